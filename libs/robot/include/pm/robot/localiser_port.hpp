#pragma once
// The seam between a middleware shell (the ROS 1 node in libs/ros1_node; a ROS 2 one
// later) and the running localiser (CONVENTIONS §15): what the shell hands in, already in
// the project's own types (a scan with its mounting and the odometry at its stamp, the
// compass, the three commands, a map that arrived as a grid), and what it reads back (the
// pose message pm-robot publishes, the hypotheses, the pose to resume from). pm-robot's
// loop object implements it; no ROS type appears here or below.

#include <optional>
#include <string>
#include <vector>

#include "pm/command/command.hpp"
#include "pm/field/grid2d.hpp"
#include "pm/robot/last_pose.hpp"
#include "pm/robot/pose_message.hpp"
#include "pm/sensors/laser_scan.hpp"
#include "pm/sensors/lidar3d.hpp"

namespace pm::robot {

struct ShellScan {
  sensors::LaserScan scan;  // t = the header stamp; sensor_pose = the mounting at that stamp
  Pose2D odometry;          // odometry frame -> base frame at the scan's stamp
};

// A 3D lidar's sweep (issue 25): its points and per-point times, sensor_pose = the mounting
// at its stamp, odometry = the readings across the sweep for its deskew (oldest first, the
// newest at the stamp: the pose the step estimates).
struct ShellSweep {
  sensors::PointSweep sweep;
  Pose2D odometry;  // odometry frame -> base frame at the sweep's stamp
};

// What the localiser's steps are, so the shell subscribes to the right sensor: a 2D or
// tilting laser's scans, or a 3D lidar's sweeps (a config with [lidar3d]).
enum class StepSensor { kScans, kSweeps };

// A map that arrived as an occupancy grid (the `map` topic, the set_map service), its
// cells classified and placed as pm-map-build does for a map_server map.
struct ShellMap {
  field::OccupancyGrid2D occupancy;
  std::string description;  // where it came from, for the log
};

struct CommandOutcome {
  bool accepted = false;
  std::string why;  // when refused: why, for the log line and the service's answer
};

class LocaliserPort {
 public:
  virtual ~LocaliserPort() = default;

  // One localiser step on a scan: the message to publish (pose_t_s = the scan's time).
  virtual PoseMessage addScan(const ShellScan& s) = 0;
  // One localiser step on a 3D lidar's sweep (only when steps() is kSweeps).
  virtual PoseMessage addSweep(const ShellSweep& s) = 0;
  virtual StepSensor steps() const = 0;
  virtual void addCompass(double t, double heading_rad) = 0;
  // Set pose, relocalise, switch map by name or path (the same three as pm-robot's
  // command datagram); the pose in a command has passed command::checkPose.
  virtual CommandOutcome apply(const command::Command& c) = 0;
  // A map received as a grid, with or without a pose on it.
  virtual CommandOutcome setMap(ShellMap map, std::optional<command::PoseWithCovariance> pose) = 0;
  virtual bool hasMap() const = 0;  // false until a map is loaded or has arrived
  // Initial Position Computation's hypotheses while it runs (METHOD §4), else empty.
  virtual std::vector<Pose2D> hypotheses() const = 0;
  // The last valid estimate with its variances, for a restart to resume from.
  virtual std::optional<SavedPose> lastPose() const = 0;
};

}  // namespace pm::robot
