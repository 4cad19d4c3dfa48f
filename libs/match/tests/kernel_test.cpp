// Oracle: the AVX2 field lookups and cost sums against the scalar reference
// (docs/performance.md "Kernels"), on the 2D grid (dense 16-byte cells and sparse
// quantised blocks) and the tilting laser's 3D grid, for
// clouds of 1..1000 points (odd counts exercise the 8-lane tails) with points outside the
// map, on its outer boundary, on the border cell centres and between them and the
// boundary. Both paths do the same float operations in the same order, so per point they
// agree exactly; the sums differ only in the order of the double additions, hence the
// 1e-6 (relative to the sum of the terms' magnitudes) asked of the vector path.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "pm/field/grid3d.hpp"
#include "pm/match/perfect_match.hpp"
#include "pm/sim/world.hpp"

namespace {
using pm::field::Kernel;

const pm::field::GridField2D& field2D() {
  static const auto f = pm::field::GridField2D::build(
      pm::sim::rasterize(pm::sim::roomsWorld(), 0.05, 0.5), {2.0, pm::field::FieldLayout::kDense16});
  return f;
}

// The same map in sparse quantised blocks (neither side a whole number of blocks, so
// lookups cross block edges and read the padded last blocks' neighbours).
const pm::field::GridField2D& blocks2D() {
  static const auto f = field2D().withLayout(pm::field::FieldLayout::kBlocks4);
  return f;
}

// A 6 x 4 x 0.6 m box of walls with a pillar and a shelf, at 0.05 m.
const pm::field::GridField3D& field3D() {
  static const pm::field::GridField3D f = [] {
    pm::field::OccupiedVoxels3D o;
    o.geometry = {120, 80, 12, 0.05, -1.0, 2.0, 0.2};
    const auto& g = o.geometry;
    for (int z = 0; z < g.depth; ++z) {
      for (int y = 0; y < g.height; ++y) {
        for (int x = 0; x < g.width; ++x) {
          const bool wall = x == 2 || y == 3 || x == g.width - 4 || y == g.height - 2;
          const bool pillar = x >= 50 && x < 54 && y >= 30 && y < 36;
          const bool shelf = z == 6 && x >= 80 && x < 100 && y >= 10 && y < 20;
          if (wall || pillar || shelf) o.add(x, y, z);
        }
      }
    }
    return pm::field::GridField3D::build(o, {1.0});
  }();
  return f;
}

// The vehicle-frame cloud: random points spread 1.5x beyond the field, plus points on the
// special lines of the grid, as the pose (0, 0, 0) maps them.
pm::PointCloud cloud(std::mt19937& rng, int n, double x0, double y0, double x1, double y1,
                     double res, double z0, double z1) {
  std::uniform_real_distribution<double> ux(x0 - 0.25 * (x1 - x0), x1 + 0.25 * (x1 - x0));
  std::uniform_real_distribution<double> uy(y0 - 0.25 * (y1 - y0), y1 + 0.25 * (y1 - y0));
  std::uniform_real_distribution<double> uz(z0 - 0.2, z1 + 0.2);
  std::uniform_int_distribution<int> kind(0, 5);
  pm::PointCloud p(3, n);
  for (int i = 0; i < n; ++i) {
    double x = ux(rng), y = uy(rng);
    switch (kind(rng)) {
      case 0: x = x0; break;              // on the outer boundary: inside
      case 1: x = x1; break;              // on the far boundary: outside
      case 2: y = y0 + 0.5 * res; break;  // on the border cell centres
      case 3: y = y1 - 0.2 * res; break;  // between them and the boundary: held
      default: break;
    }
    p.col(i) << static_cast<float>(x), static_cast<float>(y), static_cast<float>(uz(rng));
  }
  return p;
}

void expectSame(const pm::match::CostAndGradient& s, const pm::match::CostAndGradient& v,
                double scale, const std::string& what) {
  EXPECT_EQ(s.inside, v.inside) << what;
  EXPECT_EQ(s.inliers, v.inliers) << what;
  EXPECT_NEAR(s.cost, v.cost, 1e-6 * scale) << what;
  for (int j = 0; j < 3; ++j) EXPECT_NEAR(s.gradient[j], v.gradient[j], 1e-6 * scale) << what;
}

void compareOn(const pm::field::DistanceField& field, double x0, double y0, double x1,
               double y1, double z0, double z1, unsigned seed) {
  const bool have_avx2 = pm::field::resolveKernel(Kernel::kAvx2) == Kernel::kAvx2;
  std::printf("vector kernel on this CPU: %s\n",
              pm::field::toString(pm::field::resolveKernel(Kernel::kAvx2)));
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> count(1, 1000);
  std::vector<int> counts = {1, 3, 7, 8, 9, 15, 16, 17, 180, 361, 765, 999, 1000};
  for (int k = 0; k < 40; ++k) counts.push_back(count(rng) | 1);  // odd: a lane tail
  pm::match::PerfectMatcher scalar, vector;
  scalar.setKernel(Kernel::kScalar);
  vector.setKernel(Kernel::kAvx2);
  std::size_t outside = 0, total = 0;
  for (int n : counts) {
    const pm::PointCloud pts = cloud(rng, n, x0, y0, x1, y1, field.resolution(), z0, z1);
    // Identity pose: the special points stay on their lines; a random one elsewhere.
    for (const pm::Pose2D& pose : {pm::Pose2D{0, 0, 0}, pm::Pose2D{0.13, -0.07, 0.021}}) {
      const std::string what = "n = " + std::to_string(n);
      const auto s = scalar.evaluate(field, pts, pose);
      const auto v = vector.evaluate(field, pts, pose);
      // Each term of a sum is at most ~1 (cost) or ~range (theta) in magnitude.
      const double scale = n * std::max(1.0, std::hypot(x1 - x0, y1 - y0));
      expectSame(s, v, scale, what);
      const auto sc = scalar.evaluate(field, pts, pose, false);
      const auto vc = vector.evaluate(field, pts, pose, false);
      expectSame(sc, vc, scale, what + " (cost only)");
      outside += static_cast<std::size_t>(n) - s.inside;
      total += static_cast<std::size_t>(n);
    }
    // Per point, the batch lookups themselves.
    std::vector<float> x(n), y(n), z(n), ds(n), gxs(n), gys(n), dv(n), gxv(n), gyv(n);
    const Eigen::Vector2d o = field.localOrigin();
    for (int i = 0; i < n; ++i) {
      x[i] = static_cast<float>(pts(0, i) - o.x());
      y[i] = static_cast<float>(pts(1, i) - o.y());
      z[i] = pts(2, i);
    }
    const std::size_t ins = field.sampleLocalBatch(
        {x.data(), y.data(), z.data(), std::size_t(n), ds.data(), gxs.data(), gys.data()},
        Kernel::kScalar);
    const std::size_t inv = field.sampleLocalBatch(
        {x.data(), y.data(), z.data(), std::size_t(n), dv.data(), gxv.data(), gyv.data()},
        Kernel::kAvx2);
    EXPECT_EQ(ins, inv);
    for (int i = 0; i < n; ++i) {
      EXPECT_NEAR(ds[i], dv[i], 1e-6) << "point " << i << " of " << n;
      EXPECT_NEAR(gxs[i], gxv[i], 1e-6) << "point " << i << " of " << n;
      EXPECT_NEAR(gys[i], gyv[i], 1e-6) << "point " << i << " of " << n;
    }
  }
  // The clouds must really test both sides of the boundary.
  EXPECT_GT(outside, total / 10);
  EXPECT_LT(outside, total * 9 / 10);
  if (!have_avx2) std::printf("no AVX2 here: both sides ran the scalar path\n");
}

TEST(MatchKernels, Avx2AgreesWithScalarOn2DField) {
  const auto& f = field2D();
  const auto& g = f.geometry();
  // Vehicle frame = world frame at the identity pose.
  compareOn(f, g.origin_x, g.origin_y, g.origin_x + g.width * g.resolution,
            g.origin_y + g.height * g.resolution, 0.0, 0.0, 21);
}

TEST(MatchKernels, Avx2AgreesWithScalarOn2DBlocksField) {
  const auto& f = blocks2D();
  ASSERT_EQ(f.layout(), pm::field::FieldLayout::kBlocks4);
  ASSERT_GT(f.blocks().blockCount(), 2u);
  const auto& g = f.geometry();
  compareOn(f, g.origin_x, g.origin_y, g.origin_x + g.width * g.resolution,
            g.origin_y + g.height * g.resolution, 0.0, 0.0, 24);
}

TEST(MatchKernels, Avx2AgreesWithScalarOn3DField) {
  const auto& f = field3D();
  const auto& g = f.geometry();
  compareOn(f, g.origin_x, g.origin_y, g.origin_x + g.width * g.resolution,
            g.origin_y + g.height * g.resolution, g.origin_z, g.zTop(), 22);
}

TEST(MatchKernels, WholeMatchesAgree) {
  // Through RPROP: the same pose, cost and iterations from either kernel (odd trials on
  // the blocks layout).
  const pm::sim::World world = pm::sim::roomsWorld();
  pm::match::PerfectMatcher scalar, vector;
  scalar.setKernel(Kernel::kScalar);
  vector.setKernel(Kernel::kAvx2);
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> off(-0.2, 0.2);
  for (int trial = 0; trial < 20; ++trial) {
    const pm::Pose2D truth{2.0 + 0.4 * trial, 3.0, 0.1 * trial};
    pm::sim::ScanParams sp;
    sp.beams = 181 + 2 * trial * 29;  // 181..1283, odd
    const pm::PointCloud pts = pm::sim::simulateScan(world, truth, sp);
    const pm::Pose2D start{truth.x + off(rng), truth.y + off(rng), truth.theta + 0.5 * off(rng)};
    const auto& field = trial % 2 ? blocks2D() : field2D();
    const auto a = scalar.match(field, pts, start);
    const auto b = vector.match(field, pts, start);
    EXPECT_EQ(a.iterations, b.iterations) << "trial " << trial;
    EXPECT_NEAR(a.pose.x, b.pose.x, 1e-6) << "trial " << trial;
    EXPECT_NEAR(a.pose.y, b.pose.y, 1e-6) << "trial " << trial;
    EXPECT_NEAR(a.pose.theta, b.pose.theta, 1e-6) << "trial " << trial;
    EXPECT_NEAR(a.cost, b.cost, 1e-6 * pts.cols()) << "trial " << trial;
  }
}

}  // namespace
