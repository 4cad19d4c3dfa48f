#include "pm/mrpt_io/mrpt_convert.hpp"

#include <mrpt/maps/CPointsMap.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/obs/CObservationPointCloud.h>
#include <mrpt/obs/CObservationVelodyneScan.h>

namespace pm::mrpt_io {
namespace {

Eigen::Isometry3d isometry(const mrpt::poses::CPose3D& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = p.getRotationMatrix().asEigen();
  t.translation() = Eigen::Vector3d(p.x(), p.y(), p.z());
  return t;
}

}  // namespace

pm::sensors::LaserScan toLaserScan(const mrpt::obs::CObservation2DRangeScan& obs) {
  pm::sensors::LaserScan scan;
  scan.t = mrpt::Clock::toDouble(obs.timestamp);
  scan.label = obs.sensorLabel;
  const std::size_t n = obs.getScanSize();
  scan.ranges.resize(n);
  scan.valid.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    scan.ranges[i] = obs.getScanRange(i);
    scan.valid[i] = obs.getScanRangeValidity(i) ? 1 : 0;
  }
  // A single beam has no spacing; it points at the start of the aperture as in MRPT.
  const double aperture = obs.aperture;
  const double step = n > 1 ? aperture / static_cast<double>(n - 1) : 0.0;
  scan.angle_start_rad = obs.rightToLeft ? -0.5 * aperture : 0.5 * aperture;
  scan.angle_step_rad = obs.rightToLeft ? step : -step;
  scan.range_min_m = 0.0;
  scan.range_max_m = obs.maxRange;

  scan.sensor_pose = isometry(obs.sensorPose);
  return scan;
}

pm::sensors::PointSweep toPointSweep(const mrpt::obs::CObservationPointCloud& obs) {
  pm::sensors::PointSweep s;
  s.t = mrpt::Clock::toDouble(obs.timestamp);
  s.label = obs.sensorLabel;
  s.sensor_pose = isometry(obs.sensorPose);
  if (!obs.pointcloud) return s;
  const auto& xs = obs.pointcloud->getPointsBufferRef_x();
  const auto& ys = obs.pointcloud->getPointsBufferRef_y();
  const auto& zs = obs.pointcloud->getPointsBufferRef_z();
  s.points.resize(3, static_cast<Eigen::Index>(xs.size()));
  for (std::size_t i = 0; i < xs.size(); ++i) {
    s.points.col(static_cast<Eigen::Index>(i)) << xs[i], ys[i], zs[i];
  }
  return s;
}

pm::sensors::PointSweep toPointSweep(const mrpt::obs::CObservationVelodyneScan& obs) {
  pm::sensors::PointSweep s;
  s.t = mrpt::Clock::toDouble(obs.timestamp);
  s.label = obs.sensorLabel;
  s.sensor_pose = isometry(obs.sensorPose);
  mrpt::obs::CObservationVelodyneScan copy = obs;  // generatePointCloud fills the object
  mrpt::obs::CObservationVelodyneScan::TGeneratePointCloudParameters gp;
  gp.generatePerPointTimestamp = true;
  gp.minDistance = 0.0f;  // the stage's [lidar3d] range_min_m decides
  if (!copy.scan_packets.empty()) copy.generatePointCloud(gp);  // else its stored cloud
  const auto& pc = copy.point_cloud;
  const bool timed = pc.timestamp.size() == pc.size();
  s.points.resize(3, static_cast<Eigen::Index>(pc.size()));
  if (timed) s.dt_s.resize(pc.size());
  for (std::size_t i = 0; i < pc.size(); ++i) {
    s.points.col(static_cast<Eigen::Index>(i)) << pc.x[i], pc.y[i], pc.z[i];
    if (timed) s.dt_s[i] = static_cast<float>(mrpt::Clock::toDouble(pc.timestamp[i]) - s.t);
  }
  return s;
}

}  // namespace pm::mrpt_io
