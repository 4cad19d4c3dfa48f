#pragma once
// ROS bags (ROS 1 .bag, ROS 2 .db3/.mcap files and bag folders) turned into the plain
// odometry / scan / compass event stream the localiser replays: scans as
// pm::sensors::LaserScan with their mounting from tf (base frame -> laser frame),
// odometry from a nav_msgs/Odometry topic or tf (odom frame -> base frame), the compass
// from sensor_msgs/Imu yaw. No MRPT, no ROS installation.

#include <string>
#include <vector>

#include "pm/common/pose.hpp"
#include "pm/rosbag/bag.hpp"
#include "pm/sensors/laser_scan.hpp"

namespace pm::rosbag {

struct RosbagReadOptions {
  // Empty: "/scan" when the bag has it, else the only sensor_msgs/LaserScan topic.
  std::string scan_topic;
  // nav_msgs/Odometry topic. Empty: "/odom" when the bag has it and odom_frame is empty,
  // else tf (odom_frame -> base_frame) when /tf links them, else no odometry. A topic
  // named here wins over odom_frame.
  std::string odom_topic;
  std::string odom_frame;  // tf odometry: empty = "odom"
  // The robot frame the laser mounting is given in. Empty: the Odometry topic's
  // child_frame_id, else "base_link".
  std::string base_frame;
  bool read_compass = false;  // compass events from a sensor_msgs/Imu topic's yaw, if any
  std::string imu_topic;      // empty: the only sensor_msgs/Imu topic
};

struct RosbagEvent {
  enum class Type { kOdometry, kScan, kCompass };
  Type type = Type::kOdometry;
  double t = 0.0;      // the message's header stamp, seconds
  double t_bag = 0.0;  // when the recorder received it (bag time), seconds
  Pose2D odometry;     // kOdometry: pose of the base frame in the odometry frame
  sensors::LaserScan scan;           // kScan (t = header stamp, t_logger = bag time)
  double compass_heading_rad = 0.0;  // kCompass: Imu orientation yaw
  std::string where;                 // "message N (/scan)", for messages
};

struct RosbagContents {
  std::string file;
  std::string format;             // toString(BagFormat)
  std::vector<BagTopic> topics;   // everything the bag holds, with counts
  std::vector<RosbagEvent> events;  // bag (file) order
  std::string scan_topic, odom_source, base_frame;  // what was chosen ("/odom" or "tf odom")
  std::size_t scans_without_tf = 0;  // scans before their mounting's tf arrived (dropped)
  bool has_odometry = false;
  bool has_compass = false;
  // Non-empty for a truncated or damaged bag: events hold what came before.
  std::string error;
};

// Throws io::InputError naming the bag for: no laser topic (listing the topics there
// are), a chosen topic that is missing or of another type, a message that does not
// decode (naming the message and byte), no tf chain from the base frame to the laser
// frame (listing the links there are), and the readBag errors.
RosbagContents readRosbag(const std::string& path, const RosbagReadOptions& options = {});

// "  /scan  sensor_msgs/msg/LaserScan  4934" lines, for --list-topics.
std::string describeTopics(const std::vector<BagTopic>& topics);

}  // namespace pm::rosbag
