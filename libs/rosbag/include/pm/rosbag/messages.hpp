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
#include "pm/sensors/lidar3d.hpp"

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

// sensor_msgs/PointCloud2 (issue 25): the layout and the raw point bytes.
struct PointFieldMsg {
  std::string name;
  std::uint32_t offset = 0;
  std::uint8_t datatype = 0;  // 1..8: INT8 UINT8 INT16 UINT16 INT32 UINT32 FLOAT32 FLOAT64
  std::uint32_t count = 1;
};
struct PointCloud2Msg {
  Header header;
  std::uint32_t height = 0, width = 0;
  std::vector<PointFieldMsg> fields;
  bool is_bigendian = false;
  std::uint32_t point_step = 0, row_step = 0;
  std::string data;
};

LaserScanMsg decodeLaserScan(std::string_view bytes, Encoding enc);
OdometryMsg decodeOdometry(std::string_view bytes, Encoding enc);
ImuMsg decodeImu(std::string_view bytes, Encoding enc);
std::vector<TransformMsg> decodeTfMessage(std::string_view bytes, Encoding enc);
PointCloud2Msg decodePointCloud2(std::string_view bytes, Encoding enc);

// A PointCloud2's points as a sweep (sensor frame; sensor_pose and odometry left to the
// caller): x, y, z (FLOAT32 or FLOAT64; NaN points dropped) and the per-point time where
// the drivers write one: `time` (FLOAT32/64 seconds after the stamp: Velodyne), `t`
// (UINT32 nanoseconds after the stamp: Ouster) or `timestamp` (FLOAT64 absolute seconds:
// Hesai). Throws DecodeError (byte 0) for a layout without x, y, z, a field outside the
// point, data shorter than width * height * point_step, or big-endian data.
sensors::PointSweep pointCloud2ToSweep(const PointCloud2Msg& m);

// The same over a cloud's layout and its point bytes held elsewhere (a live
// sensor_msgs::PointCloud2 in the ROS node, without copying its data into a PointCloud2Msg):
// what both the bag reader and the node decode, so the two see the same sweep.
struct PointCloud2View {
  double stamp_s = 0.0;  // the header stamp (Header::stampSeconds)
  std::uint32_t height = 0, width = 0, point_step = 0;
  bool is_bigendian = false;
  std::vector<PointFieldMsg> fields;
  std::string_view data;
};
sensors::PointSweep pointCloud2ToSweep(const PointCloud2View& v);

// The double nearest to sec + nanosec / 1e9, correctly rounded (through the decimal
// text): a stamp split exactly from a decimal time (a CARMEN log's "976052857.337530")
// gives back the very double that text parses to, where sec + nanosec * 1e-9 can be a
// bit off.
double toSeconds(std::int64_t sec, std::uint32_t nanosec);

// Yaw (rotation about z, radians) of a rotation: atan2 of its rotated x axis.
double yawOf(const Eigen::Quaterniond& q);

}  // namespace pm::rosbag
