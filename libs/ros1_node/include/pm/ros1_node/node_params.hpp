#pragma once
// pm_localize_node's parameters (docs/ros.md, "Running on a ROS robot"): AMCL's names where
// the meaning is the same, so a launch file written for AMCL keeps working; checked where
// they are made (pm/common/params.hpp). AMCL's parameters that have no pm equivalent are
// accepted and reported as ignored; any other name in the node's private namespace is an
// error, as an unknown key is in the INI files. No roscpp: the node hands in the private
// namespace as a ParamMap.

#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "pm/command/command.hpp"

namespace pm::ros1_node {

struct NodeParams {
  std::string global_frame_id = "map";
  std::string odom_frame_id = "odom";
  std::string base_frame_id = "base_link";
  bool tf_broadcast = true;          // publish map -> odom
  double transform_tolerance = 0.1;  // s: map -> odom is future-dated by this, and a scan
                                     // waits this long for its transforms
  // initial_pose_x/y/a and initial_cov_xx/yy/aa: set when any of the six is given (AMCL's
  // defaults fill the others); where the localiser starts is the loop's decision.
  std::optional<command::PoseWithCovariance> initial_pose;
  std::string config;           // the pm INI file (configs/radish.ini and the like)
  std::string map_file;         // a .pmmap built by pm-map-build
  bool use_map_topic = false;   // build the map from the `map` topic instead of map_file
  bool first_map_only = false;  // with use_map_topic: later maps on `map` are ignored
  double save_pose_rate = 0.5;  // Hz the last pose is written to ~initial_pose_*; -1 = never
  bool use_imu = false;         // pm's: the `imu` topic's yaw as the compass
  // pm's: the broadcast map -> odom follows the filter's with this time constant (s), so a
  // correction is spread over it (pm/ros1_node/smooth.hpp); 0 = off. amcl_pose is not.
  double smooth_corrections_s = 0.0;

  void validate() const;  // ParamError naming the parameter
};

// AMCL's defaults for the initial covariance: 0.5 m, 0.5 m, pi/12 rad standard deviations.
constexpr double kAmclInitialCovXY = 0.5 * 0.5;
constexpr double kAmclInitialCovA = (3.14159265358979323846 / 12) * (3.14159265358979323846 / 12);

struct OtherValue {
  std::string type;  // "a list", "a dictionary", ...
};
using ParamValue = std::variant<bool, int, double, std::string, OtherValue>;
using ParamMap = std::map<std::string, ParamValue>;  // names without the leading "~"

struct ReadParams {
  NodeParams params;
  std::vector<std::string> ignored;  // AMCL parameters with no pm equivalent that were set
};

// Throws ParamError (key = the parameter's name) for a value of the wrong type, out of
// range, or a name that is neither the node's nor AMCL's.
ReadParams readNodeParams(const ParamMap& values);

// AMCL's parameters (wiki.ros.org/amcl) that the node accepts and ignores.
const std::vector<std::string>& amclParamsWithoutEquivalent();

}  // namespace pm::ros1_node
