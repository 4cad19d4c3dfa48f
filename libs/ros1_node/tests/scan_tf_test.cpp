// tf at the scan's stamp, from a tf2 buffer filled by hand: the odometry interpolated at
// the stamp, the mounting, a stamp tf has not reached yet waits (up to the tolerance) and
// then drops, a stamp older than the buffer fails, and waiting scans leave in order.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "pm/ros1_node/scan_tf.hpp"

namespace pm::ros1_node {
namespace {

geometry_msgs::TransformStamped link(const std::string& parent, const std::string& child, double t,
                                     double x, double yaw) {
  geometry_msgs::TransformStamped s;
  s.header.stamp = ros::Time(t);
  s.header.frame_id = parent;
  s.child_frame_id = child;
  s.transform.translation.x = x;
  s.transform.rotation.z = std::sin(yaw / 2);
  s.transform.rotation.w = std::cos(yaw / 2);
  return s;
}

class ScanTf : public ::testing::Test {
 protected:
  void SetUp() override {
    buffer_.setTransform(link("odom", "base_link", 10.0, 1.0, 0.0), "test");
    buffer_.setTransform(link("odom", "base_link", 11.0, 2.0, 0.2), "test");
    buffer_.setTransform(link("base_link", "laser", 0.0, 0.25, 0.5), "test", true);  // static
  }
  tf2::BufferCore buffer_{ros::Duration(30.0)};
  ScanTfParams params_;  // odom, base_link, 0.1 s
};

TEST_F(ScanTf, OdometryIsInterpolatedAtTheStampAndTheMountingFound) {
  const TfLookup l = lookupAtStamp(buffer_, params_, "laser", ros::Time(10.5));
  ASSERT_EQ(l.status, TfLookup::Status::kReady) << l.why;
  EXPECT_NEAR(l.transforms.odometry.x, 1.5, 1e-12);
  EXPECT_NEAR(l.transforms.odometry.theta, 0.1, 1e-12);
  EXPECT_NEAR(l.transforms.mount.translation().x(), 0.25, 1e-12);
  const TfLookup exact = lookupAtStamp(buffer_, params_, "laser", ros::Time(11.0));
  ASSERT_EQ(exact.status, TfLookup::Status::kReady);
  EXPECT_NEAR(exact.transforms.odometry.theta, 0.2, 1e-12);
}

TEST_F(ScanTf, FutureStampWaitsPastStampFails) {
  EXPECT_EQ(lookupAtStamp(buffer_, params_, "laser", ros::Time(11.5)).status,
            TfLookup::Status::kWait);
  EXPECT_EQ(lookupAtStamp(buffer_, params_, "camera", ros::Time(10.5)).status,
            TfLookup::Status::kWait);  // a frame tf has not heard of yet
  const TfLookup past = lookupAtStamp(buffer_, params_, "laser", ros::Time(5.0));
  EXPECT_EQ(past.status, TfLookup::Status::kFailed);
  EXPECT_NE(past.why.find("past"), std::string::npos) << past.why;
}

// A 3D lidar sweep's deskew odometry: every step from the stamp back over the span, oldest
// first, each the straight line between the two hand-set samples (x from 1 to 2, yaw from
// 0 to 0.2 over 10 s to 11 s); a time before the buffer's first sample is left out.
TEST_F(ScanTf, SweepOdometryIsSampledAcrossTheSpanOldestFirst) {
  const auto s = odometryAcross(buffer_, params_, ros::Time(10.5), 0.1, 0.025);
  ASSERT_EQ(s.size(), 5u);  // 10.4, 10.425, 10.45, 10.475, 10.5
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double t = 10.4 + 0.025 * static_cast<double>(i);
    EXPECT_NEAR(s[i].t, t, 1e-9);
    EXPECT_NEAR(s[i].pose.x, 1.0 + (t - 10.0), 1e-9);
    EXPECT_NEAR(s[i].pose.theta, 0.2 * (t - 10.0), 1e-9);
  }
  EXPECT_EQ(s.back().t, 10.5);  // the stamp itself, exactly: the pose the step estimates
  // A span reaching before 10 s: the times tf cannot give are left out; 0.5 s at most.
  const auto early = odometryAcross(buffer_, params_, ros::Time(10.1), 2.0, 0.1);
  ASSERT_EQ(early.size(), 2u);  // 10.0 and 10.1 (9.6 .. 9.9 are older than the buffer)
  EXPECT_NEAR(early.front().t, 10.0, 1e-9);
  // No span (a sweep without per-point times): the stamp alone.
  EXPECT_EQ(odometryAcross(buffer_, params_, ros::Time(10.5), 0.0, 0.01).size(), 1u);
}

// The first scans of a run: one odometry sample in the buffer, a scan stamped after it.
// tf2 says "only time T is in the buffer" (not "into the future"): the scan waits for the
// second sample instead of being dropped (seen as 2 of 600 scans dropped on a loaded machine).
TEST(ScanTfStart, AScanAfterTheOnlySampleWaitsForTheNext) {
  tf2::BufferCore buffer{ros::Duration(30.0)};
  buffer.setTransform(link("odom", "base_link", 10.0, 1.0, 0.0), "test");
  buffer.setTransform(link("base_link", "laser", 0.0, 0.25, 0.5), "test", true);
  const ScanTfParams params;
  const TfLookup early = lookupAtStamp(buffer, params, "laser", ros::Time(10.05));
  EXPECT_EQ(early.status, TfLookup::Status::kWait) << early.why;
  buffer.setTransform(link("odom", "base_link", 10.1, 2.0, 0.0), "test");
  const TfLookup later = lookupAtStamp(buffer, params, "laser", ros::Time(10.05));
  ASSERT_EQ(later.status, TfLookup::Status::kReady) << later.why;
  EXPECT_NEAR(later.transforms.odometry.x, 1.5, 1e-9);
}

TEST_F(ScanTf, WaitingScansLeaveInArrivalOrderWhenTfArrives) {
  ScanTfQueue<int> q(buffer_, params_);
  std::vector<int> out;
  std::vector<double> odo_x;
  const auto ready = [&](int&& i, const ScanTransforms& t) {
    out.push_back(i);
    odo_x.push_back(t.odometry.x);
  };
  const auto dropped = [&](int&&, const std::string& why) { FAIL() << why; };
  q.push(1, "laser", ros::Time(11.5), {100.0, 100.0});  // ahead of tf
  q.push(2, "laser", ros::Time(10.5), {100.0, 100.0});  // ready, but behind scan 1
  q.drain({100.05, 100.05}, ready, dropped);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(q.size(), 2u);
  buffer_.setTransform(link("odom", "base_link", 12.0, 3.0, 0.2), "test");
  q.drain({100.06, 100.06}, ready, dropped);
  EXPECT_EQ(out, (std::vector<int>{1, 2}));
  EXPECT_NEAR(odo_x[0], 2.5, 1e-12);
  EXPECT_NEAR(odo_x[1], 1.5, 1e-12);
}

TEST_F(ScanTf, ScanWaitingLongerThanTheToleranceOnBothClocksIsDropped) {
  ScanTfQueue<int> q(buffer_, params_);
  std::vector<std::string> why;
  const auto ready = [&](int&&, const ScanTransforms&) { FAIL() << "no tf at 20 s"; };
  const auto dropped = [&](int&&, const std::string& w) { why.push_back(w); };
  q.push(1, "laser", ros::Time(20.0), {100.0, 100.0});
  q.drain({100.1, 100.1}, ready, dropped);  // exactly the tolerance: still waiting
  EXPECT_TRUE(why.empty());
  q.drain({105.0, 100.05}, ready, dropped);  // a fast sim clock alone does not end the wait
  EXPECT_TRUE(why.empty());
  q.drain({100.05, 105.0}, ready, dropped);  // nor does the wall clock alone
  EXPECT_TRUE(why.empty());
  q.drain({100.11, 100.11}, ready, dropped);
  ASSERT_EQ(why.size(), 1u);
  EXPECT_NE(why[0].find("within 0.1"), std::string::npos) << why[0];
  EXPECT_EQ(q.size(), 0u);
}

}  // namespace
}  // namespace pm::ros1_node
