// The NEES of compare(): the joint (x, y, theta) value and its position and heading parts
// against values worked out by hand for a known error and covariance.

#include <gtest/gtest.h>

#include <cmath>

#include "pm/evaluation/evaluate.hpp"

namespace pm::evaluation {
namespace {

TEST(Nees, JointPositionAndHeadingPartsAreTheHandWorkedValues) {
  Reference ref;
  ref.poses.push_back({1.0, {0.0, 0.0, 0.0}, 0});
  EstimatedPose e;
  e.t = 1.0;
  e.pose = {0.3, -0.4, 0.1};  // errors 0.3, -0.4 m and 0.1 rad
  // Correlated position block [[0.04, 0.01], [0.01, 0.09]], heading variance 0.0025.
  e.covariance << 0.04, 0.01, 0.0, 0.01, 0.09, 0.0, 0.0, 0.0, 0.0025;
  const Comparison c = compare({e}, ref);
  ASSERT_EQ(c.nees_position.n, 1u);
  // [0.3 -0.4] inv([[0.04 0.01] [0.01 0.09]]) [0.3 -0.4]^T, det = 0.0035:
  // (0.09 * 0.09 - 2 * 0.01 * 0.3 * -0.4 + 0.04 * 0.16) / 0.0035.
  const double position = (0.09 * 0.09 + 2 * 0.01 * 0.12 + 0.04 * 0.16) / 0.0035;
  EXPECT_NEAR(c.nees_position.mean, position, 1e-9);
  EXPECT_NEAR(c.nees_heading.mean, 0.01 / 0.0025, 1e-9);
  // Block diagonal: the joint value is the sum of the two.
  EXPECT_NEAR(c.nees.mean, position + 4.0, 1e-9);
}

TEST(Nees, AnEstimateWithoutCovarianceAddsNothing) {
  Reference ref;
  ref.poses.push_back({1.0, {0.0, 0.0, 0.0}, 0});
  EstimatedPose e;
  e.t = 1.0;
  e.pose = {0.3, -0.4, 0.1};
  const Comparison c = compare({e}, ref);
  EXPECT_EQ(c.position.n, 1u);
  EXPECT_EQ(c.nees.n, 0u);
  EXPECT_EQ(c.nees_position.n, 0u);
  EXPECT_EQ(c.nees_heading.n, 0u);
}

}  // namespace
}  // namespace pm::evaluation
