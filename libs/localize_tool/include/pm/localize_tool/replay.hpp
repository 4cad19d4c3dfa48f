#pragma once
// Logs (MRPT rawlogs, CARMEN logs) turned into one event stream, in file order, for the
// streaming localiser.

#include <string>
#include <vector>

#include "pm/common/pose.hpp"
#include "pm/localize_tool/config.hpp"
#include "pm/sensors/laser_scan.hpp"

namespace pm::localize_tool {

struct ReplayEvent {
  enum class Type { kOdometry, kScan, kCompass };
  Type type = Type::kOdometry;
  double t = 0.0;         // the timestamp outputs use (CARMEN: ipc_ts of the line)
  double t_logger = 0.0;  // CARMEN logger_ts (the clock the corrected logs share); else = t
  Pose2D odometry;        // kOdometry: cumulative odometry pose
  sensors::LaserScan scan;  // kScan
  double compass_heading_rad = 0.0;  // kCompass: heading in the compass's frame
  std::string where;      // "line 123" / "entry 45", for messages
};

// Compass events in the replay (global localisation, METHOD §4): off by default, so a
// consumer that knows only odometry and scans never sees one.
struct ReplayCompassOptions {
  bool read = false;
  std::string label;  // MRPT rawlog IMU label; empty = the only IMU with a yaw
};

struct ReplayLog {
  std::string file;
  std::string format;  // "CARMEN" or "MRPT rawlog"
  std::vector<ReplayEvent> events;  // in file order
  bool has_odometry = false;
  bool has_compass = false;  // at least one kCompass event
  std::size_t backwards = 0;  // scans stamped before a record above them (kept in file order)
  // Non-empty when the log is truncated or corrupt: events hold what came before.
  std::string error;
};

// Chooses the reader by extension: .rawlog (MRPT), .clf/.log (CARMEN), with .gz/.bz2.
// Throws io::InputError for an unreadable file, an unknown extension, or a timestamp
// jump backwards larger than max_time_backwards_s (naming the record).
ReplayLog loadReplayLog(const std::string& path, const ReplayParams& params);
// The same, with compass events when compass.read: an MRPT rawlog's CObservationIMU with
// a yaw (chosen by label; InputError for a label the log lacks or several unchosen); a
// CARMEN log has none (use pm/localize_tool/compass.hpp to make them from a reference).
ReplayLog loadReplayLog(const std::string& path, const ReplayParams& params,
                        const ReplayCompassOptions& compass);

}  // namespace pm::localize_tool
