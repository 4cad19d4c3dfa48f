// RobotCore without any I/O, in the simulated rooms world (ground truth from the
// simulator): tracking, the health states on a silent laser, the exploration command.
#include <gtest/gtest.h>

#include "pm/robot/robot_core.hpp"
#include "pm/sensors/laser_scan.hpp"
#include "pm/sim/world.hpp"
#include "rooms_scan.hpp"
#include "sim_drive.hpp"

namespace pm::robot {
namespace {

// The simulated scan at `truth`, through the planar laser's stage with its defaults.
PointCloud scanAt(const Pose2D& truth, double t, std::uint32_t seed) {
  return sensors::laserScanToPoints(test::roomsScan(truth, t, seed), {});
}

CoreParams params() {
  CoreParams p;
  p.health.laser_timeout_s = 0.5;
  p.health.laser_lost_s = 5.0;
  return p;
}

TEST(RobotCore, TracksThenPredictsThenLosesASilentLaser) {
  const auto& path = test::path();
  RobotCore core(test::rooms().field, test::rooms().occ, params(),
                 {StartPose::Kind::kPose, path[0].truth, "test", std::nullopt}, false);
  EXPECT_EQ(core.status(0.0).state, RobotState::kInitialising);
  EXPECT_EQ(core.status(0.0).reason, "waiting for the first laser scan");
  std::size_t k = 0;
  for (; k < 300; ++k) {
    core.addOdometry(path[k].t, path[k].odometry);
    const PoseMessage m = core.addPoints(path[k].t, scanAt(path[k].truth, path[k].t, 7 + k));
    ASSERT_TRUE(m.pose_valid);
    EXPECT_LT(test::positionError(m.pose, path[k].truth), 0.1) << "step " << k;
    EXPECT_EQ(m.pose_t_s, path[k].t);
    EXPECT_FALSE(m.predicted);
  }
  const double last_scan_t = path[k - 1].t;
  // The laser stops; odometry goes on for 1 s (10 steps).
  for (std::size_t j = k; j < k + 10; ++j) core.addOdometry(path[j].t, path[j].odometry);
  const Pose2D truth_now = path[k + 9].truth;
  const PoseMessage soon = core.status(last_scan_t + 0.3);  // within the timeout
  EXPECT_EQ(soon.state, RobotState::kTracking);
  EXPECT_TRUE(soon.predicted);  // moved on by the odometry since the scan
  const PoseMessage stale = core.status(last_scan_t + 1.0);
  EXPECT_EQ(stale.state, RobotState::kPredictOnly);
  EXPECT_TRUE(stale.pose_valid && stale.predicted);
  EXPECT_EQ(stale.pose_t_s, path[k + 9].t);  // the odometry's time, not the sending time
  EXPECT_EQ(stale.stamp_s, last_scan_t + 1.0);
  EXPECT_LT(test::positionError(stale.pose, truth_now), 0.1);  // 2 % odometry over < 0.5 m
  EXPECT_EQ(stale.reason, "no laser scan for 1.0 s");
  const PoseMessage lost = core.status(last_scan_t + 5.5);
  EXPECT_EQ(lost.state, RobotState::kLost);
  EXPECT_FALSE(lost.pose_valid);
  EXPECT_EQ(lost.reason, "laser silent for 5.5 s (LOST after 5.0 s)");
  // The laser comes back: tracking again, on the true pose.
  const std::size_t b = k + 10;
  core.addOdometry(path[b].t, path[b].odometry);
  const PoseMessage again = core.addPoints(path[b].t, scanAt(path[b].truth, path[b].t, 99));
  EXPECT_EQ(again.state, RobotState::kTracking);
  EXPECT_LT(test::positionError(again.pose, path[b].truth), 0.1);
}

TEST(RobotCore, ExplorationCommandWhileInitialisingWithoutCompass) {
  // Facing the outer wall at x = 0 from 0.5 m: turn. Facing 11 m of room: forward.
  const Pose2D at_wall{0.5, 2.0, kPi};
  const Pose2D open{0.5, 2.0, 0.0};
  for (const bool enabled : {true, false}) {
    CoreParams p = params();
    p.exploration.enabled = enabled;
    RobotCore core(test::rooms().field, test::rooms().occ, p, {StartPose::Kind::kGlobal, {}, "test", std::nullopt}, false);
    const PoseMessage turn = core.addPoints(0.0, scanAt(at_wall, 0.0, 1));
    EXPECT_EQ(turn.state, RobotState::kInitialising);
    EXPECT_EQ(turn.command_valid, enabled);
    if (enabled) {
      EXPECT_EQ(turn.command_v_mps, 0.0);
      EXPECT_GT(turn.command_w_radps, 0.0);
    }
    const PoseMessage fwd = core.addPoints(0.1, scanAt(open, 0.1, 2));
    EXPECT_EQ(fwd.command_valid, enabled);
    if (enabled) {
      EXPECT_GT(fwd.command_v_mps, 0.0);
      EXPECT_EQ(fwd.command_w_radps, 0.0);
    }
  }
  // With a compass there is no exploration (METHOD §4: the compass narrows the headings).
  RobotCore with_compass(test::rooms().field, test::rooms().occ, params(),
                         {StartPose::Kind::kGlobal, {}, "test", std::nullopt}, true);
  with_compass.addCompass(0.0, 0.0);
  EXPECT_FALSE(with_compass.addPoints(0.0, scanAt(open, 0.0, 3)).command_valid);
  // A compass configured but silent: global localisation waits [global] compass_wait_s,
  // then runs without it, and the robot explores.
  CoreParams p = params();
  RobotCore silent(test::rooms().field, test::rooms().occ, p, {StartPose::Kind::kGlobal, {}, "test", std::nullopt}, true);
  EXPECT_FALSE(silent.addPoints(0.0, scanAt(open, 0.0, 4)).command_valid);
  const double after_wait = p.localizer.global.compass_wait_s + 0.1;
  EXPECT_TRUE(silent.addPoints(after_wait, scanAt(open, after_wait, 5)).command_valid);
}

// Resuming that checks itself (StartPose::check_fit): a restored pose the first scan fits
// is tracked from as any start pose; one the robot was moved away from (2 m and 90 degrees
// off: the scan fits it poorly) starts Initial Position Computation seeded with it, and
// that step publishes no pose.
TEST(RobotCore, RestoredPoseThatFitsIsTracked) {
  const auto& path = test::path();
  StartPose start{StartPose::Kind::kPose, path[0].truth, "restored", std::nullopt, true};
  RobotCore core(test::rooms().field, test::rooms().occ, params(), start, false);
  core.addOdometry(path[0].t, path[0].odometry);
  const PoseMessage m = core.addPoints(path[0].t, scanAt(path[0].truth, path[0].t, 11));
  EXPECT_EQ(m.state, RobotState::kTracking) << m.reason;
  ASSERT_TRUE(m.pose_valid);
  EXPECT_LT(test::positionError(m.pose, path[0].truth), 0.1);
  EXPECT_EQ(core.localizer().state(), localize::LocalizerState::kTracking);
}

TEST(RobotCore, RestoredPoseAfterTheRobotWasMovedStartsGlobalLocalisationSeeded) {
  const auto& path = test::path();
  const Pose2D moved = compose(path[0].truth, Pose2D{2.0, 0.0, 1.5707963});
  StartPose start{StartPose::Kind::kPose, moved, "restored", std::nullopt, true};
  RobotCore core(test::rooms().field, test::rooms().occ, params(), start, false);
  core.addOdometry(path[0].t, path[0].odometry);
  const PoseMessage m = core.addPoints(path[0].t, scanAt(path[0].truth, path[0].t, 11));
  EXPECT_EQ(m.state, RobotState::kInitialising);
  EXPECT_FALSE(m.pose_valid);
  EXPECT_NE(m.reason.find("the restored pose fits the scan poorly"), std::string::npos) << m.reason;
  EXPECT_EQ(core.localizer().state(), localize::LocalizerState::kInitialising);
  // The same start without the check tracks from the wrong pose: the check is what differs.
  start.check_fit = false;
  RobotCore unchecked(test::rooms().field, test::rooms().occ, params(), start, false);
  unchecked.addOdometry(path[0].t, path[0].odometry);
  EXPECT_TRUE(unchecked.addPoints(path[0].t, scanAt(path[0].truth, path[0].t, 11)).pose_valid);
}

}  // namespace
}  // namespace pm::robot
