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

#include "pm/carmen/carmen.hpp"
#include "pm/io/error.hpp"
#include "pm/io/file_kind.hpp"
#include "pm/mrpt_io/rawlog.hpp"
#include "pm/rosbag/bag.hpp"
#include "pm/rosbag/rosbag.hpp"

namespace pm::replay {
namespace {

// CARMEN: each laser line carries the odometry pose at its own time, which is exactly
// what the prediction needs, so that pose becomes an odometry event just before the scan.
// ODOM lines are counted by the reader but not replayed (their poses are in the same
// frame and would only add an interpolation). False for a RAWLASER line (no pose fields).
bool carmenEvents(carmen::CarmenLaser& l, ReplayEvent& odo, ReplayEvent& scan) {
  if (l.kind == carmen::CarmenLaser::Kind::kRawLaser) return false;
  const std::string where = "line " + std::to_string(l.line);
  odo = ReplayEvent::odometryAt(l.ipc_ts, l.logger_ts, l.robot_pose, where);
  sensors::LaserScan s;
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
  scan = ReplayEvent::scanAt(l.ipc_ts, l.logger_ts, std::move(s), where);
  return true;
}

carmen::CarmenReadOptions carmenOptions(const ReplayParams& params) {
  carmen::CarmenReadOptions opts;
  opts.default_range_max_m = params.carmen_range_max_m;
  return opts;
}

// A CARMEN log a record at a time: each FLASER/RLASER/ROBOTLASER line gives its odometry
// event and its scan event (carmenEvents).
class CarmenReader : public LogReader {
 public:
  CarmenReader(const std::string& path, const ReplayParams& params)
      : stream_(path, carmenOptions(params)) {
    info_.file = path;
    info_.format = "CARMEN";
  }
  std::optional<ReplayEvent> next() override {
    if (pending_) {
      std::optional<ReplayEvent> e = std::move(pending_);
      pending_.reset();
      return e;
    }
    ReplayEvent odo, scan;
    while (stream_.next(item_)) {
      if (item_.type != carmen::CarmenRecord::Type::kLaser) continue;
      if (!carmenEvents(item_.laser, odo, scan)) continue;
      info_.has_odometry = true;
      pending_ = std::move(scan);
      return odo;
    }
    info_.error = stream_.info().error;
    return std::nullopt;
  }

 private:
  carmen::CarmenStream stream_;
  carmen::CarmenItem item_;
  std::optional<ReplayEvent> pending_;  // the scan after the odometry just handed out
};

std::unique_ptr<LogReader> openReader(const std::string& path, const ReplayParams& params,
                                      const ReplayCompassOptions& compass) {
  if (rosbag::looksLikeBag(path)) {  // by content: ROS 1 / sqlite3 / MCAP magic, bag folder
    rosbag::RosbagReadOptions opts;
    opts.scan_topic = params.scan_topic;
    opts.cloud_topic = params.lidar_label;
    opts.odom_topic = params.odom_topic;
    opts.odom_frame = params.odom_frame;
    opts.base_frame = params.base_frame;
    opts.read_compass = compass.read;
    opts.imu_topic = compass.label;
    return std::make_unique<rosbag::RosbagSource>(path, opts);
  }
  const io::FileKind kind = io::fileKind(path);
  if (kind == io::FileKind::kMrptRawlog) {
    mrpt_io::RawlogReadOptions opts;
    opts.sensor_label = params.sensor_label;
    opts.read_compass = compass.read;
    opts.compass_label = compass.label;
    opts.read_images = params.read_images;
    opts.image_label = params.camera_label;
    opts.lidar_label = params.lidar_label;
    return std::make_unique<mrpt_io::RawlogSource>(path, opts);
  }
  if (kind == io::FileKind::kCarmenLog) {
    io::requireFile(path);
    return std::make_unique<CarmenReader>(path, params);
  }
  io::requireFile(path);
  throw io::InputError(path, "",
                       "unknown log type (expected .rawlog, .clf or .log, "
                       "optionally .gz or .bz2, or a ROS bag)");
}

}  // namespace

// Records are replayed in file order. The CARMEN logs' timestamps jitter (the Intel log
// has 631 laser lines stamped up to 0.9 s before the line above them, while their
// odometry poses are in file order), so sorting by time would make the odometry run
// back and forth. A small step back is counted; a real jump back is an error.
struct CheckedLog::Order {
  std::string path;
  ReplayParams params;
  double latest = -INFINITY;

