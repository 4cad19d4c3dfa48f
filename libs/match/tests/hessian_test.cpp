// Oracle: PerfectMatcher::curvature(), the analytic second derivative of E (METHOD §2,
// one pass at the solution), against central differences of the analytic gradient, which
// match() still uses (docs/perfect-match.md "Confidence": curvature() is not switched on).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "pm/field/grid3d.hpp"
#include "pm/match/perfect_match.hpp"
#include "pm/sim/world.hpp"
#include "match_test_scenes.hpp"

namespace {

using pm::match_test::AnalyticField;

double relErr(double a, double b) { return std::abs(a - b) / std::max(1.0, std::abs(b)); }

TEST(MatchHessian, AnalyticMatchesCentralDifferencesOnSmoothField) {
  AnalyticField field;
  pm::match::PerfectMatcher m;
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> pos(-3.0, 3.0), ang(-pm::kPi, pm::kPi);
  std::uniform_real_distribution<float> pt(-4.0f, 4.0f);
  double worst = 0.0;
  for (int trial = 0; trial < 50; ++trial) {
    pm::PointCloud pts(3, 61);
    for (Eigen::Index i = 0; i < pts.cols(); ++i) pts.col(i) << pt(rng), pt(rng), 0.0f;
    const pm::Pose2D pose{pos(rng), pos(rng), ang(rng)};
    const Eigen::Vector3d a = m.curvature(field, pts, pose).hessian_diag;
    const Eigen::Vector3d n = m.numericHessianDiagonal(field, pts, pose, 1e-2, 1e-3);
    for (int j = 0; j < 3; ++j) worst = std::max(worst, relErr(a[j], n[j]));
  }
  std::printf("smooth field: worst relative difference %.2e\n", worst);
  // Closed-form slopes against central differences at 0.01 m / 0.001 rad: the reference's
  // own truncation (h^2 times the field's third derivatives, ~1e-4) and float per-point
  // gradients (~1e-7 of each term over 2h) stay below 1e-3 (measured 3.9e-4).
  EXPECT_LT(worst, 1e-3);
}

// Scans of `world` along a line of poses, matched from 3 cm / 0.6 degrees off; at each
// solution the analytic diagonal against central differences of the gradient with fine
// steps (the same derivative) and with match()'s former steps (0.01 m, 0.002 rad).
void compareOnScans(const pm::field::DistanceField& field, const pm::sim::World& world,
                    const pm::Pose2D& a0, const pm::Pose2D& a1, double z, const char* name) {
  pm::match::PerfectMatcher m;
  std::mt19937 rng(32);
  std::uniform_real_distribution<double> off(-0.03, 0.03), offa(-0.01, 0.01);
  double worst_fine = 0.0, worst_prod = 0.0, sum_log_prod = 0.0;
  int count = 0;
  for (int trial = 0; trial < 30; ++trial) {
    const double t = trial / 29.0;
    const pm::Pose2D truth{a0.x + t * (a1.x - a0.x), a0.y + t * (a1.y - a0.y),
                           a0.theta + t * (a1.theta - a0.theta)};
    pm::sim::ScanParams sp;
    sp.range_noise_sigma_m = 0.01;
    pm::PointCloud pts = pm::sim::simulateScan(world, truth, sp);
    pts.row(2).setConstant(static_cast<float>(z));
    const pm::Pose2D start{truth.x + off(rng), truth.y + off(rng), truth.theta + offa(rng)};
    const pm::match::MatchResult r = m.match(field, pts, start);
    ASSERT_TRUE(r.ok());
    const Eigen::Vector3d analytic = m.curvature(field, pts, r.pose).hessian_diag;
    // 1e-4 m: large against the float resolution of a coordinate (1e-6 m at 10 m), small
    // against a cell, so few points cross a kink of the piecewise-bilinear slopes.
    const Eigen::Vector3d fine = m.numericHessianDiagonal(field, pts, r.pose, 1e-4, 1e-5);
    const Eigen::Vector3d prod = m.numericHessianDiagonal(field, pts, r.pose, 0.01, 0.002);
    for (int j = 0; j < 3; ++j) {
      worst_fine = std::max(worst_fine, std::abs(analytic[j] - fine[j]) / std::abs(fine[j]));
      worst_prod = std::max(worst_prod, std::abs(analytic[j] - prod[j]) / std::abs(prod[j]));
      sum_log_prod += std::log(analytic[j] / prod[j]);
      ++count;
    }
  }
  const double mean_ratio = std::exp(sum_log_prod / count);
  std::printf("%s: worst relative difference to steps 1e-4 m/1e-5 rad %.3f, to 0.01 m/0.002 rad "
              "%.3f, geometric mean ratio to the latter %.3f\n",
              name, worst_fine, worst_prod, mean_ratio);
  // The same derivative: only the points whose +-1e-4 m window crosses a cell boundary
  // (where the slopes jump) differ, and float rounding of the reference. 2D measured
  // 0.5 %; 2 % leaves room for the 3D grid's quantised cells.
  EXPECT_LT(worst_fine, 0.02) << name;
  // The former method averages the slopes over +-1 cm (a fifth of a cell each way) and
  // +-0.002 rad (+-2 cm at 10 m); the analytic one takes them at the point. On a
  // piecewise-bilinear field these differ per match by up to ~26 % (measured, 2D), and
  // on average the analytic curvature is lower (geometric mean ratio 0.82, measured).
  // Bound the worst at 40 % and the mean ratio to [0.7, 1.05] so that a change of
  // method shows here.
  EXPECT_LT(worst_prod, 0.4) << name;
  EXPECT_GT(mean_ratio, 0.7) << name;
  EXPECT_LT(mean_ratio, 1.05) << name;
}

TEST(MatchHessian, AnalyticMatchesCentralDifferencesOn2DGrid) {
  const pm::sim::World world = pm::sim::roomsWorld();
  const auto field = pm::field::GridField2D::build(pm::sim::rasterize(world, 0.05, 1.0), {2.0});
  compareOnScans(field, world, {2.0, 2.0, 0.2}, {10.0, 6.0, 2.5}, 0.0, "2D grid");
}

TEST(MatchHessian, AnalyticMatchesCentralDifferencesOn3DGrid) {
  // The same building extruded into a 0.5 m band of the tilting laser's 3D field.
  const pm::sim::World world = pm::sim::roomsWorld();
  const pm::field::OccupancyGrid2D occ = pm::sim::rasterize(world, 0.05, 1.0);
  pm::field::OccupiedVoxels3D o;
  const auto& g2 = occ.geometry;
  o.geometry = {g2.width, g2.height, 10, g2.resolution, g2.origin_x, g2.origin_y, 0.5};
  for (int z = 0; z < o.geometry.depth; ++z) {
    for (int y = 0; y < g2.height; ++y) {
      for (int x = 0; x < g2.width; ++x) {
        if (occ.isOccupied(x, y)) o.add(x, y, z);
      }
    }
  }
  const auto field = pm::field::GridField3D::build(o, {2.0});
  compareOnScans(field, world, {2.0, 2.0, 0.2}, {10.0, 6.0, 2.5}, 0.77, "3D grid");
}

}  // namespace
