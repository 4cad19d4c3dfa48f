#pragma once
// ROS bags (ROS 1 .bag, ROS 2 .db3/.mcap files and bag folders) turned into the one
// replay event type (pm/replay/event.hpp), read in a stream: scans with their mounting
// from tf (base frame -> laser frame), odometry from a nav_msgs/Odometry topic or tf (odom
// frame -> base frame), the compass from sensor_msgs/Imu yaw. No MRPT, no ROS
// installation.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "pm/replay/event.hpp"
#include "pm/rosbag/bag.hpp"

namespace pm::rosbag {

struct RosbagReadOptions {
  // Empty: "/scan" when the bag has it, else the only sensor_msgs/LaserScan topic (none
  // needed in a bag with a point cloud topic).
  std::string scan_topic;
  // A 3D lidar's sensor_msgs/PointCloud2 (issue 25). Empty: "/points" when the bag has it,
  // else the only PointCloud2 topic, else none. Its sweeps become kPoints events with the
  // mounting from tf at their stamps and the odometry of the second before them.
  std::string cloud_topic;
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

// A bag's events are replay events: t = the message's header stamp (what the TUM output
// carries), t_logger = when the recorder received it (bag time); a scan's own t and
// t_logger are the same two; where = "message N (/scan)".
using RosbagEvent = replay::ReplayEvent;

// What the reader chose, for the user: the topics, the odometry source, the base frame.
struct RosbagChoice {
  std::string format;                               // toString(BagFormat)
  std::vector<BagTopic> topics;                     // everything the bag holds, with counts
  std::string scan_topic, odom_source, base_frame;  // odom_source: "/odom" or "tf odom -> ..."
  std::string cloud_topic;                          // "" without a point cloud topic
};

// A bag read while it is replayed. Opening it reads the bag once through, decoding only
// tf, the Imu messages and the first Odometry message (the survey: the topics there are,
// the static mountings wherever they were recorded, which frames tf links, whether the
// Imu carries an orientation), so the choices are the same as if the whole bag had been
// read first; next() then reads it again and makes the events. Memory holds one record
// of the bag (a chunk, or a sqlite row) whatever its length.
//
// Opening throws io::InputError naming the bag for: no laser topic (listing the topics
// there are), a chosen topic that is missing or of another type, a tf or first Odometry
// message that does not decode, no tf chain from the base frame to the odometry frame,
// and BagReader's errors. next() throws for a message that does not decode (naming the
// message and byte) and for no tf chain from the base frame to the laser frame (at the
// first scan).
//
// A scan's (or a cloud's) mounting is tf at its header stamp: a moving link (a tilt joint
// in /tf) interpolated between its transforms around the stamp, whatever order they were
// recorded in; the scan waits (up to 1 s of bag time) for the link's transforms to pass
// its stamp, so joint transforms recorded late give the same poses as on-time ones
// (docs/lidar3d.md). Events keep bag order. A truncated or damaged bag keeps the events before the place: info().error
// says where.
class RosbagSource : public replay::LogReader {
 public:
  explicit RosbagSource(const std::string& path, const RosbagReadOptions& options = {});
  ~RosbagSource() override;
  RosbagSource(const RosbagSource&) = delete;
  RosbagSource& operator=(const RosbagSource&) = delete;
  std::optional<replay::ReplayEvent> next() override;
  const RosbagChoice& choice() const;
  // Scans before their mounting's tf arrived (dropped), so far.
  std::size_t scansWithoutTf() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct RosbagContents {
  std::string file;
  std::string format;               // toString(BagFormat)
  std::vector<BagTopic> topics;     // everything the bag holds, with counts
  std::vector<RosbagEvent> events;  // bag (file) order
  std::string scan_topic, odom_source, base_frame;  // as RosbagChoice
  std::string cloud_topic;
  std::size_t scans_without_tf = 0;  // scans before their mounting's tf arrived (dropped)
  bool has_odometry = false;
  bool has_compass = false;
  // Non-empty for a truncated or damaged bag: events hold what came before.
  std::string error;
};

// The whole bag: RosbagSource's events collected, with its choices.
RosbagContents readRosbag(const std::string& path, const RosbagReadOptions& options = {});

// "  /scan  sensor_msgs/msg/LaserScan  4934" lines, for --list-topics.
std::string describeTopics(const std::vector<BagTopic>& topics);

}  // namespace pm::rosbag
