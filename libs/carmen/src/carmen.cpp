#include "pm/carmen/carmen.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <optional>

#include "pm/io/compressed.hpp"
#include "pm/io/error.hpp"
#include "pm/io/number.hpp"
#include "pm/io/text.hpp"

namespace pm::carmen {

using io::CutShortError;
using io::InputError;
using io::TextStream;

namespace {

using Tokens = std::vector<std::string_view>;

// A bad line: the message without "FILE:LINE: ".
struct LineError {
  std::string message;
};

bool isMessageName(std::string_view s) {
  if (s.empty() || !std::isalpha(static_cast<unsigned char>(s.front()))) return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
  });
}

class LineParser {
 public:
  explicit LineParser(const Tokens& tok) : tok_(tok) {}

  double number(std::size_t i, const char* what) const {
    double v = 0.0;
    if (!io::parseFinite(tok_[i], v)) {
      throw LineError{std::string(tok_[0]) + " field " + std::to_string(i) + " (" + what +
                      ") is " + io::quoted(tok_[i]) + ": expected a finite number"};
    }
    return v;
  }

  std::size_t count(std::size_t i, const char* what) const {
    std::size_t v = 0;
    if (!io::parseInteger(tok_[i], v)) {
      throw LineError{std::string(tok_[0]) + " field " + std::to_string(i) + " (" + what +
                      ") is " + io::quoted(tok_[i]) + ": expected a non-negative integer"};
    }
    return v;
  }

  // Fields [i, i + n) must exist.
  void need(std::size_t i, std::size_t n, const std::string& layout) const {
    if (n > tok_.size() || i > tok_.size() - n) tooFew(layout);  // no overflow on huge n
  }
  void exactly(std::size_t n, const std::string& layout) const {
    if (tok_.size() != n) {
      throw LineError{std::string(tok_[0]) + ": expected " + std::to_string(n) +
                      " fields (" + layout + "), got " + std::to_string(tok_.size()) +
                      (tok_.size() < n ? " (truncated line?)" : "")};
    }
  }

  std::vector<float> ranges(std::size_t first, std::size_t n) const {
    std::vector<float> r(n);
    for (std::size_t k = 0; k < n; ++k) {
      const double v = number(first + k, "range");
      if (v < 0.0) {
        throw LineError{std::string(tok_[0]) + " field " + std::to_string(first + k) +
                        " (range " + std::to_string(k) + ") is " + io::quoted(tok_[first + k]) +
                        ": expected a range >= 0"};
      }
      r[k] = static_cast<float>(v);
    }
    return r;
  }

  pm::Pose2D pose(std::size_t i) const {
    return {number(i, "x"), number(i + 1, "y"), pm::wrapAngle(number(i + 2, "theta"))};
  }

  // The three fields every CARMEN message ends with: ipc_ts host logger_ts.
  void timestamps(std::size_t i, double& ipc, double& logger) const {
    ipc = number(i, "ipc timestamp");
    logger = number(i + 2, "logger timestamp");
  }

 private:
  [[noreturn]] void tooFew(const std::string& layout) const {
    throw LineError{std::string(tok_[0]) + ": too few fields (" + std::to_string(tok_.size()) +
                    ") for " + layout + " (truncated line?)"};
  }
  const Tokens& tok_;
};

std::optional<double> paramNumber(const std::map<std::string, std::string>& params,
                                  const std::string& name) {
  const auto it = params.find(name);
  double v = 0.0;
  if (it == params.end() || !io::parseFinite(it->second, v)) return std::nullopt;
  return v;
}

