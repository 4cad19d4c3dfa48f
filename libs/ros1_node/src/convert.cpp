#include "pm/ros1_node/convert.hpp"

#include <mrpt/maps/CSimplePointsMap.h>
#include <mrpt/obs/CObservationIMU.h>
#include <mrpt/poses/CPose3D.h>
#include <mrpt/poses/CPose3DPDFGaussian.h>
#include <mrpt/poses/CPosePDFGaussian.h>
#include <mrpt/ros1bridge/imu.h>
#include <mrpt/ros1bridge/point_cloud2.h>
#include <mrpt/ros1bridge/pose.h>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "pm/field/grid2d.hpp"
#include "pm/io/error.hpp"
#include "pm/mapbuild/image_grid.hpp"
#include "pm/rosbag/messages.hpp"

namespace pm::ros1_node {
namespace {

// MapMetaData carries the resolution as a float32, the map_server yaml as decimal text:
// the float's shortest decimal is the yaml's value (to 7 digits), so the grid is placed
// at the same resolution as pm-map-build places it from the yaml.
double decimalResolution(float r) {
  char buf[32];
  const auto end = std::to_chars(buf, buf + sizeof buf, r).ptr;
  double d = r;
  std::from_chars(buf, end, d);
  return d;
}

}  // namespace

double toSeconds(const ros::Time& t) {
  rosbag::Header h;
  h.stamp_sec = static_cast<std::int32_t>(t.sec);
  h.stamp_nanosec = t.nsec;
  return h.stampSeconds();
}

sensors::LaserScan toLaserScan(const sensor_msgs::LaserScan& msg, const Eigen::Isometry3d& mount,
                               const std::string& label) {
  sensors::LaserScan s;
  s.t = toSeconds(msg.header.stamp);
  s.label = label;
  s.ranges = msg.ranges;
  s.angle_start_rad = msg.angle_min;
  s.angle_step_rad = msg.angle_increment;
  s.range_min_m = msg.range_min;
  s.range_max_m = msg.range_max;
  s.sensor_pose = mount;
  return s;
}

PointCloud toPointCloud(const sensor_msgs::PointCloud2& msg) {
  mrpt::maps::CSimplePointsMap points;
  if (!mrpt::ros1bridge::fromROS(msg, points)) return PointCloud(3, 0);
  const auto& xs = points.getPointsBufferRef_x();
  const auto& ys = points.getPointsBufferRef_y();
  const auto& zs = points.getPointsBufferRef_z();
  PointCloud out(3, static_cast<Eigen::Index>(xs.size()));
  for (std::size_t i = 0; i < xs.size(); ++i) {
    out.col(static_cast<Eigen::Index>(i)) << xs[i], ys[i], zs[i];
  }
  return out;
}

sensors::PointSweep toPointSweep(const sensor_msgs::PointCloud2& msg,
                                 const Eigen::Isometry3d& mount, const std::string& label) {
  rosbag::PointCloud2View v;
  v.stamp_s = toSeconds(msg.header.stamp);
  v.height = msg.height;
  v.width = msg.width;
  v.point_step = msg.point_step;
  v.is_bigendian = msg.is_bigendian != 0;
  for (const sensor_msgs::PointField& f : msg.fields)
    v.fields.push_back(rosbag::PointFieldMsg{f.name, f.offset, f.datatype, f.count});
  v.data = std::string_view(reinterpret_cast<const char*>(msg.data.data()), msg.data.size());
  sensors::PointSweep s = rosbag::pointCloud2ToSweep(v);
  s.label = label;
  s.sensor_pose = mount;
  return s;
}

std::optional<double> compassHeading(const sensor_msgs::Imu& msg) {
  mrpt::obs::CObservationIMU imu;
  if (!mrpt::ros1bridge::fromROS(msg, imu) || !imu.has(mrpt::obs::IMU_ORI_QUAT_W)) {
    return std::nullopt;  // the bridge sets no orientation when covariance[0] is -1
  }
  const mrpt::math::CQuaternionDouble q(
      imu.get(mrpt::obs::IMU_ORI_QUAT_W), imu.get(mrpt::obs::IMU_ORI_QUAT_X),
      imu.get(mrpt::obs::IMU_ORI_QUAT_Y), imu.get(mrpt::obs::IMU_ORI_QUAT_Z));
  return mrpt::poses::CPose3D(q, 0, 0, 0).yaw();
}

Pose2D toPose2D(const geometry_msgs::Pose& p) {
  const mrpt::poses::CPose3D q = mrpt::ros1bridge::fromROS(p);
  return {q.x(), q.y(), q.yaw()};
}

Eigen::Isometry3d toIsometry(const geometry_msgs::Transform& t) {
  tf2::Transform tf;
  tf2::fromMsg(t, tf);
  const mrpt::poses::CPose3D p = mrpt::ros1bridge::fromROS(tf);
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = p.getRotationMatrix().asEigen();
  out.translation() << p.x(), p.y(), p.z();
  return out;
}

Pose2D planar(const Eigen::Isometry3d& t) {
  return {t.translation().x(), t.translation().y(), std::atan2(t.linear()(1, 0), t.linear()(0, 0))};
}

geometry_msgs::Transform toTransform(const Pose2D& p) {
  return tf2::toMsg(mrpt::ros1bridge::toROS_tfTransform(mrpt::math::TPose2D(p.x, p.y, p.theta)));
}

command::PoseWithCovariance fromPoseWithCovariance(const geometry_msgs::PoseWithCovariance& p) {
  // MRPT's 6x6 order is x y z yaw pitch roll: (0, 1, 3) are x, y, yaw.
  const mrpt::poses::CPose3DPDFGaussian g = mrpt::ros1bridge::fromROS(p);
  command::PoseWithCovariance out;
  out.pose = {g.mean.x(), g.mean.y(), g.mean.yaw()};
  const int idx[3] = {0, 1, 3};
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out.covariance(r, c) = g.cov(idx[r], idx[c]);
  }
  return out;
}

