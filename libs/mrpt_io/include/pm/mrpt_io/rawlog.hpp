#pragma once
// MRPT rawlogs turned into the project's plain event stream. This header includes no MRPT
// header, so the localiser can consume events without depending on MRPT (CONVENTIONS §1);
// the MRPT-facing conversions are in pm/mrpt_io/mrpt_convert.hpp.

#include <cstddef>
#include <string>
#include <vector>

#include "pm/common/pose.hpp"
#include "pm/sensors/camera_image.hpp"
#include "pm/sensors/laser_scan.hpp"

namespace pm::mrpt_io {

// Cumulative odometry pose at time t (seconds since the Unix epoch). Only differences
// between successive poses carry meaning; the frame is the odometry's own.
struct OdometryEvent {
  double t = 0.0;
  pm::Pose2D pose;
};

// A compass heading: the yaw of a CObservationIMU that carries one (IMU_YAW), in radians,
// in the IMU's own global frame (METHOD §5: heading in the world frame, with its own
// noise and disturbances).
struct CompassEvent {
  double t = 0.0;
  double heading_rad = 0.0;
  std::string label;
};

struct LogEvent {
  enum class Type { kOdometry, kScan, kCompass, kImage };
  Type type = Type::kOdometry;
  OdometryEvent odometry;       // set when type == kOdometry
  pm::sensors::LaserScan scan;  // set when type == kScan
  CompassEvent compass;         // set when type == kCompass
  pm::sensors::CameraImage image;  // set when type == kImage
  std::size_t index = 0;        // 0-based entry (serialized object) in the rawlog

  double time() const {
    if (type == Type::kImage) return image.t;
    return type == Type::kOdometry ? odometry.t : (type == Type::kScan ? scan.t : compass.t);
  }
};

struct RawlogReadOptions {
  // Which 2D laser to keep. Empty: keep all scans if the log has a single laser label;
  // with several labels and none chosen, readRawlog throws InputError listing them.
  std::string sensor_label;
  // Compass events are produced only when asked for, from the IMU labelled compass_label
  // (empty: the only IMU with a yaw; several and none chosen is an InputError).
  bool read_compass = false;
  std::string compass_label;
  // Camera images (CObservationImage) only when asked for, labelled image_label (empty:
  // the only camera). An externally stored image's file is resolved in the folder MRPT
  // keeps them in, "<rawlog name without extension>_Images" beside the rawlog.
  bool read_images = false;
  std::string image_label;
};

struct RawlogContents {
  std::vector<LogEvent> events;          // log order; backward timestamps are kept as read
  std::vector<std::string> laser_labels;  // every 2D laser label seen, in first-seen order
  std::vector<std::string> compass_labels;  // every IMU label with a valid yaw, likewise
  std::vector<std::string> image_labels;    // every camera (CObservationImage) label
  std::size_t entries = 0;               // entries read completely
  // Empty when the whole file was read. Otherwise "FILE:entry N (byte B): ..." for a
  // truncated or corrupt rawlog; events then hold everything before entry N.
  std::string error;
  bool has_odometry = false;
  // True for the action/sensory-frame layout, false for a stream of observations.
  bool action_sf_layout = false;
};

// Reads both rawlog layouts, plain or gzip-compressed. Odometry comes from
// CActionRobotMovement2D increments (accumulated from (0, 0, 0)) or, when the log has no
// such actions, from CObservationOdometry; scans from CObservation2DRangeScan; compass
// headings (when read_compass) from CObservationIMU with IMU_YAW set.
// Throws pm::io::InputError when the file cannot be opened, when several laser (or, with
// read_compass, compass) labels exist and none is chosen, or when the chosen label is
// not in the log.
RawlogContents readRawlog(const std::string& path, const RawlogReadOptions& opts = {});

}  // namespace pm::mrpt_io