  void check(const ReplayEvent& e, ReplayLog& info) {
    if (!std::isfinite(e.t_logger)) {
      throw io::InputError(path, e.where, "timestamp is not finite");
    }
    if (e.t_logger < latest - params.max_time_backwards_s) {
      std::ostringstream msg;
      msg.precision(15);
      msg << "timestamp goes backwards by " << (latest - e.t_logger) << " s (from " << latest
          << " to " << e.t_logger
          << "); at most max_time_backwards_s = " << params.max_time_backwards_s
          << " s of timestamp jitter is accepted";
      throw io::InputError(path, e.where, msg.str());
    }
    if (e.t_logger < latest &&
        (e.type == ReplayEvent::Type::kScan || e.type == ReplayEvent::Type::kImage ||
         e.type == ReplayEvent::Type::kPoints)) {
      ++info.backwards;
      info.max_backwards_s = std::max(info.max_backwards_s, latest - e.t_logger);
    }
    latest = std::max(latest, e.t_logger);
  }
};

CheckedLog::CheckedLog(std::unique_ptr<LogReader> inner, const std::string& path,
                       const ReplayParams& params)
    : inner_(std::move(inner)), order_(std::make_unique<Order>(Order{path, params})) {
  info_ = inner_->info();
}

CheckedLog::~CheckedLog() = default;

std::optional<ReplayEvent> CheckedLog::next() {
  std::optional<ReplayEvent> e = inner_->next();
  if (!e) {
    const std::size_t backwards = info_.backwards;
    const double max_back = info_.max_backwards_s;
    info_ = inner_->info();  // the reader's final fields (has_odometry, error)
    info_.backwards = backwards;
    info_.max_backwards_s = max_back;
    return e;
  }
  order_->check(*e, info_);
  if (e->type == ReplayEvent::Type::kOdometry) info_.has_odometry = true;
  return e;
}

CarmenLogSource::CarmenLogSource(const std::string& path, const ReplayParams& params)
    : CheckedLog(std::make_unique<CarmenReader>(path, params), path, params) {}

std::unique_ptr<LogReader> openLog(const std::string& path, const ReplayParams& params,
                                   const ReplayCompassOptions& compass) {
  return std::make_unique<CheckedLog>(openReader(path, params, compass), path, params);
}

bool streamable(const std::string& path) {
  const io::FileKind kind = io::fileKind(path);
  return kind == io::FileKind::kCarmenLog || kind == io::FileKind::kMrptRawlog ||
         rosbag::looksLikeBag(path);
}

ReplayLog loadReplayLog(const std::string& path, const ReplayParams& params) {
  return loadReplayLog(path, params, ReplayCompassOptions{});
}

ReplayLog loadReplayLog(const std::string& path, const ReplayParams& params,
                        const ReplayCompassOptions& compass) {
  const std::unique_ptr<LogReader> reader = openLog(path, params, compass);
  std::vector<ReplayEvent> events;
  while (std::optional<ReplayEvent> e = reader->next()) events.push_back(std::move(*e));
  ReplayLog log = reader->info();
  log.events = std::move(events);
  return log;
}

std::optional<ReplayEvent> ReplayLogSource::next() {
  if (next_ >= log_->events.size()) return std::nullopt;
  return std::move(log_->events[next_++]);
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
  bool opened = false;    // `open` has returned
  ReplayLog opened_info;  // the LogReader's info() then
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
        if (const auto* r = dynamic_cast<const LogReader*>(s)) sh.opened_info = r->info();
        sh.inner = std::move(src);
        sh.opened = true;
      }
      sh.changed.notify_all();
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

const ReplayLog& ThreadedLogSource::info() {
  Shared& sh = *shared_;
  std::unique_lock<std::mutex> lock(sh.mutex);
  sh.changed.wait(lock, [&] { return sh.opened || sh.finished; });
  if (!sh.opened && sh.error) std::rethrow_exception(sh.error);
  return sh.opened_info;
}

const LogSource* ThreadedLogSource::inner() const {
  std::lock_guard<std::mutex> lock(shared_->mutex);
  return shared_->inner.get();
}

}  // namespace pm::replay
