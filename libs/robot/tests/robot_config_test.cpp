// The example configs load (every key known, every value in range), their MRPT laser
// sections load through the driver's own loadConfig, and the defaults of a minimal file
// are the documented ones.
#include <gtest/gtest.h>

#include "pm/devices/mrpt_laser.hpp"
#include "pm/robot/robot_config.hpp"
#include "pm_test_util.hpp"

namespace pm::robot {
namespace {

const std::string kConfigs = std::string(PM_SOURCE_DIR) + "/configs/";

TEST(RobotConfig, ExampleConfigsLoad) {
  const RobotConfig replay = loadRobotConfig(kConfigs + "robot-replay.ini");
  EXPECT_EQ(replay.loop.source, "replay");
  EXPECT_EQ(replay.loop.period_ms, 100.0);
  EXPECT_EQ(replay.udp_out.port, 5600);
  EXPECT_TRUE(replay.output.jsonl.empty());
  for (const char* name : {"robot-hokuyo.ini", "robot-lms100.ini"}) {
    const RobotConfig live = loadRobotConfig(kConfigs + name);
    EXPECT_EQ(live.loop.source, "live") << name;
    EXPECT_EQ(live.laser_source.section, "LASER");
    EXPECT_EQ(live.odometry_in.address, "127.0.0.1");
    const devices::MrptLaser laser(kConfigs + name, "LASER");  // not opened: no laser here
    EXPECT_FALSE(laser.isOpen());
  }
  EXPECT_EQ(loadRobotConfig(kConfigs + "robot-lms100.ini").loop.period_ms, 40.0);
  // The replay examples of the other two set-ups select their sensor stage.
  const RobotConfig robvigil = loadRobotConfig(kConfigs + "robot-robvigil.ini");
  EXPECT_TRUE(robvigil.localize.tilting.has_value());
  EXPECT_FALSE(robvigil.localize.vision.has_value());
  EXPECT_EQ(robvigil.dynamixel.level_deg, 150.0);
  EXPECT_EQ(robvigil.loop.period_ms, 100.0);
  const RobotConfig msl = loadRobotConfig(kConfigs + "robot-msl.ini");
  EXPECT_TRUE(msl.localize.vision.has_value());
  EXPECT_TRUE(msl.localize.replay.read_images);
  EXPECT_FALSE(msl.localize.tilting.has_value());
  EXPECT_EQ(msl.loop.period_ms, 40.0);
}

TEST(RobotConfig, MinimalFileHasTheDocumentedDefaults) {
  const std::string dir = test::makeTempDir("robot_cfg");
  test::writeFile(dir + "/r.ini", "[robot]\nmap = m.pmmap\n[replay]\nlog = l.clf\n");
  const RobotConfig c = loadRobotConfig(dir + "/r.ini");
  EXPECT_EQ(c.loop.map, dir + "/m.pmmap");  // relative to the file
  EXPECT_EQ(c.udp_out.address, "127.0.0.1");
  EXPECT_FALSE(c.odometry_in.enabled);
  EXPECT_EQ(c.odometry_in.address, "127.0.0.1");  // loopback unless the config says otherwise
  EXPECT_EQ(c.health.laser_timeout_s, 0.5);
  EXPECT_NEAR(c.exploration.turn_speed_rad_s, deg2rad(30.0), 1e-12);
}

}  // namespace
}  // namespace pm::robot
