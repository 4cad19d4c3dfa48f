#pragma once
// ROS 1 messages <-> the project's own types, the only place the node's ROS types meet
// them. MRPT's bridge (mrpt::ros1bridge) does what it does exactly: poses and their
// covariances (ROS's x y z roll pitch yaw order), transforms, the Imu orientation,
// PointCloud2. Two conversions do not go through it, because it changes what it carries
// (docs/ros.md, "Running on a ROS robot"):
//  - LaserScan: the bridge keeps angle_max - angle_min as an aperture centred on the
//    sensor's x axis, which turns a scan from -90 deg in 1 deg steps (Intel's) by half a
//    degree and drops the offset of a scan that is not symmetric, and it drops range_min.
//    The scan is copied field by field as the bag reader (libs/rosbag) copies it, so the
//    node and pm-localize on a bag see the same scan.
//  - OccupancyGrid: the bridge refuses a rotated origin and re-quantises cells to log-odds.
//    The cells are classified by AMCL's rule and placed by libs/mapbuild's placeLocalGrid,
//    as pm-map-build places a map_server map, so a received map is the same field.

#include <geometry_msgs/Pose.h>
#include <geometry_msgs/PoseWithCovariance.h>
#include <geometry_msgs/Transform.h>
#include <nav_msgs/OccupancyGrid.h>
#include <ros/time.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/LaserScan.h>
#include <sensor_msgs/PointCloud2.h>

#include <Eigen/Geometry>
#include <optional>
#include <string>

#include "pm/command/command.hpp"
#include "pm/common/pose.hpp"
#include "pm/mapbuild/build.hpp"
#include "pm/sensors/laser_scan.hpp"
#include "pm/sensors/lidar3d.hpp"

namespace pm::ros1_node {

// The double nearest to the decimal sec.nsec, as the bag reader converts a stamp.
double toSeconds(const ros::Time& t);

// ranges (NaN and inf kept: the sensor stage drops them), angle_min + i * angle_increment,
// range_min, range_max; t = the header stamp; label = the topic.
sensors::LaserScan toLaserScan(const sensor_msgs::LaserScan& msg, const Eigen::Isometry3d& mount,
                               const std::string& label);

// The points (x, y, z) of a PointCloud2 in its own frame; empty for a cloud without x, y, z.
PointCloud toPointCloud(const sensor_msgs::PointCloud2& msg);

// A 3D lidar's cloud as a sweep, decoded as the bag reader decodes a bag's (libs/rosbag's
// pointCloud2ToSweep: x, y, z, NaN points dropped, the per-point `time`, `t` or
// `timestamp`); t = the header stamp, sensor_pose = mount, odometry left to the caller.
// Throws rosbag::DecodeError for a layout it cannot read.
sensors::PointSweep toPointSweep(const sensor_msgs::PointCloud2& msg,
                                 const Eigen::Isometry3d& mount, const std::string& label);

// The yaw of the orientation, none when the Imu says it has none (covariance[0] = -1).
std::optional<double> compassHeading(const sensor_msgs::Imu& msg);

Pose2D toPose2D(const geometry_msgs::Pose& p);  // x, y and yaw
Eigen::Isometry3d toIsometry(const geometry_msgs::Transform& t);
Pose2D planar(const Eigen::Isometry3d& t);  // x, y and the yaw of the rotation's x axis
geometry_msgs::Transform toTransform(const Pose2D& p);

// x, y, yaw and their 3x3 block of the 6x6 covariance; the pose's checkPose is the caller's.
command::PoseWithCovariance fromPoseWithCovariance(const geometry_msgs::PoseWithCovariance& p);
geometry_msgs::PoseWithCovariance toPoseWithCovariance(const Pose2D& pose,
                                                       const Eigen::Matrix3d& covariance);

// AMCL's reading of a map: 0 free, 100 occupied, every other value unknown; the cells
// placed in the world by info.origin (x, y and yaw) at the grid's own resolution, or at
// params.resolution_m when that is set. Throws pm::io::InputError naming `source` for a
// grid whose data does not match width x height or whose resolution is not positive, and
// MemoryLimitError (params.max_memory_mb) for one too big to build.
mapbuild::SourceGrid fromOccupancyGrid(const nav_msgs::OccupancyGrid& msg,
                                       const mapbuild::BuildParams& params,
                                       const std::string& source);

}  // namespace pm::ros1_node