// FLASER/RLASER carry no geometry: beam count and PARAM lines decide it (README "CARMEN
// logs: facts worth knowing"; CARMEN's laser module names the PARAMs laser_front_laser_* and
// laser_rear_laser_*, in degrees).
void flaserGeometry(std::size_t n, bool front, const CarmenLog& log, double default_max,
                    CarmenLaser& laser) {
  carmenDefaultGeometry(n, laser.angle_start_rad, laser.angle_step_rad, laser.fov_rad);
  const std::string prefix = front ? "laser_front_laser_" : "laser_rear_laser_";
  const std::size_t spans = (n % 2 == 1) ? n - 1 : n;  // odd counts include both ends
  const auto res = paramNumber(log.params, prefix + "resolution");
  const auto fov = paramNumber(log.params, prefix + "fov");
  if (res && *res > 0.0) {
    laser.angle_step_rad = pm::deg2rad(*res);
    laser.fov_rad = fov && *fov > 0.0 ? pm::deg2rad(*fov) : laser.angle_step_rad * spans;
  } else if (fov && *fov > 0.0 && spans > 0) {
    laser.fov_rad = pm::deg2rad(*fov);
    laser.angle_step_rad = laser.fov_rad / static_cast<double>(spans);
  }
  if (res || fov) laser.angle_start_rad = -0.5 * laser.angle_step_rad * spans;
  // CARMEN's robot module calls the cap robot_front_laser_max / robot_rear_laser_max.
  const auto max =
      paramNumber(log.params, front ? "robot_front_laser_max" : "robot_rear_laser_max");
  laser.range_max_m = max && *max > 0.0 ? *max : default_max;
}

// FLASER n r1..rn x y theta odom_x odom_y odom_theta ipc_ts host logger_ts
CarmenLaser parseFlaser(const Tokens& tok, bool front, const CarmenLog& log,
                        const CarmenReadOptions& opts) {
  LineParser p(tok);
  p.need(1, 1, "'" + std::string(tok[0]) + " n ranges...'");
  const std::size_t n = p.count(1, "number of readings");
  p.need(2, n, "'" + std::string(tok[0]) + " n' with " + std::to_string(n) + " ranges");
  p.exactly(n + 11, "type, n, " + std::to_string(n) +
                        " ranges, x y theta odom_x odom_y odom_theta, ipc_ts host logger_ts");
  CarmenLaser laser;
  laser.kind = front ? CarmenLaser::Kind::kFront : CarmenLaser::Kind::kRear;
  laser.type_name = std::string(tok[0]);
  laser.ranges = p.ranges(2, n);
  laser.laser_pose = p.pose(2 + n);
  laser.robot_pose = p.pose(5 + n);
  p.timestamps(8 + n, laser.ipc_ts, laser.logger_ts);
  flaserGeometry(n, front, log, opts.default_range_max_m, laser);
  return laser;
}

// ROBOTLASER1 type start fov res max_range accuracy remission_mode n r1..rn m e1..em
//   laser_x laser_y laser_theta robot_x robot_y robot_theta tv rv fwd_safety side_safety
//   turn_axis ipc_ts host logger_ts
// RAWLASERk has the same head, no poses and velocities.
CarmenLaser parseLaserWithConfig(const Tokens& tok, bool robot) {
  LineParser p(tok);
  const std::string head = "type, laser_type start_angle fov resolution max_range accuracy "
                           "remission_mode, n, ranges, m, remissions";
  p.need(1, 8, head);
  CarmenLaser laser;
  laser.kind = robot ? CarmenLaser::Kind::kRobotLaser : CarmenLaser::Kind::kRawLaser;
  laser.type_name = std::string(tok[0]);
  laser.angle_start_rad = p.number(2, "start_angle");
  laser.fov_rad = p.number(3, "fov");
  laser.angle_step_rad = p.number(4, "angular_resolution");
  laser.range_max_m = p.number(5, "maximum_range");
  const std::size_t n = p.count(8, "number of readings");
  p.need(9, n, head);  // then the remission count; n + 1 would wrap for n = 2^64 - 1
  p.need(9 + n, 1, head);
  laser.ranges = p.ranges(9, n);
  const std::size_t m = p.count(9 + n, "number of remissions");
  p.need(10 + n, m, head);
  const std::size_t after = 10 + n + m;
  const std::size_t tail = robot ? 6 + 5 + 3 : 3;
  p.exactly(after + tail, head + (robot ? ", laser pose, robot pose, tv rv forward_safety "
                                          "side_safety turn_axis, ipc_ts host logger_ts"
                                        : ", ipc_ts host logger_ts"));
  for (std::size_t k = 0; k < m; ++k) p.number(10 + n + k, "remission");
  if (robot) {
    laser.laser_pose = p.pose(after);
    laser.robot_pose = p.pose(after + 3);
    for (std::size_t k = 0; k < 5; ++k) p.number(after + 6 + k, "velocity/safety");
  }
  p.timestamps(after + tail - 3, laser.ipc_ts, laser.logger_ts);
  if (laser.angle_step_rad <= 0.0 || laser.range_max_m <= 0.0) {
    throw LineError{laser.type_name + ": angular_resolution and maximum_range must be > 0"};
  }
  return laser;
}

