// The LOST rules of pm/localize/lost_rules.hpp one by one, on constructed steps, and the
// Localizer's params checked where it is made.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "pm/common/params.hpp"
#include "pm/localize/localizer.hpp"
#include "pm/localize/lost_rules.hpp"
#include "sim_drive.hpp"

namespace pm::localize {
namespace {

TEST(InlierWindow, LostAfterTimeSBelowTheThresholdOfTheFilteredFraction) {
  LostParams p;  // min 0.5, tau 1 s, time 2.5 s
  InlierWindow w;
  w.reset(1.0);
  w.add(0.0, 0.0, 0.0, p);  // dt 0: the filter does not move
  EXPECT_DOUBLE_EQ(w.filtered(), 1.0);
  double t = 0.0;
  // Fraction 0.2 at 10 Hz: 0.2 + 0.8 exp(-t / 1 s) falls below 0.5 at t = ln(8 / 3) =
  // 0.98 s, so the bad run starts at the step at 1.0 s.
  while (w.good(p)) w.add(t += 0.1, 0.1, 0.2, p);
  ASSERT_TRUE(w.badSince());
  const double bad_from = *w.badSince();
  EXPECT_NEAR(bad_from, 1.0, 1e-9);
  EXPECT_NEAR(w.filtered(), 0.2 + 0.8 * std::exp(-bad_from / p.filter_tau_s), 1e-9);
  while (t < bad_from + 2.4) w.add(t += 0.1, 0.1, 0.2, p);
  EXPECT_FALSE(w.lost(t, p));
  w.add(t += 0.2, 0.2, 0.2, p);
  EXPECT_TRUE(w.lost(t, p));
  // A good stretch ends the bad run; a restart clears it without touching the filter.
  while (!w.good(p)) w.add(t += 0.1, 0.1, 1.0, p);
  EXPECT_FALSE(w.badSince());
  w.add(t += 5.0, 5.0, 0.0, p);
  EXPECT_TRUE(w.badSince());
  const double f = w.filtered();
  w.clearBadRun();
  EXPECT_FALSE(w.badSince());
  EXPECT_EQ(w.filtered(), f);
}

TEST(LostEvidence, GrowsOnlyOnUnusedMatchesDrainsOnGoodFitsAndNeedsARunOfRejections) {
  LostParams p;  // 0.4, limit 0.2, step cap 0.5 s, 3 scans
  LostEvidence e;
  // f = 0.1 on a rejected match: (0.4 - 0.1) x 0.1 s per step.
  EXPECT_FALSE(e.add(0.1, 0.1, false, p));
  EXPECT_NEAR(e.sum(), 0.03, 1e-12);
  // A used match on a poor scan (the tracker's rules handled it) adds nothing.
  EXPECT_FALSE(e.add(0.1, 0.1, true, p));
  EXPECT_NEAR(e.sum(), 0.03, 1e-12);
  // A good fit drains, down to 0 and no further.
  e.add(0.9, 1.0, true, p);
  EXPECT_EQ(e.sum(), 0.0);
  // dt is capped at evidence_max_step_s: 0.3 x 0.5 per step. Above the limit after one
  // step, but LOST only with the third rejection in a row.
  EXPECT_FALSE(e.add(0.1, 10.0, false, p));
  EXPECT_NEAR(e.sum(), 0.15, 1e-12);
  EXPECT_FALSE(e.add(0.1, 10.0, false, p));
  EXPECT_TRUE(e.add(0.1, 10.0, false, p));
  e.reset();
  EXPECT_EQ(e.sum(), 0.0);
  EXPECT_FALSE(e.add(0.1, 10.0, false, p));  // the run starts again
}

TEST(GoodPose, CarriedByTheOdometrySinceItWasSet) {
  GoodPose g;
  EXPECT_FALSE(g.carriedTo(Pose2D{}));
  g.set({1.0, 2.0, kPi / 2}, Pose2D{10.0, 0.0, 0.0});
  // The odometry moved 1 m forward: so does the pose, along its own heading.
  const std::optional<Pose2D> s = g.carriedTo(Pose2D{11.0, 0.0, 0.0});
  ASSERT_TRUE(s);
  EXPECT_NEAR(s->x, 1.0, 1e-12);
  EXPECT_NEAR(s->y, 3.0, 1e-12);
  // Without odometry the pose is the seed as it was.
  g.set({1.0, 2.0, 0.0}, std::nullopt);
  EXPECT_NEAR(g.carriedTo(Pose2D{11.0, 0.0, 0.0})->x, 1.0, 1e-12);
}

TEST(CompassTrust, ALostSoonAfterACompassDecisionDistrustsTheCompass) {
  LostParams p;  // 30 s
  CompassTrust c;
  EXPECT_FALSE(c.distrusted(10.0, p));
  c.decided(10.0, true);
  EXPECT_TRUE(c.distrusted(39.0, p));
  EXPECT_NEAR(c.since(39.0), 29.0, 1e-12);
  EXPECT_FALSE(c.distrusted(40.0, p));
  c.decided(10.0, false);  // decided without the compass: nothing to distrust
  EXPECT_FALSE(c.distrusted(11.0, p));
  c.decided(10.0, true);
  c.reset();  // tracking from a given pose
  EXPECT_FALSE(c.distrusted(11.0, p));
}

TEST(FitAtEstimate, TheFractionOfTheScanThatFitsAtTheStepsEstimate) {
  const auto& r = test::rooms();
  const Pose2D truth{2.0, 2.0, 0.3};
  sim::ScanParams sp;
  sp.range_noise_sigma_m = 0.0;
  const PointCloud scan = sim::simulateScan(r.world, truth, sp);
  match::PerfectMatcher checker;
  track::StepResult step;
  step.state.pose = truth;
  step.match.points_used = 0;  // no match: every point counts
  EXPECT_GT(fitAtEstimate(checker, r.field, scan, step), 0.95);
  step.state.pose = {2.5, 2.4, 0.3 + 0.3};  // 0.6 m and 17 deg off
  EXPECT_LT(fitAtEstimate(checker, r.field, scan, step), 0.3);
}

// Counted once for both uses: the fast rule's f over the points the matcher used, the
// background search's over all of them (its own scanFit, evaluated apart, is the oracle).
TEST(InliersAtEstimate, OneCountServesTheFastRuleAndTheBackgroundSearch) {
  const auto& r = test::rooms();
  const Pose2D truth{2.0, 2.0, 0.3};
  const PointCloud scan = sim::simulateScan(r.world, truth, sim::ScanParams{});
  match::PerfectMatcher checker;
  track::StepResult step;
  step.state.pose = {2.1, 2.0, 0.35};
  step.match.points_used = static_cast<std::size_t>(scan.cols()) / 2;
  InliersAtEstimate at(checker, r.field, scan, step);
  const std::size_t n = at.count();
  ASSERT_GT(n, 0u);
  EXPECT_EQ(at.fastRuleFit(), static_cast<double>(n) / static_cast<double>(scan.cols() / 2));
  EXPECT_EQ(at.scanFit(), scanFit(checker, r.field, scan, step.state.pose));
  EXPECT_EQ(at.count(), n);
  const PointCloud none(3, 0);
  step.match.points_used = 0;
  EXPECT_EQ(InliersAtEstimate(checker, r.field, none, step).scanFit(), 0.0);
  EXPECT_EQ(InliersAtEstimate(checker, r.field, none, step).fastRuleFit(), 0.0);
}

// CONVENTIONS §11: the Localizer checks every part of its params where it is made.
std::string constructorError(const LocalizerParams& p) {
  try {
    Localizer loc(test::rooms().field, test::rooms().occ, p);
  } catch (const ParamError& e) {
    return e.what();
  }
  return "";
}

TEST(LocalizerParams, EachPartOutOfRangeThrowsFromTheConstructorWithItsSectionAndKey) {
  EXPECT_EQ(constructorError({}), "");
  LocalizerParams p;
  p.lost.evidence_min_scans = 0;
  EXPECT_EQ(constructorError(p),
            "[lost] evidence_min_scans = 0: expected an integer in [1, 1000000]");
  p = {};
  p.lost.min_inlier_fraction = 1.5;
  EXPECT_EQ(constructorError(p), "[lost] min_inlier_fraction = 1.5: expected a value in [0, 1]");
  p = {};
  p.background.max_ratio = 2.0;
  EXPECT_EQ(constructorError(p), "[background] max_ratio = 2: expected a value in [0, 1]");
  p = {};
  p.global.h_score = -1;
  EXPECT_EQ(constructorError(p), "[global] h_score = -1: expected an integer in [0, 1000000]");
  p = {};
  p.tracking.odometry_check.min_step_dt_s = 0.0;
  EXPECT_EQ(constructorError(p),
            "[odometry_check] min_step_dt_s = 0: expected a value in [0.001, 10]");
}

}  // namespace
}  // namespace pm::localize
