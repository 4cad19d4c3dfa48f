#include "pm/msl/symmetry.hpp"

namespace pm::msl {

SymmetryCheck checkSymmetry(const field::DistanceField& field, const PointCloud& points,
                            const Pose2D& pose, double score_ratio, const match::MatchParams& params,
                            double min_gap_per_point) {
  match::PerfectMatcher m(params);
  SymmetryCheck c;
  c.cost = m.evaluate(field, points, pose, false).cost;
  const match::MatchResult twin = m.match(field, points, twinPose(pose));
  c.twin_cost = twin.ok() ? twin.cost : m.evaluate(field, points, twinPose(pose), false).cost;
  c.points = std::size_t(points.cols());
  c.ambiguous = !(c.cost <= score_ratio * c.twin_cost &&
                  c.twin_cost - c.cost >= min_gap_per_point * double(c.points));
  return c;
}

}  // namespace pm::msl
