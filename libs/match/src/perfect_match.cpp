#include "pm/match/perfect_match.hpp"

#include "cost_kernels.hpp"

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

void PerfectMatcher::load(const PointCloud& points) {
  const std::size_t n = static_cast<std::size_t>(points.cols());
  u_.resize(n);
  v_.resize(n);
  w_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Index k = static_cast<Eigen::Index>(i);
    u_[i] = points(0, k);
    v_[i] = points(1, k);
    w_[i] = points(2, k);
  }
  lx_.resize(n);
  ly_.resize(n);
  d_.resize(n);
  gx_.resize(n);
  gy_.resize(n);
}

CostAndGradient PerfectMatcher::evaluate(const field::DistanceField& field,
                                         const PointCloud& points, const Pose2D& pose,
                                         bool with_gradient) {
  load(points);
  return evaluateLoaded(field, pose, with_gradient);
}

CostAndGradient PerfectMatcher::evaluateLoaded(const field::DistanceField& field,
                                               const Pose2D& pose, bool with_gradient) {
  CostAndGradient out;
  const std::size_t n = u_.size();
  ++evaluations_;
  if (n == 0) return out;
  // METHOD §2: world point of each vehicle-frame point, relative to the field's own
  // origin (subtracted in double, CONVENTIONS §14), so a map 5e6 m from zero matches
  // as well as one at zero.
  const float c = static_cast<float>(std::cos(pose.theta));
  const float s = static_cast<float>(std::sin(pose.theta));
  const Eigen::Vector2d o = field.localOrigin();
  const float px = static_cast<float>(pose.x - o.x()), py = static_cast<float>(pose.y - o.y());
  for (std::size_t i = 0; i < n; ++i) {
    lx_[i] = px + u_[i] * c - v_[i] * s;
    ly_[i] = py + u_[i] * s + v_[i] * c;
  }
  const field::Kernel kernel = field::resolveKernel(kernel_);
  // z is not moved by a planar pose: the vehicle-frame w is the field's z.
  out.inside = field.sampleLocalBatch(
      {lx_.data(), ly_.data(), w_.data(), n, d_.data(), gx_.data(), gy_.data()}, kernel);

  const detail::CostInputs in{d_.data(), gx_.data(), gy_.data(), lx_.data(), ly_.data(), px, py,
                              static_cast<float>(params_.lc_m * params_.lc_m),
                              static_cast<float>(params_.inlier_threshold_m)};
  detail::CostSums sums;
  std::size_t done = 0;
  if (kernel == field::Kernel::kAvx2) {
    detail::costAvx2(in, n, with_gradient, &sums);
    done = n - n % 8;
  }
  detail::costScalar(in, done, n, with_gradient, &sums);
  out.cost = sums.cost;
  if (with_gradient) out.gradient = {sums.gx, sums.gy, sums.gt};
  out.inliers = sums.inliers;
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
  load(pts);
  evaluations_ = 0;
  CostAndGradient cg = evaluateLoaded(field, start, true);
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
      cg = evaluateLoaded(field, Pose2D::fromVec(x), true);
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
  cg = evaluateLoaded(field, Pose2D::fromVec(x), false);
  if (cg.cost > best_cost) {
    x = best;
    cg = evaluateLoaded(field, Pose2D::fromVec(x), false);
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
    const double gp = evaluateLoaded(field, Pose2D{xp.x(), xp.y(), xp.z()}, true).gradient[j];
    const double gm = evaluateLoaded(field, Pose2D{xm.x(), xm.y(), xm.z()}, true).gradient[j];
    const double hjj = (gp - gm) / (2.0 * h[j]);
    r.hessian_diag[j] = std::isfinite(hjj) ? hjj : 0.0;
    // Flat or concave: the largest variance, never a division by zero.
    var[j] = (r.hessian_diag[j] > k[j] / vmax[j]) ? k[j] / r.hessian_diag[j] : vmax[j];
    var[j] = std::max(var[j], j < 2 ? params_.variance_min_xy_m2 : params_.variance_min_theta_rad2);
  }
  r.covariance = var.asDiagonal();
  r.evaluations = evaluations_;
  return r;
}

}  // namespace pm::match
