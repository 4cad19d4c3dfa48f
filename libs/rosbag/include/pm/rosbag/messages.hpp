#pragma once
// Decoders for the messages the localiser reads, from ROS 1 serialization or CDR (ROS 2):
// sensor_msgs/LaserScan, nav_msgs/Odometry, sensor_msgs/Imu, tf2_msgs/TFMessage. Every
// length is checked before use; a short or inconsistent message throws DecodeError.

#include <Eigen/Geometry>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "pm/rosbag/bag.hpp"

namespace pm::rosbag {

class DecodeError : public std::runtime_error {
 public:
  DecodeError(std::size_t byte, const std::string& what)
      : std::runtime_error("byte " + std::to_string(byte) + " of the message: " + what),
        byte_(byte) {}
  std::size_t byte() const { return byte_; }

 private:
  std::size_t byte_;
};

struct Header {
  std::int32_t stamp_sec = 0;
  std::uint32_t stamp_nanosec = 0;
  std::string frame_id;
  double stampSeconds() const;  // the double nearest to sec.nanosec (toSeconds)
};

struct LaserScanMsg {
  Header header;
  float angle_min = 0, angle_max = 0, angle_increment = 0;
  float time_increment = 0, scan_time = 0;
  float range_min = 0, range_max = 0;
  std::vector<float> ranges, intensities;
};

struct OdometryMsg {
  Header header;
  std::string child_frame_id;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // of child in header.frame_id
};

struct ImuMsg {
  Header header;
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  double orientation_covariance0 = 0.0;  // -1 by convention: no orientation estimate
};

struct TransformMsg {
  Header header;  // frame_id = parent
  std::string child_frame_id;
  Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();  // child in parent
};

LaserScanMsg decodeLaserScan(std::string_view bytes, Encoding enc);
OdometryMsg decodeOdometry(std::string_view bytes, Encoding enc);
ImuMsg decodeImu(std::string_view bytes, Encoding enc);
std::vector<TransformMsg> decodeTfMessage(std::string_view bytes, Encoding enc);

// The double nearest to sec + nanosec / 1e9, correctly rounded (through the decimal
// text): a stamp split exactly from a decimal time (a CARMEN log's "976052857.337530")
// gives back the very double that text parses to, where sec + nanosec * 1e-9 can be a
// bit off.
double toSeconds(std::int64_t sec, std::uint32_t nanosec);

// Yaw (rotation about z, radians) of a rotation: atan2 of its rotated x axis.
double yawOf(const Eigen::Quaterniond& q);

}  // namespace pm::rosbag
