#include "pm/match_ceres/ceres_matcher.hpp"

#include <ceres/ceres.h>

#include <algorithm>
#include <memory>

namespace pm::match_ceres {
namespace {

inline double scalarPart(double v) { return v; }
template <typename T, int N>
double scalarPart(const ceres::Jet<T, N>& j) {
  return j.a;
}

// The same clamped bilinear interpolation of D as pm::field::GridField2D::sampleAt, so
// that both optimisers minimise one and the same function; its derivative is the exact
// derivative of bilinear D (through the Jet), not the Sobel field RPROP follows.
class BilinearD {
 public:
  BilinearD(const std::vector<double>* d, const field::GridGeometry2D* g, double d_max)
      : d_(d), g_(g), d_max_(d_max) {}

  template <typename T>
  T operator()(const T& x, const T& y) const {
    const T fx = (x - T(g_->origin_x)) / T(g_->resolution) - T(0.5);
    const T fy = (y - T(g_->origin_y)) / T(g_->resolution) - T(0.5);
    const double sx = scalarPart(fx), sy = scalarPart(fy);
    if (!(sx >= -0.5 && sy >= -0.5 && sx < g_->width - 0.5 && sy < g_->height - 0.5)) {
      return T(d_max_);
    }
    const T cx = sx < 0 ? T(0) : (sx > g_->width - 1 ? T(g_->width - 1) : fx);
    const T cy = sy < 0 ? T(0) : (sy > g_->height - 1 ? T(g_->height - 1) : fy);
    const int x0 = std::min(static_cast<int>(scalarPart(cx)), std::max(g_->width - 2, 0));
    const int y0 = std::min(static_cast<int>(scalarPart(cy)), std::max(g_->height - 2, 0));
    const int x1 = std::min(x0 + 1, g_->width - 1), y1 = std::min(y0 + 1, g_->height - 1);
    const T ax = cx - T(x0), ay = cy - T(y0);
    auto at = [&](int ix, int iy) { return T((*d_)[g_->index(ix, iy)]); };
    return (T(1) - ax) * (T(1) - ay) * at(x0, y0) + ax * (T(1) - ay) * at(x1, y0) +
           (T(1) - ax) * ay * at(x0, y1) + ax * ay * at(x1, y1);
  }

 private:
  const std::vector<double>* d_;
  const field::GridGeometry2D* g_;
  double d_max_;
};

// Residual r_i = d_i / sqrt(Lc^2 + d_i^2), so r_i^2 = e_i of METHOD §2.
struct PointResidual {
  PointResidual(const BilinearD* d, double u, double v, double lc2)
      : d_(d), u_(u), v_(v), lc2_(lc2) {}

  template <typename T>
  bool operator()(const T* pose, T* residual) const {
    using std::cos;
    using std::sin;
    using std::sqrt;
    const T c = cos(pose[2]), s = sin(pose[2]);
    const T xw = pose[0] + T(u_) * c - T(v_) * s;
    const T yw = pose[1] + T(u_) * s + T(v_) * c;
    const T d = (*d_)(xw, yw);
    residual[0] = d / sqrt(T(lc2_) + d * d);
    return true;
  }

  const BilinearD* d_;
  double u_, v_, lc2_;
};

}  // namespace

CeresMatcher::CeresMatcher(const field::GridField2D& field, CeresMatchParams params)
    : geometry_(field.geometry()), d_max_(field.dMax()), params_(params) {
  d_.resize(field.geometry().cells());
  for (std::size_t i = 0; i < d_.size(); ++i) d_[i] = field.cellAt(i).d;
}

CeresMatchResult CeresMatcher::match(const PointCloud& points, const Pose2D& start) const {
  CeresMatchResult out;
  out.pose = start;
  if (d_.empty() || points.cols() == 0) {
    out.message = "empty field or point set";
    return out;
  }
  const BilinearD interp(&d_, &geometry_, d_max_);
  double pose[3] = {start.x, start.y, start.theta};
  ceres::Problem problem;
  const double lc2 = params_.lc_m * params_.lc_m;
  for (Eigen::Index i = 0; i < points.cols(); ++i) {
    if (!points.col(i).allFinite()) continue;
    auto* cost = new ceres::AutoDiffCostFunction<PointResidual, 1, 3>(
        new PointResidual(&interp, points(0, i), points(1, i), lc2));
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
