#include "pm/mrpt_io/mrpt_convert.hpp"

#include <mrpt/obs/CObservation2DRangeScan.h>

namespace pm::mrpt_io {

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

  const mrpt::poses::CPose3D& p = obs.sensorPose;
  scan.sensor_pose.setIdentity();
  scan.sensor_pose.linear() = p.getRotationMatrix().asEigen();
  scan.sensor_pose.translation() = Eigen::Vector3d(p.x(), p.y(), p.z());
  return scan;
}

}  // namespace pm::mrpt_io
