#pragma once
// Smooth corrections (docs/ros.md, "Smooth corrections"): a controller that follows
// map -> base_link sees a correction of the localiser as a jump of map -> odom. With a time
// constant tau the broadcast map -> odom follows the filter's with a first-order lag
// (after dt it has moved 1 - exp(-dt / tau) of the way), so a correction is spread over
// about tau; amcl_pose stays the filter's own. tau = 0 is off (the filter's transform as
// it is). reset() makes the next transform the filter's at once (a pose set by an
// operator, a new map, the first pose after INITIALISING). No ROS types.

#include <optional>

#include "pm/common/pose.hpp"

namespace pm::ros1_node {

class CorrectionSmoother {
 public:
  explicit CorrectionSmoother(double tau_s = 0.0) : tau_s_(tau_s) {}

  // The transform to broadcast at time t_s for the filter's `target`.
  Pose2D update(double t_s, const Pose2D& target);
  void reset() { last_.reset(); }

 private:
  struct Sample {
    double t_s;
    Pose2D pose;
  };
  double tau_s_;
  std::optional<Sample> last_;
};

}  // namespace pm::ros1_node
