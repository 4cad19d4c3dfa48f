// Initial Position Computation on the simulator: a robot driving a loop through the rooms
// world (asymmetric, so the truth is the only answer), with a simulated compass or none,
// and the bad inputs of the issue. The Localizer's LOST/recovery: libs/localize/tests.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "pm/global/global_localizer.hpp"
#include "pm/sim/world.hpp"
#include "sim_drive.hpp"

namespace pm::global {
namespace {

using test::Compass;
using test::headingErrorDeg;
using test::path;
using test::positionError;
using test::rooms;

struct GlobalRun {
  std::optional<GlobalDecision> decision;
  double t_decision = 0.0;  // since the start
  Pose2D truth;             // at the decision
  std::string notes;
  std::vector<GlobalCycle> cycles;
};

GlobalRun runGlobal(std::size_t from, const GlobalParams& gp, bool use_compass,
                    std::optional<double> compass_bias, double max_s = 60.0) {
  GlobalLocalizer g(rooms().field, gp);
  Compass compass{compass_bias};
  GlobalRun run;
  const auto& p = path();
  g.addOdometry(p[from].t, p[from].odometry);
  g.start(rooms().occ, {}, use_compass);
  for (std::size_t k = from; k < p.size() && p[k].t - p[from].t <= max_s; ++k) {
    g.addOdometry(p[k].t, p[k].odometry);
    if (const auto c = compass.read(p[k].truth)) g.addCompass(p[k].t, *c);
    GlobalCycle c =
        g.addScan(p[k].t, sim::simulateScan(rooms().world, p[k].truth,
                                            test::scanParams(static_cast<std::uint32_t>(k))));
    if (!c.note.empty()) run.notes += c.note + "\n";
    if (c.decision) {
      run.decision = c.decision;
      run.t_decision = p[k].t - p[from].t;
      run.truth = p[k].truth;
      run.cycles.push_back(std::move(c));
      break;
    }
    run.cycles.push_back(std::move(c));
  }
  return run;
}

// Thousands at the start without a compass: a pose and a few numbers, no buffers. A
// trivially copyable type owns no heap memory, so the set costs what sizeof says.
// startAgain() on a localiser that ran for a while lays and runs what start() on the map
// lays in a fresh one fed the same odometry: the same hypotheses (poses, states), kills,
// merges and decision, cycle for cycle (ids differ: they go on counting).
TEST(GlobalLocalizerStart, StartAgainIsStartOnTheSameMap) {
  const auto& p = path();
  const auto scan = [&](std::size_t k) {
    return sim::simulateScan(rooms().world, p[k].truth,
                             test::scanParams(static_cast<std::uint32_t>(k)));
  };
  GlobalParams gp;
  gp.threads = 1;
  GlobalLocalizer again(rooms().field, gp), fresh(rooms().field, gp);
  again.addOdometry(p[0].t, p[0].odometry);
  again.start(rooms().occ, {}, false);
  const std::size_t k0 = 30;
  for (std::size_t k = 0; k < k0; ++k) {
    again.addOdometry(p[k].t, p[k].odometry);
    fresh.addOdometry(p[k].t, p[k].odometry);
    again.addScan(p[k].t, scan(k));
  }
  const Pose2D seed = p[k0].truth;
  again.startAgain(seed, false);
  fresh.start(rooms().occ, seed, false);
  bool decided = false;
  for (std::size_t k = k0; k < k0 + 200 && !decided; ++k) {
    again.addOdometry(p[k].t, p[k].odometry);
    fresh.addOdometry(p[k].t, p[k].odometry);
    const GlobalCycle a = again.addScan(p[k].t, scan(k));
    const GlobalCycle b = fresh.addScan(p[k].t, scan(k));
    const std::string at = "cycle " + std::to_string(k - k0);
    ASSERT_EQ(a.live, b.live) << at;
    EXPECT_EQ(a.killed, b.killed) << at;
    EXPECT_EQ(a.merged, b.merged) << at;
    EXPECT_EQ(a.phase, b.phase) << at;
    ASSERT_EQ(a.hypotheses.size(), b.hypotheses.size()) << at;
    for (std::size_t i = 0; i < a.hypotheses.size(); ++i) {
      EXPECT_EQ(a.hypotheses[i].pose.x, b.hypotheses[i].pose.x) << at;
      EXPECT_EQ(a.hypotheses[i].pose.y, b.hypotheses[i].pose.y) << at;
      EXPECT_EQ(a.hypotheses[i].pose.theta, b.hypotheses[i].pose.theta) << at;
      EXPECT_EQ(a.hypotheses[i].state, b.hypotheses[i].state) << at;
    }
    ASSERT_EQ(a.decision.has_value(), b.decision.has_value()) << at;
    if (a.decision) {
      EXPECT_EQ(a.decision->pose.x, b.decision->pose.x);
      EXPECT_EQ(a.decision->pose.y, b.decision->pose.y);
      EXPECT_EQ(a.decision->pose.theta, b.decision->pose.theta);
      decided = true;
    }
  }
  EXPECT_TRUE(decided) << "the comparison must reach a decision";
  EXPECT_THROW(GlobalLocalizer(rooms().field, gp).startAgain(), std::logic_error);
}

TEST(Hypothesis, IsASmallValueThatOwnsNoBuffers) {
  EXPECT_TRUE(std::is_trivially_copyable_v<Hypothesis>);
  EXPECT_LE(sizeof(Hypothesis), 96u);
}

// Issue 26: a prior region keeps the positions inside it; blocks wholly inside hold the
// same positions as without it (the oracle: the whole map's grid, filtered).
TEST(GridPositions, APriorRegionKeepsOnlyThePositionsInsideIt) {
  GlobalParams whole;
  const std::vector<Eigen::Vector2d> all = gridPositions(rooms().occ, rooms().field, whole);
  GlobalParams p;
  p.prior_x_min_m = 2.0;
  p.prior_x_max_m = 8.0;
  p.prior_y_min_m = 2.0;
  p.prior_y_max_m = 6.0;
  const std::vector<Eigen::Vector2d> in = gridPositions(rooms().occ, rooms().field, p);
  ASSERT_FALSE(in.empty());
  std::vector<Eigen::Vector2d> expected;
  for (const Eigen::Vector2d& q : all) {
    if (q.x() >= 2.0 && q.x() < 8.0 && q.y() >= 2.0 && q.y() < 6.0) expected.push_back(q);
  }
  // The rectangle's edges lie on block edges (2 m grid), so no block is cut: 3 x 2 blocks.
  EXPECT_EQ(expected.size(), 6u);
  ASSERT_EQ(in.size(), expected.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    EXPECT_EQ(in[i].x(), expected[i].x());
    EXPECT_EQ(in[i].y(), expected[i].y());
  }
  EXPECT_LT(in.size(), all.size());
  // A region with no free cell is an error that says so.
  p.prior_x_min_m = 100.0;
  p.prior_x_max_m = 110.0;
  GlobalLocalizer g(rooms().field, p);
  try {
    g.start(rooms().occ, std::nullopt, false);
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("inside the prior region"), std::string::npos) << e.what();
  }
}

TEST(GridPositions, OnePerBlockAtTheFreeCellNearestItsCentreWithClearance) {
  GlobalParams p;
  const std::vector<Eigen::Vector2d> pos = gridPositions(rooms().occ, rooms().field, p);
  // The 12 x 8 m room at 2 m: 6 x 4 blocks, every one has free space with clearance.
  ASSERT_EQ(pos.size(), 24u);
  for (const Eigen::Vector2d& q : pos) {
    EXPECT_GE(rooms().world.clearance(q), p.min_clearance_m - 0.05) << q.transpose();
    // Nearest to the centre: blocks without a wall near their centre hold it exactly
    // (to the cell), e.g. (1, 1), (3, 3), (11, 7).
    const Eigen::Vector2d c = ((q / 2.0).array().floor() * 2.0 + 1.0).matrix();
    if (rooms().world.clearance(c) > 0.3) {
      EXPECT_LT((q - c).norm(), 0.05) << q.transpose();
    }
  }
  // A corridor 1 m wide between two grid lines still gets one position per block.
  const sim::World corridor = sim::corridorWorld(20.0, 1.0);
  auto occ = sim::rasterize(corridor, 0.05, 0.5);
  for (int iy = 0; iy < occ.geometry.height; ++iy) {
    for (int ix = 0; ix < occ.geometry.width; ++ix) {
      const double x = occ.geometry.cellCenterX(ix), y = occ.geometry.cellCenterY(iy);
      auto& c = occ.state[occ.geometry.index(ix, iy)];
      if (c == field::kFree && !(y > 0.0 && y < 1.0 && x > 0.0 && x < 20.0)) c = field::kUnknown;
    }
  }
  const auto field = field::GridField2D::build(occ, {2.0});
  const std::vector<Eigen::Vector2d> cpos = gridPositions(occ, field, p);
  // Blocks [0, 2) x [0, 2): the centre (x, 1) lies on the wall at y = 1, so the position
  // is the free cell nearest to it with 0.2 m clearance, at y = 0.8.
  ASSERT_EQ(cpos.size(), 10u);
  for (std::size_t i = 0; i < cpos.size(); ++i) {
    EXPECT_NEAR(cpos[i].x(), 2.0 * static_cast<double>(i) + 1.0, 0.03);
    EXPECT_NEAR(cpos[i].y(), 0.8, 0.03);
  }
}

TEST(GlobalSim, ChoosesTheTruePoseWithACompass) {
  for (std::size_t from : {0u, 700u, 1500u}) {
    const GlobalRun r = runGlobal(from, GlobalParams{}, true, 0.0);
    ASSERT_TRUE(r.decision) << "start " << from << "\n" << r.notes;
    EXPECT_LT(positionError(r.decision->pose, r.truth), 0.1) << from;
    EXPECT_LT(headingErrorDeg(r.decision->pose, r.truth), 2.0) << from;
    EXPECT_LT(r.t_decision, 30.0) << from;
    EXPECT_TRUE(r.cycles.front().with_compass);
    // One hypothesis per grid position, at the compass heading.
    EXPECT_EQ(r.cycles.front().live + r.cycles.front().merged + r.cycles.front().killed, 24u);
  }
}

TEST(GlobalSim, ChoosesTheTruePoseWithoutACompass) {
  for (std::size_t from : {0u, 700u, 1500u}) {
    const GlobalRun r = runGlobal(from, GlobalParams{}, false, std::nullopt);
    ASSERT_TRUE(r.decision) << "start " << from << "\n" << r.notes;
    EXPECT_LT(positionError(r.decision->pose, r.truth), 0.1) << from;
    EXPECT_LT(headingErrorDeg(r.decision->pose, r.truth), 2.0) << from;
    EXPECT_LT(r.t_decision, 30.0) << from;
    EXPECT_FALSE(r.cycles.front().with_compass);
    EXPECT_EQ(r.cycles.front().live + r.cycles.front().merged + r.cycles.front().killed,
              24u * GlobalParams{}.headings_without_compass);
  }
}

// Issue 27: on the same runs the margin rule beside METHOD's scoring (the defaults)
// chooses the same, true pose no later than METHOD's scoring alone, and every cycle
// reports its view (the best and its ratio to the next) from the first match on.
TEST(GlobalSim, TheMarginRuleChoosesTheTruePoseNoLaterThanScoringAlone) {
  GlobalParams score_only;
  score_only.margin_rule = false;
  for (const bool use_compass : {true, false}) {
    for (std::size_t from : {0u, 700u, 1500u}) {
      const std::optional<double> bias = use_compass ? std::optional<double>(0.0) : std::nullopt;
      const GlobalRun both = runGlobal(from, GlobalParams{}, use_compass, bias);
      const GlobalRun old = runGlobal(from, score_only, use_compass, bias);
      ASSERT_TRUE(both.decision && old.decision) << from << "\n" << both.notes << old.notes;
      EXPECT_LT(positionError(both.decision->pose, both.truth), 0.1) << from;
      EXPECT_LT(headingErrorDeg(both.decision->pose, both.truth), 2.0) << from;
      EXPECT_LE(both.t_decision, old.t_decision) << from;
      // Not before the rule's minimum time, unless METHOD's scoring chose first.
      if (both.t_decision < old.t_decision) {
        EXPECT_GE(both.t_decision, GlobalParams{}.margin_min_time_s) << from;
      }
      for (const GlobalCycle& c : both.cycles) {
        if (c.live == 0) continue;
        ASSERT_TRUE(c.margin) << from << " at " << c.t;
        EXPECT_GE(c.margin->ratio, 0.0);
        EXPECT_LE(c.margin->ratio, 1.0);
      }
      std::printf("start %zu %s: decided after %.1f s (METHOD's scoring alone %.1f s)\n", from,
                  use_compass ? "with compass" : "no compass", both.t_decision, old.t_decision);
    }
  }
}

TEST(GlobalSim, CycleReportsEveryHypothesisOnce) {
  const GlobalRun r = runGlobal(0, GlobalParams{}, false, std::nullopt, 10.0);
  for (const GlobalCycle& c : r.cycles) {
    std::size_t alive = 0, killed = 0, merged = 0, chosen = 0;
    for (const HypothesisSnapshot& h : c.hypotheses) {
      alive += h.state == HypothesisState::kAlive;
      killed += h.state == HypothesisState::kKilled;
      merged += h.state == HypothesisState::kMerged;
      chosen += h.state == HypothesisState::kChosen;
      if (h.state == HypothesisState::kKilled) {
        EXPECT_NE(h.reason, KillReason::kNone);
      }
      if (h.state == HypothesisState::kMerged) {
        EXPECT_NE(h.merged_into, 0u);
      }
    }
    EXPECT_EQ(alive + chosen, c.live);
    EXPECT_EQ(killed, c.killed);
    EXPECT_EQ(merged, c.merged);
    EXPECT_EQ(chosen, c.decision ? 1u : 0u);
  }
}

TEST(GlobalBadInput, AMapWithoutFreeCellsIsAClearError) {
  GlobalLocalizer g(rooms().field, GlobalParams{});
  field::OccupancyGrid2D occ(rooms().occ.geometry, field::kUnknown);
  try {
    g.start(occ);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no free position"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("0 free cells"), std::string::npos) << e.what();
  }
  // Free cells, but none with clearance from an obstacle.
  field::OccupancyGrid2D thin(rooms().occ.geometry, field::kOccupied);
  thin.state[thin.geometry.index(100, 60)] = field::kFree;
  const auto thin_field = field::GridField2D::build(thin, {2.0});
  GlobalLocalizer g2(thin_field, GlobalParams{});
  try {
    g2.start(thin);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("1 free cells, none at least 0.2 m"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(g2.start(std::vector<Eigen::Vector2d>{}), std::invalid_argument);
}

TEST(GlobalBadInput, ACompassThatNeverReportsFallsBackToTheCompassFreeMode) {
  GlobalParams gp;
  const GlobalRun r = runGlobal(0, gp, true, std::nullopt);
  // Waiting for compass_wait_s, then the compass-free hypotheses, said so.
  ASSERT_GT(r.cycles.size(), 20u);
  EXPECT_EQ(r.cycles.front().phase, GlobalPhase::kWaitingForCompass);
  EXPECT_EQ(r.cycles.front().live, 0u);
  std::size_t waited = 0;
  while (r.cycles[waited].phase == GlobalPhase::kWaitingForCompass) ++waited;
  EXPECT_NEAR(r.cycles[waited].t - r.cycles.front().t, gp.compass_wait_s, 0.11);
  EXPECT_NE(r.cycles[waited].note.find("no compass reading within compass_wait_s"),
            std::string::npos)
      << r.cycles[waited].note;
  EXPECT_FALSE(r.cycles[waited].with_compass);
  ASSERT_TRUE(r.decision) << r.notes;
  EXPECT_LT(positionError(r.decision->pose, r.truth), 0.1);
}

TEST(GlobalBadInput, HypothesesThatAllDieRestartAndSaySo) {
  GlobalParams gp;
  // Every position far outside the map: each hypothesis sees its scan outside the field.
  const std::vector<Eigen::Vector2d> far = {{100.0, 100.0}, {110.0, 100.0}};
  const auto& p = path();
  for (bool use_compass : {true, false}) {
    GlobalLocalizer g(rooms().field, gp);
    g.start(far, {}, use_compass);
    g.addOdometry(p[0].t, p[0].odometry);
    g.addCompass(p[0].t, p[0].truth.theta);
    const GlobalCycle c =
        g.addScan(p[0].t, sim::simulateScan(rooms().world, p[0].truth, test::scanParams(1)));
    const std::size_t headings = static_cast<std::size_t>(gp.headings_without_compass);
    EXPECT_EQ(c.killed, use_compass ? 2u : 2u * headings);
    EXPECT_TRUE(c.restarted);
    EXPECT_EQ(c.attempt, 1);
    EXPECT_NE(c.note.find("all hypotheses died"), std::string::npos) << c.note;
    // The next attempt runs without the compass (it disagreed, or there was none).
    EXPECT_FALSE(c.with_compass);
    EXPECT_EQ(c.live, 2u * headings);
    for (const HypothesisSnapshot& h : c.hypotheses) {
      if (h.state == HypothesisState::kKilled) {
        EXPECT_EQ(h.reason, KillReason::kOutsideMap);
      }
    }
  }
}

}  // namespace
}  // namespace pm::global
