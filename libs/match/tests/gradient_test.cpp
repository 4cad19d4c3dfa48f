// Oracle: the analytic gradient of E (METHOD §2) against central differences of E.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "pm/match/perfect_match.hpp"
#include "pm/sim/world.hpp"
#include "match_test_scenes.hpp"

namespace {

using pm::match_test::AnalyticField;

Eigen::Vector3d numericGradient(pm::match::PerfectMatcher& m, const pm::field::DistanceField& f,
                                const pm::PointCloud& pts, const pm::Pose2D& p, double h) {
  Eigen::Vector3d g;
  for (int j = 0; j < 3; ++j) {
    Eigen::Vector3d a = p.vec(), b = p.vec();
    a[j] += h;
    b[j] -= h;
    g[j] = (m.evaluate(f, pts, {a.x(), a.y(), a.z()}, false).cost -
            m.evaluate(f, pts, {b.x(), b.y(), b.z()}, false).cost) /
           (2 * h);
  }
  return g;
}

TEST(MatchGradient, AnalyticMatchesCentralDifferencesOnSmoothField) {
  AnalyticField field;
  pm::match::PerfectMatcher matcher;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> pos(-3.0, 3.0), ang(-pm::kPi, pm::kPi);
  std::uniform_real_distribution<float> pt(-4.0f, 4.0f);
  for (int trial = 0; trial < 100; ++trial) {
    pm::PointCloud pts(3, 60);
    for (Eigen::Index i = 0; i < pts.cols(); ++i) pts.col(i) << pt(rng), pt(rng), 0.0f;
    const pm::Pose2D pose{pos(rng), pos(rng), ang(rng)};
    const Eigen::Vector3d analytic = matcher.evaluate(field, pts, pose).gradient;
    const Eigen::Vector3d numeric = numericGradient(matcher, field, pts, pose, 1e-3);
    for (int j = 0; j < 3; ++j) {
      EXPECT_NEAR(analytic[j], numeric[j], 2e-3 * std::max(1.0, std::abs(numeric[j])))
          << "trial " << trial << " component " << j;
    }
  }
}

TEST(MatchGradient, GridFieldGradientPointsLikeTheNumericOne) {
  // On the real grid field the gradient comes from Sobel, E from bilinear D: they are
  // two discretisations of one function, so compare directions away from the optimum.
  const pm::sim::World world = pm::sim::roomsWorld();
  const auto field = pm::field::GridField2D::build(pm::sim::rasterize(world, 0.05, 1.0), {2.0});
  pm::match::PerfectMatcher matcher;
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> off(-0.3, 0.3), offa(-0.2, 0.2);
  int agree = 0;
  const int trials = 100;
  for (int trial = 0; trial < trials; ++trial) {
    const pm::Pose2D truth{2.0 + 8.0 * (trial % 10) / 10.0, 1.0 + 0.6 * (trial / 10), 0.3};
    const pm::PointCloud pts = pm::sim::simulateScan(world, truth, {});
    const pm::Pose2D pose{truth.x + off(rng), truth.y + off(rng), truth.theta + offa(rng)};
    const Eigen::Vector3d a = matcher.evaluate(field, pts, pose).gradient;
    const Eigen::Vector3d n = numericGradient(matcher, field, pts, pose, 0.02);
    agree += a.normalized().dot(n.normalized()) > 0.95;
  }
  EXPECT_GE(agree, 95) << "gradients point alike in " << agree << " of " << trials;
}

}  // namespace
