// The LoopPort the node drives: its steps are a 3D lidar's sweeps exactly when the config
// has [lidar3d] (the node then subscribes to `points`), and a sweep before any map is a
// caller's error, as a scan is (the node drops both until hasMap()).
#include <gtest/gtest.h>

#include <sstream>
#include <stdexcept>

#include "pm/robot/loop_port.hpp"

namespace pm::robot {
namespace {

const std::string kConfigs = std::string(PM_SOURCE_DIR) + "/configs/";

StepSensor stepsOf(const std::string& ini) {
  std::ostringstream log;
  LoopPort port(shellRobotConfig(kConfigs + ini, ""), {}, log);  // no map: nothing opened
  EXPECT_FALSE(port.hasMap());
  return port.steps();
}

TEST(LoopPortSteps, SweepsWithTheLidarStageScansOtherwise) {
  EXPECT_EQ(stepsOf("lidar3d.ini"), StepSensor::kSweeps);
  EXPECT_EQ(stepsOf("radish.ini"), StepSensor::kScans);
  EXPECT_EQ(stepsOf("robvigil.ini"), StepSensor::kScans);  // the tilting laser's are scans
}

TEST(LoopPortSteps, ASweepBeforeAMapIsRefused) {
  std::ostringstream log;
  LoopPort port(shellRobotConfig(kConfigs + "lidar3d.ini", ""), {}, log);
  EXPECT_THROW(port.addSweep(ShellSweep{}), std::logic_error);
}

}  // namespace
}  // namespace pm::robot
