// The kBlocks4 layout against the dense 16-byte cells it quantises (blocks of 32 x 32
// cells that overlap by one, FieldBlocks): every cell within
// half a quantisation step, lookups within the steps, far space in the one shared
// constant block, the block count against a brute-force count, bad blocks refused.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>
#include <stdexcept>

#include "pm/field/grid2d.hpp"
#include "pm/sim/world.hpp"

namespace {
using pm::field::FieldBlocks;
using pm::field::FieldCell;
using pm::field::FieldLayout;
using pm::field::GridField2D;
using pm::field::GridGeometry2D;
using pm::field::Sample;

constexpr float kDMax = 2.0f;
// Half a step of each quantised channel (grid2d.hpp: QuantCell).
constexpr double kHalfD = 0.5 * kDMax / 65535.0;
constexpr double kHalfG = 0.5 / 127.0;

// The rooms world at 0.05 m: its grid is not a whole number of blocks on either axis.
const pm::field::OccupancyGrid2D& rooms() {
  static const auto occ = pm::sim::rasterize(pm::sim::roomsWorld(), 0.05, 0.5);
  return occ;
}

TEST(FieldBlocks, EveryCellIsTheDenseCellWithinHalfAStep) {
  const GridField2D dense = GridField2D::build(rooms(), {kDMax, FieldLayout::kDense16});
  const GridField2D blocks = GridField2D::build(rooms(), {kDMax, FieldLayout::kBlocks4});
  ASSERT_EQ(blocks.layout(), FieldLayout::kBlocks4);
  const GridGeometry2D& g = dense.geometry();
  ASSERT_NE(g.width % FieldBlocks::kStride, 1);
  ASSERT_NE(g.height % FieldBlocks::kStride, 1);
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      const FieldCell a = dense.cell(x, y), b = blocks.cell(x, y);
      ASSERT_NEAR(b.d, a.d, kHalfD * 1.0001) << x << ", " << y;
      ASSERT_NEAR(b.gx, a.gx, kHalfG * 1.0001) << x << ", " << y;
      ASSERT_NEAR(b.gy, a.gy, kHalfG * 1.0001) << x << ", " << y;
    }
  }
  // Converting the dense field gives the very blocks the build made.
  const GridField2D converted = dense.withLayout(FieldLayout::kBlocks4);
  ASSERT_EQ(converted.blocks().blockCount(), blocks.blocks().blockCount());
  for (std::size_t i = 0; i < g.cells(); ++i) ASSERT_EQ(converted.cellAt(i).d, blocks.cellAt(i).d);
}

TEST(FieldBlocks, LookupsAreTheDenseLookupsWithinTheSteps) {
  const GridField2D dense = GridField2D::build(rooms(), {kDMax, FieldLayout::kDense16});
  const GridField2D blocks = dense.withLayout(FieldLayout::kBlocks4);
  const GridGeometry2D& g = dense.geometry();
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> ux(g.origin_x - 1.0, g.origin_x + g.width * g.resolution + 1);
  std::uniform_real_distribution<double> uy(g.origin_y - 1.0, g.origin_y + g.height * g.resolution + 1);
  int inside = 0;
  for (int k = 0; k < 20000; ++k) {
    const float x = static_cast<float>(ux(rng)), y = static_cast<float>(uy(rng));
    Sample a, b;
    const bool in_a = dense.sampleAt(x, y, &a), in_b = blocks.sampleAt(x, y, &b);
    ASSERT_EQ(in_a, in_b);
    inside += in_a;
    // A bilinear mix of cells each within half a step (plus float rounding).
    EXPECT_NEAR(b.d, a.d, kHalfD + 2e-6) << x << ", " << y;
    EXPECT_NEAR(b.gx, a.gx, kHalfG + 1e-6) << x << ", " << y;
    EXPECT_NEAR(b.gy, a.gy, kHalfG + 1e-6) << x << ", " << y;
  }
  EXPECT_GT(inside, 10000);
}

