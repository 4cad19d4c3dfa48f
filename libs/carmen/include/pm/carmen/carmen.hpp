#pragma once
// Reader of CARMEN logs (the Radish logs, ../shared/datasets) (.log, .clf, optionally .gz/.bz2): ODOM, FLASER/RLASER,
// ROBOTLASER1 and RAWLASER1..4 lines. Facts about the format: ../shared/datasets/README.md.

#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "pm/common/pose.hpp"
#include "pm/io/compressed.hpp"
#include "pm/io/error.hpp"

namespace pm::carmen {

struct CarmenOdom {
  double x = 0.0, y = 0.0, theta = 0.0;
  double tv = 0.0, rv = 0.0, accel = 0.0;
  double ipc_ts = 0.0;     // field after the pose fields (IPC time on the robot)
  double logger_ts = 0.0;  // last field (logger time)
  std::size_t line = 0;    // 1-based line in the file
};

struct CarmenLaser {
  enum class Kind { kFront, kRear, kRobotLaser, kRawLaser };
  Kind kind = Kind::kFront;
  std::string type_name;  // "FLASER", "RLASER", "ROBOTLASER1", "RAWLASER1", ...
  std::vector<float> ranges;
  // Beam i at angle_start_rad + i * angle_step_rad in the laser frame (CCW positive).
  double angle_start_rad = 0.0;
  double angle_step_rad = 0.0;
  double fov_rad = 0.0;
  double range_max_m = 0.0;
  // FLASER/RLASER/ROBOTLASER: world pose of the laser as the line gives it (SLAM-corrected
  // in a corrected log). For RLASER it is taken as written: CARMEN's robot module already
  // writes the rear laser's theta as robot theta + pi, so beams are in the laser's own
  // frame and no extra rotation is applied; the mounting is laser_pose relative to
  // robot_pose. RAWLASER lines carry no pose: both stay zero.
  pm::Pose2D laser_pose;
  // FLASER/RLASER/ROBOTLASER: the robot (odometry) pose fields of the line.
  pm::Pose2D robot_pose;
  double ipc_ts = 0.0;
  double logger_ts = 0.0;
  std::size_t line = 0;
};

struct CarmenRecord {
  enum class Type { kOdom, kLaser };
  Type type = Type::kOdom;
  std::size_t index = 0;  // into CarmenLog::odometry or CarmenLog::lasers
};

struct CarmenLog {
  std::string file;
  std::vector<CarmenOdom> odometry;
  std::vector<CarmenLaser> lasers;
  std::vector<CarmenRecord> records;          // file order
  std::map<std::string, std::string> params;  // PARAM name value
  // Empty if the whole file parsed; else "FILE:LINE: message" of the first bad line.
  // Records hold everything before it.
  std::string error;
  std::size_t lines_read = 0;  // lines looked at, including comments and the bad line
  // Lines of message types this reader does not decode (TRUEPOS, NMEA, SYNC, ...).
  std::map<std::string, std::size_t> ignored;
};

struct CarmenReadOptions {
  // Max range for FLASER/RLASER, which do not carry one; returns at or beyond it mean "no
  // echo". The SICK LMS "no return" readings in the radish logs are 81.83 m (Intel) and
  // 81.91 m (FR079) while real returns stay below 50 m, so 81.0 drops both markers. A PARAM
  // robot_front_laser_max / robot_rear_laser_max line (CARMEN's robot module; FR079 has
  // 80.99) overrides it.
  double default_range_max_m = 81.0;
  // If false, bad lines are skipped (the first one still recorded in `error`).
  bool stop_at_first_error = true;
};

// PARAM lines apply to the laser lines after them (CARMEN logs write them first).
// Timestamps: logger_ts is the one clock shared by every line of a log and by the corrected
// logs; ipc_ts is per-host (FR079: ODOM and FLASER drift apart by 0.5 s) or absolute (Intel).
// Throws InputError for an unreadable or damaged compressed file, or one without a single
// ODOM or laser record (one cut before its first record included). A bad line in the
// middle, or compressed data that ends early (a file cut short), fills `error` and (by
// default) stops, so a truncated log keeps what came before.
CarmenLog readCarmenLog(const std::string& path, const CarmenReadOptions& opts = {});
CarmenLog parseCarmenLog(const std::string& text, const std::string& name,
                         const CarmenReadOptions& opts = {});

// One record as CarmenStream hands it out.
struct CarmenItem {
  CarmenRecord::Type type = CarmenRecord::Type::kOdom;
  CarmenOdom odom;    // kOdom
  CarmenLaser laser;  // kLaser
};

// The same reader a record at a time, decompressing and parsing as it goes, so that a
// consumer can work on the first records while the rest of the file is still compressed
// (readCarmenLog is this stream collected). The same records, params, errors and line
// numbers as readCarmenLog.
class CarmenStream {
 public:
  explicit CarmenStream(const std::string& path, const CarmenReadOptions& opts = {});
  CarmenStream(io::TextStream text, const std::string& name, const CarmenReadOptions& opts = {});

