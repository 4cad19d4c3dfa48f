// Smooth corrections: a step of the filter's map -> odom is followed with the first-order
// lag of the time constant (the analytic 1 - exp(-t / tau)), off passes it through, a reset
// takes the next value as it is, and angles are followed the short way round.
#include <gtest/gtest.h>

#include <cmath>

#include "pm/ros1_node/smooth.hpp"

namespace pm::ros1_node {
namespace {

TEST(CorrectionSmoother, OffPassesTheFiltersTransformThrough) {
  CorrectionSmoother s(0.0);
  EXPECT_EQ(s.update(0.0, {0, 0, 0}).x, 0.0);
  EXPECT_EQ(s.update(0.1, {0.05, -0.02, 0.01}).x, 0.05);
  EXPECT_EQ(s.update(0.2, {0.05, -0.02, 0.01}).y, -0.02);
}

TEST(CorrectionSmoother, AStepIsFollowedWithTheTimeConstant) {
  const double tau = 0.5;
  CorrectionSmoother s(tau);
  s.update(0.0, {1.0, 2.0, 0.0});
  // A 5 cm correction at t = 0 (the filter's transform jumps), then scans every 0.1 s.
  double t = 0.0;
  for (int k = 1; k <= 20; ++k) {
    t = 0.1 * k;
    const Pose2D b = s.update(t, {1.05, 2.0, 0.0});
    EXPECT_NEAR(b.x - 1.0, 0.05 * (1.0 - std::exp(-t / tau)), 1e-12) << "t = " << t;
    EXPECT_EQ(b.y, 2.0);
  }
  // The first broadcast step is 1 - exp(-0.2) of the jump, not all of it.
  CorrectionSmoother again(tau);
  again.update(0.0, {0, 0, 0});
  EXPECT_NEAR(again.update(0.1, {0.05, 0, 0}).x, 0.05 * (1.0 - std::exp(-0.2)), 1e-15);
}

TEST(CorrectionSmoother, ResetAndTimeGoingBackTakeTheFiltersValue) {
  CorrectionSmoother s(1.0);
  s.update(0.0, {0, 0, 0});
  s.reset();
  EXPECT_EQ(s.update(0.1, {3.0, 0, 0}).x, 3.0);
  EXPECT_EQ(s.update(0.05, {4.0, 0, 0}).x, 4.0);  // a stamp before the last one
}

TEST(CorrectionSmoother, AnglesAreFollowedTheShortWayRound) {
  CorrectionSmoother s(0.1);
  s.update(0.0, {0, 0, 3.1});
  const Pose2D b = s.update(0.1, {0, 0, -3.1});  // 0.083 rad away across +-pi, not 6.2
  const double a = 1.0 - std::exp(-1.0);
  EXPECT_NEAR(b.theta, wrapAngle(3.1 + a * wrapAngle(-3.1 - 3.1)), 1e-12);
  EXPECT_GT(std::abs(b.theta), 3.1);
}

}  // namespace
}  // namespace pm::ros1_node
