#include "pm/match/perfect_match.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pm::match {

const char* toString(MatchStatus s) {
  switch (s) {
    case MatchStatus::kConverged: return "converged";
    case MatchStatus::kMaxIterations: return "max_iterations";
    case MatchStatus::kNoValidPoints: return "no_valid_points";
    case MatchStatus::kOutsideMap: return "outside_map";
  }
  return "unknown";
}

const PointCloud& PerfectMatcher::finitePoints(const PointCloud& points) {
  if (points.allFinite()) return points;
  finite_.resize(3, points.cols());
  Eigen::Index k = 0;
  for (Eigen::Index i = 0; i < points.cols(); ++i) {
    if (points.col(i).allFinite()) finite_.col(k++) = points.col(i);
  }
  finite_.conservativeResize(3, k);
  return finite_;
}

CostAndGradient PerfectMatcher::evaluate(const field::DistanceField& field,
                                         const PointCloud& points, const Pose2D& pose,
                                         bool with_gradient) {
  CostAndGradient out;
  const Eigen::Index n = points.cols();
  if (n == 0) return out;
  // METHOD §2: world point of each vehicle-frame point, relative to the field's own
  // origin (subtracted in double, CONVENTIONS §14), so a map 5e6 m from zero matches
  // as well as one at zero.
  const float c = static_cast<float>(std::cos(pose.theta));
  const float s = static_cast<float>(std::sin(pose.theta));
  const Eigen::Vector2d o = field.localOrigin();
  const float px = static_cast<float>(pose.x - o.x()), py = static_cast<float>(pose.y - o.y());
  world_.resize(3, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const float u = points(0, i), v = points(1, i);
    world_(0, i) = px + u * c - v * s;
    world_(1, i) = py + u * s + v * c;
    world_(2, i) = points(2, i);
  }
  samples_.resize(static_cast<std::size_t>(n));
  field.sampleLocal(world_, samples_.data(), &out.inside);

  // Per-point arithmetic in float, sums in double.
  const float lc2 = static_cast<float>(params_.lc_m * params_.lc_m);
  const float thr = static_cast<float>(params_.inlier_threshold_m);
  double cost = 0.0, gx_sum = 0.0, gy_sum = 0.0, gt_sum = 0.0;
  std::size_t inliers = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const field::Sample& sm = samples_[static_cast<std::size_t>(i)];
    const float d = sm.d;
    const float inv_den = 1.0f / (lc2 + d * d);
    cost += d * d * inv_den;  // e_i = d^2 / (Lc^2 + d^2)
    inliers += d < thr;
    if (with_gradient) {
      const float de = 2.0f * lc2 * d * inv_den * inv_den;  // de_i/dd_i
      // dd/dtheta = gx (-u sin - v cos) + gy (u cos - v sin) = -gx (y_i - y) + gy (x_i - x)
      const float rx = world_(0, i) - px, ry = world_(1, i) - py;
      gx_sum += de * sm.gx;
      gy_sum += de * sm.gy;
      gt_sum += de * (sm.gy * rx - sm.gx * ry);
    }
  }
  out.cost = cost;
  out.gradient = {gx_sum, gy_sum, gt_sum};
  out.inliers = inliers;
  return out;
}

