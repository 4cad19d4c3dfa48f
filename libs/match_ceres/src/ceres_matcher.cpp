#include "pm/match_ceres/ceres_matcher.hpp"

#include <ceres/ceres.h>
#include <ceres/cubic_interpolation.h>

#include <memory>

namespace pm::match_ceres {
namespace {

using Grid = ceres::Grid2D<double, 1>;
using Interpolator = ceres::BiCubicInterpolator<Grid>;

// Residual r_i = d_i / sqrt(Lc^2 + d_i^2), so r_i^2 = e_i of METHOD §2.
struct PointResidual {
  PointResidual(const Interpolator* interp, const field::GridGeometry2D* g, double u, double v,
                double lc2)
      : interp_(interp), g_(g), u_(u), v_(v), lc2_(lc2) {}

  template <typename T>
  bool operator()(const T* pose, T* residual) const {
    using std::cos;
    using std::sin;
    using std::sqrt;
    const T c = cos(pose[2]), s = sin(pose[2]);
    const T xw = pose[0] + T(u_) * c - T(v_) * s;
    const T yw = pose[1] + T(u_) * s + T(v_) * c;
    // Grid values sit at cell centres: (row, col) = (iy, ix).
    const T col = (xw - T(g_->origin_x)) / T(g_->resolution) - T(0.5);
    const T row = (yw - T(g_->origin_y)) / T(g_->resolution) - T(0.5);
    T d;
    interp_->Evaluate(row, col, &d);
    residual[0] = d / sqrt(T(lc2_) + d * d);
    return true;
  }

  const Interpolator* interp_;
  const field::GridGeometry2D* g_;
  double u_, v_, lc2_;
};

}  // namespace

CeresMatcher::CeresMatcher(const field::GridField2D& field, CeresMatchParams params)
    : geometry_(field.geometry()), params_(params) {
  d_.resize(field.cells().size());
  for (std::size_t i = 0; i < d_.size(); ++i) d_[i] = field.cells()[i].d;
}

CeresMatchResult CeresMatcher::match(const PointCloud& points, const Pose2D& start) const {
  CeresMatchResult out;
  out.pose = start;
  if (d_.empty() || points.cols() == 0) {
    out.message = "empty field or point set";
    return out;
  }
  const Grid grid(d_.data(), 0, geometry_.height, 0, geometry_.width);
  const Interpolator interp(grid);
  double pose[3] = {start.x, start.y, start.theta};
  ceres::Problem problem;
  const double lc2 = params_.lc_m * params_.lc_m;
  for (Eigen::Index i = 0; i < points.cols(); ++i) {
    if (!points.col(i).allFinite()) continue;
    auto* cost = new ceres::AutoDiffCostFunction<PointResidual, 1, 3>(
        new PointResidual(&interp, &geometry_, points(0, i), points(1, i), lc2));
    problem.AddResidualBlock(cost, nullptr, pose);
  }
  ceres::Solver::Options opts;
  opts.linear_solver_type = ceres::DENSE_QR;
  opts.max_num_iterations = params_.max_iterations;
  opts.function_tolerance = params_.function_tolerance;
  opts.parameter_tolerance = params_.parameter_tolerance;
  opts.logging_type = ceres::SILENT;
  opts.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(opts, &problem, &summary);
  out.pose = Pose2D{pose[0], pose[1], wrapAngle(pose[2])};
  out.cost = 2.0 * summary.final_cost;  // Ceres minimises 1/2 sum r^2
  out.iterations = static_cast<int>(summary.iterations.size());
  out.converged = summary.termination_type == ceres::CONVERGENCE;
  out.message = summary.message;
  return out;
}

}  // namespace pm::match_ceres
