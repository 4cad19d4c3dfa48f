#pragma once
// The heart of pm-robot without any I/O: events in (odometry, compass, and each step's
// vehicle-frame points from the sensor stage, pm/sensor_stage), the Localizer run per
// step, and the message to publish out (pose, covariance, state and reason, the
// exploration command). Sensor health is judged here on the source clock the caller
// passes: a main sensor silent for laser_timeout_s makes the output PREDICT_ONLY (the pose
// moved on by odometry, flagged as predicted), silent for laser_lost_s makes it LOST; a
// stale pose is never presented as a fresh one. The runtime commands (set pose,
// relocalise, switch map: issue 24) change the belief here, at once.

#include <memory>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "pm/field/grid2d.hpp"
#include "pm/localize/localizer.hpp"
#include "pm/robot/exploration.hpp"
#include "pm/robot/pose_message.hpp"

namespace pm::robot {

// [health] section.
struct HealthParams {
  double laser_timeout_s = 0.5;  // no scan for this long: PREDICT_ONLY
  double laser_lost_s = 5.0;     // no scan for this long: LOST

  // Both in [0.01, 3600] s, laser_lost_s above laser_timeout_s; throws pm::ParamError.
  void validate() const;
};

struct CoreParams {
  localize::LocalizerParams localizer;
  HealthParams health;
  ExplorationParams exploration;
};

// How the localiser starts, at the first scan.
struct StartPose {
  enum class Kind { kPose, kGlobal };
  Kind kind = Kind::kGlobal;
  Pose2D pose;
  std::string origin;  // "command line", "last pose FILE", "global" (for the messages)
  // kPose: the start covariance (x, y, theta); none = [tracking] init_sigma_*.
  std::optional<Eigen::Matrix3d> covariance;
  // kPose restored from a previous run (pm-robot's saved pose, the ROS node's
  // initial_pose_*): matched first. When the first step's scan fits it poorly (the fraction
  // of the scan on the map, Localizer::lastFit, below [lost] min_inlier_fraction: the robot
  // was moved while off), Initial Position Computation starts seeded with it instead of
  // tracking from a wrong place (issue 24).
  bool check_fit = false;
};

class RobotCore {
 public:
  RobotCore(const field::DistanceField& field, const field::OccupancyGrid2D& occupancy,
            CoreParams params, StartPose start, bool use_compass);

  void addOdometry(double t, const Pose2D& odometry);
  void addCompass(double t, double heading_rad);
  // One Localizer step on the points the sensor stage made from a scan or an image, in
  // the vehicle frame; the message for this step (pose_t = the step's time).
  PoseMessage addPoints(double t, const PointCloud& points);
  // The message for "now" on the source clock when no step came this cycle.
  PoseMessage status(double now_s) const;

  // Runtime commands (issue 24). Each takes effect at once, at the time of the last
  // odometry received (the next step predicts from there), replaces the start pose if no
  // step has been made yet, and is what status() says until the next step (state, pose,
  // covariance, a reason "... by command").
  // Tracking from `pose`; `covariance` (x, y, theta; m and rad) or, without one, the
  // [tracking] init_sigma_* of a start pose. Throws std::invalid_argument for a pose or
  // covariance that is not finite, or a covariance that is not symmetric positive definite.
  void setPose(const Pose2D& pose, const std::optional<Eigen::Matrix3d>& covariance = {});
  // Initial Position Computation now, over the whole map or seeded around `seed`.
  void relocalise(std::optional<Pose2D> seed = {});
  // Another map: a new Localizer on `field` / `occupancy` (which must outlive this core or
  // the next switchMap), tracking from `pose` when given, else global localisation. The
  // odometry received last is handed to the new Localizer, so the next step's motion is
  // not lost.
  void switchMap(const field::DistanceField& field, const field::OccupancyGrid2D& occupancy,
                 std::optional<Pose2D> pose = {},
                 const std::optional<Eigen::Matrix3d>& covariance = {});

  const localize::Localizer& localizer() const { return *localizer_; }
  std::size_t steps() const { return steps_; }
  // The last valid estimate (for the saved pose), if any.
  const std::optional<track::EkfState>& lastEstimate() const { return last_estimate_; }
  double lastEstimateTime() const { return last_estimate_t_; }
  // The time of the last odometry received (when a command takes effect), if any.
  std::optional<double> lastOdometryTime() const { return last_odom_t_; }

 private:
  PoseMessage fromStep(const localize::LocalizerStep& st, const PointCloud& points) const;
  void startIfNeeded();
  void trackFrom(const Pose2D& pose, const std::optional<Eigen::Matrix3d>& covariance);
  void noteCommand(const std::string& reason);
  void checkRestoredFit(PoseMessage& m);

  CoreParams params_;
  StartPose start_;
  bool use_compass_;
  // Re-made by switchMap (the Localizer holds its map by reference).
  std::unique_ptr<localize::Localizer> localizer_;
  bool started_ = false;
  bool fit_check_pending_ = false;  // the restored start pose's first step is still to come
  std::size_t steps_ = 0;
  std::optional<double> last_scan_t_;
  std::optional<double> last_odom_t_;
  std::optional<Pose2D> odom_latest_, odom_at_step_;
  std::optional<track::EkfState> last_estimate_;
  double last_estimate_t_ = 0.0;
  PoseMessage last_step_msg_;
};

}  // namespace pm::robot
