// The Intel and FR079 CARMEN logs written as ROS bags by an independent writer (the
// Python rosbags package, scripts/make-test-bags.py): ROS 2 sqlite3, ROS 2 MCAP (zstd
// chunks) and ROS 1 (lz4 chunks), replayed next to the CARMEN logs they were made from.
// What a bag can carry, it carries exactly; what it cannot (LaserScan's beam angles and
// range_max are float32, rotations are quaternions) is rounded, and each rounding is
// stated here. docs/ros.md has the mapping.
#include <gtest/gtest.h>

#include <cmath>

#include "pm/replay/replay.hpp"

namespace pm::replay {
namespace {

const std::string kRadish = std::string(PM_SHARED_DATASETS) + "/radish/";
const std::string kBags = std::string(PM_TEST_BAGS) + "/radish/";
const std::vector<std::string> kKinds = {"db3", "mcap-zstd", "ros1-lz4.bag"};

double yaw(const Eigen::Isometry3d& T) { return std::atan2(T.linear()(1, 0), T.linear()(0, 0)); }

// Every event of the bag is the CARMEN replay's event: same order, type, timestamps
// (bit for bit: header stamp = ipc time, bag time = logger time), ranges (bit for bit),
// odometry x, y (bit for bit) and heading (through a quaternion: within 2 ulp of pi),
// mounting (within 1e-15), and beam geometry rounded to float32, as LaserScan stores it.
void expectSameEvents(const std::string& name) {
  const ReplayParams params;
  const ReplayLog carmen = loadReplayLog(kRadish + name + ".clf.bz2", params);
  for (const std::string& kind : kKinds) {
    SCOPED_TRACE(kind);
    const ReplayLog bag = loadReplayLog(kBags + name + "-" + kind, params);
    EXPECT_TRUE(bag.error.empty()) << bag.error;
    ASSERT_EQ(bag.events.size(), carmen.events.size());
    EXPECT_EQ(bag.backwards, carmen.backwards);
    for (std::size_t i = 0; i < bag.events.size(); ++i) {
      const ReplayEvent& b = bag.events[i];
      const ReplayEvent& c = carmen.events[i];
      ASSERT_EQ(b.type, c.type) << i;
      ASSERT_EQ(b.t, c.t) << i;
      ASSERT_EQ(b.t_logger, c.t_logger) << i;
      if (c.type == ReplayEvent::Type::kOdometry) {
        ASSERT_EQ(b.odometry.x, c.odometry.x) << i;
        ASSERT_EQ(b.odometry.y, c.odometry.y) << i;
        ASSERT_NEAR(b.odometry.theta, c.odometry.theta, 9e-16) << i;
        continue;
      }
      const sensors::LaserScan& bs = b.scan;
      const sensors::LaserScan& cs = c.scan;
      ASSERT_EQ(bs.ranges, cs.ranges) << i;
      ASSERT_EQ(bs.angle_start_rad, static_cast<double>(static_cast<float>(cs.angle_start_rad))) << i;
      ASSERT_EQ(bs.angle_step_rad, static_cast<double>(static_cast<float>(cs.angle_step_rad))) << i;
      ASSERT_EQ(bs.range_max_m, static_cast<double>(static_cast<float>(cs.range_max_m))) << i;
      ASSERT_NEAR((bs.sensor_pose.translation() - cs.sensor_pose.translation()).norm(), 0.0, 1e-15)
          << i;
      ASSERT_NEAR(yaw(bs.sensor_pose), yaw(cs.sensor_pose), 1e-15) << i;
    }
  }
}

TEST(RosbagReplay, IntelBagEventsAreTheCarmenEvents) { expectSameEvents("intel"); }
TEST(RosbagReplay, Fr079BagEventsAreTheCarmenEvents) { expectSameEvents("fr079"); }

}  // namespace
}  // namespace pm::replay
