#pragma once
// Conversions from MRPT observation classes to the project's plain structs. Only forward
// declarations here; callers that hold MRPT objects include MRPT themselves.

#include "pm/sensors/laser_scan.hpp"
#include "pm/sensors/lidar3d.hpp"

namespace mrpt::obs {
class CObservation2DRangeScan;
class CObservationPointCloud;
class CObservationVelodyneScan;
}  // namespace mrpt::obs

namespace pm::mrpt_io {

// Ranges, validity flags, maxRange, label, timestamp (mrpt::Clock::toDouble) and the full
// 3D sensorPose. Beam angles follow CObservation2DRangeScan::getScanAngle: from
// -aperture/2 upwards when rightToLeft, from +aperture/2 downwards otherwise.
pm::sensors::LaserScan toLaserScan(const mrpt::obs::CObservation2DRangeScan& obs);

// A 3D lidar's sweep (issue 25): points in the sensor frame, the 6-DoF sensorPose, the
// label and the timestamp. A CObservationPointCloud carries no per-point times (MRPT 2.5's
// point maps have none): dt_s stays empty and the stage derives them from the azimuth
// ([lidar3d] sweep_period_s). A CObservationVelodyneScan's points come from MRPT's own
// generatePointCloud with its per-point timestamps (dt_s relative to the observation's
// timestamp, the first firing), from its raw packets when it holds no point cloud yet.
pm::sensors::PointSweep toPointSweep(const mrpt::obs::CObservationPointCloud& obs);
pm::sensors::PointSweep toPointSweep(const mrpt::obs::CObservationVelodyneScan& obs);

}  // namespace pm::mrpt_io
