// Every log type is read in a stream: replaying a log ten times the Intel log's length
// (13,631 scans) takes no more memory than replaying one as long as the Intel log. Each
// log is replayed in a child process (replay_peak_memory, as pm-localize replays it:
// openLog on a reader thread) that reports its peak resident memory (VmHWM). The same
// probe loading the shorter log whole shows what holding a log costs, so "flat" is
// measured against a difference the probe does see. Logs: a CARMEN .clf.gz and an MRPT
// .rawlog.gz written here, and ROS 1 (lz4), MCAP (zstd) and sqlite3 bags written by the
// rosbags package (scripts/make-test-bags.py, OUT_DIR/long).
#include <gtest/gtest.h>
#include <mrpt/io/CFileGZOutputStream.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/obs/CObservationOdometry.h>
#include <mrpt/serialization/CArchive.h>
#include <zlib.h>

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "pm/common/pose.hpp"
#include "pm_test_util.hpp"

namespace pm::replay {
namespace {

constexpr std::size_t kIntelScans =
    13631;  // FLASER lines of ../shared/datasets/radish/intel.clf.bz2
constexpr int kBeams = 180;

// A robot driving along x at 10 Hz; the ranges repeat a short pattern (full-size scans
// that compress well, so the files stay small).
float rangeOf(int beam) { return 2.0f + 0.25f * static_cast<float>(beam % 7); }

std::string writeCarmen(const std::string& path, std::size_t lines) {
  gzFile f = gzopen(path.c_str(), "wb1");
  EXPECT_NE(f, nullptr);
  std::string text;
  for (std::size_t k = 0; k < lines; ++k) {
    char pose[160];
    const double x = 0.01 * static_cast<double>(k), t = 1000.0 + 0.1 * static_cast<double>(k);
    std::snprintf(pose, sizeof pose, " %.3f 0 0 %.3f 0 0 %.6f host %.6f\n", x, x, t, t);
    text = "FLASER 180";
    for (int i = 0; i < kBeams; ++i) text += i % 7 ? " 2.50" : " 2.00";
    text += pose;
    gzwrite(f, text.data(), static_cast<unsigned>(text.size()));
  }
  gzclose(f);
  return path;
}

std::string writeRawlog(const std::string& path, std::size_t scans) {
  mrpt::io::CFileGZOutputStream f(path);
  auto ar = mrpt::serialization::archiveFrom(f);
  mrpt::obs::CObservationOdometry odo;
  odo.sensorLabel = "ODOMETRY";
  mrpt::obs::CObservation2DRangeScan scan;
  scan.sensorLabel = "LASER";
  scan.aperture = static_cast<float>(kPi);
  scan.maxRange = 50.0f;
  scan.resizeScan(kBeams);
  for (int i = 0; i < kBeams; ++i) {
    scan.setScanRange(i, rangeOf(i));
    scan.setScanRangeValidity(i, true);
  }
  for (std::size_t k = 0; k < scans; ++k) {
    const double t = 1000.0 + 0.1 * static_cast<double>(k);
    odo.timestamp = mrpt::Clock::fromDouble(t);
    odo.odometry = mrpt::poses::CPose2D(0.01 * static_cast<double>(k), 0.0, 0.0);
    ar << odo;
    scan.timestamp = mrpt::Clock::fromDouble(t + 0.01);
    ar << scan;
  }
  return path;
}

struct Probe {
  std::size_t events = 0, scans = 0;
  long peak_kb = 0;
};

// In the sanitized build AddressSanitizer keeps freed memory in a quarantine (up to 256 MB
// by default) instead of reusing it, so the probe's peak would grow with everything the
// replay ever allocated and freed, not with what it holds: the probe runs without the
// quarantine. A probe built without ASan ignores the variable.
std::string withoutAsanQuarantine() {
  const char* given = std::getenv("ASAN_OPTIONS");
  return std::string("ASAN_OPTIONS='") + (given ? std::string(given) + ":" : std::string()) +
         "quarantine_size_mb=0:thread_local_quarantine_size_kb=0' ";
}

Probe probe(const std::string& log, bool whole) {
  const std::string cmd = withoutAsanQuarantine() + PM_PEAK_MEMORY_PROBE + " '" + log + "'" +
                          (whole ? " --whole" : "");
  std::unique_ptr<FILE, decltype(&pclose)> p(popen(cmd.c_str(), "r"), pclose);
  Probe r;
  char line[256] = {};
  EXPECT_TRUE(p && std::fgets(line, sizeof line, p.get())) << cmd;
  EXPECT_EQ(std::sscanf(line, "events %zu scans %zu vmhwm_kb %ld", &r.events, &r.scans, &r.peak_kb),
            3)
      << cmd << ": " << line;
  return r;
}

// The one check: 10x the log, the same memory (within `slack_kb`, the reader's chunk
// buffers and allocator noise); the whole 1x log in memory costs more than the slack, so
// the probe would see a reader that kept the log.
void expectFlat(const std::string& one, const std::string& ten, std::size_t events_per_scan) {
  const Probe a = probe(one, false), b = probe(ten, false), whole = probe(one, true);
  EXPECT_EQ(a.scans, kIntelScans);
  EXPECT_EQ(b.scans, 10 * kIntelScans);
  EXPECT_EQ(a.events, events_per_scan * kIntelScans);
  EXPECT_EQ(b.events, 10 * a.events);
  EXPECT_EQ(whole.events, a.events);
  ::testing::Test::RecordProperty("peak_kb_1x", std::to_string(a.peak_kb));
  ::testing::Test::RecordProperty("peak_kb_10x", std::to_string(b.peak_kb));
  ::testing::Test::RecordProperty("peak_kb_1x_whole", std::to_string(whole.peak_kb));
  const long slack_kb = 8 * 1024;
  EXPECT_LT(b.peak_kb, a.peak_kb + slack_kb) << "peak resident memory: " << a.peak_kb << " kB for "
                                             << one << ", " << b.peak_kb << " kB for " << ten;
  EXPECT_GT(whole.peak_kb, a.peak_kb + 2 * slack_kb)
      << "the probe does not see a log held in memory: " << whole.peak_kb << " kB whole, "
      << a.peak_kb << " kB streamed";
  std::printf("%s: peak %ld kB streamed, %ld kB for 10x, %ld kB loaded whole\n", one.c_str(),
              a.peak_kb, b.peak_kb, whole.peak_kb);
}

class LongLog : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { dir_ = test::makeTempDir("replay_long"); }
  static std::string dir_;
};
std::string LongLog::dir_;

TEST_F(LongLog, CarmenLogMemoryDoesNotGrowWithItsLength) {
  expectFlat(writeCarmen(dir_ + "/1x.clf.gz", kIntelScans),
             writeCarmen(dir_ + "/10x.clf.gz", 10 * kIntelScans), 2);
}

TEST_F(LongLog, RawlogMemoryDoesNotGrowWithItsLength) {
  expectFlat(writeRawlog(dir_ + "/1x.rawlog.gz", kIntelScans),
             writeRawlog(dir_ + "/10x.rawlog.gz", 10 * kIntelScans), 2);
}

const std::string kLong = std::string(PM_TEST_BAGS) + "/long/";

TEST_F(LongLog, Ros1BagMemoryDoesNotGrowWithItsLength) {
  expectFlat(kLong + "long1x-ros1-lz4.bag", kLong + "long10x-ros1-lz4.bag", 2);
}

TEST_F(LongLog, McapBagMemoryDoesNotGrowWithItsLength) {
  expectFlat(kLong + "long1x-mcap-zstd", kLong + "long10x-mcap-zstd", 2);
}

TEST_F(LongLog, SqliteBagMemoryDoesNotGrowWithItsLength) {
  expectFlat(kLong + "long1x-db3", kLong + "long10x-db3", 2);
}

}  // namespace
}  // namespace pm::replay
