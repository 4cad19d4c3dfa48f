#include "pm/replay/replay.hpp"

#include <cmath>
#include <sstream>
#include <utility>

#include "pm/io/carmen.hpp"
#include "pm/io/error.hpp"
#include "pm/io/file_kind.hpp"
#include "pm/mrpt_io/rawlog.hpp"
#include "pm/rosbag/rosbag.hpp"

namespace pm::replay {
namespace {

// CARMEN: each laser line carries the odometry pose at its own time, which is exactly
// what the prediction needs, so that pose becomes an odometry event just before the scan.
// ODOM lines are counted by the reader but not replayed (their poses are in the same
// frame and would only add an interpolation).
ReplayLog fromCarmen(const std::string& path, const ReplayParams& params) {
  io::CarmenReadOptions opts;
  opts.default_range_max_m = params.carmen_range_max_m;
  io::CarmenLog log = io::readCarmenLog(path, opts);
  ReplayLog out;
  out.file = path;
  out.format = "CARMEN";
  out.error = log.error;
  for (io::CarmenLaser& l : log.lasers) {
    if (l.kind == io::CarmenLaser::Kind::kRawLaser) continue;  // no pose fields
    ReplayEvent odo;
    odo.type = ReplayEvent::Type::kOdometry;
    odo.t = l.ipc_ts;
    odo.t_logger = l.logger_ts;
    odo.odometry = l.robot_pose;
    odo.where = "line " + std::to_string(l.line);
    ReplayEvent scan = odo;
    scan.type = ReplayEvent::Type::kScan;
    sensors::LaserScan& s = scan.scan;
    s.t = l.ipc_ts;
    s.t_logger = l.logger_ts;
    s.label = l.type_name;
    s.ranges = std::move(l.ranges);
    s.angle_start_rad = l.angle_start_rad;
    s.angle_step_rad = l.angle_step_rad;
    s.range_max_m = l.range_max_m;
    // Laser mounting = laser pose relative to the robot pose of the same line.
    const Pose2D mount = between(l.robot_pose, l.laser_pose);
    s.sensor_pose = Eigen::Translation3d(mount.x, mount.y, 0.0) *
                    Eigen::AngleAxisd(mount.theta, Eigen::Vector3d::UnitZ());
    out.events.push_back(std::move(odo));
    out.events.push_back(std::move(scan));
  }
  out.has_odometry = !out.events.empty();
  return out;
}

ReplayLog fromRawlog(const std::string& path, const ReplayParams& params,
                     const ReplayCompassOptions& compass) {
  mrpt_io::RawlogReadOptions opts;
  opts.sensor_label = params.sensor_label;
  opts.read_compass = compass.read;
  opts.compass_label = compass.label;
  opts.read_images = params.read_images;
  opts.image_label = params.camera_label;
  mrpt_io::RawlogContents raw = mrpt_io::readRawlog(path, opts);
  ReplayLog out;
  out.file = path;
  out.format = "MRPT rawlog";
  out.error = raw.error;
  out.has_odometry = raw.has_odometry;
  for (mrpt_io::LogEvent& e : raw.events) {
    ReplayEvent r;
    r.where = "entry " + std::to_string(e.index);
    if (e.type == mrpt_io::LogEvent::Type::kOdometry) {
      r.type = ReplayEvent::Type::kOdometry;
      r.t = r.t_logger = e.odometry.t;
      r.odometry = e.odometry.pose;
    } else if (e.type == mrpt_io::LogEvent::Type::kCompass) {
      r.type = ReplayEvent::Type::kCompass;
      r.t = r.t_logger = e.compass.t;
      r.compass_heading_rad = e.compass.heading_rad;
      out.has_compass = true;
    } else if (e.type == mrpt_io::LogEvent::Type::kImage) {
      r.type = ReplayEvent::Type::kImage;
      r.t = r.t_logger = e.image.t;
      r.image = std::move(e.image);
    } else {
      r.type = ReplayEvent::Type::kScan;
      r.t = r.t_logger = e.scan.t;
      r.scan = std::move(e.scan);
    }
    out.events.push_back(std::move(r));
  }
  return out;
}

// ROS bags: t = the header stamp (what the TUM output carries), t_logger = the bag time.
ReplayLog fromRosbag(const std::string& path, const ReplayParams& params,
                     const ReplayCompassOptions& compass) {
  rosbag::RosbagReadOptions opts;
  opts.scan_topic = params.scan_topic;
  opts.odom_topic = params.odom_topic;
  opts.odom_frame = params.odom_frame;
  opts.base_frame = params.base_frame;
  opts.read_compass = compass.read;
  opts.imu_topic = compass.label;
  rosbag::RosbagContents bag = rosbag::readRosbag(path, opts);
  ReplayLog out;
  out.file = path;
  out.format = bag.format;
  out.error = bag.error;
  out.has_odometry = bag.has_odometry;
  out.has_compass = bag.has_compass;
  out.events.reserve(bag.events.size());
  for (rosbag::RosbagEvent& e : bag.events) {
    ReplayEvent r;
    r.type = e.type == rosbag::RosbagEvent::Type::kOdometry ? ReplayEvent::Type::kOdometry
             : e.type == rosbag::RosbagEvent::Type::kScan   ? ReplayEvent::Type::kScan
                                                            : ReplayEvent::Type::kCompass;
    r.t = e.t;
    r.t_logger = e.t_bag;
    r.odometry = e.odometry;
    r.scan = std::move(e.scan);
    r.compass_heading_rad = e.compass_heading_rad;
    r.where = std::move(e.where);
    out.events.push_back(std::move(r));
  }
  return out;
}

}  // namespace

ReplayLog loadReplayLog(const std::string& path, const ReplayParams& params) {
  return loadReplayLog(path, params, ReplayCompassOptions{});
}

ReplayLog loadReplayLog(const std::string& path, const ReplayParams& params,
                        const ReplayCompassOptions& compass) {
  ReplayLog log;
  const io::FileKind kind = io::fileKind(path);
  if (rosbag::looksLikeBag(path)) {  // by content: ROS 1 / sqlite3 / MCAP magic, bag folder
    log = fromRosbag(path, params, compass);
  } else if (kind == io::FileKind::kMrptRawlog) {
    log = fromRawlog(path, params, compass);
  } else if (kind == io::FileKind::kCarmenLog) {
    log = fromCarmen(path, params);
  } else {
    throw io::InputError(path, "", "unknown log type (expected .rawlog, .clf or .log, "
                                   "optionally .gz or .bz2, or a ROS bag)");
  }
  // Records are replayed in file order. The CARMEN logs' timestamps jitter (the Intel log
  // has 631 laser lines stamped up to 0.9 s before the line above them, while their
  // odometry poses are in file order), so sorting by time would make the odometry run
  // back and forth. A small step back is counted; a real jump back is an error.
  double latest = -INFINITY;
  for (const ReplayEvent& e : log.events) {
    if (!std::isfinite(e.t_logger)) {
      throw io::InputError(path, e.where, "timestamp is not finite");
    }
    if (e.t_logger < latest - params.max_time_backwards_s) {
      std::ostringstream msg;
      msg.precision(15);
      msg << "timestamp goes backwards by " << (latest - e.t_logger) << " s (from " << latest
          << " to " << e.t_logger << "); at most max_time_backwards_s = "
          << params.max_time_backwards_s << " s of timestamp jitter is accepted";
      throw io::InputError(path, e.where, msg.str());
    }
    if (e.t_logger < latest && (e.type == ReplayEvent::Type::kScan || e.type == ReplayEvent::Type::kImage)) {
      ++log.backwards;
    }
    latest = std::max(latest, e.t_logger);
  }
  return log;
}

std::optional<ReplayEvent> ReplayLogSource::next() {
  if (next_ >= log_->events.size()) return std::nullopt;
  return std::move(log_->events[next_++]);
}

}  // namespace pm::replay
