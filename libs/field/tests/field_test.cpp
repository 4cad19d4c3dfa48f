// Lookup rules of the 2D field: bilinear interpolation, outside-the-grid behaviour,
// Sobel gradients in metres per metre (METHOD §1).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "pm/field/grid2d.hpp"
#include "pm/sim/world.hpp"

namespace {
using pm::field::FieldCell;
using pm::field::GridField2D;
using pm::field::GridGeometry2D;
using pm::field::Sample;

GridField2D randomField(std::mt19937& rng, GridGeometry2D g,
                        pm::field::FieldLayout layout = pm::field::FieldLayout::kDense16) {
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<FieldCell> cells(g.cells());
  for (auto& c : cells) c = {u(rng), u(rng) - 0.5f, u(rng) - 0.5f, 0.0f};
  return GridField2D(g, 2.0f, std::move(cells), layout);
}

class FieldLayouts : public ::testing::TestWithParam<pm::field::FieldLayout> {};
INSTANTIATE_TEST_SUITE_P(Field, FieldLayouts,
                         ::testing::Values(pm::field::FieldLayout::kDense16,
                                           pm::field::FieldLayout::kBlocks4));

// Both layouts: the lookup is the bilinear formula over the cells as cell() gives them
// (kBlocks4's dequantised values). 40 x 35 cells span two blocks on each axis.
TEST_P(FieldLayouts, BilinearLookupMatchesTheFormulaAtRandomPoints) {
  std::mt19937 rng(3);
  const GridGeometry2D g{40, 35, 0.1, -0.3, 0.7};
  const GridField2D f = randomField(rng, g, GetParam());
  std::uniform_real_distribution<double> ux(g.cellCenterX(0), g.cellCenterX(g.width - 1));
  std::uniform_real_distribution<double> uy(g.cellCenterY(0), g.cellCenterY(g.height - 1));
  for (int k = 0; k < 1000; ++k) {
    const double x = ux(rng), y = uy(rng);
    Sample s;
    ASSERT_TRUE(f.sampleAt(static_cast<float>(x), static_cast<float>(y), &s));
    const double fx = (x - g.origin_x) / g.resolution - 0.5;
    const double fy = (y - g.origin_y) / g.resolution - 0.5;
    const int x0 = std::min(static_cast<int>(std::floor(fx)), g.width - 2);
    const int y0 = std::min(static_cast<int>(std::floor(fy)), g.height - 2);
    const double ax = fx - x0, ay = fy - y0;
    auto bil = [&](auto get) {
      return (1 - ax) * (1 - ay) * get(f.cell(x0, y0)) + ax * (1 - ay) * get(f.cell(x0 + 1, y0)) +
             (1 - ax) * ay * get(f.cell(x0, y0 + 1)) + ax * ay * get(f.cell(x0 + 1, y0 + 1));
    };
    EXPECT_NEAR(s.d, bil([](const FieldCell& c) { return c.d; }), 1e-5);
    EXPECT_NEAR(s.gx, bil([](const FieldCell& c) { return c.gx; }), 1e-5);
    EXPECT_NEAR(s.gy, bil([](const FieldCell& c) { return c.gy; }), 1e-5);
  }
}

TEST(Field, ExactAtCellCentres) {
  std::mt19937 rng(4);
  const GridGeometry2D g{9, 7, 0.05, 1.0, -2.0};
  const GridField2D f = randomField(rng, g);
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      Sample s;
      ASSERT_TRUE(f.sampleAt(static_cast<float>(g.cellCenterX(x)),
                             static_cast<float>(g.cellCenterY(y)), &s));
      EXPECT_NEAR(s.d, f.cell(x, y).d, 1e-5);
    }
  }
}

