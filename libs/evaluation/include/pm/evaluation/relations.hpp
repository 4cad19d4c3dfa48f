#pragma once
// The relative-displacement metric of Kuemmerle et al. 2009, "On measuring the accuracy
// of SLAM algorithms": an estimate is scored by how well it reproduces the motion between
// pairs of instants (relations), not by its absolute poses, so one early error does not
// count again at every later pose.

#include <cstdint>
#include <string>
#include <vector>

#include "pm/common/pose.hpp"
#include "pm/evaluation/evaluate.hpp"

namespace pm::evaluation {

// The pose at t2 in the frame of the pose at t1.
struct Relation {
  double t1 = 0.0;
  double t2 = 0.0;
  Pose2D delta;
  std::uint64_t scan_id1 = 0, scan_id2 = 0;  // the ends' scans when known (ReferencePose)
};

// The Freiburg relations files: one "t1 t2 x y z roll pitch yaw" per line (t = the raw
// log's laser ipc timestamps, pm-localize's TUM t for CARMEN logs; metres and radians);
// z, roll and pitch are read and ignored. '#' comments and blank lines are skipped.
// A malformed line throws pm::io::InputError(name, "line N", what was expected).
std::vector<Relation> readRelations(const std::string& path);
std::vector<Relation> parseRelations(const std::string& text, const std::string& name);

// Relations between reference poses i and i + stride, for every i: the stand-in when no
// relations file exists. They carry the reference's time base (Reference::logger_time).
std::vector<Relation> relationsFromReference(const Reference& reference, std::size_t stride = 1);

struct RelationStats {
  std::size_t n = 0;          // relations whose both ends have an estimate
  std::size_t unmatched = 0;  // relations with an end no estimate is within tolerance of
  // Per relation, e = delta_ref^-1 (+) delta_est. Translation error |(e.x, e.y)| [m] and
  // rotation error |e.theta| [deg]: their mean and (population) standard deviation, as the
  // paper's "absolute" columns...
  double trans_mean_m = 0.0, trans_std_m = 0.0;
  double rot_mean_deg = 0.0, rot_std_deg = 0.0;
  // ...and the mean and standard deviation of their squares: the paper's definition of
  // the metric, eps = 1/N sum trans(e)^2 + rot(e)^2, reported per component.
  double trans_sq_mean_m2 = 0.0, trans_sq_std_m2 = 0.0;
  double rot_sq_mean_deg2 = 0.0, rot_sq_std_deg2 = 0.0;
  std::vector<double> trans_error_m, rot_error_deg;  // per matched relation, in order
};

// The estimate at a relation's t1 and t2 is found as compare() finds it (EstimateLookup:
// the same scan, else the nearest in time within tolerance_s), on the estimates' t_logger
// when use_logger_time (relations built from a corrected CARMEN log) and on t otherwise. With laser_poses the estimated motion is the laser's,
// compose(pose, mount), as compare() measures it.
RelationStats evaluateRelations(const std::vector<EstimatedPose>& estimates,
                                const std::vector<Relation>& relations, bool use_logger_time,
                                bool laser_poses, double tolerance_s = 0.05);

}  // namespace pm::evaluation
