// The 3D lidar's stage (issue 25): band, deskew and selection against direct
// constructions: a moving robot's sweep of a known wall deskewed back onto the wall,
// voxel selection against a brute-force count of occupied voxels.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>
#include <tuple>

#include "pm/common/params.hpp"
#include "pm/sensors/lidar3d.hpp"

namespace pm::sensors {
namespace {

TEST(Lidar3D, DefaultsAreValidAndBadValuesNameTheirKey) {
  Lidar3DParams p;
  EXPECT_NO_THROW(p.validate());
  const auto key = [](Lidar3DParams q) {
    try {
      q.validate();
    } catch (const ParamError& e) {
      return e.key();
    }
    return std::string("none");
  };
  Lidar3DParams q;
  q.z_max_m = 1.0;  // below z_min
  EXPECT_EQ(key(q), "z_max_m");
  q = {};
  q.range_max_m = 0.5;
  EXPECT_EQ(key(q), "range_max_m");
  q = {};
  q.voxel_m = -0.1;
  EXPECT_EQ(key(q), "voxel_m");
  q = {};
  q.max_points = 0;
  EXPECT_EQ(key(q), "max_points");
  q = {};
  q.sweep_period_s = NAN;
  EXPECT_EQ(key(q), "sweep_period_s");
  q = {};
  q.stamp_at_fraction = 1.5;
  EXPECT_EQ(key(q), "stamp_at_fraction");
}

TEST(Lidar3D, OdometryIsInterpolatedBetweenAndExtendedBeyondItsReadings) {
  const std::vector<OdometrySample> s = {{0.0, {0, 0, 0}}, {0.1, {0.3, 0, 0.1}}, {0.2, {0.6, 0.1, 0.2}}};
  EXPECT_NEAR(odometryAt(s, 0.05).x, 0.15, 1e-12);
  EXPECT_NEAR(odometryAt(s, 0.05).theta, 0.05, 1e-12);
  EXPECT_NEAR(odometryAt(s, 0.15).y, 0.05, 1e-12);
  EXPECT_NEAR(odometryAt(s, 0.3).x, 0.9, 1e-12);  // at the last pair's velocity
  EXPECT_NEAR(odometryAt(s, -0.1).x, -0.3, 1e-12);
  // the heading across +-pi takes the short way
  const std::vector<OdometrySample> w = {{0.0, {0, 0, kPi - 0.1}}, {0.1, {0, 0, -kPi + 0.1}}};
  EXPECT_NEAR(std::abs(odometryAt(w, 0.05).theta), kPi, 1e-12);
}

TEST(Lidar3D, BandKeepsRangesAndHeightsInsideItsLimits) {
  PointSweep sw;
  sw.sensor_pose.translation() << 0, 0, 1.0;  // sensor 1 m above the vehicle origin
  sw.points.resize(3, 5);
  sw.points << 0.3, 3, 3, 3, 200,  //
      0, 0, 0, 0, 0,               //
      0.9, 0.5, 0.9, 2.5, 1.0;     // z 1.9 but 0.95 m away (too close), 1.5 (low), 1.9, 3.5 (high), far
  Lidar3DParams p;
  p.z_max_m = 3.0;
  p.voxel_m = 0.0;
  LidarSweepStats st;
  const PointCloud out = lidarSweepToPoints(sw, p, &st);
  ASSERT_EQ(out.cols(), 1);
  EXPECT_NEAR(out(2, 0), 1.9, 1e-6);
  EXPECT_EQ(st.input, 5u);
  EXPECT_EQ(st.in_band, 1u);
  EXPECT_FALSE(st.deskewed);
}

TEST(Lidar3D, AzimuthTimesRunClockwiseFromTheXAxisToTheStamp) {
  PointCloud pts(3, 3);
  pts << 1, 0, -1,  //
      0, -1, 0,     //
      0, 0, 0;      // azimuth 0, 90 deg (clockwise), 180 deg
  Lidar3DParams p;  // 0.1 s a turn, stamped at its end
  const std::vector<float> dt = azimuthTimes(pts, p);
  ASSERT_EQ(dt.size(), 3u);
  EXPECT_NEAR(dt[0], -0.1, 1e-7);
  EXPECT_NEAR(dt[1], -0.075, 1e-7);
  EXPECT_NEAR(dt[2], -0.05, 1e-7);
}

// A robot driving along x at 3 m/s and turning at 1 rad/s sweeps a plane wall at
// x = 5 m (world) for 0.1 s; each point is measured from where the robot was then.
// Deskewed to the newest odometry reading, every point lies on the wall as seen from
// the robot's pose then; without deskew the spread is the 0.3 m the robot moved.
TEST(Lidar3D, DeskewPutsEachPointWhereItWasMeasured) {
  const auto truth = [](double t) { return Pose2D{3.0 * t, 0.0, 1.0 * t}; };
  PointSweep sw;
  sw.t = 0.1;  // stamped at the sweep's end
  for (int k = 0; k <= 20; ++k) sw.odometry.push_back({0.005 * k, truth(0.005 * k)});
  const int n = 200;
  sw.points.resize(3, n);
  for (int i = 0; i < n; ++i) {
    const double ti = 0.1 * i / n;
    const Pose2D at = truth(ti);
    const double bearing = -0.6 + 1.2 * i / n;  // vehicle frame, at the robot's pose then
    const double a = at.theta + bearing;
    const double r = (5.0 - at.x) / std::cos(a);  // the ray to the wall x = 5
    sw.points.col(i) << static_cast<float>(r * std::cos(bearing)), static_cast<float>(r * std::sin(bearing)),
        2.0f;
    sw.dt_s.push_back(static_cast<float>(ti - sw.t));
  }
  Lidar3DParams p;
  p.voxel_m = 0.0;
  p.max_points = n;
  const Pose2D ref = truth(0.1);
  const auto wallError = [&](const PointCloud& pts) {
    double worst = 0;
    for (Eigen::Index i = 0; i < pts.cols(); ++i) {
      const double x = ref.x + std::cos(ref.theta) * pts(0, i) - std::sin(ref.theta) * pts(1, i);
      worst = std::max(worst, std::abs(x - 5.0));
    }
    return worst;
  };
  LidarSweepStats st;
  const PointCloud fixed = lidarSweepToPoints(sw, p, &st);
  ASSERT_EQ(fixed.cols(), n);
  EXPECT_TRUE(st.deskewed);
  EXPECT_LT(wallError(fixed), 1e-4);  // float points, 5 m away
  p.deskew = false;
  EXPECT_GT(wallError(lidarSweepToPoints(sw, p)), 0.2);
}

TEST(Lidar3D, VoxelSelectionKeepsOnePointPerOccupiedVoxel) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-4.0f, 4.0f), z(2.0f, 3.0f);
  PointSweep sw;
  const int n = 5000;
  sw.points.resize(3, n);
  for (int i = 0; i < n; ++i) sw.points.col(i) << u(rng), u(rng), z(rng);
  Lidar3DParams p;
  p.range_min_m = 0.0;
  p.voxel_m = 0.5;
  p.max_points = n;
  std::set<std::tuple<int, int, int>> occupied;  // brute force
  for (int i = 0; i < n; ++i) {
    occupied.insert({static_cast<int>(std::floor(sw.points(0, i) / 0.5f)),
                     static_cast<int>(std::floor(sw.points(1, i) / 0.5f)),
                     static_cast<int>(std::floor(sw.points(2, i) / 0.5f))});
  }
  LidarSweepStats st;
  const PointCloud out = lidarSweepToPoints(sw, p, &st);
  EXPECT_EQ(static_cast<std::size_t>(out.cols()), occupied.size());
  std::set<std::tuple<int, int, int>> seen;
  for (Eigen::Index i = 0; i < out.cols(); ++i) {
    seen.insert({static_cast<int>(std::floor(out(0, i) / 0.5f)), static_cast<int>(std::floor(out(1, i) / 0.5f)),
                 static_cast<int>(std::floor(out(2, i) / 0.5f))});
  }
  EXPECT_EQ(seen, occupied);
  p.max_points = 100;  // then thinned evenly to the cap
  EXPECT_EQ(lidarSweepToPoints(sw, p).cols(), 100);
}

}  // namespace
}  // namespace pm::sensors
