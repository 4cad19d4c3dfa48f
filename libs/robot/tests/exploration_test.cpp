// The exploration rule: forward while the corridor ahead is clear, turn when it is not.
#include <gtest/gtest.h>

#include "pm/robot/exploration.hpp"

namespace pm::robot {
namespace {

PointCloud points(std::initializer_list<std::pair<float, float>> xy) {
  PointCloud p(3, static_cast<Eigen::Index>(xy.size()));
  Eigen::Index i = 0;
  for (const auto& [x, y] : xy) p.col(i++) << x, y, 0.0f;
  return p;
}

TEST(Exploration, ForwardWhenClearTurnWhenBlocked) {
  const ExplorationParams p;  // 0.8 m ahead, 0.35 m half width
  const VelocityCommand clear = explorationCommand(points({{2.0f, 0.0f}, {0.5f, 0.5f}, {-0.3f, 0.0f}}), p);
  EXPECT_FALSE(clear.turning);
  EXPECT_EQ(clear.v_mps, p.forward_speed_mps);
  EXPECT_EQ(clear.w_rad_s, 0.0);
  const VelocityCommand blocked = explorationCommand(points({{2.0f, 0.0f}, {0.6f, -0.2f}}), p);
  EXPECT_TRUE(blocked.turning);
  EXPECT_EQ(blocked.v_mps, 0.0);
  EXPECT_EQ(blocked.w_rad_s, p.turn_speed_rad_s);
  EXPECT_FALSE(explorationCommand(PointCloud(3, 0), p).turning);  // no points: nothing ahead
}

}  // namespace
}  // namespace pm::robot