// ODOM x y theta tv rv accel ipc_ts host logger_ts
CarmenOdom parseOdom(const Tokens& tok) {
  LineParser p(tok);
  p.exactly(10, "ODOM x y theta tv rv accel ipc_ts host logger_ts");
  CarmenOdom o;
  const pm::Pose2D pose = p.pose(1);
  o.x = pose.x;
  o.y = pose.y;
  o.theta = pose.theta;
  o.tv = p.number(4, "tv");
  o.rv = p.number(5, "rv");
  o.accel = p.number(6, "accel");
  p.timestamps(7, o.ipc_ts, o.logger_ts);
  return o;
}

bool startsWith(std::string_view s, std::string_view prefix) {
  return s.size() >= prefix.size() && s.substr(0, prefix.size()) == prefix;
}

}  // namespace

void carmenDefaultGeometry(std::size_t beams, double& angle_start_rad, double& angle_step_rad,
                           double& fov_rad) {
  fov_rad = pm::kPi;
  angle_start_rad = -0.5 * pm::kPi;
  const std::size_t spans = (beams % 2 == 1) ? beams - 1 : beams;
  angle_step_rad = spans > 0 ? pm::kPi / static_cast<double>(spans) : 0.0;
}

namespace {

// One line of the log: a record into `item` (true), or PARAM / ignored / comment / a bad
// line (false; a bad line fills log.error and sets *stop when the options say so).
bool parseLine(std::string_view line, std::size_t line_no, CarmenLog& log,
               const CarmenReadOptions& opts, Tokens& tok, CarmenItem& item, bool* stop) {
  log.lines_read = line_no;
  io::splitWhitespace(line, tok);
  if (tok.empty() || tok[0].front() == '#') return false;
  const std::string_view type = tok[0];
  try {
    if (type == "ODOM") {
      item.type = CarmenRecord::Type::kOdom;
      item.odom = parseOdom(tok);
      item.odom.line = line_no;
      return true;
    }
    if (type == "FLASER" || type == "RLASER" || type == "ROBOTLASER1" ||
        startsWith(type, "RAWLASER")) {
      item.type = CarmenRecord::Type::kLaser;
      item.laser = type == "FLASER"        ? parseFlaser(tok, true, log, opts)
                   : type == "RLASER"      ? parseFlaser(tok, false, log, opts)
                   : type == "ROBOTLASER1" ? parseLaserWithConfig(tok, true)
                                           : parseLaserWithConfig(tok, false);
      item.laser.line = line_no;
      return true;
    }
    if (type == "PARAM") {
      if (tok.size() < 3) throw LineError{"PARAM: expected 'PARAM name value ...'"};
      log.params[std::string(tok[1])] = std::string(tok[2]);
    } else if (isMessageName(type)) {
      ++log.ignored[std::string(type)];
    } else {
      throw LineError{"expected a message name (ODOM, FLASER, PARAM, ...) or '#', got " +
                      io::quoted(type)};
    }
  } catch (const LineError& e) {
    if (log.error.empty()) log.error = log.file + ":" + std::to_string(line_no) + ": " + e.message;
    if (opts.stop_at_first_error) *stop = true;
  }
  return false;
}

void keep(CarmenLog& log, CarmenItem& item) {
  if (item.type == CarmenRecord::Type::kOdom) {
    log.records.push_back({CarmenRecord::Type::kOdom, log.odometry.size()});
    log.odometry.push_back(item.odom);
  } else {
    log.records.push_back({CarmenRecord::Type::kLaser, log.lasers.size()});
    log.lasers.push_back(std::move(item.laser));
  }
}

}  // namespace

