// pm-robot end to end on the replay source over loopback UDP, on real data (the first
// scans of the Intel Radish log, map from its SLAM-corrected keyframes): the same
// trajectory as pm-localize from a CARMEN log and from an MRPT rawlog, the session
// rawlog replayable by pm-localize, and the faults
// the issue names (a laser that stops for 2 s, one that never comes back, garbage on the
// odometry port).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <map>

#include "pm/devices/udp.hpp"
#include "pm/io/tum.hpp"
#include "pm/localize_tool/tool.hpp"
#include "pm/robot/input_message.hpp"
#include "robot_test_util.hpp"

namespace pm::robot {
namespace {

using test_util::data;
using test_util::RobotRun;

std::vector<io::TumPose> pmLocalize(const std::string& dir, const std::string& log) {
  test::writeFile(dir + "/localize.ini", data().radish_ini);
  const test::ToolRun r = test::runTool(
      localize_tool::runLocalizeTool, "pm-localize",
      {"--map", data().map, "--log", log, "--config", dir + "/localize.ini", "--init", "0,0,0",
       "--out", dir + "/localize.tum", "--quiet"});
  EXPECT_EQ(r.code, 0) << r.err;
  return io::readTum(dir + "/localize.tum");
}

using test_util::maxDifference;

std::string replaySections(const std::string& log, double speed, double period_ms,
                           const std::string& extra = "") {
  return "[robot]\nmap = " + data().map + "\nsource = replay\nperiod_ms = " +
         std::to_string(period_ms) + "\n[replay]\nlog = " + log + "\nspeed = " +
         std::to_string(speed) + "\n" + extra;
}

TEST(RobotReplay, Intel300At10xGivesPmLocalizesTrajectoryOverUdp) {
  const std::string dir = test::makeTempDir("robot_e2e");
  const RobotRun run = test_util::runRobot(
      dir,
      replaySections(data().log300, 10.0, 100.0) + "[output]\njsonl = " + dir +
          "/poses.jsonl\nsession_rawlog = " + dir + "/session.rawlog\n",
      {"--init", "0,0,0"});
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_EQ(run.undecodable, 0u);
  const std::vector<io::TumPose> ref = pmLocalize(dir, data().log300);
  ASSERT_EQ(ref.size(), 300u);
  std::size_t matched = 0;
  const double worst = maxDifference(run.messages, ref, &matched);
  EXPECT_EQ(matched, 300u);  // every step published, each at a time pm-localize has
  EXPECT_LE(worst, 1e-3);    // the same code on the same inputs: the same trajectory
  std::cout << "pm-robot vs pm-localize, Intel first 300 scans at 10x: " << matched
            << " poses, max difference " << worst << " m\n";
  // Sequence numbers count up from 0 without gaps (loopback loses nothing here).
  for (std::size_t i = 0; i < run.messages.size(); ++i) EXPECT_EQ(run.messages[i].sequence, i);
  // The JSON-lines log holds every message.
  const std::string jsonl = test::readFile(dir + "/poses.jsonl");
  EXPECT_EQ(static_cast<std::size_t>(std::count(jsonl.begin(), jsonl.end(), '\n')), run.messages.size());

  // The session rawlog, replayed by pm-localize: the same trajectory to a few mm. Not
  // exact: MRPT stores a scan's aperture as a float and derives the beam spacing from it
  // (1e-8 rad). For the first 200 scans the two runs agree within 2 um; then RPROP's
  // iterations amplify the difference into a passing excursion (measured on this
  // integration: 2 um at scan 210, 9.1 mm at scan 284, back to ~1 mm by 290; 1.6 mm on
  // the code before the merges, which changed the rounding somewhere). So: 1e-5 m over the
  // first 200 scans, which catches a wrong beam angle or mounting from the start, and 2 cm over
  // all 300, which bounds the excursion with margin.
  const std::vector<io::TumPose> again = pmLocalize(dir, dir + "/session.rawlog");
  ASSERT_EQ(again.size(), 300u);
  double worst_session = 0.0, worst_first200 = 0.0;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    EXPECT_NEAR(again[i].t, ref[i].t, 1e-5);
    const double d = std::hypot(again[i].pose.x - ref[i].pose.x, again[i].pose.y - ref[i].pose.y);
    worst_session = std::max(worst_session, d);
    if (i < 200) worst_first200 = std::max(worst_first200, d);
  }
  EXPECT_LE(worst_first200, 1e-5);
  EXPECT_LE(worst_session, 2e-2);
  std::cout << "session rawlog through pm-localize: max difference " << worst_session
            << " m (first 200 scans " << worst_first200 << " m)\n";