TEST(FieldBlocks, FarSpaceIsTheSharedConstantBlock) {
  // 64 x 40 m with one 10 m wall: only blocks within d_max of it hold anything.
  const GridGeometry2D g{1280, 800, 0.05, 0.0, 0.0};
  pm::field::OccupancyGrid2D occ(g, pm::field::kFree);
  for (int x = 200; x < 400; ++x) occ.state[g.index(x, 300)] = pm::field::kOccupied;
  const GridField2D dense = GridField2D::build(occ, {kDMax, FieldLayout::kDense16});
  const GridField2D f = dense.withLayout(FieldLayout::kBlocks4);
  // Brute force: the blocks storing a cell that is not (d_max, 0, 0) once quantised; a
  // block stores [31 b, 31 b + 32) on each axis, so a cell on a multiple of 31 is in two.
  std::set<std::pair<int, int>> needed;
  auto owners = [](int v) {
    std::vector<int> b{v / 31};
    if (v % 31 == 0 && v > 0) b.push_back(v / 31 - 1);
    return b;
  };
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      const pm::field::QuantCell q = pm::field::quantise(dense.cell(x, y), kDMax);
      if (q.d == 65535 && q.gx == 0 && q.gy == 0) continue;
      for (int bx : owners(x)) {
        for (int by : owners(y)) needed.insert({bx, by});
      }
    }
  }
  EXPECT_EQ(f.blocks().blockCount(), needed.size() + 1);  // + the constant block
  for (int by = 0; by < f.blocks().blocks_y; ++by) {
    for (int bx = 0; bx < f.blocks().blocks_x; ++bx) {
      const std::uint32_t id = f.blocks().index[std::size_t(by) * f.blocks().blocks_x + bx];
      EXPECT_EQ(id != 0, needed.count({bx, by}) == 1) << bx << ", " << by;
    }
  }
  EXPECT_LT(f.memoryBytes() * 40, dense.memoryBytes());
  Sample s;
  ASSERT_TRUE(f.sampleAt(50.0f, 30.0f, &s));  // far from the wall: the constant block
  EXPECT_EQ(s.d, kDMax);
  EXPECT_EQ(s.gx, 0.0f);
}

TEST(FieldBlocks, BackToDenseHoldsTheQuantisedValues) {
  const GridField2D blocks = GridField2D::build(rooms(), {kDMax, FieldLayout::kBlocks4});
  const GridField2D dense = blocks.withLayout(FieldLayout::kDense16);
  ASSERT_EQ(dense.layout(), FieldLayout::kDense16);
  for (std::size_t i = 0; i < dense.geometry().cells(); ++i) {
    ASSERT_EQ(dense.cellAt(i).d, blocks.cellAt(i).d);
    ASSERT_EQ(dense.cellAt(i).gy, blocks.cellAt(i).gy);
  }
}

TEST(FieldBlocks, BadBlocksAreRefused) {
  const GridField2D f = GridField2D::build(rooms(), {kDMax, FieldLayout::kBlocks4});
  const GridGeometry2D g = f.geometry();
  FieldBlocks bad_index = f.blocks();
  std::vector<std::uint32_t> index(bad_index.index.begin(), bad_index.index.end());
  index[3] = static_cast<std::uint32_t>(bad_index.blockCount());
  bad_index.index = pm::field::CellBuffer<std::uint32_t>(std::move(index));
  EXPECT_THROW(GridField2D::fromBlocks(g, kDMax, bad_index), std::invalid_argument);
  FieldBlocks bad_zero = f.blocks();
  std::vector<pm::field::QuantCell> cells(bad_zero.cells.begin(), bad_zero.cells.end());
  cells[5].d = 7;
  bad_zero.cells = pm::field::CellBuffer<pm::field::QuantCell>(std::move(cells));
  EXPECT_THROW(GridField2D::fromBlocks(g, kDMax, bad_zero), std::invalid_argument);
  GridGeometry2D wider = g;
  wider.width += FieldBlocks::kStride;
  EXPECT_THROW(GridField2D::fromBlocks(wider, kDMax, f.blocks()), std::invalid_argument);
}

TEST(FieldBlocks, LayoutNamesParse) {
  FieldLayout l = FieldLayout::kDense16;
  EXPECT_TRUE(pm::field::parseFieldLayout("blocks4", &l));
  EXPECT_EQ(l, FieldLayout::kBlocks4);
  EXPECT_TRUE(pm::field::parseFieldLayout("dense16", &l));
  EXPECT_EQ(l, FieldLayout::kDense16);
  EXPECT_FALSE(pm::field::parseFieldLayout("blocks", &l));
  EXPECT_STREQ(pm::field::toString(FieldLayout::kBlocks4), "blocks4");
}

}  // namespace
