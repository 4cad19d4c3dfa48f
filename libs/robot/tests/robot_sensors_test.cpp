// pm-robot with the other two sensor set-ups, end to end on the replay source over
// loopback UDP: a simulated RobVigil run (the tilting laser against geb079's 3D field,
// configs/robvigil.ini) and a simulated MSL run (the omnidirectional camera against the
// 18 x 12 m field, configs/msl.ini), each compared with pm-localize on the same log and
// config: the same trajectory (same stages, same inputs). And the 2D map a tilting-laser
// config refuses.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "pm/io/tum.hpp"
#include "pm/localize_tool/tool.hpp"
#include "pm/mapbuild/tool.hpp"
#include "pm/sim_msl/tool.hpp"
#include "pm/sim_robvigil/simulate.hpp"
#include "robot_test_util.hpp"

namespace pm::robot {
namespace {

using test_util::maxDifference;
using test_util::RobotRun;

const std::string kGeb079 = std::string(PM_SHARED_DATASETS) + "/octomap/geb079.bt";
const std::string kRobVigilIni = std::string(PM_SOURCE_DIR) + "/configs/robvigil.ini";
const std::string kMslIni = std::string(PM_SOURCE_DIR) + "/configs/msl.ini";
const std::string kMslField = std::string(PM_SOURCE_DIR) + "/configs/msl-field-18x12.ini";

std::string initOf(const std::string& truth) {
  const std::vector<io::TumPose> t = io::readTum(truth);
  EXPECT_FALSE(t.empty()) << truth;
  char buf[96];
  std::snprintf(buf, sizeof buf, "%.6f,%.6f,%.6f", t[0].pose.x, t[0].pose.y, rad2deg(t[0].pose.theta));
  return buf;
}

std::vector<io::TumPose> pmLocalize(const std::string& dir, const std::string& map, const std::string& log,
                                    const std::string& config, const std::string& init) {
  const test::ToolRun r = test::runTool(
      localize_tool::runLocalizeTool, "pm-localize",
      {"--map", map, "--log", log, "--config", config, "--init", init, "--out", dir + "/localize.tum", "--quiet"});
  EXPECT_EQ(r.code, 0) << r.err;
  return io::readTum(dir + "/localize.tum");
}

std::string replaySections(const std::string& map, const std::string& log, double speed, double period_ms) {
  return "[robot]\nmap = " + map + "\nsource = replay\nperiod_ms = " + std::to_string(period_ms) +
         "\n[replay]\nlog = " + log + "\nspeed = " + std::to_string(speed) + "\n";
}

std::string buildMap(const std::vector<std::string>& args) {
  const test::ToolRun r = test::runTool(mapbuild::runMapBuildTool, "pm-map-build", args);
  EXPECT_EQ(r.code, 0) << r.err;
  return args[2];
}

TEST(RobotSensors, RobVigilTiltingLaserAt5xGivesPmLocalizesTrajectoryOverUdp) {
  const std::string dir = std::filesystem::path(test::makeTempDir("robot_robvigil")).lexically_normal().string();
  sim_robvigil::SimParams sp;
  sp.seconds = 10.0;
  sp.people = 10;
  sp.seed = 3;
  sim_robvigil::simulate(kGeb079, dir, sp);
  const std::string map = buildMap({kGeb079, "--out", dir + "/band.pmmap", "--quiet"});
  const std::string log = dir + "/log.rawlog", init = initOf(dir + "/truth.tum");

  const RobotRun run = test_util::runRobotConfig(
      dir, test::readFile(kRobVigilIni) + "\n" + replaySections(map, log, 5.0, 100.0), {"--init", init}, [] {});
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_EQ(run.undecodable, 0u);
  const std::vector<io::TumPose> ref = pmLocalize(dir, map, log, kRobVigilIni, init);
  ASSERT_GE(ref.size(), 90u);  // 10 s of 10 Hz scans, the first one without a sweep direction
  std::size_t matched = 0;
  const double worst = maxDifference(run.messages, ref, &matched);
  EXPECT_EQ(matched, ref.size());  // every pm-localize pose published by pm-robot
  EXPECT_LE(worst, 1e-3);          // the same stages on the same inputs: the same trajectory
  std::cout << "pm-robot vs pm-localize, RobVigil tilting laser 10 s at 5x: " << matched
            << " poses, max difference " << worst << " m\n";
}

TEST(RobotSensors, MslCameraAt2xGivesPmLocalizesTrajectoryOverUdp) {
  const std::string dir = std::filesystem::path(test::makeTempDir("robot_msl")).lexically_normal().string();
  const test::ToolRun sim = test::runTool(sim_msl::runSimulateMslTool, "msl",
                                          {"--field", kMslField, "--out", dir, "--seconds", "3", "--seed", "9",
                                           "--rate", "25", "--quiet"});
  ASSERT_EQ(sim.code, 0) << sim.err;
  const std::string map = buildMap({kMslField, "--out", dir + "/field.pmmap", "--quiet"});
  const std::string log = dir + "/log.rawlog", init = initOf(dir + "/truth.tum");

  const RobotRun run = test_util::runRobotConfig(
      dir, test::readFile(kMslIni) + "\n" + replaySections(map, log, 2.0, 40.0), {"--init", init}, [] {});
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_EQ(run.undecodable, 0u);
  const std::vector<io::TumPose> ref = pmLocalize(dir, map, log, kMslIni, init);
  ASSERT_GE(ref.size(), 70u);  // 3 s of 25 Hz frames
  std::size_t matched = 0;
  const double worst = maxDifference(run.messages, ref, &matched);
  EXPECT_EQ(matched, ref.size());
  EXPECT_LE(worst, 1e-3);
  std::cout << "pm-robot vs pm-localize, MSL camera 3 s at 2x: " << matched << " poses, max difference "
            << worst << " m\n";
}

TEST(RobotSensors, TiltingLaserConfigRefusesA2DMap) {
  const std::string dir = test::makeTempDir("robot_tilt2d");
  const std::string map = buildMap({kMslField, "--out", dir + "/field.pmmap", "--quiet"});
  test::writeFile(dir + "/empty.rawlog", "");
  const RobotRun run = test_util::runRobotConfig(
      dir, test::readFile(kRobVigilIni) + "\n" + replaySections(map, dir + "/empty.rawlog", 1.0, 100.0), {}, [] {});
  EXPECT_EQ(run.code, 1);
  EXPECT_NE(run.err.find("a 2D map, but the config's [tilting_laser] stage needs the 3D field"), std::string::npos)
      << run.err;
  EXPECT_NE(run.err.find(dir + "/field.pmmap"), std::string::npos) << run.err;
}

}  // namespace
}  // namespace pm::robot
