// CONVENTIONS §14: the same map at 0 and shifted by 5e6 m (a ROS map in UTM) gives the
// same match, relative to the map.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "pm/match/perfect_match.hpp"
#include "pm/sim/world.hpp"

#include <vector>

namespace {

pm::field::GridField2D shifted(const pm::field::GridField2D& f, double dx, double dy) {
  pm::field::GridGeometry2D g = f.geometry();
  g.origin_x += dx;
  g.origin_y += dy;
  if (f.layout() == pm::field::FieldLayout::kBlocks4) {
    return pm::field::GridField2D::fromBlocks(g, f.dMax(), f.blocks());
  }
  return pm::field::GridField2D::fromBuffer(g, f.dMax(), f.denseCells());
}

TEST(FarOrigin, MatchAt5e6MetresEqualsMatchAtZero) {
  const pm::sim::World world = pm::sim::roomsWorld();
  const pm::field::GridField2D near =
      pm::field::GridField2D::build(pm::sim::rasterize(world, 0.05, 1.0), {2.0});
  constexpr double kShift = 5e6;  // UTM northing scale: a float step here is 0.5 m
  const pm::field::GridField2D far = shifted(near, kShift, -kShift);
  std::mt19937 rng(14);
  std::uniform_real_distribution<double> off(-0.15, 0.15);
  pm::match::PerfectMatcher matcher;
  for (int t = 0; t < 20; ++t) {
    const pm::Pose2D truth = pm::sim::randomFreePose(world, rng);
    const pm::PointCloud pts = pm::sim::simulateScan(world, truth, {});
    const pm::Pose2D start{truth.x + off(rng), truth.y + off(rng), truth.theta + 0.3 * off(rng)};
    const auto a = matcher.match(near, pts, start);
    const auto b = matcher.match(far, pts, {start.x + kShift, start.y - kShift, start.theta});
    ASSERT_TRUE(a.ok()) << a.reason;
    ASSERT_TRUE(b.ok()) << b.reason;
    // Same local arithmetic up to the rounding of one double subtraction (1e-9 m).
    EXPECT_NEAR(b.pose.x - kShift, a.pose.x, 1e-6) << "trial " << t;
    EXPECT_NEAR(b.pose.y + kShift, a.pose.y, 1e-6) << "trial " << t;
    EXPECT_NEAR(b.pose.theta, a.pose.theta, 1e-7) << "trial " << t;
    EXPECT_NEAR(b.cost, a.cost, 1e-9 * std::max(1.0, a.cost)) << "trial " << t;
    EXPECT_EQ(b.iterations, a.iterations) << "trial " << t;
    // And the near match is right, so the comparison is between two good answers.
    EXPECT_LT(std::hypot(a.pose.x - truth.x, a.pose.y - truth.y), 0.02) << "trial " << t;
  }
}

TEST(FarOrigin, WorldLookupInDoubleIsExactFarFromZero) {
  const pm::sim::World world = pm::sim::roomsWorld();
  const pm::field::GridField2D near =
      pm::field::GridField2D::build(pm::sim::rasterize(world, 0.05, 1.0), {2.0});
  const pm::field::GridField2D far = shifted(near, 5e6, 5e6);
  pm::field::Sample a, b;
  for (double x = 0.3; x < 10.0; x += 0.37) {
    ASSERT_TRUE(near.sampleAtWorld(x, 2.1, &a));
    ASSERT_TRUE(far.sampleAtWorld(x + 5e6, 2.1 + 5e6, &b));
    EXPECT_FLOAT_EQ(a.d, b.d) << x;
    EXPECT_FLOAT_EQ(a.gx, b.gx) << x;
  }
}

}  // namespace
