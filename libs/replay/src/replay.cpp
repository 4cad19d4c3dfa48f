#include "pm/replay/replay.hpp"

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <sstream>
#include <thread>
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
// frame and would only add an interpolation). False for a RAWLASER line (no pose fields).
bool carmenEvents(io::CarmenLaser& l, ReplayEvent& odo, ReplayEvent& scan) {
  if (l.kind == io::CarmenLaser::Kind::kRawLaser) return false;
  odo = ReplayEvent{};
  odo.type = ReplayEvent::Type::kOdometry;
  odo.t = l.ipc_ts;
  odo.t_logger = l.logger_ts;
  odo.odometry = l.robot_pose;
  odo.where = "line " + std::to_string(l.line);
  scan = odo;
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
  return true;
}

io::CarmenReadOptions carmenOptions(const ReplayParams& params) {
  io::CarmenReadOptions opts;
  opts.default_range_max_m = params.carmen_range_max_m;
  return opts;
}

ReplayLog fromCarmen(const std::string& path, const ReplayParams& params) {
  io::CarmenLog log = io::readCarmenLog(path, carmenOptions(params));
  ReplayLog out;
  out.file = path;
  out.format = "CARMEN";
  out.error = log.error;
  ReplayEvent odo, scan;
  for (io::CarmenLaser& l : log.lasers) {
    if (!carmenEvents(l, odo, scan)) continue;
    out.events.push_back(std::move(odo));
    out.events.push_back(std::move(scan));
  }
  out.has_odometry = !out.events.empty();
  return out;
}

// Records are replayed in file order. The CARMEN logs' timestamps jitter (the Intel log
// has 631 laser lines stamped up to 0.9 s before the line above them, while their
// odometry poses are in file order), so sorting by time would make the odometry run
// back and forth. A small step back is counted; a real jump back is an error.
class TimeOrderCheck {
 public:
  void check(const ReplayEvent& e, const std::string& path, const ReplayParams& params,
             std::size_t& backwards) {
    if (!std::isfinite(e.t_logger)) {
      throw io::InputError(path, e.where, "timestamp is not finite");
    }
    if (e.t_logger < latest_ - params.max_time_backwards_s) {
      std::ostringstream msg;
      msg.precision(15);
      msg << "timestamp goes backwards by " << (latest_ - e.t_logger) << " s (from " << latest_
          << " to " << e.t_logger << "); at most max_time_backwards_s = "
          << params.max_time_backwards_s << " s of timestamp jitter is accepted";
      throw io::InputError(path, e.where, msg.str());
    }
    if (e.t_logger < latest_ &&
        (e.type == ReplayEvent::Type::kScan || e.type == ReplayEvent::Type::kImage)) {
      ++backwards;
    }
    latest_ = std::max(latest_, e.t_logger);
  }

 private:
  double latest_ = -INFINITY;
};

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
  TimeOrderCheck order;
  for (const ReplayEvent& e : log.events) order.check(e, path, params, log.backwards);
  return log;
}

std::optional<ReplayEvent> ReplayLogSource::next() {
  if (next_ >= log_->events.size()) return std::nullopt;
  return std::move(log_->events[next_++]);
}

bool streamable(const std::string& path) {
  return io::fileKind(path) == io::FileKind::kCarmenLog && !rosbag::looksLikeBag(path);
}

struct CarmenLogSource::Impl {
  io::CarmenStream stream;
  std::string path;
  ReplayParams params;
  TimeOrderCheck order;
  io::CarmenItem item;
  std::optional<ReplayEvent> pending;  // the scan after the odometry just handed out
  Impl(const std::string& p, const ReplayParams& par)
      : stream(p, carmenOptions(par)), path(p), params(par) {}
};

CarmenLogSource::CarmenLogSource(const std::string& path, const ReplayParams& params)
    : impl_(std::make_unique<Impl>(path, params)) {
  info_.file = path;
  info_.format = "CARMEN";
}

CarmenLogSource::~CarmenLogSource() = default;

