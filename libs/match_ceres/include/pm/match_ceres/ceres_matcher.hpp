#pragma once
// Cross-check optimiser: the Perfect Match cost of METHOD §2 minimised by Ceres
// (Levenberg-Marquardt, automatic derivatives of the bilinear interpolation of D).
// It shares with RPROP the cost and the interpolated D, nothing else: not the Sobel
// gradient fields, not the step logic. That is what makes it an oracle of the optimiser. Used by tests and by `--optimizer ceres`; never on the default path.

#include <vector>

#include "pm/common/pose.hpp"
#include "pm/field/grid2d.hpp"

namespace pm::match_ceres {

struct CeresMatchParams {
  double lc_m = 1.0;
  int max_iterations = 100;
  double function_tolerance = 1e-10;
  double parameter_tolerance = 1e-10;
};

struct CeresMatchResult {
  Pose2D pose;
  double cost = 0.0;  // E (sum of e_i), same definition as RPROP's
  int iterations = 0;
  bool converged = false;
  std::string message;
};

class CeresMatcher {
 public:
  // Copies D once into the double grid Ceres' interpolator reads.
  explicit CeresMatcher(const field::GridField2D& field, CeresMatchParams params = {});

  CeresMatchResult match(const PointCloud& points, const Pose2D& start) const;

 private:
  field::GridGeometry2D geometry_;
  std::vector<double> d_;
  double d_max_ = 2.0;
  CeresMatchParams params_;
};

}  // namespace pm::match_ceres
