#pragma once
// A ROS 1 bag (v2.0) writer for the messages the simulators produce (issue 25: the same
// run as a rawlog and as a bag, so the bag paths are tested on the same data): tf2
// TFMessage, nav_msgs/Odometry, sensor_msgs/LaserScan and sensor_msgs/PointCloud2, with
// their real MD5 sums and message definitions in the connection records, uncompressed
// chunks, the index and chunk-info records, so `rosbag info` and other ROS tools read it.
// The whole bag is built in memory and written atomically on close().

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "pm/common/pose.hpp"

namespace pm::rosbag {

struct RosTime {
  std::uint32_t sec = 0, nsec = 0;
  static RosTime fromSeconds(double t);  // rounded to the nanosecond
};

struct Ros1Transform {
  RosTime stamp;
  std::string parent, child;
  Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();  // child in parent
};

struct Ros1LaserScan {
  RosTime stamp;
  std::string frame;
  float angle_min = 0, angle_increment = 0, time_increment = 0, scan_time = 0;
  float range_min = 0, range_max = 0;
  std::vector<float> ranges;
};

// Points x, y, z (FLOAT32) and `time` (FLOAT32 seconds after the stamp: the Velodyne
// driver's layout), one row.
struct Ros1PointCloud {
  RosTime stamp;
  std::string frame;
  std::vector<Eigen::Vector3f> points;
  std::vector<float> time_s;
};

class Ros1BagWriter {
 public:
  explicit Ros1BagWriter(std::string path);
  ~Ros1BagWriter();
  Ros1BagWriter(const Ros1BagWriter&) = delete;
  Ros1BagWriter& operator=(const Ros1BagWriter&) = delete;

  // Each message is recorded at `received` (the bag time).
  void tf(const std::string& topic, const std::vector<Ros1Transform>& transforms, RosTime received);
  void odometry(const std::string& topic, RosTime stamp, const std::string& frame,
                const std::string& child, const Pose2D& pose, RosTime received);
  void laserScan(const std::string& topic, const Ros1LaserScan& scan, RosTime received);
  void pointCloud(const std::string& topic, const Ros1PointCloud& cloud, RosTime received);
  // Writes the file (atomically); throws io::InputError naming it when it cannot.
  void close();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pm::rosbag
