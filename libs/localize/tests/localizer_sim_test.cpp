// The Localizer state machine on the simulator: no pose while initialising, a kidnapped
// robot that goes LOST and finds itself again, and a compass wrong by 90 degrees, on a
// robot driving a loop through the rooms world.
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
// steps further along the loop while the odometry carries on without a jump.
LocalizerRun runLocalizer(Localizer& loc, std::size_t from, double seconds,
                          std::optional<double> compass_bias, double kidnap_at = INFINITY,
                          std::size_t kidnap_to = 0) {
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
        loc.addScan(t, sim::simulateScan(rooms().world, s.truth,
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

TEST(LocalizerSim, AKidnappedRobotFindsItselfAgain) {
  for (bool use_compass : {true, false}) {
    Localizer loc(rooms().field, rooms().occ, LocalizerParams{});
    loc.startTracking(path()[100].truth, use_compass);
    // Tracking for 20 s, then carried 600 steps further along the loop (another room).
    const double jump = 20.0;
    const LocalizerRun r = runLocalizer(
        loc, 100, 70.0, use_compass ? std::optional<double>(0.0) : std::nullopt, jump, 600);
    const double t0 = path()[100].t;
    std::optional<double> lost_at, back_at;
    for (std::size_t i = 0; i < r.steps.size(); ++i) {
      const LocalizerStep& s = r.steps[i];
      const double t = s.t - t0;
      if (t < jump) {
        EXPECT_EQ(s.state, LocalizerState::kTracking) << t;
        EXPECT_LT(positionError(s.estimate.pose, r.truth[i]), 0.1) << t;
        continue;
      }
      if (!lost_at && s.state == LocalizerState::kLost) {
        lost_at = t;
        EXPECT_NE(s.note.find("seeded with the last good pose"), std::string::npos) << s.note;
      }
      // The first cycle after LOST lays the grid plus the seed.
      if (lost_at && s.global && s.global->restarted) {
        EXPECT_NE(s.global->note.find("plus the seed"), std::string::npos) << s.global->note;
      }
      if (lost_at && !back_at && s.state == LocalizerState::kTracking) back_at = t;
      if (back_at) {
        EXPECT_EQ(s.state, LocalizerState::kTracking) << t;
        EXPECT_LT(positionError(s.estimate.pose, r.truth[i]), 0.1) << t;
      }
    }
    ASSERT_TRUE(lost_at) << "compass " << use_compass;
    ASSERT_TRUE(back_at) << "compass " << use_compass;
    EXPECT_GT(positionError(r.truth[static_cast<std::size_t>(jump * 10)], r.truth[199]), 3.0);
    EXPECT_LT(*back_at - jump, 20.0) << "compass " << use_compass;
    EXPECT_EQ(loc.restarts(), 1);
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
