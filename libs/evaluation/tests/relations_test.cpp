// The relations metric (Kuemmerle et al. 2009): the reader, relations from a reference,
// and evaluateRelations against analytically known errors.

#include <gtest/gtest.h>

#include <cmath>

#include "pm_test_util.hpp"
#include "pm/io/error.hpp"
#include "pm/evaluation/relations.hpp"

namespace pm::evaluation {
namespace {

TEST(Relations, ParsesTheFreiburgFormat) {
  const std::string text =
      "# t1 t2 x y z roll pitch yaw\n"
      "\n"
      "10.5 11.0 0.25 -0.1 0 0 0 0.05\n"
      "  11.0 12.0   1e-1 2 0.0 0.0 0.0 -3.0  # trailing comment\n"
      "12 13 0 0 0 0 0 6.5\n";
  const std::string path = pm::test::makeTempDir("relations") + "/intel.relations";
  pm::test::writeFile(path, text);
  const std::vector<Relation> r = readRelations(path);
  ASSERT_EQ(r.size(), 3u);
  EXPECT_DOUBLE_EQ(r[0].t1, 10.5);
  EXPECT_DOUBLE_EQ(r[0].t2, 11.0);
  EXPECT_DOUBLE_EQ(r[0].delta.x, 0.25);
  EXPECT_DOUBLE_EQ(r[0].delta.y, -0.1);
  EXPECT_DOUBLE_EQ(r[0].delta.theta, 0.05);
  EXPECT_DOUBLE_EQ(r[1].delta.x, 0.1);
  EXPECT_DOUBLE_EQ(r[1].delta.theta, -3.0);
  EXPECT_NEAR(r[2].delta.theta, 6.5 - 2 * kPi, 1e-12);  // wrapped
  EXPECT_THROW(readRelations(path + ".missing"), pm::io::InputError);
}

void expectBadLine(const std::string& text, const std::string& place, const std::string& what) {
  try {
    parseRelations(text, "x.relations");
    ADD_FAILURE() << "accepted: " << text;
  } catch (const pm::io::InputError& e) {
    EXPECT_EQ(e.file(), "x.relations");
    EXPECT_EQ(e.place(), place) << e.what();
    EXPECT_NE(e.message().find(what), std::string::npos) << e.what();
  }
}

TEST(Relations, RejectsMalformedLinesNamingThem) {
  const std::string ok = "1 2 0 0 0 0 0 0\n";
  expectBadLine("# header\n" + ok + "1 2 0 0 0 0 0\n", "line 3", "expected 8 fields");
  expectBadLine(ok + "1 2 0 0 0 0 0 0 9\n", "line 2", "got 9");
  expectBadLine(ok + ok + "1 2 zero 0 0 0 0 0\n", "line 3", "field x is 'zero'");
  expectBadLine("1 2 0 0 0 0 0 nan\n", "line 1", "field yaw");
  expectBadLine("1 2 0 0 0 0 0 0.5rad\n", "line 1", "expected a finite number");
}

// Points on a circle of radius 4 m, heading along it: every step is a chord of the same
// length 2 R sin(dphi / 2) and turns by dphi.
constexpr double kR = 4.0, kDphi = 0.05;
Reference circle(int n, bool logger_time = false, double dt = 0.1) {
  Reference ref;
  ref.logger_time = logger_time;
  for (int i = 0; i < n; ++i) {
    const double a = kDphi * i;
    ref.poses.push_back(
        {50.0 + dt * i, {kR * std::cos(a), kR * std::sin(a), wrapAngle(a + kPi / 2)}});
  }
  return ref;
}

std::vector<EstimatedPose> estimatesOf(const Reference& ref) {
  std::vector<EstimatedPose> est;
  for (const ReferencePose& r : ref.poses) est.push_back({r.t, r.t + 1000.0, r.pose, {}});
  return est;
}

TEST(Relations, FromReferenceAreTheConsecutiveSteps) {
  const Reference ref = circle(10);
  const std::vector<Relation> r = relationsFromReference(ref);
  ASSERT_EQ(r.size(), 9u);
  const double chord = 2 * kR * std::sin(kDphi / 2);
  for (std::size_t i = 0; i < r.size(); ++i) {
    EXPECT_DOUBLE_EQ(r[i].t1, ref.poses[i].t);
    EXPECT_DOUBLE_EQ(r[i].t2, ref.poses[i + 1].t);
    EXPECT_NEAR(std::hypot(r[i].delta.x, r[i].delta.y), chord, 1e-12);
    EXPECT_NEAR(r[i].delta.theta, kDphi, 1e-12);
  }
  EXPECT_EQ(relationsFromReference(ref, 3).size(), 7u);
  EXPECT_TRUE(relationsFromReference(circle(1)).empty());
}

TEST(Relations, PerfectEstimateScoresZero) {
  const Reference ref = circle(100);
  const RelationStats s =
      evaluateRelations(estimatesOf(ref), relationsFromReference(ref), false, false);
  EXPECT_EQ(s.n, 99u);
  EXPECT_EQ(s.unmatched, 0u);
  EXPECT_NEAR(s.trans_mean_m, 0.0, 1e-12);
  EXPECT_NEAR(s.rot_mean_deg, 0.0, 1e-9);
  EXPECT_NEAR(s.trans_sq_mean_m2, 0.0, 1e-20);
  EXPECT_NEAR(s.rot_sq_mean_deg2, 0.0, 1e-15);
}

TEST(Relations, BlindToARigidMotionOfTheWholeEstimate) {
  // Unlike the absolute error: the paper's reason for the metric.
  const Reference ref = circle(100);
  std::vector<EstimatedPose> est = estimatesOf(ref);
  for (EstimatedPose& e : est) e.pose = compose({3.0, -2.0, 0.7}, e.pose);
  const RelationStats s = evaluateRelations(est, relationsFromReference(ref), false, false);
  EXPECT_EQ(s.n, 99u);
  EXPECT_NEAR(s.trans_mean_m, 0.0, 1e-12);
  EXPECT_NEAR(s.rot_mean_deg, 0.0, 1e-9);
}

TEST(Relations, ConstantHeadingBias) {
  // Every estimated heading off by b, positions right: each estimated step is the true
  // chord d seen rotated by -b, so |e.xy| = |R(-b) d - d| = 2 |d| sin(b / 2); e.theta = 0.
  const double b = deg2rad(3.0);
  const Reference ref = circle(100);
  std::vector<EstimatedPose> est = estimatesOf(ref);
  for (EstimatedPose& e : est) e.pose.theta = wrapAngle(e.pose.theta + b);
  const RelationStats s = evaluateRelations(est, relationsFromReference(ref), false, false);
  const double chord = 2 * kR * std::sin(kDphi / 2);
  const double expected = 2 * chord * std::sin(b / 2);
  EXPECT_EQ(s.n, 99u);
  EXPECT_NEAR(s.trans_mean_m, expected, 1e-12);
  EXPECT_NEAR(s.trans_std_m, 0.0, 1e-12);
  EXPECT_NEAR(s.trans_sq_mean_m2, expected * expected, 1e-14);
  EXPECT_NEAR(s.rot_mean_deg, 0.0, 1e-9);
}

TEST(Relations, KnownPerStepError) {
  // The estimate integrates every true step composed with the same error e, so every
  // relation's error is e itself: |e.xy| = hypot(0.02, 0.01), |e.theta| = 0.5 deg. Every
  // other step is right, which halves the means and makes std = mean (values a or 0).
  const Pose2D e{0.02, -0.01, deg2rad(0.5)};
  const Reference ref = circle(101);
  const std::vector<Relation> rel = relationsFromReference(ref);
  std::vector<EstimatedPose> est = estimatesOf(ref);
  for (std::size_t i = 1; i < est.size(); ++i) {
    const Pose2D step = i % 2 ? compose(rel[i - 1].delta, e) : rel[i - 1].delta;
    est[i].pose = compose(est[i - 1].pose, step);
  }
  const RelationStats s = evaluateRelations(est, rel, false, false);
  const double a = std::hypot(0.02, 0.01), r = 0.5;
  ASSERT_EQ(s.n, 100u);
  for (std::size_t i = 0; i < s.n; ++i) {
    EXPECT_NEAR(s.trans_error_m[i], i % 2 ? 0.0 : a, 1e-12) << i;
    EXPECT_NEAR(s.rot_error_deg[i], i % 2 ? 0.0 : r, 1e-9) << i;
  }
  EXPECT_NEAR(s.trans_mean_m, a / 2, 1e-12);
  EXPECT_NEAR(s.trans_std_m, a / 2, 1e-12);
  EXPECT_NEAR(s.rot_mean_deg, r / 2, 1e-9);
  EXPECT_NEAR(s.rot_std_deg, r / 2, 1e-9);
  EXPECT_NEAR(s.trans_sq_mean_m2, a * a / 2, 1e-14);
  EXPECT_NEAR(s.trans_sq_std_m2, a * a / 2, 1e-14);
  EXPECT_NEAR(s.rot_sq_mean_deg2, r * r / 2, 1e-9);
  EXPECT_NEAR(s.rot_sq_std_deg2, r * r / 2, 1e-9);
}

TEST(Relations, TimeBaseAndTolerance) {
  // A corrected CARMEN log's relations are on the logger clock (here t + 1000).
  Reference logger = circle(50, true);
  for (ReferencePose& p : logger.poses) p.t += 1000.0;
  const std::vector<EstimatedPose> est = estimatesOf(circle(50));
  const std::vector<Relation> rel = relationsFromReference(logger);
  RelationStats s = evaluateRelations(est, rel, true, false);
  EXPECT_EQ(s.n, 49u);
  EXPECT_EQ(s.unmatched, 0u);
  s = evaluateRelations(est, rel, false, false);  // the wrong clock matches nothing
  EXPECT_EQ(s.n, 0u);
  EXPECT_EQ(s.unmatched, 49u);
  EXPECT_DOUBLE_EQ(s.trans_mean_m, 0.0);

  // One pose a second, so a late estimate cannot stand in for its neighbour.
  const Reference slow = circle(50, false, 1.0);
  const std::vector<Relation> slow_rel = relationsFromReference(slow);
  std::vector<EstimatedPose> late = estimatesOf(slow);
  for (EstimatedPose& e : late) e.t += 0.04;
  EXPECT_EQ(evaluateRelations(late, slow_rel, false, false).n, 49u);
  for (EstimatedPose& e : late) e.t += 0.02;  // 0.06 s > 0.05 s
  s = evaluateRelations(late, slow_rel, false, false);
  EXPECT_EQ(s.n, 0u);
  EXPECT_EQ(s.unmatched, 49u);
  EXPECT_EQ(evaluateRelations(late, slow_rel, false, false, 0.07).n, 49u);
}

TEST(Relations, LaserPosesGoThroughTheMount) {
  // Reference = laser poses compose(robot, mount); the estimate's robot poses are exact.
  const Pose2D mount{0.3, 0.1, 0.2};
  const Reference robots = circle(60);
  Reference laser = robots;
  laser.laser_poses = true;
  for (ReferencePose& p : laser.poses) p.pose = compose(p.pose, mount);
  std::vector<EstimatedPose> est = estimatesOf(robots);
  for (EstimatedPose& e : est) e.mount = mount;
  const std::vector<Relation> rel = relationsFromReference(laser);
  RelationStats s = evaluateRelations(est, rel, false, true);
  EXPECT_EQ(s.n, 59u);
  EXPECT_NEAR(s.trans_mean_m, 0.0, 1e-12);
  EXPECT_NEAR(s.rot_mean_deg, 0.0, 1e-9);
  // Robot-frame steps compared with laser-frame steps: the lever arm shows up.
  s = evaluateRelations(est, rel, false, false);
  EXPECT_GT(s.trans_mean_m, 1e-3);
}

}  // namespace
}  // namespace pm::evaluation
