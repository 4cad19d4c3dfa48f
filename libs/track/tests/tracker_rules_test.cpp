// The rules of a Tracker step (pm/track/tracker_rules.hpp), each on its own, on
// constructed inputs and the rooms world of pm::sim (docs/odometry-faults.md).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>

#include "pm/sim/world.hpp"
#include "pm/track/tracker_rules.hpp"

namespace pm::track {
namespace {

const field::GridField2D& roomsField() {
  static const field::GridField2D f =
      field::GridField2D::build(sim::rasterize(sim::roomsWorld(), 0.05, 1.0), {2.0});
  return f;
}

match::MatchResult result(const Pose2D& pose, std::size_t points, double inliers,
                          double cost = 1.0) {
  match::MatchResult m;
  m.status = match::MatchStatus::kConverged;
  m.pose = pose;
  m.points_used = points;
  m.inlier_fraction = inliers;
  m.cost = cost;
  m.covariance = Eigen::Matrix3d::Identity() * 1e-4;
  return m;
}

TEST(ScanClock, AGapIsFourTimesTheTypicalIntervalWithJitterCountedAsTheMinimum) {
  OdometryCheckParams p;  // gap_factor 4, min_step_dt_s 0.1
  ScanClock clock;
  const ScanInterval first = clock.next(10.0, p);
  EXPECT_TRUE(std::isnan(first.dt));
  EXPECT_FALSE(first.after_gap);
  double t = 10.0;
  for (int i = 0; i < 30; ++i) {
    // Scans stamped in bunches 1 ms apart (as Intel's logger does): each counts 0.1 s.
    t += (i % 2 == 0) ? 0.001 : 0.2;
    EXPECT_FALSE(clock.next(t, p).after_gap) << i;
  }
  // The typical interval is between 0.1 and 0.2 s: 0.35 s is no gap, 1 s is one.
  EXPECT_FALSE(clock.next(t += 0.35, p).after_gap);
  const ScanInterval gap = clock.next(t += 1.0, p);
  EXPECT_TRUE(gap.after_gap);
  EXPECT_DOUBLE_EQ(gap.dt, 1.0);
  EXPECT_GT(gap.typical_dt, 0.1);
  EXPECT_LT(gap.typical_dt, 0.25);
  // The gap is left out of the mean: the next long interval is a gap again.
  EXPECT_TRUE(clock.next(t += 1.0, p).after_gap);
}

TEST(OdometryFeed, TheIncrementSinceTheLastStepAndTheTimestampsOutOfOrder) {
  OdometryFeed feed;
  EXPECT_FALSE(feed.take(false).has_value());  // no odometry yet: the static prediction
  feed.add(0.0, {1.0, 1.0, 0.0});
  feed.add(0.1, {1.2, 1.0, 0.0});
  std::optional<OdometryIncrement> inc = feed.take(false);
  ASSERT_TRUE(inc);
  EXPECT_NEAR(inc->d, 0.2, 1e-12);
  EXPECT_EQ(feed.takeTimeFault(), OdometryFault::kNone);
  inc = feed.take(false);  // nothing new: no motion
  ASSERT_TRUE(inc);
  EXPECT_EQ(inc->d, 0.0);
  feed.add(0.05, {1.3, 1.0, 0.0});  // stamped before the sample before it, still used
  EXPECT_NEAR(feed.take(false)->d, 0.1, 1e-12);
  EXPECT_EQ(feed.takeTimeFault(), OdometryFault::kTimeBackward);
  EXPECT_EQ(feed.takeTimeFault(), OdometryFault::kNone);  // cleared
  feed.add(0.2, {1.3, 1.0, 0.0});
  feed.add(0.2, {1.3, 1.0, 0.0});  // the same sample twice is no fault
  EXPECT_EQ(feed.takeTimeFault(), OdometryFault::kNone);
  feed.add(0.2, {1.4, 1.0, 0.0});  // a new pose with the same stamp
  EXPECT_EQ(feed.takeTimeFault(), OdometryFault::kTimeRepeated);
  feed.restart();  // a reset: the next increment starts at the latest sample
  feed.add(0.3, {1.5, 1.0, 0.0});
  EXPECT_NEAR(feed.take(false)->d, 0.1, 1e-12);
}

TEST(PredictStep, WithoutOdometryThePoseStaysAndTheCovarianceGrowsByTheNoOdometryNoise) {
  TrackerParams p;
  EkfState s;
  s.pose = {1.0, 2.0, 0.5};
  s.covariance = Eigen::Matrix3d::Identity() * 0.01;
  predictStep(s, std::nullopt, p);
  EXPECT_EQ(s.pose.x, 1.0);
  EXPECT_EQ(s.pose.theta, 0.5);
  EXPECT_NEAR(s.covariance(0, 0), 0.01 + 0.3 * 0.3, 1e-12);
  EXPECT_NEAR(s.covariance(2, 2), 0.01 + 0.1745 * 0.1745, 1e-12);
  // With an increment it is METHOD §3's prediction.
  EkfState a, b;
  predictStep(a, OdometryIncrement{0.3, 0.1}, p);
  predict(b, OdometryIncrement{0.3, 0.1}, p.odometry);
  EXPECT_EQ(a.pose.x, b.pose.x);
  EXPECT_TRUE(a.covariance == b.covariance);
}

TEST(Acceptance, RefusesInTheOrderOfItsReasonsAndExemptsAGoodFitFromTheLimits) {
  TrackingParams tp;  // 10 points, 0.2 inliers, 0.3 m, 10 deg, 0.85 exempts
  const Acceptance a{&tp};
  const Pose2D start{0.0, 0.0, 0.0};
  match::MatchResult failed;
  failed.reason = "empty point set";
  EXPECT_EQ(a.refusal(failed, start), Refusal::kMatchFailed);
  EXPECT_EQ(describe(Refusal::kMatchFailed, failed), "match failed: empty point set");
  EXPECT_EQ(a.refusal(result(start, 9, 1.0), start), Refusal::kTooFewPoints);
  EXPECT_EQ(a.refusal(result(start, 100, 0.1), start), Refusal::kFewInliers);
  const match::MatchResult far = result({0.5, 0.0, 0.0}, 100, 0.5);
  EXPECT_EQ(a.refusal(far, start), Refusal::kCorrectionXy);
  EXPECT_EQ(describe(Refusal::kCorrectionXy, far), "correction above max_correction_xy_m");
  EXPECT_TRUE(a.usable(far));  // usable ignores the correction
  EXPECT_EQ(a.refusal(result({0.0, 0.0, 0.3}, 100, 0.5), start), Refusal::kCorrectionTheta);
  EXPECT_TRUE(a.accepts(result({0.5, 0.0, 0.3}, 100, 0.9), start));  // fits well: exempt
  TrackingParams no_limits = tp;
  no_limits.max_correction_xy_m = no_limits.max_correction_theta_rad = 0.0;
  EXPECT_TRUE((Acceptance{&no_limits}.accepts(result({5.0, 0.0, 3.0}, 100, 0.5), start)));
  // A correction that cannot be measured is refused, not let through.
  EXPECT_FALSE(a.accepts(result({std::nan(""), 0.0, 0.0}, 100, 0.5), start));
}

TEST(EffectivePoints, ScalesPMatchByTheInliersBeyondTheCountAndLeavesTheRestAlone) {
  TrackingParams tp;
  const Pose2D at{0.0, 0.0, 0.0};
  const match::MatchResult plain = result(at, 200, 0.9);  // 180 inliers, P_match 1e-4 I
  match::MatchResult m = plain;
  effectivePoints(m, tp);  // off by default: METHOD §2 as it is
  EXPECT_TRUE(m.covariance == plain.covariance);
  tp.match_effective_points = 90.0;  // 180 inliers carry the information of 90
  effectivePoints(m, tp);
  EXPECT_TRUE(m.covariance.isApprox(2.0 * plain.covariance, 1e-12)) << m.covariance;
  tp.match_effective_points = 180.0;  // no more inliers than the count: unchanged
  m = plain;
  effectivePoints(m, tp);
  EXPECT_TRUE(m.covariance == plain.covariance);
  tp.match_effective_points = 10.0;
  match::MatchResult failed = plain;
  failed.status = match::MatchStatus::kOutsideMap;
  effectivePoints(failed, tp);  // a failed match keeps the matcher's caps
  EXPECT_TRUE(failed.covariance == plain.covariance);
}

TEST(GapSearch, AppliesAfterAGapWithAnIncrementAndWinsOnlyWhenClearlyCheaper) {
  OdometryCheckParams p;  // 0.3 m, 10 deg, recheck_cost_ratio 0.8
  const GapSearch gap{&p};
  EXPECT_TRUE(gap.applies(true, true));
  EXPECT_FALSE(gap.applies(false, true));
  EXPECT_FALSE(gap.applies(true, false));
  OdometryCheckParams off = p;
  off.gap_search_xy_m = off.gap_search_theta_rad = 0.0;
  EXPECT_FALSE(GapSearch{&off}.applies(true, true));
  EXPECT_TRUE(gap.searchVariances().isApprox(Eigen::Vector3d(0.09, 0.09, 0.1745 * 0.1745)));

  const Pose2D truth{2.0, 2.0, 0.3};
  sim::ScanParams sp;
  sp.seed = 3;
  sp.range_noise_sigma_m = 0.01;
  const PointCloud scan = sim::simulateScan(sim::roomsWorld(), truth, sp);
  TrackingParams tp;
  const Acceptance acceptance{&tp};
  match::PerfectMatcher matcher;
  const match::MatchResult own = matcher.match(roomsField(), scan, truth);
  ASSERT_TRUE(acceptance.usable(own));
  // The prediction's own match is the minimum: nothing is clearly cheaper.
  EXPECT_FALSE(gap.search(matcher, roomsField(), scan, truth, own, acceptance));
  // An own match that failed loses to the search's best, which is the minimum.
  const std::optional<match::MatchResult> after_failure =
      gap.search(matcher, roomsField(), scan, truth, match::MatchResult{}, acceptance);
  ASSERT_TRUE(after_failure);
  EXPECT_LT(std::hypot(after_failure->pose.x - truth.x, after_failure->pose.y - truth.y), 0.01);
  // The margin: the search's best wins below 0.8 of the own match's cost, not at 0.85.
  match::MatchResult dearer = own;
  dearer.cost = after_failure->cost / 0.75;
  EXPECT_TRUE(gap.search(matcher, roomsField(), scan, truth, dearer, acceptance));
  dearer.cost = after_failure->cost / 0.85;
  EXPECT_FALSE(gap.search(matcher, roomsField(), scan, truth, dearer, acceptance));
}

TEST(DoubtIncrement, TimestampsFirstThenTheLimitsThenTheGate) {
  OdometryCheckParams p;  // 2 m/s, gate 16.27
  EkfState pred;
  pred.pose = {0.0, 0.0, 0.0};
  pred.covariance = Eigen::Matrix3d::Identity() * 1e-4;
  const match::MatchResult near = result({0.001, 0.0, 0.0}, 100, 0.9);
  const match::MatchResult far = result({0.3, 0.0, 0.0}, 100, 0.9);
  const OdometryIncrement fine{0.1, 0.0}, fast{1.0, 0.0};
  EXPECT_EQ(doubtIncrement(OdometryFault::kNone, fine, 0.1, pred, near, true, p).fault,
            OdometryFault::kNone);
  const Doubt late = doubtIncrement(OdometryFault::kTimeBackward, fast, 0.1, pred, far, true, p);
  EXPECT_EQ(late.fault, OdometryFault::kTimeBackward);
  EXPECT_EQ(late.why, "odometry stamped before the sample before it");
  EXPECT_EQ(doubtIncrement(OdometryFault::kNone, fast, 0.1, pred, far, true, p).fault,
            OdometryFault::kTooFast);
  const Doubt gate = doubtIncrement(OdometryFault::kNone, fine, 0.1, pred, far, true, p);
  EXPECT_EQ(gate.fault, OdometryFault::kDisagrees);
  EXPECT_NEAR(gate.m2, 0.09 / 2e-4, 1e-6);
  EXPECT_NE(gate.why.find("(gate 16.27)"), std::string::npos) << gate.why;
  // An unusable match measures no disagreement.
  EXPECT_EQ(doubtIncrement(OdometryFault::kNone, fine, 0.1, pred, far, false, p).fault,
            OdometryFault::kNone);
  // A prediction whose covariance is singular cannot vouch for the odometry: outside.
  EkfState singular = pred;
  singular.covariance.setZero();
  match::MatchResult exact = near;
  exact.covariance.setZero();
  EXPECT_EQ(doubtIncrement(OdometryFault::kNone, fine, 0.1, singular, exact, true, p).fault,
            OdometryFault::kDisagrees);
}

TEST(Recheck, RulesOneAndTwoAlwaysRuleThreeOnlyForALargeIncrementAndAClearWin) {
  OdometryCheckParams p;  // 0.05 m, 3 deg, ratio 0.8
  const Recheck recheck{&p};
  EXPECT_TRUE(recheck.worthwhile(OdometryFault::kTooFast, {0.0, 0.0}));
  EXPECT_TRUE(recheck.worthwhile(OdometryFault::kTimeBackward, {0.0, 0.0}));
  EXPECT_FALSE(recheck.worthwhile(OdometryFault::kDisagrees, {0.04, 0.05}));
  EXPECT_TRUE(recheck.worthwhile(OdometryFault::kDisagrees, {0.06, 0.0}));
  EXPECT_TRUE(recheck.worthwhile(OdometryFault::kDisagrees, {0.0, 0.06}));
  TrackingParams tp;
  const Acceptance acc{&tp};
  const Pose2D prior{0, 0, 0}, prediction{0.1, 0, 0};
  const match::MatchResult own = result(prediction, 100, 0.9, 10.0);
  // After rule 2 any lower cost wins; after rule 3 only below 0.8 of it.
  EXPECT_TRUE(recheck.better(OdometryFault::kTooFast, result(prior, 100, 0.9, 9.0), prior, own,
                             prediction, acc));
  EXPECT_FALSE(recheck.better(OdometryFault::kDisagrees, result(prior, 100, 0.9, 9.0), prior,
                              own, prediction, acc));
  EXPECT_TRUE(recheck.better(OdometryFault::kDisagrees, result(prior, 100, 0.9, 7.9), prior,
                             own, prediction, acc));
  // A re-match the acceptance refuses explains nothing; an own match it refuses loses.
  EXPECT_FALSE(recheck.better(OdometryFault::kTooFast, result(prior, 100, 0.1, 1.0), prior, own,
                              prediction, acc));
  EXPECT_TRUE(recheck.better(OdometryFault::kDisagrees, result(prior, 100, 0.9, 50.0), prior,
                             result(prediction, 100, 0.1, 10.0), prediction, acc));
}

TEST(DegradedMatchAndStall, FewInliersGiveWayAndStillOdometryWithAMovingMatchIsAStall) {
  OdometryCheckParams p;  // degraded below 0.6; still below 1 mm / 0.1 deg; moved 2 cm / 1 deg
  EXPECT_TRUE(DegradedMatch{&p}.applies(result({}, 100, 0.59)));
  EXPECT_FALSE(DegradedMatch{&p}.applies(result({}, 100, 0.6)));
  const StallRule stall{&p};
  const Pose2D prior{1.0, 1.0, 0.0};
  EXPECT_TRUE(stall.applies({0.0005, 0.0}, result({1.03, 1.0, 0.0}, 100, 0.9), prior));
  EXPECT_TRUE(stall.applies({0.0, 0.0}, result({1.0, 1.0, 0.02}, 100, 0.9), prior));
  EXPECT_FALSE(stall.applies({0.0, 0.0}, result({1.01, 1.0, 0.0}, 100, 0.9), prior));  // jitter
  EXPECT_FALSE(stall.applies({0.01, 0.0}, result({1.03, 1.0, 0.0}, 100, 0.9), prior));  // moving
}

TEST(OutlierTrim, DropsShortReturnsInFreeSpaceKeepsWallsAndWhatLiesBeyondThem) {
  const field::GridField2D& field = roomsField();
  const Pose2D robot{2.0, 2.0, 0.0};  // 2 m from the walls x = 0 and x = 4, y = 0
  PointCloud points(3, 4);
  points.col(0) << 2.0f, 0.0f, 0.0f;  // on the wall x = 4
  points.col(1) << 1.0f, 0.0f, 0.0f;  // (3, 2): 1 m from any wall, nothing in between
  points.col(2) << 3.0f, 0.0f, 0.0f;  // (5, 2): beyond the wall x = 4, 1 m from it
  points.col(3) << NAN, 0.0f, 0.0f;
  const PointCloud kept = withoutShortOutliers(field, points, robot, 0.3);
  ASSERT_EQ(kept.cols(), 2);
  EXPECT_EQ(kept(0, 0), 2.0f);
  EXPECT_EQ(kept(0, 1), 3.0f);
  // Off by default: no trimmed match at all.
  OdometryCheckParams p;
  TrackingParams tp;
  match::PerfectMatcher matcher;
  const match::MatchResult own = result(robot, 4, 0.5);
  EXPECT_FALSE(OutlierTrim{&p}.rematch(matcher, field, points, own, robot, Acceptance{&tp}));
}

}  // namespace
}  // namespace pm::track
