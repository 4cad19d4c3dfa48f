#include "pm/robot/exploration.hpp"

#include <cmath>

namespace pm::robot {

VelocityCommand explorationCommand(const PointCloud& points, const ExplorationParams& p) {
  for (Eigen::Index i = 0; i < points.cols(); ++i) {
    const double x = points(0, i), y = points(1, i);
    if (x > 0.0 && x < p.obstacle_distance_m && std::abs(y) < p.half_width_m) {
      return {0.0, p.turn_speed_rad_s, true};
    }
  }
  return {p.forward_speed_mps, 0.0, false};
}

}  // namespace pm::robot