CarmenLog parseCarmenLog(const std::string& text, const std::string& name,
                         const CarmenReadOptions& opts) {
  CarmenLog log;
  log.file = name;
  Tokens tok;
  CarmenItem item;
  std::size_t pos = 0;
  std::string_view line;
  std::size_t line_no = 0;
  bool stop = false;
  while (!stop && io::nextLine(text, pos, line)) {
    if (parseLine(line, ++line_no, log, opts, tok, item, &stop)) keep(log, item);
  }
  return log;
}

CarmenStream::CarmenStream(const std::string& path, const CarmenReadOptions& opts)
    : CarmenStream(TextStream(path), path, opts) {}

CarmenStream::CarmenStream(TextStream text, const std::string& name, const CarmenReadOptions& opts)
    : text_(std::move(text)), opts_(opts) {
  info_.file = name;
}

bool CarmenStream::nextLine(std::string_view& line) {
  for (;;) {
    const std::size_t end = buffer_.find('\n', pos_);
    if (end != std::string::npos || eof_) {
      if (pos_ >= buffer_.size()) return false;
      const std::size_t stop = end == std::string::npos ? buffer_.size() : end;
      line = std::string_view(buffer_).substr(pos_, stop - pos_);
      if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
      pos_ = stop + 1;
      return true;
    }
    buffer_.erase(0, pos_);  // the lines handed out are done with
    pos_ = 0;
    try {
      eof_ = !text_.next(buffer_);
    } catch (const CutShortError& e) {
      // The compressed data breaks off here (the file was cut short): the lines before
      // it are the log, the unfinished one after the last newline is not. (Damaged data
      // stays an InputError: the text just before it may be damaged too.)
      cut_ = e;
      buffer_.resize(buffer_.rfind('\n') == std::string::npos ? 0 : buffer_.rfind('\n') + 1);
      eof_ = true;
    }
  }
}

bool CarmenStream::next(CarmenItem& item) {
  std::string_view line;
  while (!stopped_ && nextLine(line)) {
    if (parseLine(line, ++line_no_, info_, opts_, tok_, item, &stopped_)) {
      ++records_;
      return true;
    }
  }
  stopped_ = true;
  if (cut_ && info_.error.empty()) info_.error = cut_->what();
  if (records_ == 0) {
    if (cut_) throw *cut_;
    throw InputError(info_.file, info_.error.empty() ? "" : std::to_string(info_.lines_read),
                     "no ODOM or laser record (expected a CARMEN log)" +
                         (info_.error.empty() ? std::string() : "; first error: " + info_.error));
  }
  return false;
}

CarmenLog readCarmenLog(const std::string& path, const CarmenReadOptions& opts) {
  CarmenStream stream(path, opts);
  CarmenItem item;
  CarmenLog log;
  while (stream.next(item)) keep(log, item);
  const CarmenLog& info = stream.info();
  log.file = info.file;
  log.params = info.params;
  log.error = info.error;
  log.lines_read = info.lines_read;
  log.ignored = info.ignored;
  return log;
}

std::vector<CarmenRecord> recordsInTimeOrder(const CarmenLog& log) {
  std::vector<CarmenRecord> sorted = log.records;
  const auto time = [&log](const CarmenRecord& r) {
    return r.type == CarmenRecord::Type::kOdom ? log.odometry[r.index].logger_ts
                                               : log.lasers[r.index].logger_ts;
  };
  std::stable_sort(sorted.begin(), sorted.end(), [&](const CarmenRecord& a, const CarmenRecord& b) {
    return time(a) < time(b);
  });
  return sorted;
}

