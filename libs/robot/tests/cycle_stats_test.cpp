// Cycle statistics: percentiles from the binned histogram against a sort of every value
// (brute force), to the 10 us bin width; misses counted; the summary names the figures.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "pm/robot/cycle_stats.hpp"

namespace pm::robot {
namespace {

TEST(CycleStats, PercentilesMatchBruteForce) {
  std::mt19937 rng(3);
  std::lognormal_distribution<double> dur(std::log(800.0), 0.6);  // ~0.8 ms, a long tail
  CycleStats s;
  std::vector<double> all;
  for (int i = 0; i < 50000; ++i) {
    double d = dur(rng);
    if (i % 5000 == 0) d = 2.5e6 + i;  // a few beyond the 2 s histogram
    all.push_back(d);
    s.add(d, d > 40000.0);
  }
  std::sort(all.begin(), all.end());
  for (const double q : {0.5, 0.9, 0.99, 0.999}) {
    const double exact = all[static_cast<std::size_t>(std::ceil(q * all.size())) - 1];
    EXPECT_NEAR(s.percentileUs(q), exact, CycleStats::kBinUs) << "q = " << q;
  }
  EXPECT_EQ(s.percentileUs(1.0), all.back());
  EXPECT_EQ(s.maxUs(), all.back());
  EXPECT_EQ(s.cycles(), 50000u);
  const auto misses = std::count_if(all.begin(), all.end(), [](double d) { return d > 40000.0; });
  EXPECT_EQ(s.missed(), static_cast<std::size_t>(misses));
}

TEST(CycleStats, BeyondHistogramPercentile) {
  CycleStats s;
  s.add(3e6, true);
  s.add(5e6, true);
  EXPECT_EQ(s.percentileUs(0.5), 3e6);
  EXPECT_EQ(s.percentileUs(0.99), 5e6);
}

TEST(CycleStats, EmptyAndSummary) {
  CycleStats s;
  EXPECT_EQ(s.percentileUs(0.5), 0.0);
  s.add(1000.0, false);
  s.add(3000.0, true);
  const std::string t = s.summary();
  EXPECT_NE(t.find("cycles 2"), std::string::npos) << t;
  EXPECT_NE(t.find("deadline misses 1 (50.00 %)"), std::string::npos) << t;
  EXPECT_NE(t.find("max 3.00 ms"), std::string::npos) << t;
}

}  // namespace
}  // namespace pm::robot
