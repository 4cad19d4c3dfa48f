#pragma once
// pm_localize_node's ROS shell (docs/ros.md, "Running on a ROS robot"): AMCL's topics,
// services and tf, converted to the project's types and handed to a LocaliserPort (the
// loop object pm-robot drives), whose answers are published back.
//   subscribes  scan (LaserScan), or points (PointCloud2) when the config has the 3D
//               lidar's [lidar3d] stage (scans are then refused), initialpose
//               (PoseWithCovarianceStamped), map (OccupancyGrid, with use_map_topic), imu
//               (Imu, with use_imu); tf
//   publishes   amcl_pose (PoseWithCovarianceStamped), particlecloud (PoseArray, the
//               hypotheses), /diagnostics (DiagnosticArray), tf global -> odom
//   services    global_localization (std_srvs/Empty), set_map (nav_msgs/SetMap)

#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/SetMap.h>
#include <ros/ros.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/LaserScan.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_srvs/Empty.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_broadcaster.h>
#include <tf2_ros/transform_listener.h>

#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "pm/robot/localiser_port.hpp"
#include "pm/ros1_node/node_params.hpp"
#include "pm/ros1_node/scan_tf.hpp"
#include "pm/ros1_node/smooth.hpp"

namespace pm::ros1_node {

// The node's private namespace as a ParamMap (XmlRpc types to the node's own).
ParamMap privateParams(const ros::NodeHandle& private_nh);

// The global -> odom transform that makes global -> base equal `estimate` when odom -> base
// is `odometry` (both at the scan's stamp).
Pose2D globalToOdom(const Pose2D& estimate, const Pose2D& odometry);

class Node {
 public:
  Node(ros::NodeHandle nh, ros::NodeHandle private_nh, NodeParams params,
       robot::LocaliserPort& port);
  // Writes the last pose back to ~initial_pose_* and ~initial_cov_* (as AMCL does), so a
  // restart under the same master resumes from it.
  void saveLastPose();

 private:
  void onScan(const sensor_msgs::LaserScan::ConstPtr& msg);
  void onInitialPose(const geometry_msgs::PoseWithCovarianceStamped::ConstPtr& msg);
  void onMap(const nav_msgs::OccupancyGrid::ConstPtr& msg);
  void onImu(const sensor_msgs::Imu::ConstPtr& msg);
  bool onGlobalLocalization(std_srvs::Empty::Request&, std_srvs::Empty::Response&);
  bool onSetMap(nav_msgs::SetMap::Request& req, nav_msgs::SetMap::Response& res);
  void onCloud(const sensor_msgs::PointCloud2::ConstPtr& msg);
  void drainScans();
  void drainClouds();
  bool readyToStep(const char* what);  // false (a throttled line) until a map is there
  void step(const sensor_msgs::LaserScan::ConstPtr& msg, const ScanTransforms& tf);
  void stepSweep(const sensor_msgs::PointCloud2::ConstPtr& msg, const ScanTransforms& tf);
  void publish(const robot::PoseMessage& m, const ros::Time& stamp, const Pose2D& odometry);
  void publishDiagnostics(const robot::PoseMessage& m, const ros::Time& stamp);
  std::optional<command::PoseWithCovariance> checkedPose(
      const geometry_msgs::PoseWithCovarianceStamped& msg, const char* what);

  ros::NodeHandle nh_, private_nh_;
  NodeParams params_;
  robot::LocaliserPort& port_;
  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  tf2_ros::TransformBroadcaster tf_broadcaster_;
  ScanTfQueue<sensor_msgs::LaserScan::ConstPtr> scans_;
  ScanTfQueue<sensor_msgs::PointCloud2::ConstPtr> clouds_;  // a 3D lidar's, waiting for tf
  bool sweeps_ = false;  // the port's steps are a 3D lidar's sweeps
  ros::Subscriber cloud_sub_, scan_sub_, initial_pose_sub_, map_sub_, imu_sub_;
  ros::Publisher pose_pub_, cloud_pub_, diag_pub_;
  ros::ServiceServer global_srv_, set_map_srv_;
  ros::WallTimer drain_timer_;  // wall clock: sim time stops when a bag ends
  ros::Timer save_timer_;
  bool map_received_ = false;
  std::optional<robot::RobotState> last_state_;
  ros::Time last_diagnostics_;
  double last_drop_log_ = 0.0;    // wall clock of the last "scan dropped" line
  double last_refuse_log_ = 0.0;  // ... of the last "scan refused" (a lidar config) line
  CorrectionSmoother smoother_;   // smooth_corrections_s
};

// The node's main(): ros::init (without roscpp's SIGINT handler), the private parameters
// read and checked (a bad one: a one-line error naming it, exit code 2), AMCL's ignored
// ones listed once, the port made, the Node spun until SIGINT/SIGTERM or a shutdown, the
// last pose written back, then ros::shutdown. make_port throws for a port it cannot make
// (its what() is logged, exit code 1).
using PortFactory = std::function<std::unique_ptr<robot::LocaliserPort>(const NodeParams&)>;
int runNode(int argc, char** argv, const PortFactory& make_port);

}  // namespace pm::ros1_node
