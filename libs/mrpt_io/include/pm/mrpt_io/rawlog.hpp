#pragma once
// MRPT rawlogs turned into the one replay event type (pm/replay/event.hpp), read in a
// stream. This header includes no MRPT header, so the localiser can consume events
// without depending on MRPT (CONVENTIONS §1); the MRPT-facing conversions are in
// pm/mrpt_io/mrpt_convert.hpp.

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "pm/replay/event.hpp"

namespace pm::mrpt_io {

// The rawlog's events are replay events: odometry (cumulative pose), scans, compass
// headings (the yaw of a CObservationIMU, METHOD §5) and camera images, each with
// where = "entry N" (the 0-based serialized object it came from).
using LogEvent = replay::ReplayEvent;

struct RawlogReadOptions {
  // Which 2D laser to keep. Empty: keep all scans if the log has a single laser label;
  // with several labels and none chosen, opening the log throws InputError listing them.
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
  // Which 3D lidar (CObservationPointCloud, CObservationVelodyneScan) to keep; empty: the
  // only one. Each sweep's event carries the odometry events handed out in the second
  // before it (PointSweep::odometry), for the deskew.
  std::string lidar_label;
};

// What a pass over the whole rawlog finds, before any event is handed out: the labels
// to choose from and which odometry the log carries.
struct RawlogSurvey {
  std::vector<std::string> laser_labels;    // every 2D laser label, in first-seen order
  std::vector<std::string> compass_labels;  // every IMU label with a valid yaw, likewise
  std::vector<std::string> image_labels;    // every camera (CObservationImage) label
  std::vector<std::string> lidar_labels;    // every 3D lidar label (point clouds, Velodyne)
  bool action_odometry = false;             // CActionRobotMovement2D increments
  bool observation_odometry = false;        // CObservationOdometry poses
  // True for the action/sensory-frame layout, false for a stream of observations.
  bool action_sf_layout = false;
  std::size_t entries = 0;  // entries read completely
  // Empty when the whole file was read. Otherwise "FILE:entry N (byte B): ..." for a
  // truncated or corrupt rawlog; the events then end with entry N - 1.
  std::string error;
};

// A rawlog (plain or gzip) read while it is replayed. Opening it reads the file once
// through without keeping any event (the survey: the labels to choose from and the kind
// of odometry, so the choices below are the same as if the whole log had been loaded);
// next() then reads it again, one object at a time. Memory holds one MRPT object and the
// events it made, whatever the length of the log.
//
// Odometry comes from CActionRobotMovement2D increments (accumulated from (0, 0, 0)) or,
// when the log has no such actions, from CObservationOdometry; scans from
// CObservation2DRangeScan; compass headings (when read_compass) from CObservationIMU with
// IMU_YAW set. Opening throws pm::io::InputError when the file cannot be opened, is empty,
// is not a rawlog (or breaks off inside its first object), when several laser (or, with
// read_compass, compass; with read_images, camera) labels exist and none is chosen, or
// when the chosen label is not in the log. A log cut or corrupt later keeps the events
// before the place: info().error says where.
class RawlogSource : public replay::LogReader {
 public:
  explicit RawlogSource(const std::string& path, const RawlogReadOptions& opts = {});
  ~RawlogSource() override;
  RawlogSource(const RawlogSource&) = delete;
  RawlogSource& operator=(const RawlogSource&) = delete;
  std::optional<replay::ReplayEvent> next() override;
  const RawlogSurvey& survey() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct RawlogContents {
  std::vector<LogEvent> events;           // log order; backward timestamps are kept as read
  std::vector<std::string> laser_labels;  // as RawlogSurvey
  std::vector<std::string> compass_labels;
  std::vector<std::string> image_labels;
  std::vector<std::string> lidar_labels;
  std::size_t entries = 0;  // entries read completely
  std::string error;        // as RawlogSurvey::error
  bool has_odometry = false;
  bool action_sf_layout = false;
};

// The whole log: RawlogSource's events collected, with the survey's fields.
RawlogContents readRawlog(const std::string& path, const RawlogReadOptions& opts = {});

}  // namespace pm::mrpt_io