  // An MRPT rawlog as the replay source: the session rawlog through pm-robot (at 20x)
  // gives what pm-localize gives on it.
  const std::string dir2 = test::makeTempDir("robot_e2e_rawlog");
  const RobotRun from_rawlog = test_util::runRobot(
      dir2, replaySections(dir + "/session.rawlog", 20.0, 100.0), {"--init", "0,0,0"});
  ASSERT_EQ(from_rawlog.code, 0) << from_rawlog.err;
  EXPECT_NE(from_rawlog.err.find("(MRPT rawlog, 600 events)"), std::string::npos) << from_rawlog.err;
  std::size_t matched_rawlog = 0;
  EXPECT_LE(maxDifference(from_rawlog.messages, again, &matched_rawlog), 1e-3);
  EXPECT_EQ(matched_rawlog, 300u);
}

TEST(RobotReplay, LaserStoppingFor2sIsPredictOnlyThenTrackingAgain) {
  const std::string dir = test::makeTempDir("robot_gap");
  // Gap from 8 s to 10 s of the log; 20 ms cycles at 5x = 0.1 s of log per cycle, so the
  // 1.4 s after the timeout span 14 cycles (a loaded machine that skips some still
  // leaves several).
  const RobotRun run = test_util::runRobot(
      dir,
      replaySections(data().log100, 5.0, 20.0,
                     "laser_gap_start_s = 8\nlaser_gap_duration_s = 2\n") +
          "[health]\nlaser_timeout_s = 0.5\nlaser_lost_s = 5\n",
      {"--init", "0,0,0"});
  ASSERT_EQ(run.code, 0) << run.err;
  ASSERT_FALSE(run.messages.empty());
  const double t0 = run.messages.front().pose_t_s;
  std::size_t predicted_in_gap = 0, tracking_after = 0;
  double last_scan_t = 0.0;
  for (const PoseMessage& m : run.messages) {
    const double rel = m.stamp_s - t0;
    if (!m.predicted && m.pose_valid) last_scan_t = std::max(last_scan_t, m.pose_t_s);
    if (rel > 8.6 && rel < 10.0) {
      // Inside the gap, after the timeout: never a fresh pose.
      EXPECT_EQ(m.state, RobotState::kPredictOnly) << "at " << rel << " s: " << m.reason;
      EXPECT_TRUE(m.predicted) << "at " << rel << " s";
      EXPECT_LT(m.pose_t_s - t0, 8.0 + 2.0) << "a pose from a scan inside the gap?";
      EXPECT_NE(m.reason.find("no laser scan for"), std::string::npos) << m.reason;
      ++predicted_in_gap;
    }
    if (rel > 11.0 && m.state == RobotState::kTracking && !m.predicted) ++tracking_after;
  }
  EXPECT_GE(predicted_in_gap, 3u);
  EXPECT_GE(tracking_after, 10u);
  EXPECT_EQ(run.messages.back().state, RobotState::kTracking) << run.messages.back().reason;
}

TEST(RobotReplay, LaserGoneForGoodIsLostAndKeepsPublishing) {
  const std::string dir = test::makeTempDir("robot_gone");
  const RobotRun run = test_util::runRobot(
      dir,
      replaySections(data().log100, 10.0, 20.0,
                     "laser_gap_start_s = 5\nlaser_gap_duration_s = -1\n") +
          "[health]\nlaser_timeout_s = 0.5\nlaser_lost_s = 3\n",
      {"--init", "0,0,0"});
  ASSERT_EQ(run.code, 0) << run.err;
  ASSERT_FALSE(run.messages.empty());
  const double t0 = run.messages.front().pose_t_s;
  std::size_t lost = 0;
  for (const PoseMessage& m : run.messages) {
    const double rel = m.stamp_s - t0;
    if (rel > 8.2) {  // 3 s after the last scan (and a cycle)
      EXPECT_EQ(m.state, RobotState::kLost) << "at " << rel << " s";
      EXPECT_FALSE(m.pose_valid);
      EXPECT_NE(m.reason.find("laser silent for"), std::string::npos) << m.reason;
      ++lost;
    }
  }
  // The log's odometry runs to ~19 s: about 10 s of log = 1 s of wall time, ~50 cycles;
  // 10 says "keeps publishing" even on a machine loaded enough to skip most of them.
  EXPECT_GE(lost, 10u);
  EXPECT_NE(run.err.find("the laser has stopped"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("cycle time p50"), std::string::npos) << run.err;
}

TEST(RobotReplay, GarbageOnTheOdometryPortIsCountedAndDropped) {
  const std::string dir = test::makeTempDir("robot_garbage");
  const int port = devices::UdpReceiver("127.0.0.1", 0).port();  // free now, pm-robot's input
  const RobotRun run = test_util::runRobot(
      dir,
      replaySections(data().log100, 10.0, 100.0) + "[odometry_in]\nenabled = true\naddress = 127.0.0.1\nport = " +
          std::to_string(port) + "\n",
      {"--init", "0,0,0"}, [&] {
        devices::UdpSender tx("127.0.0.1", static_cast<std::uint16_t>(port));
        std::string junk(64, '\0');
        for (int i = 0; i < 64; ++i) junk[i] = static_cast<char>(i * 37 + 5);
        tx.send(junk);                                // garbage
        tx.send("hello robot");                       // garbage
        tx.send("PMO1 1 1 nan 0 0");                  // malformed
        tx.send("PMO1 1 1 0 0");                      // malformed
        tx.send(std::string(5000, 'P'));              // oversized
        tx.send("PMC1 5 1 0.25");                     // valid (a compass heading)
        tx.send("PMC1 5 1 0.25");                     // replayed
        tx.send("PMC1 4 1 0.25");                     // replayed
      });
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_NE(run.err.find("UDP odometry/compass input: received 8, accepted 1, dropped 7 "
                         "(garbage 2, malformed 2, oversized 1, replayed 2)"),
            std::string::npos)
      << run.err;
  // The run went on as without them: pm-localize's trajectory.
  const std::vector<io::TumPose> ref = pmLocalize(dir, data().log100);
  std::size_t matched = 0;
  EXPECT_LE(maxDifference(run.messages, ref, &matched), 1e-3);
  EXPECT_EQ(matched, 100u);
}

TEST(RobotReplay, KidnappedRobotIsLostThenBackOnTheRightPose) {
  const std::string dir = test::makeTempDir("robot_kidnap");
  // At 15 s (the robot near the start) the log jumps 100 s ahead, to a place ~13 m away;
  // the odometry carries on smoothly, so only the scans tell.
  const RobotRun run = test_util::runRobot(
      dir, replaySections(data().log900, 10.0, 100.0, "kidnap_at_s = 15\nkidnap_skip_s = 100\n"),
      {"--init", "0,0,0"});
  ASSERT_EQ(run.code, 0) << run.err;
  // Reference: pm-localize tracking the same log without the jump.
  const std::vector<io::TumPose> ref = pmLocalize(dir, data().log900);
  std::map<long long, Pose2D> by_time;
  for (const io::TumPose& p : ref) by_time[std::llround(p.t * 1e6)] = p.pose;
  enum { kBefore, kLost, kInitialising, kBack } phase = kBefore;
  std::size_t back = 0, compared = 0;
  double worst = 0.0;
  for (const PoseMessage& m : run.messages) {
    if (phase == kBefore && m.state == RobotState::kLost) phase = kLost;
    if (phase == kLost && m.state == RobotState::kInitialising) phase = kInitialising;
    if (phase == kInitialising && m.state == RobotState::kTracking) phase = kBack;
    if (m.state == RobotState::kLost || m.state == RobotState::kInitialising) {
      EXPECT_FALSE(m.pose_valid) << "no pose is given while lost or initialising";
    }
    if (phase != kBack || !m.pose_valid || m.predicted) continue;
    ++back;
    // The scans after the jump are the log's own at t + 100 s.
    const auto it = by_time.find(std::llround((m.pose_t_s + 100.0) * 1e6));
    if (it == by_time.end()) continue;
    ++compared;
    worst = std::max(worst, std::hypot(m.pose.x - it->second.x, m.pose.y - it->second.y));
  }
  ASSERT_EQ(phase, kBack) << run.err;
  EXPECT_GE(back, 100u);
  EXPECT_EQ(compared, back);
  // Back on pm-localize's track: 0.3 m is the tracking targets' maximum error (the
  // dataset tests); a lock on a wrong place is metres off.
  EXPECT_LE(worst, 0.3);
  std::cout << "kidnapping: " << back << " poses after relocalisation, max " << worst
            << " m from pm-localize without the jump\n";
}

}  // namespace
}  // namespace pm::robot
