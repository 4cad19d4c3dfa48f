#include "pm/msl/symmetry.hpp"

namespace pm::msl {

SymmetryCheck checkSymmetry(const field::DistanceField& field, const PointCloud& points,
                            const Pose2D& pose, double score_ratio, const match::MatchParams& params) {
  match::PerfectMatcher m(params);
  SymmetryCheck c;
  c.cost = m.evaluate(field, points, pose, false).cost;
  const match::MatchResult twin = m.match(field, points, twinPose(pose));
  c.twin_cost = twin.ok() ? twin.cost : m.evaluate(field, points, twinPose(pose), false).cost;
  c.ambiguous = !(c.cost <= score_ratio * c.twin_cost);
  return c;
}

}  // namespace pm::msl
