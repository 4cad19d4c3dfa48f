#pragma once
// The one event type out of every log reader: a CARMEN log (pm::replay), an MRPT rawlog
// (pm::mrpt_io) and a ROS bag (pm::rosbag) each make ReplayEvents directly, one at a
// time, through the LogSource interface below. No file I/O and no MRPT here: the
// localiser and the on-robot program consume these without knowing the format.

#include <cstddef>
#include <deque>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "pm/common/pose.hpp"
#include "pm/sensors/camera_image.hpp"
#include "pm/sensors/laser_scan.hpp"
#include "pm/sensors/lidar3d.hpp"

namespace pm::replay {

struct ReplayEvent {
  enum class Type { kOdometry, kScan, kCompass, kImage, kPoints, kCommand };
  Type type = Type::kOdometry;
  double t = 0.0;         // the timestamp outputs use (CARMEN: ipc_ts; bag: header stamp)
  double t_logger = 0.0;  // CARMEN logger_ts / bag receive time (the logs' shared clock); else = t
  Pose2D odometry;        // kOdometry: cumulative odometry pose
  sensors::LaserScan scan;           // kScan
  sensors::CameraImage image;        // kImage: the camera frame (file or pixels)
  sensors::PointSweep sweep;         // kPoints: a 3D lidar's sweep (issue 25)
  double compass_heading_rad = 0.0;  // kCompass: heading in the compass's frame
  // kCommand: a runtime command pm-robot accepted, as the body of its command datagram
  // (pm/command/datagram.hpp; in pm-robot's session rawlog), applied at t.
  std::string command;
  std::string where;                 // "line 123" / "entry 45" / "message 6 (/scan)", for messages

  // The readers make their events through these, so each field is set in one place.
  static ReplayEvent odometryAt(double t, double t_logger, const Pose2D& pose, std::string where) {
    ReplayEvent e = at(Type::kOdometry, t, t_logger, std::move(where));
    e.odometry = pose;
    return e;
  }
  static ReplayEvent scanAt(double t, double t_logger, sensors::LaserScan s, std::string where) {
    ReplayEvent e = at(Type::kScan, t, t_logger, std::move(where));
    e.scan = std::move(s);
    return e;
  }
  static ReplayEvent compassAt(double t, double t_logger, double heading_rad, std::string where) {
    ReplayEvent e = at(Type::kCompass, t, t_logger, std::move(where));
    e.compass_heading_rad = heading_rad;
    return e;
  }
  static ReplayEvent pointsAt(double t, double t_logger, sensors::PointSweep s, std::string where) {
    ReplayEvent e = at(Type::kPoints, t, t_logger, std::move(where));
    e.sweep = std::move(s);
    return e;
  }
  static ReplayEvent commandAt(double t, std::string datagram_body, std::string where) {
    ReplayEvent e = at(Type::kCommand, t, t, std::move(where));
    e.command = std::move(datagram_body);
    return e;
  }
  static ReplayEvent imageAt(double t, sensors::CameraImage image, std::string where) {
    ReplayEvent e = at(Type::kImage, t, t, std::move(where));
    e.image = std::move(image);
    return e;
  }

 private:
  static ReplayEvent at(Type type, double t, double t_logger, std::string where) {
    ReplayEvent e;
    e.type = type;
    e.t = t;
    e.t_logger = t_logger;
    e.where = std::move(where);
    return e;
  }
};

// The odometry handed out in the last second, attached to each 3D lidar sweep as it is
// handed out (PointSweep::odometry, what its stage's deskew interpolates): the readers
// pass every event they hand out through pass().
class SweepOdometry {
 public:
  void pass(ReplayEvent& e) {
    constexpr double kKeepSeconds = 1.0;
    if (e.type == ReplayEvent::Type::kOdometry) {
      recent_.push_back({e.t, e.odometry});
      while (recent_.size() > 2 && recent_.front().t < e.t - kKeepSeconds) recent_.pop_front();
    } else if (e.type == ReplayEvent::Type::kPoints) {
      e.sweep.odometry.assign(recent_.begin(), recent_.end());
    }
  }

 private:
  std::deque<sensors::OdometrySample> recent_;
};

struct ReplayLog {
  std::string file;
  std::string format;               // "CARMEN", "MRPT rawlog", or a bag's toString(BagFormat)
  std::vector<ReplayEvent> events;  // in file order (empty in a LogReader's info())
  bool has_odometry = false;
  bool has_compass = false;  // at least one kCompass event
  // Scans (and camera frames) stamped earlier than the latest record before them: the
  // logs' timestamp jitter (the Intel log has 1612, at most 0.9 s early), replayed in
  // file order. A step back beyond max_time_backwards_s is an error instead.
  std::size_t backwards = 0;
  double max_backwards_s = 0.0;  // the largest of those steps back
  // Non-empty when the log is truncated or corrupt: events hold what came before. Every
  // reader reports a cut this way (a CARMEN log, a rawlog and a bag alike): the events
  // before the cut are kept and this says where it broke off.
  std::string error;
};

// Events one at a time, in file order: what a replay loop reads, whether the events come
// from a loaded log or from a reader that streams them.
class LogSource {
 public:
  virtual ~LogSource() = default;
  // The next event, or nothing at the end of the log.
  virtual std::optional<ReplayEvent> next() = 0;
};

// A log read while it is replayed: events are made as they are asked for, so memory does
// not grow with the log's length. info() holds the log's fields without its events:
// format, file, has_compass and has_odometry from the moment it is open (a reader that
// needs to know them first surveys the log when it opens, docs/architecture.md), error
// and backwards final once next() returned nothing.
class LogReader : public LogSource {
 public:
  const ReplayLog& info() const { return info_; }

 protected:
  ReplayLog info_;
};

}  // namespace pm::replay
