#include <gtest/gtest.h>

#include "pm/io/progress.hpp"

namespace pm::io {
namespace {

TEST(ProgressBar, RenderShowsPercentCountsElapsedAndEta) {
  const ProgressBar bar("scans", 200, false);
  const std::string half = bar.render(100, 30.0);
  EXPECT_EQ(half.rfind("scans", 0), 0u) << half;
  EXPECT_NE(half.find(" 50%"), std::string::npos) << half;
  EXPECT_NE(half.find("100/200"), std::string::npos) << half;
  EXPECT_NE(half.find("elapsed 0:30"), std::string::npos) << half;
  EXPECT_NE(half.find("ETA 0:30"), std::string::npos) << half;  // same time again for the rest

  const std::string start = bar.render(0, 0.0);
  EXPECT_NE(start.find("  0%"), std::string::npos) << start;
  EXPECT_NE(start.find("ETA --:--"), std::string::npos) << start;

  const std::string done = bar.render(200, 3725.0);
  EXPECT_NE(done.find("100%"), std::string::npos) << done;
  EXPECT_NE(done.find("elapsed 1:02:05"), std::string::npos) << done;
}

TEST(ProgressBar, UnknownTotalShowsCountOnly) {
  const ProgressBar bar("lines", 0, false);
  const std::string s = bar.render(42, 5.0);
  EXPECT_NE(s.find("42"), std::string::npos) << s;
  EXPECT_EQ(s.find('%'), std::string::npos) << s;
}

TEST(ProgressBar, DisabledWritesNothing) {
  testing::internal::CaptureStderr();
  {
    ProgressBar bar("quiet", 10, false);
    for (std::size_t i = 0; i <= 10; ++i) bar.update(i);
    bar.finish();
  }
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
}

TEST(ProgressBar, EnabledDrawsWithCarriageReturnAndEndsLine) {
  testing::internal::CaptureStderr();
  {
    ProgressBar bar("work", 4, true);
    for (std::size_t i = 0; i <= 4; ++i) bar.update(i);
  }  // destructor finishes
  const std::string out = testing::internal::GetCapturedStderr();
  ASSERT_FALSE(out.empty());
  EXPECT_EQ(out.front(), '\r');
  EXPECT_EQ(out.back(), '\n');
  EXPECT_NE(out.find("100%"), std::string::npos) << out;
  EXPECT_NE(out.find("4/4"), std::string::npos) << out;
}

}  // namespace
}  // namespace pm::io
