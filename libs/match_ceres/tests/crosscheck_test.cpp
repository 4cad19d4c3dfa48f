// Oracle: RPROP and Ceres minimise the same cost over the same map to the same pose.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <sstream>

#include "pm/match/perfect_match.hpp"
#include "pm/match_ceres/ceres_matcher.hpp"
#include "pm/sim/world.hpp"

namespace {

TEST(CeresCrossCheck, RpropAndCeresAgreeWithin5mmAnd02Degrees) {
  const pm::sim::World world = pm::sim::roomsWorld();
  const auto field = pm::field::GridField2D::build(pm::sim::rasterize(world, 0.05, 1.0), {2.0});
  pm::match::PerfectMatcher rprop;
  const pm::match_ceres::CeresMatcher ceres(field);
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> off(-0.15, 0.15), offa(-0.1, 0.1);
  pm::sim::ScanParams sp;
  sp.range_noise_sigma_m = 0.01;
  int compared = 0;
  for (int t = 0; t < 100; ++t) {
    const pm::Pose2D truth = pm::sim::randomFreePose(world, rng);
    sp.seed = static_cast<std::uint32_t>(t + 1);
    const pm::PointCloud pts = pm::sim::simulateScan(world, truth, sp);
    const pm::Pose2D start{truth.x + off(rng), truth.y + off(rng), truth.theta + offa(rng)};
    const auto a = rprop.match(field, pts, start);
    const auto b = ceres.match(pts, start);
    ASSERT_TRUE(a.ok()) << a.reason;
    ASSERT_TRUE(b.converged) << b.message;
    std::ostringstream what;
    what << "trial " << t << " truth " << truth.x << "," << truth.y << "," << truth.theta
         << " rprop " << a.pose.x << "," << a.pose.y << "," << a.pose.theta << " ("
         << a.iterations << " it) ceres " << b.pose.x << "," << b.pose.y << "," << b.pose.theta;
    EXPECT_LT(std::hypot(a.pose.x - b.pose.x, a.pose.y - b.pose.y), 0.005) << what.str();
    EXPECT_LT(std::abs(pm::wrapAngle(a.pose.theta - b.pose.theta)), pm::deg2rad(0.2))
        << what.str();
    ++compared;
  }
  EXPECT_EQ(compared, 100);
}

TEST(CeresCrossCheck, CostsAreTheSameDefinition) {
  // At one pose both evaluate E = sum d^2/(Lc^2+d^2) over the same bilinear D.
  const pm::sim::World world = pm::sim::roomsWorld();
  const auto field = pm::field::GridField2D::build(pm::sim::rasterize(world, 0.05, 1.0), {2.0});
  const pm::Pose2D truth{6.0, 4.0, 0.1};
  const pm::PointCloud pts = pm::sim::simulateScan(world, truth, {});
  pm::match::PerfectMatcher rprop;
  pm::match_ceres::CeresMatchParams p;
  p.max_iterations = 0;
  const pm::match_ceres::CeresMatcher ceres(field, p);
  const pm::Pose2D pose{6.2, 3.9, 0.15};
  const double e_rprop = rprop.evaluate(field, pts, pose, false).cost;
  const double e_ceres = ceres.match(pts, pose).cost;
  EXPECT_NEAR(e_rprop, e_ceres, 1e-4 * e_rprop);
}

}  // namespace
