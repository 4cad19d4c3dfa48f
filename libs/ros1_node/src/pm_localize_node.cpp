// pm_localize_node: pm-localize in AMCL's place on a ROS 1 robot (docs/ros.md, "Running on
// a ROS robot"). The ROS shell (pm/ros1_node/node.hpp) over pm-robot's loop object
// (pm/robot/loop_port.hpp): the same config, map checks and sensor stage as pm-robot.
#include <iostream>
#include <memory>

#include "pm/config/config_path.hpp"
#include "pm/mapbuild/build.hpp"
#include "pm/robot/loop_port.hpp"
#include "pm/ros1_node/node.hpp"

namespace {

// A map from the `map` topic or set_map, built as pm-map-build builds a map_server map
// (its default d_max).
std::shared_ptr<const pm::mapfile::MapData> buildReceivedMap(pm::robot::ShellMap&& m) {
  pm::mapbuild::SourceGrid g{std::move(m.occupancy), m.description, {}};
  return std::make_shared<const pm::mapfile::MapData>(
      pm::mapbuild::buildMapFromGrid(std::move(g), pm::mapbuild::BuildParams{}, m.description));
}

std::unique_ptr<pm::robot::LocaliserPort> makeLoopPort(const pm::ros1_node::NodeParams& p) {
  // A bare config name is looked up in the installed and source-tree configs, as pm-robot's.
  pm::robot::RobotConfig cfg = pm::robot::shellRobotConfig(
      pm::config::resolveConfigPath(p.config), p.use_map_topic ? std::string() : p.map_file);
  pm::robot::LoopPortOptions o;
  o.initial_pose = p.initial_pose;
  o.compass_expected = p.use_imu;
  o.grid_to_map = buildReceivedMap;
  return std::make_unique<pm::robot::LoopPort>(std::move(cfg), std::move(o), std::cerr);
}

}  // namespace

int main(int argc, char** argv) { return pm::ros1_node::runNode(argc, argv, makeLoopPort); }