std::vector<std::size_t> matchLasersByLoggerTime(const CarmenLog& raw,
                                                 const CarmenLog& corrected) {
  std::vector<std::size_t> order(raw.lasers.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&raw](std::size_t a, std::size_t b) {
    return raw.lasers[a].logger_ts < raw.lasers[b].logger_ts;
  });
  const auto sameRanges = [](const CarmenLaser& a, const CarmenLaser& b) {
    if (a.ranges.size() != b.ranges.size()) return false;
    for (std::size_t i = 0; i < a.ranges.size(); ++i) {
      if (std::abs(a.ranges[i] - b.ranges[i]) > 1e-3f) return false;
    }
    return true;
  };
  std::vector<std::size_t> match;
  match.reserve(corrected.lasers.size());
  for (const CarmenLaser& c : corrected.lasers) {
    const double t = c.logger_ts;
    // %g keeps 6 significant digits: its rounding error is at most 5e-6 relative, plus
    // the raw log's own %.6f rounding.
    const double tol = 5e-6 * std::abs(t) + 1e-6;
    const auto before = [&raw](std::size_t i, double v) { return raw.lasers[i].logger_ts < v; };
    auto it = std::lower_bound(order.begin(), order.end(), t - tol, before);
    // From t >= 1000 s on, the rounding (0.01 s) can cover two Intel scans 1 ms apart: the
    // one with the same ranges is the one that was corrected.
    std::size_t best = kNoMatch;
    double best_d = std::numeric_limits<double>::infinity();
    bool best_same = false;
    for (; it != order.end() && raw.lasers[*it].logger_ts <= t + tol; ++it) {
      const double d = std::abs(raw.lasers[*it].logger_ts - t);
      const bool same = sameRanges(raw.lasers[*it], c);
      if ((same && !best_same) || (same == best_same && d < best_d)) {
        best = *it;
        best_d = d;
        best_same = same;
      }
    }
    match.push_back(best);
  }
  return match;
}

std::string describe(const CarmenLog& log) {
  std::size_t counts[4] = {0, 0, 0, 0};
  std::map<std::size_t, std::size_t> beams;
  for (const CarmenLaser& l : log.lasers) {
    ++counts[static_cast<int>(l.kind)];
    ++beams[l.ranges.size()];
  }
  double t0 = std::numeric_limits<double>::infinity();
  double t1 = -t0;
  for (const CarmenOdom& o : log.odometry) {
    t0 = std::min(t0, o.logger_ts);
    t1 = std::max(t1, o.logger_ts);
  }
  for (const CarmenLaser& l : log.lasers) {
    t0 = std::min(t0, l.logger_ts);
    t1 = std::max(t1, l.logger_ts);
  }
  std::string s = log.file + ": " + std::to_string(log.odometry.size()) + " ODOM, " +
                  std::to_string(counts[0]) + " FLASER, " + std::to_string(counts[1]) +
                  " RLASER, " + std::to_string(counts[2]) + " ROBOTLASER, " +
                  std::to_string(counts[3]) + " RAWLASER";
  if (!beams.empty()) {
    s += " (beams:";
    for (const auto& [n, c] : beams) s += " " + std::to_string(n) + "x" + std::to_string(c);
    s += ")";
  }
  s += ", " + std::to_string(log.params.size()) + " PARAM";
  for (const auto& [type, c] : log.ignored) s += ", " + std::to_string(c) + " " + type + " ignored";
  if (!log.records.empty()) {
    char buf[64];
    std::snprintf(buf, sizeof buf, ", %.1f s of logger time", t1 - t0);
    s += buf;
  }
  s += ", " + std::to_string(log.lines_read) + " lines";
  if (!log.error.empty()) s += "; stopped: " + log.error;
  return s;
}

}  // namespace pm::carmen
