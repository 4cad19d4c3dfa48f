// Oracle: the exact EDT against brute force on random grids (CONVENTIONS §5).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include "pm/field/edt.hpp"
#include "pm/field/grid2d.hpp"

namespace {

double bruteForceSquared(const std::vector<std::uint8_t>& sites, int w, int h, int x, int y) {
  double best = std::numeric_limits<double>::infinity();
  for (int j = 0; j < h; ++j) {
    for (int i = 0; i < w; ++i) {
      if (!sites[std::size_t(j) * w + i]) continue;
      best = std::min(best, double(i - x) * (i - x) + double(j - y) * (j - y));
    }
  }
  return best;
}

TEST(Edt, MatchesBruteForceOnRandomGrids) {
  std::mt19937 rng(42);
  for (int trial = 0; trial < 40; ++trial) {
    const int w = 1 + static_cast<int>(rng() % 60), h = 1 + static_cast<int>(rng() % 60);
    const double density = std::uniform_real_distribution<double>(0.001, 0.3)(rng);
    std::bernoulli_distribution occ(density);
    std::vector<std::uint8_t> sites(std::size_t(w) * h);
    for (auto& s : sites) s = occ(rng);
    sites[rng() % sites.size()] = 1;  // at least one site
    const std::vector<double> sq = pm::field::squaredDistanceTransform2D(sites, w, h);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        ASSERT_EQ(sq[std::size_t(y) * w + x], bruteForceSquared(sites, w, h, x, y))
            << "trial " << trial << " cell " << x << "," << y;
      }
    }
  }
}

TEST(Edt, NoSiteGivesInfinity) {
  std::vector<std::uint8_t> sites(20 * 10, 0);
  for (double v : pm::field::squaredDistanceTransform2D(sites, 20, 10)) {
    EXPECT_EQ(v, pm::field::kEdtInfinity);
  }
}

TEST(Edt, FieldDistancesAreBruteForceTimesResolutionCapped) {
  std::mt19937 rng(7);
  pm::field::GridGeometry2D g{45, 33, 0.05, -1.0, 2.0};
  pm::field::OccupancyGrid2D occ(g, pm::field::kFree);
  std::bernoulli_distribution b(0.02);
  std::vector<std::uint8_t> sites(g.cells());
  for (std::size_t i = 0; i < sites.size(); ++i) {
    sites[i] = b(rng);
    if (sites[i]) occ.state[i] = pm::field::kOccupied;
  }
  const double d_max = 0.4;
  // The EDT itself: dense float cells (kBlocks4's quantisation is blocks_test.cpp's).
  const auto field = pm::field::GridField2D::build(occ, {d_max, pm::field::FieldLayout::kDense16});
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      const double expect =
          std::min(std::sqrt(bruteForceSquared(sites, g.width, g.height, x, y)) * g.resolution,
                   d_max);
      EXPECT_NEAR(field.cell(x, y).d, expect, 1e-6 * std::max(1.0, expect));
    }
  }
}

// The capped float transform the field's build uses: the double transform's values below
// the cap, the cap at and above it.
TEST(Edt, CappedFloatTransformIsTheExactOneBelowTheCap) {
  std::mt19937 rng(11);
  const int w = 53, h = 41;
  std::bernoulli_distribution b(0.01);
  std::vector<std::uint8_t> state(std::size_t(w) * h, pm::field::kFree), sites(state.size());
  for (std::size_t i = 0; i < state.size(); ++i) {
    sites[i] = b(rng);
    if (sites[i]) state[i] = pm::field::kOccupied;
  }
  const std::vector<double> exact = pm::field::squaredDistanceTransform2D(sites, w, h);
  for (const double cap : {5.0, 65.0, 1601.0}) {
    const std::vector<float> capped =
        pm::field::cappedSquaredDistanceTransform2D(state, pm::field::kOccupied, w, h, cap);
    ASSERT_EQ(capped.size(), exact.size());
    int below = 0;
    for (std::size_t i = 0; i < exact.size(); ++i) {
      if (exact[i] < cap) {
        ASSERT_EQ(double(capped[i]), exact[i]) << "cap " << cap << ", cell " << i;
        ++below;
      } else {
        ASSERT_EQ(double(capped[i]), cap) << "cap " << cap << ", cell " << i;
      }
    }
    EXPECT_GT(below, 0);
  }
  EXPECT_THROW(pm::field::cappedSquaredDistanceTransform2D(state, 2, w, h, 0.0),
               std::invalid_argument);
}

}  // namespace
