#pragma once
// Evaluation against a reference trajectory: the reference (TUM or a corrected CARMEN
// log), the pairing of estimates with reference poses (same scan, else nearest in time)
// and the absolute position and heading errors. Used by pm-localize and by the tests.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "pm/common/pose.hpp"

namespace pm::evaluation {

struct ReferencePose {
  double t = 0.0;
  Pose2D pose;
  std::uint64_t scan_id = 0;  // scanFingerprint of its laser scan (corrected logs); 0: none
};

struct Reference {
  std::vector<ReferencePose> poses;  // sorted by t
  // True for a SLAM-corrected CARMEN log: its times are the raw log's logger times, so
  // steps are matched by their logger timestamp; a TUM file is matched by t.
  bool logger_time = false;
  // True when the poses are the laser's rather than the robot's: a corrected CARMEN log
  // writes the SLAM pose into both its laser and robot fields and its map is drawn from
  // scans placed there, so the estimate is compared through the scan's mounting.
  bool laser_poses = false;
};

// A TUM file, or a SLAM-corrected CARMEN log (.log/.clf, .gz/.bz2: its laser poses).
Reference loadReference(const std::string& path);

struct ErrorStats {
  std::size_t n = 0;
  double mean = 0.0, median = 0.0, rmse = 0.0, p90 = 0.0, max = 0.0;
};
ErrorStats errorStats(std::vector<double> values);
// Linear-interpolated quantile (q in [0, 1]); 0 for no values.
double quantile(std::vector<double> values, double q);

// A corrected CARMEN log prints times with 6 significant digits (0.01 s after t = 1000 s)
// while the Intel log writes bursts of scans stamped within a few ms of each other, so
// time alone cannot say which raw scan a keyframe is. Its ranges can: this is a hash of
// the ranges rounded to centimetres, which both logs print exactly. Never 0.
std::uint64_t scanFingerprint(const std::vector<float>& ranges);

struct EstimatedPose {
  double t = 0.0;
  double t_logger = 0.0;
  Pose2D pose;   // the robot (vehicle) pose
  Pose2D mount;  // the laser in the vehicle frame for this step (2D part)
  std::uint64_t scan_id = 0;  // scanFingerprint of the step's scan
  // The filter's covariance of `pose` (zero: none), for the NEES consistency check.
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
};

// Finds the estimate of a reference instant: among the estimates within tolerance_s of t
// (on t_logger when use_logger_time, else on t), the one of the same scan when scan_id is
// not 0 and one has it, else the nearest in time.
class EstimateLookup {
 public:
  EstimateLookup(const std::vector<EstimatedPose>& estimates, bool use_logger_time,
                 double tolerance_s);
  // An index into the estimates, or their size when none is within the tolerance.
  std::size_t find(double t, std::uint64_t scan_id = 0) const;

 private:
  double time(std::size_t i) const;
  const std::vector<EstimatedPose>* est_;
  bool logger_;
  double tol_;
  std::vector<std::size_t> order_;  // estimates sorted by the chosen clock
};

struct Comparison {
  std::vector<std::size_t> estimate_index;  // which estimate each row is
  std::vector<double> position_error_m;
  std::vector<double> heading_error_deg;  // absolute
  std::vector<double> distance_m;         // distance travelled along the reference
  ErrorStats position;
  ErrorStats heading;
  // Normalised estimation error squared e^T P^-1 e (x, y, theta; 3 for a consistent
  // filter) over the pairs whose estimate carries a covariance. The reference has its
  // own error, so a value somewhat above 3 is expected even from a consistent filter.
  ErrorStats nees;
  // The same split: position (x, y with their 2x2 block; 2 when consistent) and heading
  // (1 when consistent), so a filter right in one and wrong in the other shows.
  ErrorStats nees_position;
  ErrorStats nees_heading;
  std::size_t unmatched = 0;  // reference poses with no estimate within the tolerance
  std::size_t by_scan_content = 0;  // of the paired, those paired by scan_id alone
};

// Each reference pose is paired with an estimate within tolerance_s: the one of the same
// scan when both carry a scan_id, else the nearest in time. When none is within the
// tolerance, the estimate of the same scan (scan_id), whatever its time.
Comparison compare(const std::vector<EstimatedPose>& estimates, const Reference& reference,
                   double tolerance_s = 0.05);

// The absolute errors as pm-localize and pm_score print them: "position error [m]: mean
// ..., median ..., rmse ..., p90 ..., max ..." and "heading error [deg]: ..." lines, each
// after `indent`; and the [accuracy] section of their INI summaries.
std::string accuracyLines(const Comparison& c, const std::string& indent);
std::string accuracyIniSection(const std::string& reference, const Comparison& c);

}  // namespace pm::evaluation
