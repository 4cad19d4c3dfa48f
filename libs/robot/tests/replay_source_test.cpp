// The replay source without a clock of its own: events come out when the time points the
// test passes reach their log time at the speed factor; the fault injections drop and
// shift exactly the events they say.
#include <gtest/gtest.h>

#include "pm/robot/replay_source.hpp"

namespace pm::robot {
namespace {

class VectorSource : public replay::LogSource {
 public:
  explicit VectorSource(std::vector<ReplayEvent> e) : e_(std::move(e)) {}
  std::optional<ReplayEvent> next() override {
    if (i_ >= e_.size()) return std::nullopt;
    return e_[i_++];
  }

 private:
  std::vector<ReplayEvent> e_;
  std::size_t i_ = 0;
};

// Odometry and a scan every 0.5 s from t = 100, the odometry moving 0.1 m along x each.
std::vector<ReplayEvent> events(int n) {
  std::vector<ReplayEvent> out;
  for (int i = 0; i < n; ++i) {
    ReplayEvent o;
    o.type = ReplayEvent::Type::kOdometry;
    o.t = o.t_logger = 100.0 + 0.5 * i;
    o.odometry = {0.1 * i, 0.0, 0.0};
    ReplayEvent s = o;
    s.type = ReplayEvent::Type::kScan;
    s.scan.t = s.t;
    out.push_back(o);
    out.push_back(s);
  }
  return out;
}

TEST(ReplaySource, PacesEventsAtTheSpeedFactor) {
  ReplaySource src(std::make_unique<VectorSource>(events(10)), 2.0);
  const auto t0 = ReplaySource::Clock::time_point{} + std::chrono::hours(1);
  EXPECT_EQ(src.due(t0).size(), 2u);  // t = 100: odometry and scan
  EXPECT_EQ(src.logTime(t0 + std::chrono::milliseconds(500)), 101.0);
  EXPECT_EQ(src.due(t0 + std::chrono::milliseconds(100)).size(), 0u);  // log 100.2
  EXPECT_EQ(src.due(t0 + std::chrono::milliseconds(500)).size(), 4u);  // up to 101.0
  EXPECT_FALSE(src.finished());
  EXPECT_EQ(src.due(t0 + std::chrono::seconds(10)).size(), 14u);
  EXPECT_TRUE(src.finished());
}

TEST(ReplaySource, FileOrderIsKeptWhenTimesJitterBack) {
  std::vector<ReplayEvent> e = events(3);
  e[3].t = 99.0;  // the scan after the odometry at 100.5, stamped before it
  ReplaySource src(std::make_unique<VectorSource>(e), 1.0);
  const auto t0 = ReplaySource::Clock::time_point{};
  EXPECT_EQ(src.due(t0).size(), 2u);  // 100, 100; the 99 waits behind the 100.5
  const auto next = src.due(t0 + std::chrono::milliseconds(500));
  ASSERT_EQ(next.size(), 2u);
  EXPECT_EQ(next[0].t, 100.5);
  EXPECT_EQ(next[1].t, 99.0);
}

TEST(FaultInjector, LaserGapDropsScansKeepsOdometry) {
  ReplaySourceParams p;
  p.laser_gap_start_s = 1.0;
  p.laser_gap_duration_s = 1.5;  // scans at 1.0, 1.5, 2.0 dropped; 2.5 kept
  FaultInjectingSource src(std::make_unique<VectorSource>(events(8)), p);
  std::vector<double> scans, odo;
  while (auto e = src.next()) (e->type == ReplayEvent::Type::kScan ? scans : odo).push_back(e->t - 100.0);
  EXPECT_EQ(odo.size(), 8u);
  EXPECT_EQ(scans, (std::vector<double>{0.0, 0.5, 2.5, 3.0, 3.5}));
  p.laser_gap_duration_s = -1.0;  // for good
  FaultInjectingSource gone(std::make_unique<VectorSource>(events(8)), p);
  scans.clear();
  while (auto e = gone.next()) {
    if (e->type == ReplayEvent::Type::kScan) scans.push_back(e->t - 100.0);
  }
  EXPECT_EQ(scans, (std::vector<double>{0.0, 0.5}));
}

TEST(FaultInjector, KidnapSkipsShiftsAndKeepsOdometrySmooth) {
  ReplaySourceParams p;
  p.kidnap_at_s = 1.0;
  p.kidnap_skip_s = 2.0;  // events at 1.0 .. 2.5 skipped; 3.0 comes out at 1.0
  FaultInjectingSource src(std::make_unique<VectorSource>(events(8)), p);
  std::vector<ReplayEvent> out;
  while (auto e = src.next()) out.push_back(*e);
  ASSERT_EQ(out.size(), 8u);  // 16 events, the 8 at 1.0 .. 2.5 skipped
  // Before: t 0, 0.5 with odometry x 0, 0.1. After: t 1.0, 1.5 (from 3.0, 3.5); the
  // odometry does not move across the jump (the robot was carried) and goes on from 0.1
  // by the log's own increments (0.1 per record).
  const double want_t[] = {0.0, 0.5, 1.0, 1.5};
  const double want_x[] = {0.0, 0.1, 0.1, 0.2};
  for (int i = 0; i < 4; ++i) {
    EXPECT_DOUBLE_EQ(out[2 * i].t - 100.0, want_t[i]);
    EXPECT_NEAR(out[2 * i].odometry.x, want_x[i], 1e-12);
    EXPECT_DOUBLE_EQ(out[2 * i + 1].scan.t - 100.0, want_t[i]);
  }
}

}  // namespace
}  // namespace pm::robot
