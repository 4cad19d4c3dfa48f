#include "pm/track/odometry_check.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstdio>

namespace pm::track {

const char* toString(OdometryFault f) {
  switch (f) {
    case OdometryFault::kNone: return "none";
    case OdometryFault::kTimeBackward: return "time_backward";
    case OdometryFault::kTimeRepeated: return "time_repeated";
    case OdometryFault::kTooFast: return "too_fast";
    case OdometryFault::kDisagrees: return "disagrees_with_match";
    case OdometryFault::kStall: return "stall";
    case OdometryFault::kMatchDegraded: return "match_degraded";
    case OdometryFault::kOutliersRemoved: return "outliers_removed";
  }
  return "unknown";
}

OdometryFault checkIncrement(const OdometryIncrement& inc, double dt_s,
                             const OdometryCheckParams& p, std::string* why) {
  const double dt = std::max(std::isfinite(dt_s) ? dt_s : 0.0, p.min_step_dt_s);
  const double v = std::abs(inc.d) / dt, w = std::abs(inc.dtheta) / dt;
  if (!(v <= p.max_speed_m_per_s) || !(w <= p.max_turn_rate_rad_per_s)) {
    if (why) {
      char buf[160];
      std::snprintf(buf, sizeof buf,
                    "odometry increment %.3f m / %.1f deg in %.3f s is beyond the robot's "
                    "limits (%.2f m/s, %.0f deg/s)",
                    inc.d, rad2deg(inc.dtheta), dt, p.max_speed_m_per_s,
                    rad2deg(p.max_turn_rate_rad_per_s));
      *why = buf;
    }
    return OdometryFault::kTooFast;
  }
  return OdometryFault::kNone;
}

bool isStill(const OdometryIncrement& inc, const OdometryCheckParams& p) {
  return std::abs(inc.d) < p.still_xy_m && std::abs(inc.dtheta) < p.still_theta_rad;
}

double mahalanobis2(const Pose2D& a, const Pose2D& b, const Eigen::Matrix3d& cov) {
  const Eigen::Vector3d v(b.x - a.x, b.y - a.y, wrapAngle(b.theta - a.theta));
  const Eigen::Matrix3d inv = cov.inverse();
  const double m = v.dot(inv * v);
  return std::isfinite(m) ? m : 0.0;
}

Eigen::Matrix3d widenedToGate(const Eigen::Matrix3d& p_match, const Eigen::Matrix3d& p_pred,
                              double m2, double gate_chi2) {
  if (!(m2 > gate_chi2) || !(gate_chi2 > 0)) return p_match;
  return p_match + (m2 / gate_chi2 - 1.0) * (p_pred + p_match);
}

Eigen::Matrix3d distrustedProcessNoise(double dt_s, const OdometryCheckParams& p) {
  const double dt = std::max(std::isfinite(dt_s) ? dt_s : 0.0, p.min_step_dt_s);
  const double sxy = p.max_speed_m_per_s * dt, sth = p.max_turn_rate_rad_per_s * dt;
  return Eigen::Vector3d(sxy * sxy, sxy * sxy, sth * sth).asDiagonal();
}

}  // namespace pm::track
