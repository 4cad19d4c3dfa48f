// Issue 26: the first cycle on a large map (GlobalParams::first_cycle_max_hypotheses). The
// hypotheses laid are the best K by the cost at the laid pose (against a brute force over
// every hypothesis the unscreened localiser lays), the same on any number of threads, and
// the robot is still localised right when only a sixth of them are laid.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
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

TEST(FirstCycleScreen, LaysTheBestKByTheCostAtTheLaidPose) {
  // A scan of exactly first_cycle_screen_points points: the screen uses all of them.
  GlobalParams p;
  const PointCloud scan = scanAt(700, p.first_cycle_screen_points);
  ASSERT_EQ(scan.cols(), p.first_cycle_screen_points);
  const std::vector<Pose2D> all = allLaid();
  // Brute force: every hypothesis' cost with a matcher of its own, the K lowest (ties to
  // the earlier), in laying order.
  match::PerfectMatcher m;
  std::vector<double> cost(all.size());
  for (std::size_t i = 0; i < all.size(); ++i) {
    cost[i] = m.evaluate(rooms().field, scan, all[i], false).cost;
  }
  const std::size_t k = 48;  // of 288
  std::vector<std::size_t> order(all.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return static_cast<float>(cost[a]) < static_cast<float>(cost[b]);
  });
  order.resize(k);
  std::sort(order.begin(), order.end());

  for (int threads : {1, 2}) {
    p.first_cycle_max_hypotheses = static_cast<int>(k);
    p.threads = threads;
    p.max_iterations_per_cycle = 1;
    GlobalLocalizer g(rooms().field, p);
    g.start(rooms().occ, {}, false);
    // Laid poses, in laying order: the hypotheses' ids count from 1 in that order, and the
    // first cycle's match moves each by at most one RPROP step (0.02 m, 0.01 rad).
    const GlobalCycle c = g.addScan(0.0, scan);
    std::vector<HypothesisSnapshot> s = c.hypotheses;
    std::sort(s.begin(), s.end(), [](const auto& a, const auto& b) { return a.id < b.id; });
    s.erase(std::unique(s.begin(), s.end(),
                        [](const auto& a, const auto& b) { return a.id == b.id; }),
            s.end());
    ASSERT_EQ(s.size(), k) << c.note;
    EXPECT_NE(c.note.find("the best 48 of 288"), std::string::npos) << c.note;
    for (std::size_t i = 0; i < k; ++i) {
      const Pose2D& want = all[order[i]];
      EXPECT_NEAR(s[i].pose.x, want.x, 0.021) << "threads " << threads << " #" << i;
      EXPECT_NEAR(s[i].pose.y, want.y, 0.021) << "threads " << threads << " #" << i;
      EXPECT_NEAR(wrapAngle(s[i].pose.theta - want.theta), 0.0, 0.011) << i;
    }
  }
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

}  // namespace
}  // namespace pm::global
