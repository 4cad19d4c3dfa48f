#pragma once
// The LocaliserPort over pm-robot's loop object (docs/ros.md, "Running on a ROS robot"):
// what a middleware shell hands in becomes RobotLoop's steps and commands, so the node
// opens the same map checks, sensor stage and core as pm-robot (RobotLoop's constructor)
// and every step is published to the loop's outputs ([output] jsonl, session rawlog) as
// pm-robot's are. No middleware type here.
//
// The loop opens at once when the config names a map ([robot] map, the node's map_file);
// without one it opens when the first map arrives as a grid (the ROS `map` topic), and
// until then hasMap() is false and scans are the shell's to drop.

#include <functional>
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>

#include "pm/mapfile/pmmap.hpp"
#include "pm/robot/localiser_port.hpp"
#include "pm/robot/robot_config.hpp"
#include "pm/robot/robot_loop.hpp"

namespace pm::robot {

// A map received as a grid made into a field (the shell's mapbuild::buildMapFromGrid, as
// pm-map-build builds a map_server map); throws io::InputError for one it cannot build.
using GridToMap = std::function<std::shared_ptr<const mapfile::MapData>(ShellMap&&)>;

struct LoopPortOptions {
  // Where to start: a pose restored from a previous run (the node's initial_pose_*), matched
  // first (StartPose::check_fit); none = the loop's own choice ([last_pose], else global).
  std::optional<command::PoseWithCovariance> initial_pose;
  bool compass_expected = false;  // headings will come (the node's use_imu)
  GridToMap grid_to_map;          // required for setMap
};

class LoopPort : public LocaliserPort {
 public:
  // Throws what RobotLoop's constructor throws when config.loop.map is set.
  LoopPort(RobotConfig config, LoopPortOptions options, std::ostream& log);
  ~LoopPort() override;

  PoseMessage addScan(const ShellScan& s) override;
  PoseMessage addSweep(const ShellSweep& s) override;
  StepSensor steps() const override;
  void addCompass(double t, double heading_rad) override;
  CommandOutcome apply(const command::Command& c) override;
  CommandOutcome setMap(ShellMap map, std::optional<command::PoseWithCovariance> pose) override;
  bool hasMap() const override { return loop_ != nullptr; }
  std::vector<Pose2D> hypotheses() const override;
  std::optional<SavedPose> lastPose() const override;

  // The outputs flushed and closed, the statistics on the log; once.
  void close();
  const RobotLoop* loop() const { return loop_.get(); }

 private:
  void open(std::shared_ptr<const mapfile::MapData> map, const std::string& name,
            const std::optional<command::PoseWithCovariance>& pose, bool restored);

  RobotConfig cfg_;
  LoopPortOptions opt_;
  std::ostream& log_;
  std::unique_ptr<RobotLoop> loop_;
  double last_odometry_t_ = -1e300;  // the newest odometry handed to the loop
};

// A RobotConfig for a shell from a pm-localize INI (configs/radish.ini): its stage
// sections, and pm-robot's own at their defaults with `map` as [robot] map ("" = none yet).
// Throws io::ConfigError as config::loadLocalizeConfig does.
RobotConfig shellRobotConfig(const std::string& localize_ini, const std::string& map);

}  // namespace pm::robot
