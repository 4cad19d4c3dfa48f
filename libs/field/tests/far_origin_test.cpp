// CONVENTIONS §14 for the volumetric field: the same 3D map at zero and with its corner at
// (3e5, 5e6) (UTM scale, where a float step is 0.5 m) gives the same lookups and the same
// match, relative to the map, for any 3D cloud and for the tilting laser's own points.
// The scene: the 2D rooms world's walls extruded from 1.8 m to a 3 m ceiling (the band
// a RobVigil map keeps, docs/robvigil.md); the tilting laser's ranges are cast against
// those walls here, independently of the field.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "pm/field/grid3d.hpp"
#include "pm/match/perfect_match.hpp"
#include "pm/sensors/tilting_laser.hpp"
#include "pm/sim/world.hpp"

namespace {

constexpr double kRes = 0.05;
constexpr double kBandLow = 1.8, kCeiling = 3.0;
constexpr double kFarX = 3e5, kFarY = 5e6;

pm::field::OccupiedVoxels3D extrudedRooms(double dx, double dy) {
  const pm::field::OccupancyGrid2D plan = pm::sim::rasterize(pm::sim::roomsWorld(), kRes, 1.0);
  const pm::field::GridGeometry2D& g = plan.geometry;
  pm::field::OccupiedVoxels3D o;
  const int depth = static_cast<int>(std::lround((kCeiling - kBandLow) / kRes));
  o.geometry = {g.width, g.height, depth, kRes, g.origin_x + dx, g.origin_y + dy, kBandLow};
  for (int z = 0; z < depth; ++z) {
    for (int y = 0; y < g.height; ++y) {
      for (int x = 0; x < g.width; ++x) {
        if (plan.isOccupied(x, y)) o.add(x, y, z);
      }
    }
  }
  return o;
}

const pm::field::GridField3D& nearField() {
  static const auto f = pm::field::GridField3D::build(extrudedRooms(0.0, 0.0), {1.0});
  return f;
}
const pm::field::GridField3D& farField() {
  static const auto f = pm::field::GridField3D::build(extrudedRooms(kFarX, kFarY), {1.0});
  return f;
}

// The planar scan's points lifted to random heights inside the band: a vertical wall is
// at the same place at every height.
pm::PointCloud liftedScan(const pm::Pose2D& truth, std::mt19937& rng) {
  pm::PointCloud pts = pm::sim::simulateScan(pm::sim::roomsWorld(), truth, {});
  std::uniform_real_distribution<float> z(1.85f, 2.95f);
  for (Eigen::Index i = 0; i < pts.cols(); ++i) pts(2, i) = z(rng);
  return pts;
}

// A tilting laser sweep at `truth`: every beam cast against the extruded walls (the
// horizontal distance to the first wall along the beam's heading, then up the beam to
// it; a beam that leaves the band under the ceiling first has no echo), for tilts across
// the sweep, through tiltingScanToPoints.
pm::PointCloud tiltingSweep(const pm::Pose2D& truth, const pm::sensors::TiltingLaserParams& p) {
  const pm::sim::World world = pm::sim::roomsWorld();
  pm::sim::ScanParams one;  // three beams over 0.002 rad: the middle one is the heading
  one.beams = 3;
  one.fov_rad = 0.002;
  one.range_max_m = 50.0;
  const Eigen::Isometry3d world_from_vehicle =
      Eigen::Translation3d(truth.x, truth.y, 0.0) *
      Eigen::AngleAxisd(truth.theta, Eigen::Vector3d::UnitZ());
  std::vector<pm::PointCloud> parts;
  Eigen::Index total = 0;
  for (double tilt_deg = -45.0; tilt_deg <= -10.0; tilt_deg += 5.0) {
    const double tilt = tilt_deg * pm::kPi / 180.0;
    const Eigen::Isometry3d laser = world_from_vehicle * pm::sensors::vehicleFromLaser(p, tilt);
    pm::sensors::LaserScan scan;
    scan.angle_start_rad = -120.0 * pm::kPi / 180.0;
    scan.angle_step_rad = 240.0 * pm::kPi / 180.0 / 340.0;
    scan.range_max_m = 30.0;
    for (int i = 0; i <= 340; ++i) {
      const double a = scan.angle_start_rad + i * scan.angle_step_rad;
      const Eigen::Vector3d dir = laser.linear() * Eigen::Vector3d(std::cos(a), std::sin(a), 0);
      const Eigen::Vector3d o = laser.translation();
      const double horizontal = std::hypot(dir.x(), dir.y());
      const pm::Pose2D from{o.x(), o.y(), std::atan2(dir.y(), dir.x())};
      const double wall = pm::sim::simulateRanges(world, from, one)[1];
      const double r = wall / horizontal;
      const double z = o.z() + r * dir.z();
      const bool echo = std::isfinite(r) && r < scan.range_max_m && z < kCeiling;
      scan.ranges.push_back(echo ? static_cast<float>(r) : static_cast<float>(scan.range_max_m));
    }
    parts.push_back(pm::sensors::tiltingScanToPoints({&scan, tilt, 0.0}, p));
    total += parts.back().cols();
  }
  pm::PointCloud all(3, total);
  Eigen::Index k = 0;
  for (const pm::PointCloud& part : parts) {
    all.middleCols(k, part.cols()) = part;
    k += part.cols();
  }
  return all;
}

void expectSameMatch(const pm::PointCloud& pts, const pm::Pose2D& truth, const pm::Pose2D& start,
                     int trial) {
  pm::match::PerfectMatcher matcher;
  const auto a = matcher.match(nearField(), pts, start);
  const auto b = matcher.match(farField(), pts, {start.x + kFarX, start.y + kFarY, start.theta});
  ASSERT_TRUE(a.ok()) << a.reason;
  ASSERT_TRUE(b.ok()) << b.reason;
  // The same local arithmetic up to the rounding of one double subtraction (1e-9 m), as
  // the 2D far-origin test asks.
  EXPECT_NEAR(b.pose.x - kFarX, a.pose.x, 1e-6) << "trial " << trial;
  EXPECT_NEAR(b.pose.y - kFarY, a.pose.y, 1e-6) << "trial " << trial;
  EXPECT_NEAR(b.pose.theta, a.pose.theta, 1e-7) << "trial " << trial;
  EXPECT_NEAR(b.cost, a.cost, 1e-9 * std::max(1.0, a.cost)) << "trial " << trial;
  EXPECT_EQ(b.iterations, a.iterations) << "trial " << trial;
  // And the near match is right, so the comparison is between two good answers.
  EXPECT_LT(std::hypot(a.pose.x - truth.x, a.pose.y - truth.y), 0.03) << "trial " << trial;
}

TEST(FarOrigin3D, WorldLookupInDoubleIsExactFarFromZero) {
  pm::field::Sample a, b;
  int inside = 0;
  for (double x = 0.3; x < 10.0; x += 0.37) {
    for (double z : {1.83, 2.41, 2.97}) {
      const bool in_a = nearField().sampleAtWorld(x, 2.1, z, &a);
      ASSERT_EQ(in_a, farField().sampleAtWorld(x + kFarX, 2.1 + kFarY, z, &b));
      inside += in_a;
      EXPECT_FLOAT_EQ(a.d, b.d) << x;
      EXPECT_FLOAT_EQ(a.gx, b.gx) << x;
      EXPECT_FLOAT_EQ(a.gy, b.gy) << x;
    }
  }
  EXPECT_GT(inside, 60);
}

TEST(FarOrigin3D, SliceIsTheSameFarFromZero) {
  const pm::field::GridField2D a = nearField().sliceAt(2.2), b = farField().sliceAt(2.2);
  ASSERT_EQ(a.geometry().cells(), b.geometry().cells());
  for (std::size_t i = 0; i < a.geometry().cells(); ++i) {
    ASSERT_EQ(a.cellAt(i).d, b.cellAt(i).d) << "cell " << i;
  }
}

TEST(FarOrigin3D, MatchOfA3DCloudAtUtmScaleEqualsMatchAtZero) {
  const pm::sim::World world = pm::sim::roomsWorld();
  std::mt19937 rng(14);
  std::uniform_real_distribution<double> off(-0.15, 0.15);
  for (int t = 0; t < 12; ++t) {
    const pm::Pose2D truth = pm::sim::randomFreePose(world, rng);
    const pm::PointCloud pts = liftedScan(truth, rng);
    expectSameMatch(pts, truth,
                    {truth.x + off(rng), truth.y + off(rng), truth.theta + 0.3 * off(rng)}, t);
  }
}

TEST(FarOrigin3D, TiltingLaserMatchAtUtmScaleEqualsMatchAtZero) {
  const pm::sim::World world = pm::sim::roomsWorld();
  pm::sensors::TiltingLaserParams p;  // the shipped mount: servo at 1.1 m, z_min 1.8 m
  p.max_points = 100000;
  std::mt19937 rng(15);
  std::uniform_real_distribution<double> off(-0.1, 0.1);
  for (int t = 0; t < 8; ++t) {
    const pm::Pose2D truth = pm::sim::randomFreePose(world, rng, 0.8);
    const pm::PointCloud pts = tiltingSweep(truth, p);
    ASSERT_GT(pts.cols(), 200) << "trial " << t;
    for (Eigen::Index i = 0; i < pts.cols(); ++i) ASSERT_GE(pts(2, i), p.z_min_m);
    expectSameMatch(pts, truth,
                    {truth.x + off(rng), truth.y + off(rng), truth.theta + 0.3 * off(rng)}, t);
  }
}

}  // namespace
