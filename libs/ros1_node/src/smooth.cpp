#include "pm/ros1_node/smooth.hpp"

#include <cmath>

namespace pm::ros1_node {

Pose2D CorrectionSmoother::update(double t_s, const Pose2D& target) {
  Pose2D out = target;
  // A time going back (a replayed log's jitter) is not smoothed over: the filter's value.
  if (tau_s_ > 0 && last_ && t_s > last_->t_s) {
    const double a = 1.0 - std::exp(-(t_s - last_->t_s) / tau_s_);
    const Pose2D& b = last_->pose;
    out = {b.x + a * (target.x - b.x), b.y + a * (target.y - b.y),
           wrapAngle(b.theta + a * wrapAngle(target.theta - b.theta))};
  }
  last_ = Sample{t_s, out};
  return out;
}

}  // namespace pm::ros1_node
