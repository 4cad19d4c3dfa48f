// The real radish CARMEN logs (../shared/datasets/README.md). The record counts are
// checked against the dataset README's figures and against an independent count of the
// decompressed lines by their first word, not against this reader's own output.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <string>

#include "pm/carmen/carmen.hpp"
#include "pm/io/compressed.hpp"
#include "pm/io/error.hpp"

namespace pm::carmen {
namespace {

using io::InputError;

constexpr double kDeg = 3.14159265358979323846 / 180.0;

const std::string kRadish = std::string(PM_SHARED_DATASETS) + "/radish/";

// Each log is parsed once for the whole executable.
const CarmenLog* load(const std::string& name) {
  static std::map<std::string, std::unique_ptr<CarmenLog>> cache;
  auto& slot = cache[name];
  if (!slot) {
    try {
      slot = std::make_unique<CarmenLog>(readCarmenLog(kRadish + name));
    } catch (const InputError& e) {
      ADD_FAILURE() << "dataset missing or unreadable: " << e.what();
      return nullptr;
    }
  }
  return slot.get();
}

std::size_t countLasers(const CarmenLog& log, CarmenLaser::Kind kind, std::size_t beams) {
  return static_cast<std::size_t>(std::count_if(
      log.lasers.begin(), log.lasers.end(),
      [&](const CarmenLaser& l) { return l.kind == kind && l.ranges.size() == beams; }));
}

// Lines of the decompressed log per first word ("ODOM", "FLASER", "PARAM", ...): a count
// that shares nothing with the reader but the decompression.
std::map<std::string, std::size_t> linesByFirstWord(const std::string& name) {
  const std::string text = io::readWholeFile(kRadish + name);
  std::map<std::string, std::size_t> n;
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    const std::size_t word_end = text.find_first_of(" \t\r\n", pos);
    ++n[text.substr(pos, std::min(word_end, end) - pos)];
    pos = end + 1;
  }
  return n;
}

template <typename T, typename Time>
std::size_t decreases(const std::vector<T>& v, Time time) {
  std::size_t n = 0;
  for (std::size_t i = 1; i < v.size(); ++i) n += time(v[i]) < time(v[i - 1]) ? 1 : 0;
  return n;
}

double recordTime(const CarmenLog& log, const CarmenRecord& r) {
  return r.type == CarmenRecord::Type::kOdom ? log.odometry[r.index].logger_ts
                                             : log.lasers[r.index].logger_ts;
}

void expectGeometry(const CarmenLog& log, double step_deg, double range_max) {
  for (const CarmenLaser& l : log.lasers) {
    ASSERT_NEAR(l.fov_rad, 180.0 * kDeg, 1e-9) << log.file << ":" << l.line;
    ASSERT_NEAR(l.angle_step_rad, step_deg * kDeg, 1e-9) << log.file << ":" << l.line;
    ASSERT_NEAR(l.angle_start_rad, -90.0 * kDeg, 1e-9) << log.file << ":" << l.line;
    ASSERT_DOUBLE_EQ(l.range_max_m, range_max) << log.file << ":" << l.line;
    // Real returns stay below 50 m; everything else is the LMS "no return" marker and must
    // be at or beyond range_max so that laserScanToPoints drops it.
    for (float r : l.ranges) {
      ASSERT_TRUE(r < 50.0f || r >= range_max) << log.file << ":" << l.line << " range " << r;
    }
  }
}

TEST(CarmenDataset, IntelRaw) {
  const CarmenLog* log = load("intel.clf.bz2");
  ASSERT_NE(log, nullptr);
  EXPECT_EQ(log->error, "");
  // The dataset README: 26,915 ODOM and 13,631 FLASER lines.
  const std::map<std::string, std::size_t> lines = linesByFirstWord("intel.clf.bz2");
  EXPECT_EQ(lines.at("ODOM"), 26915u);
  EXPECT_EQ(lines.at("FLASER"), 13631u);
  EXPECT_EQ(log->odometry.size(), lines.at("ODOM"));
  EXPECT_EQ(log->lasers.size(), lines.at("FLASER"));
  EXPECT_EQ(countLasers(*log, CarmenLaser::Kind::kFront, 180), lines.at("FLASER"));
  EXPECT_EQ(log->records.size(), lines.at("ODOM") + lines.at("FLASER"));
  EXPECT_EQ(log->params.size(), lines.at("PARAM"));
  EXPECT_TRUE(log->ignored.empty());
  expectGeometry(*log, 1.0, CarmenReadOptions{}.default_range_max_m);

  // The Intel log is not in time order: 602 ODOM and 631 FLASER lines have a smaller
  // logger_ts than the line of their type before (by up to 0.9 s). ipc_ts is logger_ts plus
  // a constant 976052857.337284 s here, so it tells the same.
  EXPECT_EQ(decreases(log->odometry, [](const CarmenOdom& o) { return o.logger_ts; }), 602u);
  EXPECT_EQ(decreases(log->lasers, [](const CarmenLaser& l) { return l.logger_ts; }), 631u);
  EXPECT_EQ(decreases(log->odometry, [](const CarmenOdom& o) { return o.ipc_ts; }), 602u);
  const std::vector<CarmenRecord> sorted = recordsInTimeOrder(*log);
  ASSERT_EQ(sorted.size(), log->records.size());
  for (std::size_t i = 1; i < sorted.size(); ++i) {
    ASSERT_LE(recordTime(*log, sorted[i - 1]), recordTime(*log, sorted[i])) << i;
  }
  EXPECT_NEAR(recordTime(*log, sorted.back()) - recordTime(*log, sorted.front()), 2691.297, 1e-3);
  EXPECT_NEAR(log->odometry.front().ipc_ts - log->odometry.front().logger_ts, 976052857.337284,
              1e-5);
}

TEST(CarmenDataset, Fr079Raw) {
  const CarmenLog* log = load("fr079.clf.bz2");
  ASSERT_NE(log, nullptr);
  EXPECT_EQ(log->error, "");
  // The dataset README: 8,951 ODOM and 4,934 FLASER lines.
  const std::map<std::string, std::size_t> lines = linesByFirstWord("fr079.clf.bz2");
  EXPECT_EQ(lines.at("ODOM"), 8951u);
  EXPECT_EQ(lines.at("FLASER"), 4934u);
  EXPECT_EQ(log->odometry.size(), lines.at("ODOM"));
  EXPECT_EQ(log->lasers.size(), lines.at("FLASER"));
  EXPECT_EQ(countLasers(*log, CarmenLaser::Kind::kFront, 360), lines.at("FLASER"));
  EXPECT_EQ(log->params.size(), lines.at("PARAM"));
  EXPECT_EQ(log->params.at("laser_front_laser_resolution"), "0.5");
  // PARAM robot_front_laser_max 80.99 is in the log; the no-return marker is 81.91.
  expectGeometry(*log, 0.5, 80.99);

  // logger_ts never decreases over the whole file; ipc_ts only within one message type
  // (ODOM and FLASER were stamped on different hosts' clocks).
  std::vector<double> all;
  for (const CarmenRecord& r : log->records) all.push_back(recordTime(*log, r));
  EXPECT_EQ(decreases(all, [](double t) { return t; }), 0u);
  EXPECT_EQ(decreases(log->odometry, [](const CarmenOdom& o) { return o.ipc_ts; }), 0u);
  EXPECT_EQ(decreases(log->lasers, [](const CarmenLaser& l) { return l.ipc_ts; }), 0u);
  EXPECT_NEAR(all.back() - all.front(), 1061.757, 1e-3);
}

// Corrected keyframes vs the raw log: the shared clock is logger_ts.
void checkCorrected(const CarmenLog& raw, const CarmenLog& cor, std::size_t beams) {
  const std::vector<std::size_t> match = matchLasersByLoggerTime(raw, cor);
  ASSERT_EQ(match.size(), cor.lasers.size());
  std::size_t previous = 0;
  std::size_t ipc_equal = 0;
  for (std::size_t i = 0; i < match.size(); ++i) {
    const CarmenLaser& c = cor.lasers[i];
    ASSERT_NE(match[i], kNoMatch) << cor.file << ":" << c.line << " t=" << c.logger_ts;
    const CarmenLaser& r = raw.lasers[match[i]];
    // Printed with %g (6 significant digits) in the corrected log.
    ASSERT_LE(std::abs(r.logger_ts - c.logger_ts), 5e-6 * c.logger_ts + 1e-6) << c.line;
    ASSERT_EQ(c.ranges.size(), beams);
    ASSERT_EQ(r.ranges, c.ranges) << cor.file << ":" << c.line << " vs " << raw.file << ":"
                                  << r.line;
    ASSERT_DOUBLE_EQ(c.ipc_ts, c.logger_ts) << c.line;  // both columns hold logger time
    ipc_equal += std::abs(r.ipc_ts - c.ipc_ts) <= 5e-6 * c.ipc_ts + 1e-6 ? 1 : 0;
    if (i > 0) {
      ASSERT_GT(match[i], previous) << "keyframes follow the raw log's order";
    }
    previous = match[i];
  }
  EXPECT_EQ(ipc_equal, 0u) << "the raw ipc_ts is another clock";
}

TEST(CarmenDataset, IntelCorrectedMatchesRawByLoggerTime) {
  const CarmenLog* raw = load("intel.clf.bz2");
  const CarmenLog* cor = load("intel-corrected.log.gz");
  ASSERT_NE(raw, nullptr);
  ASSERT_NE(cor, nullptr);
  EXPECT_EQ(cor->error, "");
  EXPECT_EQ(countLasers(*cor, CarmenLaser::Kind::kFront, 180), 910u);
  EXPECT_EQ(cor->lasers.size(), 910u);
  EXPECT_EQ(cor->odometry.size(), 14541u);
  EXPECT_EQ(cor->ignored.at("NEFF"), 910u);
  expectGeometry(*cor, 1.0, CarmenReadOptions{}.default_range_max_m);
  // Keyframes inherit the raw log's disorder in 4 places.
  EXPECT_EQ(decreases(cor->lasers, [](const CarmenLaser& l) { return l.logger_ts; }), 4u);
  checkCorrected(*raw, *cor, 180);
}

TEST(CarmenDataset, Fr079CorrectedMatchesRawByLoggerTime) {
  const CarmenLog* raw = load("fr079.clf.bz2");
  const CarmenLog* cor = load("freiburg-079-corrected.log.gz");
  ASSERT_NE(raw, nullptr);
  ASSERT_NE(cor, nullptr);
  EXPECT_EQ(cor->error, "");
  EXPECT_EQ(countLasers(*cor, CarmenLaser::Kind::kFront, 360), 4791u);
  EXPECT_EQ(cor->lasers.size(), 4791u);
  EXPECT_EQ(cor->odometry.size(), 9725u);
  EXPECT_EQ(cor->ignored.at("NEFF"), 4791u);
  expectGeometry(*cor, 0.5, 80.99);
  EXPECT_EQ(decreases(cor->lasers, [](const CarmenLaser& l) { return l.logger_ts; }), 0u);
  checkCorrected(*raw, *cor, 360);
}

TEST(CarmenDataset, TruncatedRealLogKeepsWhatCameBefore) {
  // The first 200,000 bytes of the Intel log end inside a line.
  const std::string text = io::readWholeFile(kRadish + "intel.clf.bz2").substr(0, 200000);
  const auto complete_lines =
      static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
  const CarmenLog log = parseCarmenLog(text, "intel-cut.clf");
  EXPECT_EQ(log.error.rfind("intel-cut.clf:" + std::to_string(complete_lines + 1) + ":", 0), 0u)
      << log.error;
  EXPECT_EQ(log.lines_read, complete_lines + 1);
  const CarmenLog* full = load("intel.clf.bz2");
  ASSERT_NE(full, nullptr);
  ASSERT_GT(log.records.size(), 0u);
  ASSERT_LT(log.records.size(), full->records.size());
  for (std::size_t i = 0; i < log.odometry.size(); ++i) {
    ASSERT_EQ(log.odometry[i].logger_ts, full->odometry[i].logger_ts);
  }
}

// readCarmenLog streams the file (CarmenStream: decompressing and parsing a piece at a
// time); the whole text parsed in one go must give the same log.
TEST(CarmenDataset, StreamedReadIsTheWholeTextParsed) {
  for (const char* name : {"intel.clf.bz2", "fr079.clf.bz2"}) {
    const CarmenLog whole = parseCarmenLog(io::readWholeFile(kRadish + name), kRadish + name);
    const CarmenLog* streamed = load(name);
    ASSERT_NE(streamed, nullptr);
    ASSERT_EQ(streamed->records.size(), whole.records.size()) << name;
    ASSERT_EQ(streamed->lasers.size(), whole.lasers.size()) << name;
    for (std::size_t i = 0; i < whole.lasers.size(); ++i) {
      ASSERT_EQ(streamed->lasers[i].line, whole.lasers[i].line) << name << " " << i;
      ASSERT_EQ(streamed->lasers[i].ranges, whole.lasers[i].ranges) << name << " " << i;
      ASSERT_EQ(streamed->lasers[i].logger_ts, whole.lasers[i].logger_ts) << name << " " << i;
    }
    for (std::size_t i = 0; i < whole.odometry.size(); ++i) {
      ASSERT_EQ(streamed->odometry[i].line, whole.odometry[i].line) << name << " " << i;
    }
    EXPECT_EQ(streamed->error, whole.error);
    EXPECT_EQ(streamed->params, whole.params);
    EXPECT_EQ(streamed->ignored, whole.ignored);
    EXPECT_EQ(streamed->lines_read, whole.lines_read);
  }
}

}  // namespace
}  // namespace pm::carmen
