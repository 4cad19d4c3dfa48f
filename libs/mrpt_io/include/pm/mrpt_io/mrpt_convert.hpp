#pragma once
// Conversions from MRPT observation classes to the project's plain structs. Only forward
// declarations here; callers that hold MRPT objects include MRPT themselves.

#include "pm/sensors/laser_scan.hpp"

namespace mrpt::obs {
class CObservation2DRangeScan;
}  // namespace mrpt::obs

namespace pm::mrpt_io {

// Ranges, validity flags, maxRange, label, timestamp (mrpt::Clock::toDouble) and the full
// 3D sensorPose. Beam angles follow CObservation2DRangeScan::getScanAngle: from
// -aperture/2 upwards when rightToLeft, from +aperture/2 downwards otherwise.
pm::sensors::LaserScan toLaserScan(const mrpt::obs::CObservation2DRangeScan& obs);

}  // namespace pm::mrpt_io
