// The EKF of METHOD §3.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <Eigen/LU>

#include "pm/track/ekf.hpp"

namespace {
using pm::track::EkfState;

Eigen::Vector3d motion(const Eigen::Vector3d& x, double d, double dth) {
  return {x.x() + d * std::cos(x.z() + dth / 2), x.y() + d * std::sin(x.z() + dth / 2),
          x.z() + dth};
}

TEST(Ekf, PredictionFollowsTheMotionModel) {
  EkfState s;
  s.pose = {1.0, 2.0, 0.3};
  pm::track::predict(s, {0.5, 0.2}, {});
  const Eigen::Vector3d e = motion({1.0, 2.0, 0.3}, 0.5, 0.2);
  EXPECT_NEAR(s.pose.x, e.x(), 1e-12);
  EXPECT_NEAR(s.pose.y, e.y(), 1e-12);
  EXPECT_NEAR(s.pose.theta, e.z(), 1e-12);
}

TEST(Ekf, JacobianMatchesNumericDifferentiation) {
  // P' = F P F^T + Q: with Q known, recover F's effect and compare with numeric F.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int t = 0; t < 50; ++t) {
    const Eigen::Vector3d x(u(rng), u(rng), 3 * u(rng));
    const double d = u(rng), dth = 0.5 * u(rng);
    Eigen::Matrix3d Fn;
    for (int j = 0; j < 3; ++j) {
      Eigen::Vector3d a = x, b = x;
      a[j] += 1e-6;
      b[j] -= 1e-6;
      Fn.col(j) = (motion(a, d, dth) - motion(b, d, dth)) / 2e-6;
    }
    pm::track::OdometryModelParams zero_q;
    zero_q.sigma_d_per_m = zero_q.sigma_dtheta_per_m = zero_q.sigma_theta_per_rad = 0.0;
    zero_q.q_floor_xy_m2 = zero_q.q_floor_theta_rad2 = 0.0;
    EkfState s;
    s.pose = {x.x(), x.y(), x.z()};
    s.covariance = Eigen::Matrix3d::Identity();
    pm::track::predict(s, {d, dth}, zero_q);
    const Eigen::Matrix3d expect = Fn * Fn.transpose();
    EXPECT_LT((s.covariance - expect).cwiseAbs().maxCoeff(), 1e-6) << "trial " << t;
  }
}

TEST(Ekf, QGrowsWithDistanceAndHasAFloor) {
  pm::track::OdometryModelParams p;
  EkfState still, moved;
  still.covariance = moved.covariance = Eigen::Matrix3d::Zero();
  pm::track::predict(still, {0.0, 0.0}, p);
  pm::track::predict(moved, {1.0, 0.0}, p);
  EXPECT_GT(still.covariance.determinant(), 0.0);  // floor keeps it positive definite
  EXPECT_NEAR(moved.covariance(0, 0), std::pow(p.sigma_d_per_m, 2), 1e-12);
  EXPECT_NEAR(moved.covariance(2, 2), std::pow(p.sigma_dtheta_per_m, 2), 1e-12);
}

TEST(Ekf, UpdateWithEqualCovariancesGoesHalfway) {
  EkfState s;
  s.pose = {0.0, 0.0, 0.0};
  s.covariance = Eigen::Matrix3d::Identity() * 0.04;
  pm::track::update(s, {1.0, -2.0, 0.2}, Eigen::Matrix3d::Identity() * 0.04);
  EXPECT_NEAR(s.pose.x, 0.5, 1e-12);
  EXPECT_NEAR(s.pose.y, -1.0, 1e-12);
  EXPECT_NEAR(s.pose.theta, 0.1, 1e-12);
  EXPECT_NEAR(s.covariance(0, 0), 0.02, 1e-12);
}

TEST(Ekf, UpdateWrapsHeadingAcrossPi) {
  EkfState s;
  s.pose = {0.0, 0.0, pm::deg2rad(179.0)};
  s.covariance = Eigen::Matrix3d::Identity();
  pm::track::update(s, {0.0, 0.0, pm::deg2rad(-179.0)}, Eigen::Matrix3d::Identity());
  EXPECT_NEAR(std::abs(s.pose.theta), pm::kPi, 1e-9);  // halfway is 180, not 0
}

TEST(Ekf, IncrementBetweenOdometryPoses) {
  const auto fwd = pm::track::incrementBetween({1, 1, pm::kPi / 2}, {1, 2, pm::kPi / 2});
  EXPECT_NEAR(fwd.d, 1.0, 1e-12);
  EXPECT_NEAR(fwd.dtheta, 0.0, 1e-12);
  const auto back = pm::track::incrementBetween({1, 1, pm::kPi / 2}, {1, 0.5, pm::kPi / 2});
  EXPECT_NEAR(back.d, -0.5, 1e-12);
  const auto turn = pm::track::incrementBetween({0, 0, 3.0}, {0, 0, -3.0});
  EXPECT_NEAR(turn.dtheta, 2 * pm::kPi - 6.0, 1e-12);
}

}  // namespace