geometry_msgs::PoseWithCovariance toPoseWithCovariance(const Pose2D& pose,
                                                       const Eigen::Matrix3d& covariance) {
  mrpt::poses::CPosePDFGaussian g;
  g.mean = mrpt::poses::CPose2D(pose.x, pose.y, pose.theta);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) g.cov(r, c) = covariance(r, c);
  }
  return mrpt::ros1bridge::toROS(g);
}

mapbuild::SourceGrid fromOccupancyGrid(const nav_msgs::OccupancyGrid& msg,
                                       const mapbuild::BuildParams& params,
                                       const std::string& source) {
  const nav_msgs::MapMetaData& info = msg.info;
  const std::size_t cells = std::size_t(info.width) * info.height;
  if (cells == 0 || msg.data.size() != cells) {
    throw io::InputError(source, "",
                         "the grid has " + std::to_string(msg.data.size()) +
                             " cells, width x height = " + std::to_string(cells));
  }
  if (!(info.resolution > 0) || !std::isfinite(info.resolution) || info.width > 1u << 20 ||
      info.height > 1u << 20) {
    throw io::InputError(source, "", "expected a positive resolution and sides below 2^20 cells");
  }
  const Pose2D origin = toPose2D(info.origin);
  const double cell = decimalResolution(info.resolution);
  const double res = params.resolution_m > 0 ? params.resolution_m : cell;
  const int w = static_cast<int>(info.width), h = static_cast<int>(info.height);
  mapbuild::checkMemory(mapbuild::placedGeometry(w, h, cell, origin, res), params, source);
  // Row 0 of the message is the bottom row, x fastest: the local layout placeLocalGrid takes.
  std::vector<std::uint8_t> local(cells, field::kUnknown);
  for (std::size_t i = 0; i < cells; ++i) {
    if (msg.data[i] == 0) local[i] = field::kFree;
    if (msg.data[i] == 100) local[i] = field::kOccupied;
  }
  mapbuild::SourceGrid out;
  out.occupancy = mapbuild::placeLocalGrid(std::move(local), w, h, cell, origin, res);
  out.description = "ROS OccupancyGrid from " + source + " (" + std::to_string(w) + " x " +
                    std::to_string(h) + " cells at " + std::to_string(cell) + " m)";
  return out;
}

}  // namespace pm::ros1_node