MatchResult PerfectMatcher::match(const field::DistanceField& field, const PointCloud& input,
                                  const Pose2D& start) {
  MatchResult r;
  r.pose = start;
  r.covariance = Eigen::Vector3d(params_.variance_max_xy_m2, params_.variance_max_xy_m2,
                                 params_.variance_max_theta_rad2)
                     .asDiagonal();
  if (!std::isfinite(start.x) || !std::isfinite(start.y) || !std::isfinite(start.theta)) {
    r.status = MatchStatus::kNoValidPoints;
    r.reason = "start pose is not finite";
    r.pose = Pose2D{};
    return r;
  }
  const PointCloud& pts = finitePoints(input);
  r.points_used = static_cast<std::size_t>(pts.cols());
  if (pts.cols() == 0) {
    r.status = MatchStatus::kNoValidPoints;
    r.reason = input.cols() == 0 ? "empty point set" : "every point is NaN or infinite";
    return r;
  }
  CostAndGradient cg = evaluate(field, pts, start);
  if (cg.inside == 0) {
    r.status = MatchStatus::kOutsideMap;
    r.reason = "no point falls inside the map at the start pose";
    r.cost = cg.cost;
    return r;
  }

  const RpropParams& rp = params_.rprop;
  Eigen::Vector3d x = start.vec();
  Eigen::Vector3d step(rp.step_init_xy_m, rp.step_init_xy_m, rp.step_init_theta_rad);
  const Eigen::Vector3d step_min(rp.step_min_xy_m, rp.step_min_xy_m, rp.step_min_theta_rad);
  const Eigen::Vector3d step_max(rp.step_max_xy_m, rp.step_max_xy_m, rp.step_max_theta_rad);
  const Eigen::Vector3d tol(rp.tolerance_xy_m, rp.tolerance_xy_m, rp.tolerance_theta_rad);
  Eigen::Vector3d prev = Eigen::Vector3d::Zero();
  // RPROP is not monotone: keep the lowest-cost pose seen.
  Eigen::Vector3d best = x;
  double best_cost = cg.cost;
  r.status = MatchStatus::kMaxIterations;
  int it = 0;
  for (; it < rp.max_iterations; ++it) {
    if (it > 0) {
      cg = evaluate(field, pts, Pose2D::fromVec(x));
      if (cg.cost < best_cost) {
        best_cost = cg.cost;
        best = x;
      }
    }
    bool settled = true;
    for (int j = 0; j < 3; ++j) {
      double g = cg.gradient[j];
      const double raw = g;
      if (g * prev[j] > 0) {
        step[j] = std::min(step[j] * rp.eta_plus, step_max[j]);
      } else if (g * prev[j] < 0) {
        step[j] = std::max(step[j] * rp.eta_minus, step_min[j]);
        g = 0.0;  // METHOD §2: no move on a sign change
      }
      x[j] -= (g > 0 ? 1.0 : (g < 0 ? -1.0 : 0.0)) * step[j];
      prev[j] = g;
      // A variable with no gradient at all carries no information: it is settled.
      settled = settled && (step[j] < tol[j] || raw == 0.0);
    }
    x[2] = wrapAngle(x[2]);
    if (settled) {
      r.status = MatchStatus::kConverged;
      ++it;
      break;
    }
  }
  r.iterations = it;
  cg = evaluate(field, pts, Pose2D::fromVec(x), false);
  if (cg.cost > best_cost) {
    x = best;
    cg = evaluate(field, pts, Pose2D::fromVec(x), false);
  }
  r.pose = Pose2D::fromVec(x);
  r.cost = cg.cost;
  r.inlier_fraction = static_cast<double>(cg.inliers) / static_cast<double>(pts.cols());

  // METHOD §2: second derivative by central differences of the analytic gradient.
  const Eigen::Vector3d h(params_.hessian_step_xy_m, params_.hessian_step_xy_m,
                          params_.hessian_step_theta_rad);
  const Eigen::Vector3d k(params_.k_xy, params_.k_xy, params_.k_theta);
  const Eigen::Vector3d vmax(params_.variance_max_xy_m2, params_.variance_max_xy_m2,
                             params_.variance_max_theta_rad2);
  Eigen::Vector3d var;
  for (int j = 0; j < 3; ++j) {
    Eigen::Vector3d xp = x, xm = x;
    xp[j] += h[j];
    xm[j] -= h[j];
    const double gp = evaluate(field, pts, Pose2D{xp.x(), xp.y(), xp.z()}).gradient[j];
    const double gm = evaluate(field, pts, Pose2D{xm.x(), xm.y(), xm.z()}).gradient[j];
    const double hjj = (gp - gm) / (2.0 * h[j]);
    r.hessian_diag[j] = std::isfinite(hjj) ? hjj : 0.0;
    // Flat or concave: the largest variance, never a division by zero.
    var[j] = (r.hessian_diag[j] > k[j] / vmax[j]) ? k[j] / r.hessian_diag[j] : vmax[j];
    var[j] = std::max(var[j], j < 2 ? params_.variance_min_xy_m2 : params_.variance_min_theta_rad2);
  }
  r.covariance = var.asDiagonal();
  return r;
}

}  // namespace pm::match
