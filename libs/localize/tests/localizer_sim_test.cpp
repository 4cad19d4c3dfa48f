// The Localizer state machine on the simulator: no pose while initialising, a kidnapped
// robot that goes LOST and finds itself again (by the LOST rules alone, and noticed by the
// background search), a robot among unmapped clutter that the search leaves alone, and a
// compass wrong by 90 degrees, on a robot driving a loop through the rooms world.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <string>

#include "pm/localize/localizer.hpp"
#include "pm/sim/world.hpp"
#include "sim_drive.hpp"

namespace pm::localize {
namespace {

using test::Compass;
using test::path;
using test::positionError;
using test::rooms;

// The full localiser over a stretch of the loop: the steps, and the truth beside them.
struct LocalizerRun {
  std::vector<LocalizerStep> steps;
  std::vector<Pose2D> truth;
};

// `kidnap_at` (s) teleports the robot: from then on the truth comes from `kidnap_to`
// steps further along the loop while the odometry carries on without a jump. The scans
// are of `world` (the map's by default).
LocalizerRun runLocalizer(Localizer& loc, std::size_t from, double seconds,
                          std::optional<double> compass_bias, double kidnap_at = INFINITY,
                          std::size_t kidnap_to = 0, const sim::World& world = rooms().world) {
  LocalizerRun run;
  Compass compass{compass_bias};
  const auto& p = path();
  Pose2D odom_offset;  // keeps the odometry continuous across the jump
  bool jumped = false;
  std::size_t k = from;
  for (std::size_t i = from; i < p.size() && p[i].t - p[from].t <= seconds; ++i) {
    const double t = p[i].t;
    if (!jumped && t - p[from].t >= kidnap_at) {
      jumped = true;
      const std::size_t j = i + kidnap_to;
      odom_offset = compose(p[i - 1].odometry, inverse(p[j - 1].odometry));
      k = j;
    } else {
      k = jumped ? k + 1 : i;
    }
    const test::DriveStep& s = p[k];
    loc.addOdometry(t, compose(odom_offset, s.odometry));
    if (const auto c = compass.read(s.truth)) loc.addCompass(t, *c);
    run.steps.push_back(
        loc.addScan(t, sim::simulateScan(world, s.truth,
                                         test::scanParams(static_cast<std::uint32_t>(i)))));
    run.truth.push_back(s.truth);
  }
  return run;
}

TEST(LocalizerSim, NoPoseWhileInitialisingThenTracking) {
  Localizer loc(rooms().field, rooms().occ, LocalizerParams{});
  loc.startGlobal({}, true);
  const LocalizerRun r = runLocalizer(loc, 300, 40.0, 0.0);
  std::size_t first_tracking = r.steps.size();
  for (std::size_t i = 0; i < r.steps.size(); ++i) {
    const LocalizerStep& s = r.steps[i];
    if (s.state == LocalizerState::kTracking && first_tracking == r.steps.size())
      first_tracking = i;
    if (i < first_tracking) {
      EXPECT_EQ(s.state, LocalizerState::kInitialising);
      EXPECT_FALSE(s.pose_valid);
      EXPECT_TRUE(s.global.has_value());
      EXPECT_FALSE(s.tracking.has_value());
    } else {
      EXPECT_EQ(s.state, LocalizerState::kTracking) << i;
      EXPECT_TRUE(s.pose_valid);
      EXPECT_LT(positionError(s.estimate.pose, r.truth[i]), 0.1) << i;
      if (i > first_tracking) {
        EXPECT_TRUE(s.tracking.has_value());
      }
    }
  }
  ASSERT_LT(first_tracking, r.steps.size());
  EXPECT_NE(r.steps[first_tracking].note.find("chosen"), std::string::npos);
  EXPECT_STREQ(toString(LocalizerState::kInitialising), "INITIALISING");
  EXPECT_STREQ(toString(LocalizerState::kTracking), "TRACKING");
  EXPECT_STREQ(toString(LocalizerState::kLost), "LOST");
}

// Tracking from step 100 for 20 s, then carried 600 steps further along the loop (another
// room): when the localiser went LOST (relative to the jump), when it tracked again, its
// notes; every step before the jump tracks the truth, every step after the recovery too.
struct KidnapOutcome {
  std::optional<double> lost_at, back_at;
  std::string lost_note, restart_note;
  int restarts = 0, kidnaps = 0;
};

KidnapOutcome runKidnap(const LocalizerParams& params, bool use_compass) {
  Localizer loc(rooms().field, rooms().occ, params);
  loc.startTracking(path()[100].truth, use_compass);
  const double jump = 20.0;
  const LocalizerRun r = runLocalizer(
      loc, 100, 70.0, use_compass ? std::optional<double>(0.0) : std::nullopt, jump, 600);
  EXPECT_GT(positionError(r.truth[static_cast<std::size_t>(jump * 10)], r.truth[199]), 3.0);
  const double t0 = path()[100].t;
  KidnapOutcome o;
  for (std::size_t i = 0; i < r.steps.size(); ++i) {
    const LocalizerStep& s = r.steps[i];
    const double t = s.t - t0;
    if (t < jump) {
      EXPECT_EQ(s.state, LocalizerState::kTracking) << t;
      EXPECT_LT(positionError(s.estimate.pose, r.truth[i]), 0.1) << t;
      continue;
    }
    if (!o.lost_at && s.state == LocalizerState::kLost) {
      o.lost_at = t - jump;
      o.lost_note = s.note;
    }
    // The first cycle after LOST that lays hypotheses.
    if (o.lost_at && s.global && s.global->restarted && o.restart_note.empty()) {
      o.restart_note = s.global->note;
    }
    if (o.lost_at && !o.back_at && s.state == LocalizerState::kTracking) o.back_at = t - jump;
    if (o.back_at) {
      EXPECT_EQ(s.state, LocalizerState::kTracking) << t;
      EXPECT_LT(positionError(s.estimate.pose, r.truth[i]), 0.1) << t;
    }
  }
  o.restarts = loc.restarts();
  o.kidnaps = loc.kidnaps();
  return o;
}

// The LOST rules alone (the background search off): LOST, global localisation seeded with
// the last good pose, tracking the truth again.
TEST(LocalizerSim, AKidnappedRobotFindsItselfAgain) {
  LocalizerParams params;
  params.background.enabled = false;
  for (bool use_compass : {true, false}) {
    const KidnapOutcome o = runKidnap(params, use_compass);
    ASSERT_TRUE(o.lost_at) << "compass " << use_compass;
    ASSERT_TRUE(o.back_at) << "compass " << use_compass;
    EXPECT_NE(o.lost_note.find("seeded with the last good pose"), std::string::npos) << o.lost_note;
    EXPECT_NE(o.restart_note.find("plus the seed"), std::string::npos) << o.restart_note;
    EXPECT_LT(*o.back_at, 20.0) << "compass " << use_compass;
    EXPECT_EQ(o.restarts, 1);
    EXPECT_EQ(o.kidnaps, 0);
  }
}

// The default: the background search sees the scan fit the other room far better than the
// tracked pose and says so within a second (10 scans); tracking the truth again within
// 5 s (the figures), one LOST, declared by the search.
TEST(LocalizerSim, TheBackgroundSearchNoticesAKidnapWithinASecond) {
  for (bool use_compass : {true, false}) {
    const KidnapOutcome o = runKidnap(LocalizerParams{}, use_compass);
    ASSERT_TRUE(o.lost_at) << "compass " << use_compass;
    ASSERT_TRUE(o.back_at) << "compass " << use_compass;
    EXPECT_NE(o.lost_note.find("the background search found a place"), std::string::npos)
        << o.lost_note;
    EXPECT_LE(*o.lost_at, 1.0) << "compass " << use_compass;
    EXPECT_LE(*o.back_at, 5.0) << "compass " << use_compass;
    EXPECT_EQ(o.restarts, 1);
    EXPECT_EQ(o.kidnaps, 1);
  }
}

// [background]'s overrides of [global] are for a search without a compass: with the compass
// the kidnapped run is the same step for step as without overrides (the oracle; this
// fails if they apply with the compass too, the iterations change its cycles); without it
// the search does run on them (the steps differ) and still notices the kidnap within a
// second. The overrides are cheap ones for the rooms world, not radish.ini's.
TEST(LocalizerSim, TheBackgroundSearchsOverridesAreForASearchWithoutACompass) {
  LocalizerParams more;
  more.background.min_points_per_hypothesis = 80;
  more.background.max_iterations_per_cycle = 30;
  for (bool use_compass : {true, false}) {
    Localizer plain(rooms().field, rooms().occ, LocalizerParams{});
    Localizer over(rooms().field, rooms().occ, more);
    plain.startTracking(path()[100].truth, use_compass);
    over.startTracking(path()[100].truth, use_compass);
    const std::optional<double> bias = use_compass ? std::optional<double>(0.0) : std::nullopt;
    const LocalizerRun a = runLocalizer(plain, 100, 30.0, bias, 20.0, 600);
    const LocalizerRun b = runLocalizer(over, 100, 30.0, bias, 20.0, 600);
    ASSERT_EQ(a.steps.size(), b.steps.size());
    bool same = true;
    std::optional<double> lost_at;
    for (std::size_t i = 0; i < a.steps.size(); ++i) {
      const LocalizerStep& x = a.steps[i];
      const LocalizerStep& y = b.steps[i];
      same = same && x.state == y.state && x.note == y.note &&
             x.estimate.pose.x == y.estimate.pose.x && x.estimate.pose.y == y.estimate.pose.y &&
             x.estimate.pose.theta == y.estimate.pose.theta;
      if (!lost_at && y.state == LocalizerState::kLost) lost_at = y.t - a.steps.front().t - 20.0;
    }
    EXPECT_EQ(same, use_compass) << "compass " << use_compass;
    ASSERT_TRUE(lost_at) << "compass " << use_compass;
    EXPECT_LE(*lost_at, 1.0) << "compass " << use_compass;
    EXPECT_EQ(over.kidnaps(), 1) << "compass " << use_compass;
  }
}

// A located robot among clutter the map does not hold (posts 0.1 m thick every 0.8 m off
// the robot's way, as table and chair legs are): the tracked pose explains little of the scan, so the search runs, but no
// place explains it clearly better, so nothing is declared and the track goes on.
TEST(LocalizerSim, TheBackgroundSearchLeavesAPoorlyFittingTrackAlone) {
  sim::World cluttered = rooms().world;
  for (double x = 0.8; x < 11.6; x += 0.8) {
    for (double y = 0.8; y < 7.6; y += 0.8) {
      const Eigen::Vector2d c(x, y);
      bool on_path = false;  // keep the loop's way clear
      for (const test::DriveStep& s : path()) {
        on_path = on_path || std::hypot(s.truth.x - c.x(), s.truth.y - c.y()) < 0.8;
      }
      if (!on_path) cluttered.addBox(x - 0.05, y - 0.05, x + 0.05, y + 0.05, true);
    }
  }
  for (bool use_compass : {true, false}) {
    Localizer loc(rooms().field, rooms().occ, LocalizerParams{});
    loc.startTracking(path()[100].truth, use_compass);
    const LocalizerRun r = runLocalizer(
        loc, 100, 60.0, use_compass ? std::optional<double>(0.0) : std::nullopt, INFINITY, 0,
        cluttered);
    EXPECT_GE(loc.backgroundStarts(), 1) << "the clutter must make the search look";
    for (std::size_t i = 0; i < r.steps.size(); ++i) {
      ASSERT_EQ(r.steps[i].state, LocalizerState::kTracking) << r.steps[i].note;
      // The clutter pulls the match (0.11 m measured at the start), so "the right pose" is
      // the global tests' 0.3 m here, not the clean runs' 0.1 m.
      EXPECT_LT(positionError(r.steps[i].estimate.pose, r.truth[i]), 0.3) << i;
    }
    EXPECT_EQ(loc.restarts(), 0);
    EXPECT_EQ(loc.kidnaps(), 0);
  }
}

TEST(LocalizerBadInput, ACompassWrongBy90DegreesNeverLocksOntoAWrongPoseSilently) {
  LocalizerParams params;
  Localizer loc(rooms().field, rooms().occ, params);
  loc.startGlobal({}, true);
  const LocalizerRun r = runLocalizer(loc, 300, 120.0, deg2rad(90.0));
  // Every stretch of wrong poses ends in LOST within the lost rule's time (plus its
  // filter's settling); the run ends tracking the truth.
  std::optional<double> wrong_since;
  std::string notes;
  for (std::size_t i = 0; i < r.steps.size(); ++i) {
    const LocalizerStep& s = r.steps[i];
    if (!s.note.empty()) notes += s.note + "\n";
    if (s.global && !s.global->note.empty()) notes += s.global->note + "\n";
    const bool wrong = s.pose_valid && positionError(s.estimate.pose, r.truth[i]) > 0.3;
    if (wrong && !wrong_since) wrong_since = s.t;
    if (!wrong) wrong_since.reset();
    if (wrong_since) {
      EXPECT_LT(s.t - *wrong_since, params.lost.time_s + 3.0) << notes;
    }
  }
  ASSERT_EQ(r.steps.back().state, LocalizerState::kTracking) << notes;
  EXPECT_LT(positionError(r.steps.back().estimate.pose, r.truth.back()), 0.1) << notes;
  EXPECT_NE(notes.find("without the compass"), std::string::npos) << notes;
}

}  // namespace
}  // namespace pm::localize
