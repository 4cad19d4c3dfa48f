// Issue 26: the first cycle on a large map (GlobalParams::first_cycle_max_hypotheses). The
// hypotheses laid are the best K by the cost at the laid pose (against a brute force over
// every hypothesis the unscreened localiser lays), the same on any number of threads, and
// the robot is still localised right when only a sixth of them are laid. And the grid's
// positions from an occupancy grid (a row of blocks at a time, each block's nearest cell
// looked up first) are those of the plain choice over the list of every free cell, and
// the walk hands a mapped map's pages back.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <type_traits>
#include <utility>
#include <vector>

#include "pm/global/global_localizer.hpp"
#include "sim_drive.hpp"

namespace pm::global {
namespace {

using test::path;
using test::rooms;

// The grid positions x headings in the order the localiser lays them (row-major, then
// heading), as the unscreened first cycle reports them.
std::vector<Pose2D> allLaid() {
  GlobalParams p;
  p.first_cycle_max_hypotheses = 0;
  p.max_iterations_per_cycle = 1;
  GlobalLocalizer g(rooms().field, p);
  g.start(rooms().occ, {}, false);
  std::vector<Pose2D> out;
  const std::vector<Eigen::Vector2d> grid = gridPositions(rooms().occ, rooms().field, p);
  for (const Eigen::Vector2d& q : grid) {
    for (int k = 0; k < p.headings_without_compass; ++k) {
      out.push_back({q.x(), q.y(), wrapAngle(2.0 * kPi * k / p.headings_without_compass)});
    }
  }
  EXPECT_EQ(out.size(), g.gridSize() * static_cast<std::size_t>(p.headings_without_compass));
  return out;
}

PointCloud scanAt(std::size_t k, int points) {
  sim::ScanParams sp = test::scanParams(static_cast<std::uint32_t>(k));
  sp.beams = points;
  return sim::simulateScan(rooms().world, path()[k].truth, sp);
}

// Which of `all` each hypothesis of the first cycle was laid as: the first cycle's match
// moves it by at most one RPROP step (0.02 m, 0.01 rad) with max_iterations_per_cycle = 1,
// and the grid positions are 2 m apart, the headings 30 degrees.
std::vector<std::size_t> laidIndices(const GlobalCycle& c, const std::vector<Pose2D>& all) {
  std::vector<std::size_t> out;
  for (const HypothesisSnapshot& h : c.hypotheses) {
    for (std::size_t i = 0; i < all.size(); ++i) {
      if (std::hypot(h.pose.x - all[i].x, h.pose.y - all[i].y) < 0.05 &&
          std::abs(wrapAngle(h.pose.theta - all[i].theta)) < 0.02) {
        out.push_back(i);
      }
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

TEST(FirstCycleScreen, LaysTheBestKByTheCostAtTheLaidPose) {
  // A scan of exactly first_cycle_screen_points points: the screen uses all of them.
  GlobalParams p;
  const PointCloud scan = scanAt(700, p.first_cycle_screen_points);
  ASSERT_EQ(scan.cols(), p.first_cycle_screen_points);
  const std::vector<Pose2D> all = allLaid();
  // Brute force: every hypothesis' cost by the matcher's own evaluation (double sums;
  // the screen's are float, hence the tolerance below).
  match::PerfectMatcher m;
  std::vector<double> cost(all.size());
  for (std::size_t i = 0; i < all.size(); ++i) {
    cost[i] = m.evaluate(rooms().field, scan, all[i], false).cost;
  }
  const std::size_t k = 48;  // of 288
  const std::size_t exact_best = static_cast<std::size_t>(
      std::min_element(cost.begin(), cost.end()) - cost.begin());
  // On the map's field (resolution 0) the screen's costs are the matcher's, in float sums.
  // On the coarse field a lookup is off by at most sqrt(2) x res / sqrt(2) (the bilinear
  // field is at most sqrt(2)-Lipschitz) + half a 0.02 m byte step, and a point's cost
  // d^2 / (Lc^2 + d^2) moves by at most 9 / (8 sqrt(3) Lc) per metre: a hypothesis laid
  // ahead of one left out is worse by at most twice that over the points.
  for (double res : {0.0, 0.25}) {
    const double lc = match::MatchParams{}.lc_m;
    const double tol = res == 0.0 ? 1e-4
                                  : 2.0 * static_cast<double>(scan.cols()) * 9.0 /
                                        (8.0 * std::sqrt(3.0) * lc) * (res + 0.01);
    std::vector<std::size_t> one_thread;
    for (int threads : {1, 2}) {
      p.first_cycle_max_hypotheses = static_cast<int>(k);
      p.first_cycle_screen_resolution_m = res;
      p.first_cycle_region_keep = 0;  // the best K alone: the quota is the next test's
      p.threads = threads;
      p.max_iterations_per_cycle = 1;
      GlobalLocalizer g(rooms().field, p);
      g.start(rooms().occ, {}, false);
      const GlobalCycle c = g.addScan(0.0, scan);
      EXPECT_NE(c.note.find("48 of 288 laid"), std::string::npos) << c.note;
      const std::vector<std::size_t> laid = laidIndices(c, all);
      ASSERT_EQ(laid.size(), k) << c.note;
      std::vector<bool> is_laid(all.size(), false);
      for (std::size_t i : laid) is_laid[i] = true;
      double worst_laid = 0.0, best_left = INFINITY;
      for (std::size_t i = 0; i < all.size(); ++i) {
        if (is_laid[i]) worst_laid = std::max(worst_laid, cost[i]);
        else best_left = std::min(best_left, cost[i]);
      }
      EXPECT_LE(worst_laid, best_left + tol) << "res " << res << " threads " << threads;
      EXPECT_TRUE(is_laid[exact_best]) << "res " << res << " threads " << threads;
      if (threads == 1) one_thread = laid;
      EXPECT_EQ(laid, one_thread) << "res " << res << " threads " << threads;
    }
  }
}

// The quota per region: with one hypothesis overall and the best of every 4 m square, each
// square's laid hypothesis is within the coarse field's bound (as above) of the square's
// best by the matcher's own cost, and nothing else is laid.
TEST(FirstCycleScreen, EveryRegionKeepsItsBest) {
  GlobalParams p;
  const PointCloud scan = scanAt(1500, p.first_cycle_screen_points);
  const std::vector<Pose2D> all = allLaid();
  match::PerfectMatcher m;
  std::vector<double> cost(all.size());
  for (std::size_t i = 0; i < all.size(); ++i) {
    cost[i] = m.evaluate(rooms().field, scan, all[i], false).cost;
  }
  const double region = 4.0;
  const auto key = [&](const Pose2D& q) {
    return std::make_pair(std::floor(q.x / region), std::floor(q.y / region));
  };
  std::map<std::pair<double, double>, double> region_best;
  for (std::size_t i = 0; i < all.size(); ++i) {
    auto [it, fresh] = region_best.try_emplace(key(all[i]), cost[i]);
    if (!fresh) it->second = std::min(it->second, cost[i]);
  }
  p.first_cycle_max_hypotheses = 1;
  p.first_cycle_region_m = region;
  p.first_cycle_region_keep = 1;
  p.max_iterations_per_cycle = 1;  // laidIndices
  GlobalLocalizer g(rooms().field, p);
  g.start(rooms().occ, {}, false);
  const GlobalCycle c = g.addScan(0.0, scan);
  const std::vector<std::size_t> laid = laidIndices(c, all);
  // One per region; the overall best is one of them.
  ASSERT_EQ(laid.size(), region_best.size()) << c.note;
  const double tol = 2.0 * static_cast<double>(scan.cols()) * 9.0 /
                     (8.0 * std::sqrt(3.0) * match::MatchParams{}.lc_m) * (0.25 + 0.01);
  std::map<std::pair<double, double>, int> per_region;
  for (std::size_t i : laid) {
    ++per_region[key(all[i])];
    EXPECT_LE(cost[i], region_best[key(all[i])] + tol) << i;
  }
  for (const auto& [r, n] : per_region) EXPECT_EQ(n, 1) << r.first << " " << r.second;
}

TEST(FirstCycleScreen, OffOrAboveTheCountLaysEveryHypothesisAsBefore) {
  const PointCloud scan = scanAt(0, 181);
  for (int k : {0, 288, 1000}) {
    GlobalParams p;
    p.first_cycle_max_hypotheses = k;
    GlobalLocalizer g(rooms().field, p);
    g.start(rooms().occ, {}, false);
    const GlobalCycle c = g.addScan(0.0, scan);
    EXPECT_EQ(c.live + c.merged + c.killed, 288u) << k;
    EXPECT_EQ(c.note.find("screened"), std::string::npos) << c.note;
  }
}

// A sixth of the hypotheses laid: the robot of the dataset-like drive is still localised
// right, from the same three starts as the unscreened tests in global_sim_test.cpp.
TEST(FirstCycleScreen, ASixthOfTheHypothesesStillChoosesTheTruePose) {
  for (std::size_t from : {0u, 700u, 1500u}) {
    GlobalParams p;
    p.first_cycle_max_hypotheses = 48;
    GlobalLocalizer g(rooms().field, p);
    const auto& d = path();
    g.addOdometry(d[from].t, d[from].odometry);
    g.start(rooms().occ, {}, false);
    std::optional<GlobalDecision> decision;
    Pose2D truth;
    for (std::size_t k = from; k < d.size() && d[k].t - d[from].t <= 30.0 && !decision; ++k) {
      g.addOdometry(d[k].t, d[k].odometry);
      const GlobalCycle c = g.addScan(
          d[k].t, sim::simulateScan(rooms().world, d[k].truth,
                                    test::scanParams(static_cast<std::uint32_t>(k))));
      if (k == from) {
        EXPECT_EQ(c.live + c.merged + c.killed, 48u) << c.note;
      }
      decision = c.decision;
      truth = d[k].truth;
    }
    ASSERT_TRUE(decision) << "start " << from;
    EXPECT_LT(test::positionError(decision->pose, truth), 0.1) << from;
    EXPECT_LT(test::headingErrorDeg(decision->pose, truth), 2.0) << from;
  }
}

TEST(GridPositions, FromTheGridTheSameAsFromTheListOfEveryFreeCell) {
  const field::OccupancyGrid2D& occ = rooms().occ;
  const field::GridGeometry2D& g = occ.geometry;
  std::vector<Eigen::Vector2d> free_cells;
  for (int iy = 0; iy < g.height; ++iy) {
    for (int ix = 0; ix < g.width; ++ix) {
      if (occ.state[g.index(ix, iy)] == field::kFree) {
        free_cells.emplace_back(g.cellCenterX(ix), g.cellCenterY(iy));
      }
    }
  }
  // Clearances that many blocks' nearest cells lack (walls, the rooms' doors), spacings
  // that are and are not multiples of the cells, and a prior region.
  for (double spacing : {0.25, 0.5, 1.0, 2.0, 3.3}) {
    for (double clearance : {0.0, 0.2, 0.6}) {
      for (bool prior : {false, true}) {
        GlobalParams p;
        p.grid_spacing_m = spacing;
        p.min_clearance_m = clearance;
        if (prior) {
          p.prior_x_min_m = 1.0;
          p.prior_x_max_m = 7.5;
          p.prior_y_min_m = 0.5;
          p.prior_y_max_m = 6.0;
        }
        const auto a = gridPositions(occ, rooms().field, p);
        const auto b = gridPositions(free_cells, rooms().field, p);
        ASSERT_EQ(a.size(), b.size()) << spacing << " " << clearance << " " << prior;
        EXPECT_FALSE(a.empty());
        for (std::size_t i = 0; i < a.size(); ++i) {
          EXPECT_EQ(a[i], b[i]) << spacing << " " << clearance << " " << prior << " #" << i;
        }
      }
    }
  }
}

// The map's pages, when they are a mapped file's, go back once start() has walked them
// (DistanceField::releaseResident, CellStates::releaseResident): here the rooms map's
// blocks and states are views with a hook that counts what is handed back.
TEST(GridPositions, StartHandsTheWalkedPagesOfTheFieldAndTheOccupancyBack) {
  const field::GridField2D blocks =
      field::GridField2D::build(rooms().occ, {2.0, field::FieldLayout::kBlocks4});
  auto released = std::make_shared<std::map<const void*, std::size_t>>();
  const auto hook = [released](const void* p, std::size_t n) { (*released)[p] += n; };
  const auto view = [&](const auto& buffer) {
    using T = std::remove_cv_t<std::remove_reference_t<decltype(buffer[0])>>;
    return field::CellBuffer<T>(nullptr, buffer.data(), buffer.size(), hook);
  };
  field::FieldBlocks fb;
  fb.blocks_x = blocks.blocks().blocks_x;
  fb.blocks_y = blocks.blocks().blocks_y;
  fb.index = view(blocks.blocks().index);
  fb.cells = view(blocks.blocks().cells);
  const field::GridField2D mapped =
      field::GridField2D::fromBlocks(blocks.geometry(), blocks.dMax(), fb);
  field::OccupancyGrid2D occ;
  occ.geometry = rooms().occ.geometry;
  occ.state = field::CellStates(view(rooms().occ.state));
  GlobalLocalizer g(mapped, GlobalParams{});
  g.start(occ, {}, false);
  EXPECT_GT(g.gridSize(), 0u);
  EXPECT_EQ(g.gridSize(), gridPositions(rooms().occ, rooms().field, GlobalParams{}).size());
  EXPECT_GE((*released)[blocks.blocks().cells.data()],
            blocks.blocks().cells.size() * sizeof(field::QuantCell));
  EXPECT_GE((*released)[blocks.blocks().index.data()],
            blocks.blocks().index.size() * sizeof(std::uint32_t));
  EXPECT_GE((*released)[rooms().occ.state.data()], rooms().occ.state.size());
  EXPECT_TRUE(occ.state.isView());  // read, never copied
}

}  // namespace
}  // namespace pm::global
