// Global localisation on the Radish logs (dataset tier): from start scans spread over the
// Intel and FR079 logs, no initial pose, the chosen pose against the SLAM-corrected
// keyframes; with a reference compass (sigma 5 deg) and without a compass; a kidnapped
// robot (two distant parts of the Intel log spliced); a compass wrong by 90 degrees.
// Missing data is a failure (CONVENTIONS §5). Thresholds are the issue's.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <vector>

#include "radish_harness.hpp"

namespace pm::test {
namespace {

const std::string kDir = PM_SHARED_DATASETS "/radish/";

bool haveFiles(const std::vector<std::string>& files) {
  bool ok = true;
  for (const std::string& f : files) {
    if (!std::filesystem::exists(f)) {
      ADD_FAILURE() << "dataset file missing: " << f;
      ok = false;
    }
  }
  return ok;
}

std::unique_ptr<RadishData> load(const std::string& which, double compass_bias_deg = 0.0) {
  const auto [raw, corrected] = radishFiles(kDir, which);
  if (!haveFiles({raw, corrected})) return nullptr;
  evaluation::ReferenceCompassParams compass;  // sigma 5 deg, seed 1
  compass.bias_rad = deg2rad(compass_bias_deg);
  auto d = std::make_unique<RadishData>(loadRadish(which, raw, corrected, compass));
  // Every keyframe found its raw scan by its ranges: the reference is complete.
  EXPECT_EQ(d->matched_keyframes, d->keyframes);
  return d;
}

constexpr int kStarts = 50;        // per log and compass mode (the issue asks for >= 20)
constexpr double kMaxLogS = 60.0;  // no decision by then counts as "no decision"

// Runs every start, prints one line each and the summary, checks the thresholds.
void checkStarts(const RadishData& d, bool use_compass, double min_success) {
  const std::vector<std::size_t> starts = spreadStarts(d, kStarts, kMaxLogS);
  ASSERT_EQ(starts.size(), static_cast<std::size_t>(kStarts));
  std::size_t correct = 0, wrong = 0, none = 0;
  std::vector<double> log_s, cpu_s, cycle_s;
  for (std::size_t s : starts) {
    const StartOutcome o = runGlobalFrom(d, s, use_compass, global::GlobalParams{}, kMaxLogS);
    if (o.decided) {
      (o.correct ? correct : wrong) += 1;
      log_s.push_back(o.log_time_s);
      cpu_s.push_back(o.cpu_s);
    } else {
      ++none;
    }
    cycle_s.push_back(o.max_cycle_cpu_s);
    std::printf(
        "  %s start scan %5zu: %-11s %6.3f m %6.2f deg  log %5.1f s  cpu %.3f s "
        "(worst cycle %.1f ms)  %4zu hypotheses, %d survivors, attempt %d\n",
        d.name.c_str(), s, o.decided ? (o.correct ? "correct" : "WRONG") : "no decision",
        o.position_error_m, o.heading_error_deg, o.log_time_s, o.cpu_s, 1e3 * o.max_cycle_cpu_s,
        o.hypotheses, o.survivors, o.attempts);
  }
  // The log's scan period, for "runs at the log's rate".
  std::vector<double> periods;
  for (std::size_t i = 1; i < d.scans.size(); ++i)
    periods.push_back(d.scans[i].t - d.scans[i - 1].t);
  const double n = static_cast<double>(starts.size());
  std::printf(
      "%s, %s: %zu correct, %zu wrong, %zu no decision of %zu starts; start to "
      "decision: log time median %.1f s, max %.1f s; CPU median %.3f s, max %.3f s\n",
      d.name.c_str(), use_compass ? "reference compass (sigma 5 deg)" : "no compass", correct,
      wrong, none, starts.size(), evaluation::quantile(log_s, 0.5),
      evaluation::quantile(log_s, 1.0), evaluation::quantile(cpu_s, 0.5),
      evaluation::quantile(cpu_s, 1.0));
  std::printf(
      "%s: worst single cycle %.1f ms (median over starts %.1f ms); the log's median "
      "scan period %.0f ms\n",
      d.name.c_str(), 1e3 * evaluation::quantile(cycle_s, 1.0),
      1e3 * evaluation::quantile(cycle_s, 0.5), 1e3 * evaluation::quantile(periods, 0.5));
  ::testing::Test::RecordProperty("correct", static_cast<int>(correct));
  ::testing::Test::RecordProperty("wrong", static_cast<int>(wrong));
  ::testing::Test::RecordProperty("no_decision", static_cast<int>(none));
  EXPECT_GE(static_cast<double>(correct) / n, min_success);
  // Issue 27: no wrong decision, none undecided, and a median of at most 5 s of log.
  EXPECT_EQ(wrong, 0u);
  EXPECT_EQ(none, 0u);
  EXPECT_LE(evaluation::quantile(log_s, 0.5), 5.0);
}

TEST(RadishGlobal, IntelWithReferenceCompass) {
  const auto d = load("intel");
  ASSERT_TRUE(d);
  checkStarts(*d, true, 0.95);
}

TEST(RadishGlobal, IntelWithoutCompass) {
  const auto d = load("intel");
  ASSERT_TRUE(d);
  checkStarts(*d, false, 0.90);
}

TEST(RadishGlobal, Fr079WithReferenceCompass) {
  const auto d = load("fr079");
  ASSERT_TRUE(d);
  checkStarts(*d, true, 0.95);
}

TEST(RadishGlobal, Fr079WithoutCompass) {
  const auto d = load("fr079");
  ASSERT_TRUE(d);
  checkStarts(*d, false, 0.90);
}

// Tracking from the reference pose at a0 until a1, then the robot is carried to b0 with its
// odometry continuing (splice): when it went LOST and when it tracked the right pose
// again (log time after the jump, on a clock that never runs back: the raw stamps now and
// then do), whether it tracked right before, and the wrong poses it published after the
// LOST (a wrong recovery).
struct KidnapRun {
  bool tracked_before = true;
  std::optional<double> lost_at, back_at;
  int wrong_after_lost = 0;
};

KidnapRun runKidnap(const RadishData& d, const SpliceScans& k, bool use_compass,
                    const localize::LocalizerParams& params) {
  localize::Localizer loc(d.map.field, d.map.occupancy, params);
  loc.startTracking(*d.scans[k.a0].truth, use_compass);
  const std::vector<Item> items = splice(d, k.a0, k.a1, k.b0);
  const double t_jump = spliceTime(d, items, k.a0, k.a1);
  KidnapRun o;
  double clock = -INFINITY;  // log time, never back
  replay(d, items, 0, loc, use_compass, [&](const Item& it, const localize::LocalizerStep& s) {
    clock = std::max(clock, it.t);
    double dist = 0.0, dth = 0.0;
    if (s.pose_valid) poseError(d.scans[it.scan], s.estimate.pose, &dist, &dth);
    const bool right = dist < 0.3 && dth < 10.0;
    if (clock < t_jump) {
      o.tracked_before = o.tracked_before && s.state == localize::LocalizerState::kTracking && right;
      return true;
    }
    if (!o.lost_at && s.state == localize::LocalizerState::kLost) o.lost_at = clock - t_jump;
    if (o.lost_at && s.pose_valid && (dist > 1.0 || dth > 20.0)) ++o.wrong_after_lost;
    if (o.lost_at && !o.back_at && s.state == localize::LocalizerState::kTracking && right) {
      o.back_at = clock - t_jump;
    }
    return clock - t_jump < 60.0;
  });
  return o;
}

// The four splices of the docs (more than 10 m each): LOST, global localisation, and
// TRACKING at the right pose again within 20 s of log time after the jump.
TEST(RadishGlobal, IntelKidnappedRobotRecoversWithin20s) {
  const auto d = load("intel");
  ASSERT_TRUE(d);
  for (const SpliceScans k : {SpliceScans{3000, 3300, 11000}, SpliceScans{9000, 9300, 5000},
                              SpliceScans{7500, 7800, 2500}, SpliceScans{10500, 10800, 4000}}) {
    const Pose2D& from = *d->scans[k.a1 - 1].truth;
    const Pose2D& to = *d->scans[k.b0].truth;
    ASSERT_GT(std::hypot(from.x - to.x, from.y - to.y), 10.0);
    for (bool use_compass : {true, false}) {
      const KidnapRun r =
          runKidnap(*d, k, use_compass, localizerParams(*d, global::GlobalParams{}));
      std::printf(
          "kidnap scan %zu -> %zu (%.1f m), %s: LOST after %.1f s, tracking the right "
          "pose after %.1f s\n",
          k.a1, k.b0, std::hypot(from.x - to.x, from.y - to.y),
          use_compass ? "reference compass" : "no compass", r.lost_at.value_or(-1.0),
          r.back_at.value_or(-1.0));
      EXPECT_TRUE(r.tracked_before);
      ASSERT_TRUE(r.lost_at) << k.a1 << " -> " << k.b0;
      ASSERT_TRUE(r.back_at) << k.a1 << " -> " << k.b0;
      EXPECT_LE(*r.back_at, 20.0) << k.a1 << " -> " << k.b0;
    }
  }
}

// Issue 27's kidnap figures on 10 splices spread over each log (spreadSplices; the same
// as bench/decide/kidnap_times): with the background search (radish.ini's, which gives the
// search 80 points per hypothesis) the LOST comes within 1 s in at least 9 of 10 in both
// modes, issue 27's target (measured 10 of 10 on both logs in both modes; with the [global]
// 24 points, 8 of 10 without a compass, docs/global-localisation.md), never later than
// with the LOST rules alone (the oracle: until the first LOST the tracker does not see the
// search), the right pose again within a median of 5 s, and no wrong pose published after
// the LOST.
void checkKidnaps(const RadishData& d) {
  const std::vector<SpliceScans> splices = spreadSplices(d, 10);
  ASSERT_EQ(splices.size(), 10u);
  localize::LocalizerParams with = localizerParams(d, global::GlobalParams{});
  with.lost = d.config.localizer.lost;
  with.background = d.config.localizer.background;
  ASSERT_TRUE(with.background.enabled);
  localize::LocalizerParams rules_alone = with;
  rules_alone.background.enabled = false;
  for (bool use_compass : {true, false}) {
    int within_1s = 0;
    std::vector<double> back;
    for (const SpliceScans& k : splices) {
      const KidnapRun r = runKidnap(d, k, use_compass, with);
      const KidnapRun base = runKidnap(d, k, use_compass, rules_alone);
      EXPECT_TRUE(r.tracked_before) << k.a1 << " -> " << k.b0;
      ASSERT_TRUE(r.lost_at && r.back_at && base.lost_at) << k.a1 << " -> " << k.b0;
      EXPECT_LE(*r.lost_at, *base.lost_at) << k.a1 << " -> " << k.b0;
      EXPECT_EQ(r.wrong_after_lost, 0) << k.a1 << " -> " << k.b0;
      within_1s += *r.lost_at <= 1.0;
      back.push_back(*r.back_at);
    }
    std::sort(back.begin(), back.end());
    const double median = 0.5 * (back[4] + back[5]);
    std::printf("%s, %s: LOST within 1 s in %d of 10, right again after a median %.1f s\n",
                d.name.c_str(), use_compass ? "reference compass" : "no compass", within_1s,
                median);
    EXPECT_GE(within_1s, 9);
    EXPECT_LE(median, 5.0);
  }
}

TEST(RadishGlobal, IntelTheBackgroundSearchNoticesKidnapsWithinASecond) {
  const auto d = load("intel");
  ASSERT_TRUE(d);
  checkKidnaps(*d);
}

TEST(RadishGlobal, Fr079TheBackgroundSearchNoticesKidnapsWithinASecond) {
  const auto d = load("fr079");
  ASSERT_TRUE(d);
  checkKidnaps(*d);
}

// A compass wrong by 90 degrees all the time on FR079 (orthogonal corridors, where a
// rotated pose can fit for a while): every start ends tracking the right pose or without
// a decision, and every wrong pose the localiser outputs ends in a LOST it reports, within
// the time a wrong lock needs to fall below the lost threshold. Run with METHOD's scoring
// alone (score_rule, the rule before issue 27), which must lead to at least one wrong
// lock, or the test would show nothing about catching one (measured: 1 of the 10 starts,
// scan 3718, wrong for 10.9 s, then LOST; the other starts' compass attempts never decide
// and the compass-free restart decides right); and with the defaults (the margin rule
// beside it), which must catch whatever wrong lock they make the same way.
struct WrongCompassOutcome {
  int recovered = 0, wrong_locks = 0, caught = 0;
};

WrongCompassOutcome runWrongCompass(const RadishData& d, const global::GlobalParams& gp,
                                    const char* rules) {
  const std::vector<std::size_t> starts = spreadStarts(d, 10, 120.0);
  const localize::LocalizerParams params = localizerParams(d, gp);
  WrongCompassOutcome out;
  for (std::size_t s : starts) {
    localize::Localizer loc(d.map.field, d.map.occupancy, params);
    loc.startGlobal({}, true);
    const double t0 = d.scans[s].t;
    bool in_wrong = false, right_at_end = false, initialising_at_end = false;
    double wrong_since = 0.0, longest_wrong = 0.0;
    int lost = 0, locks = 0;
    replay(d, d.items, d.first_item[s], loc, true,
           [&](const Item& it, const localize::LocalizerStep& st) {
             double dist = 0.0, dth = 0.0;
             if (st.pose_valid) poseError(d.scans[it.scan], st.estimate.pose, &dist, &dth);
             const bool wrong = st.pose_valid && (dist > 0.5 || dth > 10.0);
             if (wrong && !in_wrong) {
               wrong_since = it.t;
               ++locks;
             }
             // A wrong stretch that ends, ends in a LOST step (the localiser says so).
             if (in_wrong && !wrong) out.caught += st.state == localize::LocalizerState::kLost;
             in_wrong = wrong;
             if (in_wrong) longest_wrong = std::max(longest_wrong, it.t - wrong_since);
             lost += st.state == localize::LocalizerState::kLost;
             right_at_end = st.pose_valid && !wrong;
             initialising_at_end = !st.pose_valid;
             return it.t - t0 < 120.0;
           });
    std::printf(
        "fr079 compass +90 deg, %s, start %zu: %s at the end, %d wrong lock(s), %d LOST, "
        "longest wrong stretch %.1f s\n",
        rules, s,
        right_at_end ? "tracking right" : (initialising_at_end ? "initialising" : "WRONG"), locks,
        lost, longest_wrong);
    EXPECT_TRUE(right_at_end || initialising_at_end) << rules << ", start " << s;
    // Wrong poses last at most the time a wrong lock needs to fall below the lost
    // threshold (measured up to 18 s on FR079) plus the lost rule's time.
    EXPECT_LT(longest_wrong, 25.0) << rules << ", start " << s;
    out.recovered += right_at_end;
    out.wrong_locks += locks;
  }
  return out;
}

TEST(RadishGlobal, Fr079CompassWrongBy90DegreesNeverLocksOnSilently) {
  const auto d = load("fr079", 90.0);
  ASSERT_TRUE(d);
  global::GlobalParams score_only;
  score_only.margin_rule = false;
  const WrongCompassOutcome old = runWrongCompass(*d, score_only, "METHOD's scoring");
  EXPECT_GE(old.recovered, 8);
  EXPECT_GE(old.wrong_locks, 1) << "the wrong compass never led to a wrong lock: nothing tested";
  EXPECT_EQ(old.caught, old.wrong_locks) << "a wrong lock ended without a LOST";
  const WrongCompassOutcome now = runWrongCompass(*d, global::GlobalParams{}, "defaults");
  EXPECT_GE(now.recovered, 8);
  EXPECT_EQ(now.caught, now.wrong_locks) << "a wrong lock ended without a LOST";
}

// The trade-off table of docs/global-localisation.md: grid spacing and headings per grid
// point against success and cost. Not run by ctest (minutes of CPU); run it with
//   build/libs/localize/tests/localize_dataset_test --gtest_also_run_disabled_tests
//       --gtest_filter='*TradeOff*'
TEST(RadishGlobal, DISABLED_GridSpacingAndHeadingStepTradeOff) {
  for (const std::string which : {"intel", "fr079"}) {
    const auto d = load(which);
    ASSERT_TRUE(d);
    const std::vector<std::size_t> starts = spreadStarts(*d, kStarts, kMaxLogS);
    struct Config {
      double grid;
      int headings;  // 0 = with the reference compass
    };
    for (const Config c : {Config{1.5, 0}, Config{2, 0}, Config{3, 0}, Config{1.5, 8},
                           Config{1.5, 12}, Config{1.5, 16}, Config{2, 8}, Config{2, 12},
                           Config{2, 16}, Config{3, 8}, Config{3, 12}, Config{3, 16}}) {
      global::GlobalParams gp;
      gp.grid_spacing_m = c.grid;
      if (c.headings) gp.headings_without_compass = c.headings;
      std::size_t correct = 0, wrong = 0, none = 0, hyps = 0;
      std::vector<double> log_s, cpu_s, cycle_s;
      for (std::size_t s : starts) {
        const StartOutcome o = runGlobalFrom(*d, s, c.headings == 0, gp, kMaxLogS);
        hyps = o.hypotheses;
        if (o.decided) {
          (o.correct ? correct : wrong) += 1;
          log_s.push_back(o.log_time_s);
        } else {
          ++none;
        }
        cpu_s.push_back(o.cpu_s);
        cycle_s.push_back(o.max_cycle_cpu_s);
      }
      std::printf(
          "| %s | %.1f m | %s | %zu | %zu / %zu / %zu | %.1f / %.1f s | %.3f / %.3f s | "
          "%.0f ms |\n",
          which.c_str(), c.grid, c.headings ? std::to_string(c.headings).c_str() : "compass", hyps,
          correct, wrong, none, evaluation::quantile(log_s, 0.5),
          evaluation::quantile(log_s, 1.0), evaluation::quantile(cpu_s, 0.5),
          evaluation::quantile(cpu_s, 1.0), 1e3 * evaluation::quantile(cycle_s, 1.0));
    }
  }
}

}  // namespace
}  // namespace pm::test
