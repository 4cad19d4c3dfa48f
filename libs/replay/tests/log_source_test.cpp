// ReplayLogSource: every event once, in file order, moved out (the scan is not copied),
// then the end.
#include <gtest/gtest.h>

#include "pm/replay/replay.hpp"

namespace pm::replay {
namespace {

TEST(LogSource, YieldsEveryEventOnceInFileOrderByMoving) {
  ReplayLog log;
  for (int i = 0; i < 3; ++i) {
    ReplayEvent odo;
    odo.type = ReplayEvent::Type::kOdometry;
    odo.t = i;
    ReplayEvent scan;
    scan.type = ReplayEvent::Type::kScan;
    scan.t = i + 0.5;
    scan.scan.ranges.assign(361, 2.0f + static_cast<float>(i));
    log.events.push_back(odo);
    log.events.push_back(scan);
  }
  const float* first_ranges = log.events[1].scan.ranges.data();
  ReplayLogSource source(log);
  std::optional<ReplayEvent> e = source.next();
  ASSERT_TRUE(e);
  EXPECT_EQ(e->type, ReplayEvent::Type::kOdometry);
  e = source.next();
  ASSERT_TRUE(e);
  EXPECT_EQ(e->type, ReplayEvent::Type::kScan);
  EXPECT_EQ(e->scan.ranges.data(), first_ranges) << "the scan's buffer moved, not copied";
  EXPECT_TRUE(log.events[1].scan.ranges.empty());
  std::size_t rest = 0;
  double last_t = e->t;
  while (const std::optional<ReplayEvent> n = source.next()) {
    EXPECT_GT(n->t, last_t);
    last_t = n->t;
    ++rest;
  }
  EXPECT_EQ(rest, 4u);
  EXPECT_EQ(source.position(), 6u);
  EXPECT_FALSE(source.next());
}

}  // namespace
}  // namespace pm::replay
