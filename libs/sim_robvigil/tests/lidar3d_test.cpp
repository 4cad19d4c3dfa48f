// The 3D lidar end to end (issue 25): pm-simulate's VLP-16 in geb079 and in a larger
// building the test makes, 25 people, localised through configs/lidar3d.ini's stage from
// the rawlog and from the ROS 1 bag of the same run; the bag read by ROS's own rosbag.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <memory>

#include "lidar3d_run.hpp"

namespace pm::lidar3d_test {
namespace {

// The runs are large (a sweep holds ~28,000 points: ~35 MB of rawlog and 45 MB of bag per
// 10 s run): removed when the tests end.
class RemoveRuns : public ::testing::Environment {
 public:
  void TearDown() override { std::filesystem::remove_all(tempDir()); }
};
[[maybe_unused]] ::testing::Environment* const kRemoveRuns =
    ::testing::AddGlobalTestEnvironment(new RemoveRuns);

// The bar at 1 m/s with 25 people: mean error <= 0.01 m and <= 0.15 deg. Seed 1
// in each building (the tests' runs); over seeds 1-5 the means are 0.0085 m / 0.116 deg
// in geb079 and 0.0069 m / 0.074 deg in the larger building, but not every seed meets the
// bar: geb079 seed 3 0.0109 m and seed 5 0.158 deg, the larger building's seed 5 0.0117 m
// (docs/lidar3d.md, "The cost and the floor").
void expectAccurate(const LidarRun& spec) {
  const LidarResult r = localise(spec, false);
  std::printf("lidar3d %s: %zu sweeps, %.0f points, mean %.4f m / %.3f deg, max %.3f m, NEES %.2f / %.2f\n",
              spec.map.c_str(), r.sweeps, r.mean_points, r.mean_pos_m, r.mean_head_deg, r.max_pos_m,
              r.nees_position, r.nees_heading);
  EXPECT_GT(r.sweeps, static_cast<std::size_t>(spec.seconds * 10 - 2));
  EXPECT_EQ(r.trajectory.size(), r.sweeps);  // a pose at every sweep
  EXPECT_LE(r.mean_pos_m, 0.01);
  EXPECT_LE(r.mean_head_deg, 0.15);
}

TEST(Lidar3DRun, Geb079At1MsWith25PeopleTracksWithinACentimetre) { expectAccurate({}); }

TEST(Lidar3DRun, LargerBuildingAt1MsWith25PeopleTracksWithinACentimetre) {
  LidarRun spec;
  spec.map = largeBuilding();
  expectAccurate(spec);
}

// The tilting laser through tf: the bag's moving laser frame (base_link -> laser at
// 100 Hz, looked up at each scan's stamp) is the rawlog's sensor pose at every scan, and
// the ranges are the same. The trajectories agree within 5 mm, not 1 mm: the bag's
// float32 angle_increment differs from the rawlog's double by 2e-10 rad a beam (under
// 1 um at 5 m), and RPROP's stopping rule turns such a difference into up to 4 mm
// (measured 1.93 mm, 3.7 mm in an earlier build) on a run whose own error is 27 mm.
TEST(Lidar3DRun, TheTiltingLaserThroughTfGivesTheRawlogsPosesAndTrajectory) {
  LidarRun spec;
  spec.sensor = sim_robvigil::SimSensor::kTilting;
  spec.speed_m_s = 0.4;
  spec.seconds = 8.0;
  const std::string dir = simulated(spec);
  std::vector<sensors::LaserScan> ra, ba;
  for (auto& e : mrpt_io::readRawlog(dir + "/log.rawlog").events)
    if (e.type == replay::ReplayEvent::Type::kScan) ra.push_back(e.scan);
  for (auto& e : rosbag::readRosbag(dir + "/run.bag").events)
    if (e.type == replay::ReplayEvent::Type::kScan) ba.push_back(e.scan);
  ASSERT_EQ(ra.size(), ba.size());
  for (std::size_t i = 0; i < ra.size(); ++i) {
    EXPECT_NEAR(ra[i].t, ba[i].t, 1e-6);
    EXPECT_LT((ra[i].sensor_pose.matrix() - ba[i].sensor_pose.matrix()).norm(), 1e-12) << "scan " << i;
    ASSERT_EQ(ra[i].ranges.size(), ba[i].ranges.size());
    for (std::size_t k = 0; k < ra[i].ranges.size(); ++k) {
      if (ra[i].valid[k]) {
        EXPECT_EQ(ra[i].ranges[k], ba[i].ranges[k]);
      }
    }
  }
  const LidarResult rawlog = localise(spec, false), bag = localise(spec, true);
  ASSERT_GT(rawlog.trajectory.size(), 70u);
  ASSERT_EQ(bag.trajectory.size(), rawlog.trajectory.size());
  double worst = 0;
  for (std::size_t i = 0; i < bag.trajectory.size(); ++i) {
    const Pose2D &a = rawlog.trajectory[i].pose, &b = bag.trajectory[i].pose;
    worst = std::max(worst, std::hypot(a.x - b.x, a.y - b.y));
  }
  std::printf("tilting rawlog vs bag: %zu poses, worst %.2e m; rawlog mean %.4f m\n",
              bag.trajectory.size(), worst, rawlog.mean_pos_m);
  EXPECT_LT(worst, 5e-3);
}

// The same run from its bag: float32 points and times, stamps in nanoseconds, the
// mounting from tf; the trajectory within 1 mm of the rawlog's.
TEST(Lidar3DRun, TheBagGivesTheRawlogsTrajectoryWithinAMillimetre) {
  const LidarResult rawlog = localise({}, false), bag = localise({}, true);
  ASSERT_EQ(bag.trajectory.size(), rawlog.trajectory.size());
  double worst = 0, worst_head = 0;
  for (std::size_t i = 0; i < bag.trajectory.size(); ++i) {
    const Pose2D &a = rawlog.trajectory[i].pose, &b = bag.trajectory[i].pose;
    EXPECT_NEAR(bag.trajectory[i].t, rawlog.trajectory[i].t, 1e-6);
    worst = std::max(worst, std::hypot(a.x - b.x, a.y - b.y));
    worst_head = std::max(worst_head, std::abs(std::remainder(a.theta - b.theta, 2 * kPi)));
  }
  std::printf("rawlog vs bag: %zu poses, worst %.2e m, %.2e rad\n", bag.trajectory.size(), worst,
              worst_head);
  EXPECT_LT(worst, 1e-3);
  EXPECT_LT(worst_head, 1e-3);
}

// ROS's own tool reads the simulator's bag: its topics, types and message counts.
TEST(Lidar3DRun, RosbagInfoReadsTheSimulatedBag) {
  const std::string bag = simulated({}) + "/run.bag";
  const std::string cmd = "rosbag info " + bag + " 2>&1";
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(cmd.c_str(), "r"), pclose);
  ASSERT_TRUE(pipe) << cmd;
  std::string out;
  std::array<char, 4096> buf{};
  while (fgets(buf.data(), buf.size(), pipe.get())) out += buf.data();
  const int status = pclose(pipe.release());
  ASSERT_EQ(status, 0) << out;
  for (const char* want : {"/points", "sensor_msgs/PointCloud2", "/odom", "nav_msgs/Odometry",
                           "/tf_static", "tf2_msgs/TFMessage"}) {
    EXPECT_NE(out.find(want), std::string::npos) << want << " in:\n" << out;
  }
}

// At 3 m/s a sweep spans 0.3 m of travel: deskew puts the points back where they were
// measured, and the error is smaller than without.
TEST(Lidar3DRun, DeskewHelpsAt3Ms) {
  LidarRun fast;
  fast.speed_m_s = 3.0;
  fast.seconds = 6.0;
  const LidarResult with = localise(fast, false, true), without = localise(fast, false, false);
  std::printf("3 m/s: deskew %.4f m / %.3f deg, without %.4f m / %.3f deg\n", with.mean_pos_m,
              with.mean_head_deg, without.mean_pos_m, without.mean_head_deg);
  EXPECT_LT(with.mean_pos_m, without.mean_pos_m);
  EXPECT_LT(with.mean_head_deg, without.mean_head_deg);
}

// pm-simulate robvigil's new options: a sensor it does not know, a speed beyond 3 m/s and
// a planar-only run without its laser are command-line errors (exit 2) that say so.
TEST(Lidar3DTool, SensorAndSpeedAreCheckedOnTheCommandLine) {
  const auto run = [](std::vector<std::string> extra) {
    std::vector<std::string> args = {"--map", kGeb079, "--out", tempDir() + "/tool"};
    args.insert(args.end(), extra.begin(), extra.end());
    return pm::test::runTool(sim_robvigil::runRobvigilTool, "robvigil", args);
  };
  pm::test::ToolRun r = run({"--sensor", "sonar"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--sensor must be tilting, planar or lidar3d, got sonar"), std::string::npos) << r.err;
  r = run({"--speed", "4"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--speed must be in (0, 3] m/s, got 4"), std::string::npos) << r.err;
  r = run({"--sensor", "planar", "--no-planar"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--sensor planar and --no-planar leave no sensor"), std::string::npos) << r.err;
}

// The deskew against the simulator's truth: at 3 m/s the sweep's points, deskewed and
// placed at the true pose, lie on the map's surfaces (the median distance about the
// range noise and the field's voxel-centre surfaces); without deskew they are off by the
// motion.
TEST(Lidar3DRun, DeskewedSweepsLieOnTheMapAtTheTruePose) {
  LidarRun fast;
  fast.speed_m_s = 3.0;
  fast.seconds = 6.0;
  const double with = medianDistanceAtTruth(fast, true), without = medianDistanceAtTruth(fast, false);
  std::printf("3 m/s at the true pose: median |D| deskewed %.4f m, not %.4f m\n", with, without);
  EXPECT_LT(with, 0.02);
  EXPECT_GT(without, 2 * with);
}

}  // namespace
}  // namespace pm::lidar3d_test