TEST(Field, OutsideTheGridIsDMaxWithZeroGradient) {
  std::mt19937 rng(5);
  const GridGeometry2D g{10, 10, 0.1, 0.0, 0.0};
  const GridField2D f = randomField(rng, g);
  Eigen::Matrix3Xf pts(3, 5);
  pts << -0.01f, 1.01f, 0.5f, 0.5f, 1e9f,  //
      0.5f, 0.5f, -0.2f, 1.5f, 0.5f,       //
      0, 0, 0, 0, 0;
  std::vector<Sample> out(5);
  std::size_t inside = 99;
  f.sample(pts, out.data(), &inside);
  EXPECT_EQ(inside, 0u);
  for (const Sample& s : out) {
    EXPECT_EQ(s.d, f.dMax());
    EXPECT_EQ(s.gx, 0.0f);
    EXPECT_EQ(s.gy, 0.0f);
  }
  // Between the border cell centre and the boundary the border value holds.
  Sample s;
  EXPECT_TRUE(f.sampleAt(0.01f, 0.01f, &s));
  EXPECT_NEAR(s.d, f.cell(0, 0).d, 1e-6);
}

TEST(Field, NaNPointIsOutside) {
  std::mt19937 rng(6);
  const GridField2D f = randomField(rng, {4, 4, 0.1, 0.0, 0.0});
  Sample s;
  EXPECT_FALSE(f.sampleAt(NAN, 0.1f, &s));
  EXPECT_EQ(s.d, f.dMax());
}

TEST(Field, ZeroSizeFieldAnswersDMaxEverywhere) {
  const GridField2D f(GridGeometry2D{0, 0, 0.05, 0.0, 0.0}, 1.5f, {});
  Eigen::Matrix3Xf pts = Eigen::Matrix3Xf::Zero(3, 3);
  std::vector<Sample> out(3);
  std::size_t inside = 9;
  f.sample(pts, out.data(), &inside);
  EXPECT_EQ(inside, 0u);
  for (const Sample& s : out) EXPECT_EQ(s.d, 1.5f);
}

TEST(Field, SobelGradientIsUnitSlopeBesideAStraightWall) {
  // D = |x - x_wall| grows by exactly one metre per metre away from a wall.
  pm::sim::World w;
  w.walls.push_back({{2.0, -5.0}, {2.0, 5.0}});
  const auto occ = pm::sim::rasterize(w, 0.05, 1.5);
  const GridField2D f = GridField2D::build(occ, {3.0});
  for (double x : {0.9, 1.3, 1.7, 2.3, 2.8, 3.2}) {
    Sample s;
    ASSERT_TRUE(f.sampleAt(static_cast<float>(x), 0.3f, &s));
    EXPECT_NEAR(s.gx, x < 2.0 ? -1.0 : 1.0, 1e-4) << "x=" << x;
    EXPECT_NEAR(s.gy, 0.0, 1e-4);
    EXPECT_NEAR(s.d, std::abs(x - 2.0), 0.026);  // rasterisation: within half a cell
  }
}

TEST(Field, GradientAgreesWithNumericSlopeOfDAroundAPost) {
  // A single occupied cell: D is radial and smooth away from it.
  const GridGeometry2D g{200, 200, 0.02, -2.0, -2.0};
  pm::field::OccupancyGrid2D occ(g, pm::field::kFree);
  occ.state[g.index(100, 100)] = pm::field::kOccupied;
  const GridField2D f = GridField2D::build(occ, {5.0});
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> ang(-pm::kPi, pm::kPi), rad(0.4, 1.5);
  const double cx = g.cellCenterX(100), cy = g.cellCenterY(100);
  for (int k = 0; k < 200; ++k) {
    const double a = ang(rng), r = rad(rng);
    const float x = static_cast<float>(cx + r * std::cos(a));
    const float y = static_cast<float>(cy + r * std::sin(a));
    Sample s, sxp, sxm, syp, sym;
    const float h = 0.05f;
    ASSERT_TRUE(f.sampleAt(x, y, &s));
    f.sampleAt(x + h, y, &sxp);
    f.sampleAt(x - h, y, &sxm);
    f.sampleAt(x, y + h, &syp);
    f.sampleAt(x, y - h, &sym);
    EXPECT_NEAR(s.gx, (sxp.d - sxm.d) / (2 * h), 0.03);
    EXPECT_NEAR(s.gy, (syp.d - sym.d) / (2 * h), 0.03);
    EXPECT_NEAR(std::hypot(s.gx, s.gy), 1.0, 0.03);
  }
}

}  // namespace