std::optional<ReplayEvent> CarmenLogSource::next() {
  Impl& m = *impl_;
  if (m.pending) {
    std::optional<ReplayEvent> e = std::move(m.pending);
    m.pending.reset();
    return e;
  }
  while (m.stream.next(m.item)) {
    if (m.item.type != io::CarmenRecord::Type::kLaser) continue;
    ReplayEvent odo, scan;
    if (!carmenEvents(m.item.laser, odo, scan)) continue;
    m.order.check(odo, m.path, m.params, info_.backwards);
    m.order.check(scan, m.path, m.params, info_.backwards);
    info_.has_odometry = true;
    m.pending = std::move(scan);
    return odo;
  }
  info_.error = m.stream.info().error;
  return std::nullopt;
}

struct ThreadedLogSource::Shared {
  std::mutex mutex;
  std::condition_variable changed;
  std::deque<std::vector<ReplayEvent>> batches;
  std::size_t queued_events = 0;
  std::size_t capacity = 0;
  bool stop = false;      // the consumer has gone
  bool finished = false;  // the reader has gone
  std::exception_ptr error;
  std::unique_ptr<LogSource> inner;
  std::thread reader;
  std::vector<ReplayEvent> current;  // consumer side: the batch being handed out
  std::size_t current_pos = 0;
};

namespace {
// Events go over in batches, so that the lock is taken once per batch, not per event.
constexpr std::size_t kBatchEvents = 32;
}  // namespace

ThreadedLogSource::ThreadedLogSource(Open open, std::size_t capacity_events)
    : shared_(std::make_shared<Shared>()) {
  Shared& sh = *shared_;
  sh.capacity = std::max(capacity_events, kBatchEvents);
  sh.reader = std::thread([&sh, open = std::move(open)] {
    std::exception_ptr error;
    try {
      std::unique_ptr<LogSource> src = open();
      LogSource* s = src.get();
      {
        std::lock_guard<std::mutex> lock(sh.mutex);
        sh.inner = std::move(src);
      }
      for (bool more = true; more;) {
        std::vector<ReplayEvent> batch;
        batch.reserve(kBatchEvents);
        try {
          while (batch.size() < kBatchEvents) {
            std::optional<ReplayEvent> e = s->next();
            if (!e) {
              more = false;
              break;
            }
            batch.push_back(std::move(*e));
          }
        } catch (...) {  // the events before the error go first
          error = std::current_exception();
          more = false;
        }
        std::unique_lock<std::mutex> lock(sh.mutex);
        sh.changed.wait(lock, [&] { return sh.stop || sh.queued_events < sh.capacity; });
        if (sh.stop) break;
        sh.queued_events += batch.size();
        if (!batch.empty()) sh.batches.push_back(std::move(batch));
        sh.changed.notify_all();
      }
    } catch (...) {
      error = std::current_exception();
    }
    std::lock_guard<std::mutex> lock(sh.mutex);
    sh.error = error;
    sh.finished = true;
    sh.changed.notify_all();
  });
}

ThreadedLogSource::~ThreadedLogSource() {
  {
    std::lock_guard<std::mutex> lock(shared_->mutex);
    shared_->stop = true;
  }
  shared_->changed.notify_all();
  if (shared_->reader.joinable()) shared_->reader.join();
}

std::optional<ReplayEvent> ThreadedLogSource::next() {
  Shared& sh = *shared_;
  if (sh.current_pos >= sh.current.size()) {
    std::unique_lock<std::mutex> lock(sh.mutex);
    sh.changed.wait(lock, [&] { return !sh.batches.empty() || sh.finished; });
    if (sh.batches.empty()) {
      if (sh.error) {
        std::exception_ptr e = sh.error;
        sh.error = nullptr;
        std::rethrow_exception(e);
      }
      return std::nullopt;
    }
    sh.current = std::move(sh.batches.front());
    sh.batches.pop_front();
    sh.queued_events -= sh.current.size();
    sh.current_pos = 0;
    sh.changed.notify_all();
  }
  return std::move(sh.current[sh.current_pos++]);
}

const LogSource* ThreadedLogSource::inner() const {
  std::lock_guard<std::mutex> lock(shared_->mutex);
  return shared_->inner.get();
}

}  // namespace pm::replay
