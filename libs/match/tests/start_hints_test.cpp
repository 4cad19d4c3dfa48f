// MatchStart (docs/perfect-match.md "Start from the prediction"): RPROP's initial steps
// from the start pose's covariance and the final Newton step on the diagonal keep the
// basin of convergence, also when the covariance is ten times too confident, and converge
// in fewer iterations when it is right.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "pm/match/perfect_match.hpp"
#include "pm/sim/world.hpp"
#include "match_test_scenes.hpp"

namespace {
using pm::match::PerfectMatcher;

using pm::match_test::rooms;
using pm::match_test::Rooms;

struct Outcome {
  double success = 0.0;     // within 1 cm / 0.2 deg of the truth
  double iterations = 0.0;  // mean
};

// As rprop_test.cpp's successRate(): starts at exactly `offset_m` in a random direction
// and `offset_deg` in heading; with hints, the covariance says sigma_xy / sigma_theta.
Outcome run(double offset_m, double offset_deg, bool hints, double sigma_xy_m,
            double sigma_theta_deg, int trials, std::uint32_t seed) {
  const Rooms& r = rooms();
  PerfectMatcher matcher;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> dir(-pm::kPi, pm::kPi), unit(0.0, 1.0);
  const Eigen::Matrix3d cov =
      Eigen::Vector3d(sigma_xy_m * sigma_xy_m, sigma_xy_m * sigma_xy_m,
                      std::pow(pm::deg2rad(sigma_theta_deg), 2))
          .asDiagonal();
  pm::match::MatchStart ms;
  if (hints) {
    ms.covariance = &cov;
    ms.newton_step = true;
  }
  Outcome o;
  for (int t = 0; t < trials; ++t) {
    const pm::Pose2D truth = pm::sim::randomFreePose(r.world, rng);
    pm::sim::ScanParams sp;
    sp.range_noise_sigma_m = 0.01;
    const pm::PointCloud pts = pm::sim::simulateScan(r.world, truth, sp);
    const double a = dir(rng);
    const double sign = unit(rng) < 0.5 ? -1.0 : 1.0;
    const pm::Pose2D start{truth.x + offset_m * std::cos(a), truth.y + offset_m * std::sin(a),
                           truth.theta + sign * pm::deg2rad(offset_deg)};
    const auto res = matcher.match(r.field, pts, start, ms);
    const double e = std::hypot(res.pose.x - truth.x, res.pose.y - truth.y);
    const double eth = std::abs(pm::wrapAngle(res.pose.theta - truth.theta));
    o.success += res.ok() && e < 0.01 && eth < pm::deg2rad(0.2);
    o.iterations += res.iterations;
  }
  o.success /= trials;
  o.iterations /= trials;
  return o;
}

TEST(MatchStart, BasinKeptWithRightAndOverconfidentCovariance) {
  std::printf("offset_m sigma_m: success plain / hints, mean iterations plain / hints\n");
  for (double off : {0.02, 0.05, 0.1, 0.3, 0.5}) {
    for (double sigma_factor : {1.0, 0.1}) {
      const double sigma = off * sigma_factor;
      const Outcome plain = run(off, 5.0 * off / 0.1, false, 0, 0, 60, 91);
      const Outcome hint = run(off, 5.0 * off / 0.1, true, sigma, 5.0 * sigma / 0.1, 60, 91);
      std::printf("%.2f %.3f: %.2f / %.2f, %.1f / %.1f\n", off, sigma, plain.success,
                  hint.success, plain.iterations, hint.iterations);
      // Same seeds, same starts: the hints may not lose a start the plain match keeps
      // beyond one in sixty (a different path can end in a different local minimum).
      EXPECT_GE(hint.success, plain.success - 1.0 / 60) << off << " m, sigma " << sigma;
      EXPECT_GE(hint.success, 0.95) << off << " m, sigma " << sigma;
    }
  }
}

TEST(MatchStart, RightCovarianceSavesIterationsForSmallOffsets) {
  // A tracking step: 2 cm and 1 degree off, the prediction knows it.
  const Outcome plain = run(0.02, 1.0, false, 0, 0, 100, 92);
  const Outcome hint = run(0.02, 1.0, true, 0.02, 1.0, 100, 92);
  std::printf("2 cm / 1 deg: mean iterations %.1f plain, %.1f with hints\n", plain.iterations,
              hint.iterations);
  EXPECT_LT(hint.iterations, plain.iterations);
  EXPECT_GE(hint.success, plain.success);
}

}  // namespace
