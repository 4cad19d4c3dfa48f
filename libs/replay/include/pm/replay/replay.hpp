#pragma once
// Log sources: recorded logs (CARMEN logs, MRPT rawlogs, ROS 1 and ROS 2 bags) turned into
// one stream of odometry, scan, compass and image events in file order, for the streaming
// localiser. Every format is read in a stream (openLog); the event type and the
// LogSource interface are in pm/replay/event.hpp, so the readers below this library
// (pm::mrpt_io, pm::rosbag) make the events themselves. The on-robot program's replay
// source and pm-localize use the same LogSource.

#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "pm/common/params.hpp"
#include "pm/replay/event.hpp"

namespace pm::replay {

// [log] section of the config: how logs are replayed.
struct ReplayParams {
  std::string sensor_label;          // which laser of a rawlog (empty: the only one)
  double carmen_range_max_m = 81.0;  // FLASER/RLASER "no echo" threshold (no PARAM line)
  // Records stay in file order. A timestamp a little before the one above it (the Intel
  // log has hundreds, < 1 s) is jitter and accepted; a jump back by more than this is an
  // error naming the line.
  double max_time_backwards_s = 1.0;
  // Which compass of a rawlog (CObservationIMU with a yaw; empty: the only one), or the
  // sensor_msgs/Imu topic of a ROS bag (empty: /imu, else the only one).
  std::string compass_label;
  // ROS bags (pm/rosbag/rosbag.hpp): the LaserScan topic (empty: /scan, else the only
  // one), the Odometry topic (empty: /odom), or odometry from tf odom_frame -> base_frame;
  // base_frame is also the frame the laser mounting is looked up in (empty: the Odometry's
  // child frame, else base_link).
  std::string scan_topic;
  std::string odom_topic;
  std::string odom_frame;
  std::string base_frame;
  // Which camera of a rawlog (CObservationImage; empty: the only one).
  std::string camera_label;
  // Which 3D lidar of a rawlog (CObservationPointCloud / CObservationVelodyneScan; empty:
  // the only one), or the sensor_msgs/PointCloud2 topic of a ROS bag (empty: /points,
  // else the only one), docs/lidar3d.md.
  std::string lidar_label;
  // Camera images become kImage events (set by the config when it has the vision
  // sections, docs/msl.md); off, a log's images are skipped.
  bool read_images = false;

  // ParamError (pm/common/params.hpp): carmen_range_max_m in [0.1, 1000],
  // max_time_backwards_s in [0, 3600].
  void validate() const {
    checkRange("carmen_range_max_m", carmen_range_max_m, 0.1, 1000.0);
    checkRange("max_time_backwards_s", max_time_backwards_s, 0.0, 3600.0);
  }
};

// Compass events in the replay (global localisation, METHOD §4): off by default, so a
// consumer that knows only odometry and scans never sees one.
struct ReplayCompassOptions {
  bool read = false;
  std::string label;  // MRPT rawlog IMU label; empty = the only IMU with a yaw
};

// Opens a log to be read in a stream, with the checks below applied as the events come.
// A ROS bag (ROS 1 .bag, ROS 2 .db3/.mcap or bag folder) is recognised by content
// (pm/rosbag); other logs by extension: .rawlog (MRPT), .clf/.log (CARMEN), with
// .gz/.bz2. Compass events come when compass.read: an MRPT rawlog's CObservationIMU with
// a yaw, a bag's sensor_msgs/Imu orientation (chosen by label / topic; InputError for a
// label the log lacks or several unchosen); a CARMEN log has none
// (pm/evaluation/reference_compass.hpp makes them from a reference). Memory does not grow
// with the log's length: a CARMEN log is read a line at a time, a rawlog an object at a
// time, a bag a record at a time (rawlogs and bags are surveyed once when they are
// opened, so that the choice of sensors is made on the whole log; docs/architecture.md).
// Throws io::InputError for an unreadable file, a directory, an empty log, a file that is
// not of its kind, or an unknown extension. The next() that meets a timestamp jump
// backwards larger than max_time_backwards_s throws InputError naming the record. A log
// cut short or damaged ends early with info().error saying where (the events before it
// are handed out): the same for every format.
std::unique_ptr<LogReader> openLog(const std::string& path, const ReplayParams& params,
                                   const ReplayCompassOptions& compass = {});

// True for a log openLog reads: a ROS bag, an MRPT rawlog or a CARMEN log.
bool streamable(const std::string& path);

// The whole log in memory: openLog's events collected (the same events and fields a
// streamed replay sees), for tools that need the log at once (a reference compass, a
// camera's images checked against the config) and for tests.
ReplayLog loadReplayLog(const std::string& path, const ReplayParams& params);
ReplayLog loadReplayLog(const std::string& path, const ReplayParams& params,
                        const ReplayCompassOptions& compass);

// A loaded log as a LogSource: each event is moved out as it is read (a scan is never
// copied), so the log's events are spent once the source has passed them.
class ReplayLogSource : public LogSource {
 public:
  explicit ReplayLogSource(ReplayLog& log) : log_(&log) {}
  std::optional<ReplayEvent> next() override;
  std::size_t position() const { return next_; }  // events read so far

 private:
  ReplayLog* log_;
  std::size_t next_ = 0;
};

// Another reader with the replay's time-order check (ReplayParams::max_time_backwards_s)
// and its count of scans stamped before a record above them: what openLog returns.
class CheckedLog : public LogReader {
 public:
  CheckedLog(std::unique_ptr<LogReader> inner, const std::string& path, const ReplayParams& params);
  ~CheckedLog() override;
  std::optional<ReplayEvent> next() override;

 private:
  struct Order;
  std::unique_ptr<LogReader> inner_;
  std::unique_ptr<Order> order_;
};

// A CARMEN log (.clf/.log, optionally .gz/.bz2) read while it is replayed: openLog's
// reader for that format, by name (InputError when the file cannot be read or
// decompressed at its start).
class CarmenLogSource : public CheckedLog {
 public:
  CarmenLogSource(const std::string& path, const ReplayParams& params);
};

// Another source read on a thread of its own: the reader runs ahead of the consumer
// by at most `capacity_events` events (a bounded queue, so memory stays bounded), so that
// decompressing and parsing overlap the consumer's work. The source is made on the reader
// thread by `open` (so opening overlaps the consumer's start-up too); an exception there
// or in its next() is rethrown by the consumer's next() after the events before it.
class ThreadedLogSource : public LogSource {
 public:
  using Open = std::function<std::unique_ptr<LogSource>()>;
  explicit ThreadedLogSource(Open open, std::size_t capacity_events = 2048);
  ~ThreadedLogSource() override;  // stops the reader and waits for it
  ThreadedLogSource(const ThreadedLogSource&) = delete;
  ThreadedLogSource& operator=(const ThreadedLogSource&) = delete;
  std::optional<ReplayEvent> next() override;
  // The log's fields as its reader had them once open (format, has_compass; a snapshot
  // taken on the reader thread), when `open` made a LogReader: waits for `open` to
  // return, and rethrows what it threw.
  const ReplayLog& info();
  // The source `open` made; valid to read once next() returned nothing.
  const LogSource* inner() const;

 private:
  struct Shared;
  std::shared_ptr<Shared> shared_;
};

}  // namespace pm::replay
