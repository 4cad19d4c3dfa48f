// METHOD §4.2's rules on constructed hypothesis sets: kill, merge (against a brute-force
// greedy oracle), convergence, scoring and the margin rule (issue 27); expected values
// worked out from the rules.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "pm/global/rules.hpp"

namespace pm::global {
namespace {

Hypothesis hyp(std::uint32_t id, double x, double y, double theta, double cost,
               double inliers = 1.0) {
  Hypothesis h;
  h.id = id;
  h.pose = {x, y, theta};
  h.cost = cost;
  h.inlier_fraction = static_cast<float>(inliers);
  return h;
}

// Time of the first cycle (every dt from 0) at which a constant compass difference kills.
double killTime(double diff_rad, double dt, const GlobalParams& p, double t_max = 30.0) {
  Hypothesis h = hyp(1, 0, 0, diff_rad, 0);
  for (double t = 0.0; t <= t_max; t += dt) {
    if (compassRuleKills(h, 0.0, t == 0.0 ? 0.0 : dt, t, p)) return t;
  }
  return INFINITY;
}

TEST(CompassRule, KillsAfterTheFilteredDifferenceStaysAboveAlphaLostForTLost) {
  GlobalParams p;  // alpha_lost 45 deg, t_lost 4 s, tau 1 s
  const double dt = 0.01;
  // 60 deg: the filter output 60 (1 - exp(-t / tau)) crosses 45 at tau ln 4, the kill
  // comes t_lost after that.
  const double expected = p.compass_filter_tau_s * std::log(4.0) + p.t_lost_s;
  EXPECT_NEAR(killTime(deg2rad(60.0), dt, p), expected, 2 * dt);
  // 90 deg crosses at tau ln 2.
  EXPECT_NEAR(killTime(deg2rad(90.0), dt, p), p.compass_filter_tau_s * std::log(2.0) + 4.0, 2 * dt);
  // Below alpha_lost: never.
  EXPECT_EQ(killTime(deg2rad(40.0), dt, p), INFINITY);
  EXPECT_EQ(killTime(deg2rad(-40.0), dt, p), INFINITY);
}

TEST(CompassRule, ABurstShorterThanTLostDoesNotKill) {
  GlobalParams p;
  // A 90 deg disturbance for 3 s: the filtered difference is above 45 deg from ln 2 s to
  // 3 + ln(90 (1 - e^-3) / 45) s, i.e. 2.95 s < t_lost.
  Hypothesis h = hyp(1, 0, 0, 0, 0);
  bool killed = false;
  for (int k = 0; k <= 2000; ++k) {
    const double t = 0.01 * k;
    const double compass = t < 3.0 ? deg2rad(90.0) : 0.0;
    killed = killed || compassRuleKills(h, compass, k ? 0.01 : 0.0, t, p);
  }
  EXPECT_FALSE(killed);
  // The same disturbance for 6 s kills.
  h = hyp(1, 0, 0, 0, 0);
  for (int k = 0; k <= 2000 && !killed; ++k) {
    const double t = 0.01 * k;
    killed = compassRuleKills(h, t < 6.0 ? deg2rad(90.0) : 0.0, k ? 0.01 : 0.0, t, p);
  }
  EXPECT_TRUE(killed);
}

TEST(MergeRule, KeepsTheCheaperOfTwoCloseHypothesesWithSimilarHeading) {
  GlobalParams p;  // d_merge 0.7 m, alpha_merge 45 deg
  std::vector<Hypothesis> live = {
      hyp(1, 0.0, 0.0, 0.0, 1.0),
      hyp(2, 0.5, 0.0, 0.2, 2.0),          // within reach of 1 and 3: joins the cheaper, 3
      hyp(3, 0.8, 0.0, 0.0, 0.5),          // 0.8 m from 1: both kept
      hyp(4, 0.0, 0.1, deg2rad(50.0), 3),  // beside 1 but 50 deg off: kept
      hyp(5, 0.0, 0.69, deg2rad(44.0), 4)  // 0.69 m, 44 deg from 1 (and near 4): joins 1
  };
  const std::vector<MergeRecord> merged = mergeHypotheses(live, p);
  ASSERT_EQ(merged.size(), 2u);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  for (const MergeRecord& m : merged) {
    EXPECT_EQ(m.merged.state, HypothesisState::kMerged);
    pairs.emplace_back(m.merged.id, m.into);
  }
  std::sort(pairs.begin(), pairs.end());
  EXPECT_EQ(pairs, (std::vector<std::pair<std::uint32_t, std::uint32_t>>{{2, 3}, {5, 1}}));
  std::vector<std::uint32_t> kept;
  for (const Hypothesis& h : live) kept.push_back(h.id);
  EXPECT_EQ(kept, (std::vector<std::uint32_t>{1, 3, 4}));
}

TEST(MergeRule, SpatialHashAgreesWithBruteForceGreedy) {
  GlobalParams p;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> xy(0.0, 10.0), th(-kPi, kPi), c(0.0, 10.0);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<Hypothesis> live;
    for (std::uint32_t i = 0; i < 400; ++i)
      live.push_back(hyp(i + 1, xy(rng), xy(rng), th(rng), c(rng)));
    // Oracle: sort by cost, O(n^2) greedy.
    std::vector<Hypothesis> sorted = live;
    std::stable_sort(sorted.begin(), sorted.end(),
                     [](const Hypothesis& a, const Hypothesis& b) { return a.cost < b.cost; });
    std::vector<const Hypothesis*> kept;
    std::vector<std::pair<std::uint32_t, std::uint32_t>> expected;
    for (const Hypothesis& h : sorted) {
      const Hypothesis* into = nullptr;
      for (const Hypothesis* k : kept) {
        if (std::hypot(k->pose.x - h.pose.x, k->pose.y - h.pose.y) < p.d_merge_m &&
            std::abs(wrapAngle(k->pose.theta - h.pose.theta)) < p.alpha_merge_rad) {
          into = k;
          break;
        }
      }
      if (into) {
        expected.emplace_back(h.id, into->id);
      } else {
        kept.push_back(&h);
      }
    }
    std::vector<std::pair<std::uint32_t, std::uint32_t>> got;
    for (const MergeRecord& m : mergeHypotheses(live, p)) got.emplace_back(m.merged.id, m.into);
    std::sort(expected.begin(), expected.end());
    std::sort(got.begin(), got.end());
    EXPECT_GT(expected.size(), 50u);  // the sets are dense enough to exercise the rule
    EXPECT_EQ(got, expected) << "trial " << trial;
    EXPECT_EQ(live.size(), kept.size());
  }
}

TEST(Convergence, ConvergedOnceTConvHoldsAtMostDeltaHRemovals) {
  GlobalParams p;  // t_conv 4 s, delta_h 10
  ConvergenceMonitor m;
  m.reset(0.0);
  // 5 removals per 0.1 s cycle until t = 2.0, none after: the window (t - 4, t] holds at
  // most 10 once it starts after 1.8 s, i.e. at t = 5.8.
  double converged_at = -1.0;
  for (int k = 0; k <= 100; ++k) {
    const double t = 0.1 * k;
    const std::size_t removals = t <= 2.0 + 1e-9 ? 5 : 0;
    if (m.add(t, removals, p) && converged_at < 0) converged_at = t;
  }
  EXPECT_NEAR(converged_at, 5.8, 1e-9);

  // Nothing removed at all: converged exactly at t_conv after the start.
  m.reset(10.0);
  converged_at = -1.0;
  for (int k = 0; k <= 60; ++k) {
    if (m.add(10.0 + 0.1 * k, 0, p) && converged_at < 0) converged_at = 10.0 + 0.1 * k;
  }
  EXPECT_NEAR(converged_at, 14.0, 1e-9);

  // Removals that never slow down: never converged.
  m.reset(0.0);
  bool ever = false;
  for (int k = 0; k <= 200; ++k) ever = m.add(0.1 * k, 1, p) || ever;  // 40 per 4 s
  EXPECT_FALSE(ever);
}

TEST(Scoring, OnlyACostAtMostHalfOfEveryOtherScores) {
  GlobalParams p;  // score_ratio 0.5, score_min_inlier_fraction 0.7
  std::vector<Hypothesis> live = {hyp(1, 0, 0, 0, 3.0), hyp(2, 5, 0, 0, 1.0), hyp(3, 9, 0, 0, 2.1)};
  EXPECT_EQ(scoreCycle(live, p), 1u);
  EXPECT_EQ(live[1].score, 1);
  live[2].cost = 1.9;  // no longer at most half
  EXPECT_EQ(scoreCycle(live, p), kNone);
  live[2].cost = 2.0;  // exactly half: scores (at most)
  EXPECT_EQ(scoreCycle(live, p), 1u);
  EXPECT_EQ(live[1].score, 2);
  // A best-of-bad fit does not score.
  live[1].inlier_fraction = 0.6f;
  EXPECT_EQ(scoreCycle(live, p), kNone);
  // One survivor: "every other" is vacuous, it scores if it fits.
  std::vector<Hypothesis> one = {hyp(7, 0, 0, 0, 4.0, 0.9)};
  EXPECT_EQ(scoreCycle(one, p), 0u);
  std::vector<Hypothesis> none;
  EXPECT_EQ(scoreCycle(none, p), kNone);
}

Hypothesis windowed(std::uint32_t id, double window_cost, double inliers = 1.0) {
  Hypothesis h = hyp(id, id, 0, 0, 0, inliers);
  h.window_cost = static_cast<float>(window_cost);
  return h;
}

TEST(MarginRule, TheViewIsTheLowestWindowedCostAgainstTheNextLowest) {
  std::vector<Hypothesis> live = {windowed(1, 0.8), windowed(2, 0.2), windowed(3, 0.5),
                                  windowed(4, -1.0)};  // 4: not matched yet, no part
  const MarginView v = marginOf(live);
  EXPECT_EQ(v.best, 1u);
  EXPECT_NEAR(v.ratio, 0.2 / 0.5, 1e-6);  // costs are floats
  live[2].state = HypothesisState::kKilled;  // dead ones take no part either
  EXPECT_NEAR(marginOf(live).ratio, 0.2 / 0.8, 1e-6);
  // Alone: ratio 0; nobody matched yet: no best.
  EXPECT_DOUBLE_EQ(marginOf({windowed(9, 0.3)}).ratio, 0.0);
  EXPECT_EQ(marginOf({windowed(9, -1.0)}).best, kNone);
  // Two perfect fits: no margin at all.
  EXPECT_DOUBLE_EQ(marginOf({windowed(1, 0.0), windowed(2, 0.0)}).ratio, 1.0);
}

TEST(MarginRule, ChoosesOnlyPastTheMinimumTimeWithTheMarginAndAGoodFit) {
  GlobalParams p;
  p.margin_ratio = 0.5;
  p.margin_min_time_s = 2.0;  // score_min_inlier_fraction 0.7
  std::vector<Hypothesis> live = {windowed(1, 1.0), windowed(2, 0.5), windowed(3, 1.5)};
  EXPECT_EQ(marginChoice(live, marginOf(live), 2.0, p), 1u);     // 0.5 = 0.5 x 1.0: at most, chosen
  EXPECT_EQ(marginChoice(live, marginOf(live), 1.99, p), kNone);  // too early
  live[1].window_cost = 0.51f;                    // just above the margin
  EXPECT_EQ(marginChoice(live, marginOf(live), 5.0, p), kNone);
  live[1].window_cost = 0.3f;
  live[1].inlier_fraction = 0.69f;  // a best of bad fits is never chosen
  EXPECT_EQ(marginChoice(live, marginOf(live), 5.0, p), kNone);
  live[1].inlier_fraction = 0.71f;
  EXPECT_EQ(marginChoice(live, marginOf(live), 5.0, p), 1u);
}

TEST(MarginHold, ChoosesTheSameBestOnceItHasHeldTheRatioForTheHoldTime) {
  GlobalParams p;
  p.margin_hold_s = 2.0;
  p.margin_hold_ratio = 0.5;
  p.margin_min_time_s = 2.0;  // score_min_inlier_fraction 0.7
  std::vector<Hypothesis> live = {windowed(1, 1.0), windowed(2, 0.45), windowed(3, 1.5)};
  MarginHold hold;
  const auto update = [&](double t, double age_s) {
    return hold.update(live, marginOf(live), t, age_s, p);
  };
  // Before margin_min_time_s nothing counts: the run starts at age 2 (t 12).
  EXPECT_EQ(update(11.0, 1.0), kNone);
  EXPECT_EQ(update(12.0, 2.0), kNone);
  EXPECT_EQ(update(13.9, 3.9), kNone);  // held 1.9 s
  EXPECT_EQ(update(14.0, 4.0), 1u);     // held 2 s: chosen
  // A cycle above the ratio ends the run; the next starts again from zero.
  live[1].window_cost = 0.55f;
  EXPECT_EQ(update(14.5, 4.5), kNone);
  live[1].window_cost = 0.45f;
  EXPECT_EQ(update(15.0, 5.0), kNone);
  EXPECT_EQ(update(16.9, 6.9), kNone);
  EXPECT_EQ(update(17.0, 7.0), 1u);
  // Another hypothesis taking the lead is another run, even within the ratio.
  hold.reset();
  EXPECT_EQ(update(20.0, 10.0), kNone);
  live[0].window_cost = 0.2f;  // 1 is now the best, 0.2 / 0.45 = 0.44
  EXPECT_EQ(update(21.0, 11.0), kNone);
  EXPECT_EQ(update(22.5, 12.5), kNone);  // 1.5 s of 1's lead
  EXPECT_EQ(update(23.0, 13.0), 0u);
  // A poor fit is never held, and 0 s turns the rule off.
  hold.reset();
  live[0].inlier_fraction = 0.69f;
  EXPECT_EQ(update(30.0, 20.0), kNone);
  EXPECT_EQ(update(40.0, 30.0), kNone);
  live[0].inlier_fraction = 1.0f;
  p.margin_hold_s = 0.0;
  EXPECT_EQ(update(50.0, 40.0), kNone);
  EXPECT_EQ(update(60.0, 50.0), kNone);
}

TEST(PriorRule, KillsAHypothesisWhoseStartLiesBeyondTheMarginOutsideTheRegion) {
  GlobalParams p;
  EXPECT_EQ((PriorRule{&p, Pose2D{}}.check(hyp(1, 50, 50, 0, 0))), KillReason::kNone);  // no region
  p.prior_x_min_m = -10.0;  // the -x half of a field
  p.prior_x_max_m = 0.0;
  p.prior_y_min_m = -10.0;
  p.prior_y_max_m = 10.0;
  p.prior_margin_m = 1.0;
  // The robot drove 4 m along +x since the hypotheses were laid: `back` takes a pose 4 m
  // back along its own heading.
  const Pose2D back = inverse(Pose2D{4.0, 0.0, 0.0});
  const PriorRule rule{&p, back};
  EXPECT_EQ(rule.check(hyp(1, 3.0, 0, 0, 0)), KillReason::kNone);   // started at -1: inside
  EXPECT_EQ(rule.check(hyp(2, 4.9, 0, 0, 0)), KillReason::kNone);   // at 0.9: within the margin
  EXPECT_EQ(rule.check(hyp(3, 5.1, 0, 0, 0)), KillReason::kOutsidePrior);  // at 1.1
  // Heading pi: "4 m back" is towards +x, so the same place started at 7 m: outside.
  EXPECT_EQ(rule.check(hyp(4, 3.0, 0, kPi, 0)), KillReason::kOutsidePrior);
  EXPECT_NEAR(p.outsidePriorRegion(1.0, 11.0), std::hypot(1.0, 1.0), 1e-12);  // a corner
  EXPECT_DOUBLE_EQ(p.outsidePriorRegion(-5.0, 0.0), 0.0);
  EXPECT_STREQ(toString(KillReason::kOutsidePrior), "outside_prior");
}

}  // namespace
}  // namespace pm::global
