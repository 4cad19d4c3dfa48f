#pragma once
// The heart of pm-robot without any I/O: events in (odometry, compass, laser scans, with
// their times), the Localizer run per scan, and the message to publish out (pose,
// covariance, state and reason, the exploration command). Sensor health is judged here
// on the source clock the caller passes: a laser silent for laser_timeout_s makes the
// output PREDICT_ONLY (the pose moved on by odometry, flagged as predicted), silent for
// laser_lost_s makes it LOST; a stale pose is never presented as a fresh one.

#include <optional>
#include <string>

#include "pm/field/grid2d.hpp"
#include "pm/localize/localizer.hpp"
#include "pm/robot/exploration.hpp"
#include "pm/robot/pose_message.hpp"
#include "pm/sensors/laser_scan.hpp"

namespace pm::robot {

// [health] section.
struct HealthParams {
  double laser_timeout_s = 0.5;  // no scan for this long: PREDICT_ONLY
  double laser_lost_s = 5.0;     // no scan for this long: LOST
};

struct CoreParams {
  localize::LocalizerParams localizer;
  sensors::LaserToPointsParams laser;
  HealthParams health;
  ExplorationParams exploration;
};

// How the localiser starts, at the first scan.
struct StartPose {
  enum class Kind { kPose, kGlobal };
  Kind kind = Kind::kGlobal;
  Pose2D pose;
  std::string origin;  // "command line", "last pose FILE", "global" (for the messages)
};

class RobotCore {
 public:
  RobotCore(const field::DistanceField& field, const field::OccupancyGrid2D& occupancy,
            CoreParams params, StartPose start, bool use_compass);

  void addOdometry(double t, const Pose2D& odometry);
  void addCompass(double t, double heading_rad);
  // One Localizer step; the message for this step (pose_t = the scan's time).
  PoseMessage addScan(double t, const sensors::LaserScan& scan);
  // The same step on points another sensor stage made (the tilting laser's 3D points, the
  // MSL camera's line points), in the vehicle frame.
  PoseMessage addPoints(double t, const PointCloud& points);
  // The message for "now" on the source clock when no scan came this cycle.
  PoseMessage status(double now_s) const;

  const localize::Localizer& localizer() const { return localizer_; }
  std::size_t steps() const { return steps_; }
  // The last valid estimate (for the saved pose), if any.
  const std::optional<track::EkfState>& lastEstimate() const { return last_estimate_; }
  double lastEstimateTime() const { return last_estimate_t_; }

 private:
  PoseMessage fromStep(const localize::LocalizerStep& st, const PointCloud& points) const;

  CoreParams params_;
  StartPose start_;
  bool use_compass_;
  localize::Localizer localizer_;
  bool started_ = false;
  std::size_t steps_ = 0;
  std::optional<double> last_scan_t_;
  std::optional<double> last_odom_t_;
  std::optional<Pose2D> odom_latest_, odom_at_step_;
  std::optional<track::EkfState> last_estimate_;
  double last_estimate_t_ = 0.0;
  PoseMessage last_step_msg_;
};

}  // namespace pm::robot