  // The next ODOM or laser record in file order; false at the end of the log, at the
  // first bad line when opts.stop_at_first_error, or where the compressed data of a file
  // cut short ends (info().error then says which; the records before it were handed out,
  // as a cut rawlog or bag keeps what came before). Throws InputError as readCarmenLog
  // does: compressed data that is damaged (when next() reaches it), or a log that ends
  // (or is cut) without a single record.
  bool next(CarmenItem& item);
  // The log without its records: file, params so far, error, lines_read, ignored
  // (complete once next() returned false).
  const CarmenLog& info() const { return info_; }
  // Progress through the file (compressed bytes).
  std::size_t bytesConsumed() const { return text_.bytesConsumed(); }
  std::size_t bytesTotal() const { return text_.bytesTotal(); }

 private:
  bool nextLine(std::string_view& line);

  io::TextStream text_;
  CarmenReadOptions opts_;
  CarmenLog info_;
  std::string buffer_;  // decompressed text not yet split into lines, from pos_
  std::size_t pos_ = 0;
  bool eof_ = false;
  bool stopped_ = false;
  std::optional<io::CutShortError> cut_;  // where the compressed data ended early, if it did
  std::size_t line_no_ = 0;
  std::size_t records_ = 0;
  std::vector<std::string_view> tok_;
};

// FLASER/RLASER beam geometry from the beam count (no PARAM override): 180° field of
// view starting at -90°; step = 180°/n for even n, 180°/(n-1) for odd n.
void carmenDefaultGeometry(std::size_t beams, double& angle_start_rad, double& angle_step_rad,
                           double& fov_rad);

// Records stably sorted by logger_ts. The Intel raw log is not in time order (hundreds of
// lines are up to 0.9 s early in the file), so a consumer that needs time order uses this.
std::vector<CarmenRecord> recordsInTimeOrder(const CarmenLog& log);

constexpr std::size_t kNoMatch = static_cast<std::size_t>(-1);

// For each laser of `corrected`, the index into raw.lasers with the same logger_ts, or
// kNoMatch. The corrected radish logs print timestamps with %g (6 significant digits), so
// "the same" means within that rounding. logger_ts, not ipc_ts, is the shared clock: in the
// raw logs ipc_ts is on another clock (absolute, or offset), in the corrected ones both equal
// the raw logger_ts. Where the rounding covers several raw lasers (two Intel scans 1 ms
// apart past t = 1000 s), the one with identical ranges wins, else the nearest in time.
std::vector<std::size_t> matchLasersByLoggerTime(const CarmenLog& raw, const CarmenLog& corrected);

// One-line summary: counts per record type, beams, time span, error if any.
std::string describe(const CarmenLog& log);

}  // namespace pm::carmen
