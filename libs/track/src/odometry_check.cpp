#include "pm/track/odometry_check.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "pm/common/params.hpp"

namespace pm::track {

void OdometryCheckParams::validate() const {
  checkRange("max_speed_m_per_s", max_speed_m_per_s, 0.01, 100.0);
  checkDegrees("max_turn_rate_per_s_deg", max_turn_rate_rad_per_s, 1.0, 7200.0);
  // > 0: rule 2 divides by the interval (a 0 made every increment NaN m/s).
  checkRange("min_step_dt_s", min_step_dt_s, 1e-3, 10.0);
  // Down to 1e-4: a config whose covariance is calibrated by a factor F states the gate
  // as the chi-square quantile / F (configs/radish.ini: 16.27 / 650).
  checkRange("gate_chi2", gate_chi2, 1e-4, 1e6);
  checkRange("still_xy_m", still_xy_m, 0.0, 1.0);
  checkDegrees("still_theta_deg", still_theta_rad, 0.0, 90.0);
  checkRange("stall_min_motion_xy_m", stall_min_motion_xy_m, 0.0, 10.0);
  checkDegrees("stall_min_motion_theta_deg", stall_min_motion_theta_rad, 0.0, 180.0);
  checkRange("recheck_min_xy_m", recheck_min_xy_m, 0.0, 10.0);
  checkDegrees("recheck_min_theta_deg", recheck_min_theta_rad, 0.0, 180.0);
  checkRange("recheck_cost_ratio", recheck_cost_ratio, 0.01, 1.0);
  checkRange("degraded_inlier_fraction", degraded_inlier_fraction, 0.0, 1.0);
  checkRange("gap_factor", gap_factor, 1.0, 1e6);
  checkRange("gap_search_xy_m", gap_search_xy_m, 0.0, 10.0);
  checkDegrees("gap_search_theta_deg", gap_search_theta_rad, 0.0, 90.0);
  checkRange("outlier_distance_m", outlier_distance_m, 0.0, 100.0);
  checkRange("outlier_max_fraction", outlier_max_fraction, 0.0, 1.0);
}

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
  bool possible = false;
  if (dt > 0) {
    const double v = std::abs(inc.d) / dt, w = std::abs(inc.dtheta) / dt;
    possible = v <= p.max_speed_m_per_s && w <= p.max_turn_rate_rad_per_s;
  } else {
    // No time at all (min_step_dt_s <= 0, which validate() refuses): only standing still
    // is possible, and no speed is computed (it would be 0 / 0).
    possible = inc.d == 0.0 && inc.dtheta == 0.0;
  }
  if (possible) return OdometryFault::kNone;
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

bool isStill(const OdometryIncrement& inc, const OdometryCheckParams& p) {
  return std::abs(inc.d) < p.still_xy_m && std::abs(inc.dtheta) < p.still_theta_rad;
}

double mahalanobis2(const Pose2D& a, const Pose2D& b, const Eigen::Matrix3d& cov) {
  constexpr double kOutside = std::numeric_limits<double>::infinity();
  if (!cov.allFinite() || Eigen::LLT<Eigen::Matrix3d>(cov).info() != Eigen::Success) {
    return kOutside;
  }
  // The same inverse as cov.inverse() (cofactors for a 3 x 3), with the zero determinant
  // of a singular matrix reported instead of divided by.
  Eigen::Matrix3d inv;
  bool invertible = false;
  cov.computeInverseWithCheck(inv, invertible, 0.0);
  if (!invertible) return kOutside;
  const Eigen::Vector3d v(b.x - a.x, b.y - a.y, wrapAngle(b.theta - a.theta));
  const double m = v.dot(inv * v);
  return std::isfinite(m) && m >= 0.0 ? m : kOutside;
}

Eigen::Matrix3d widenedToGate(const Eigen::Matrix3d& p_match, const Eigen::Matrix3d& p_pred,
                              double m2, double gate_chi2) {
  if (!(m2 > gate_chi2) || !(gate_chi2 > 0) || !std::isfinite(m2)) return p_match;
  return p_match + (m2 / gate_chi2 - 1.0) * (p_pred + p_match);
}

Eigen::Matrix3d distrustedProcessNoise(double dt_s, const OdometryCheckParams& p) {
  const double dt = std::max(std::isfinite(dt_s) ? dt_s : 0.0, p.min_step_dt_s);
  const double sxy = p.max_speed_m_per_s * dt, sth = p.max_turn_rate_rad_per_s * dt;
  return Eigen::Vector3d(sxy * sxy, sxy * sxy, sth * sth).asDiagonal();
}

}  // namespace pm::track
