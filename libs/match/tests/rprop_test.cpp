// Perfect Match with RPROP on synthetic rooms: basin of convergence, confidence, bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "pm/match/perfect_match.hpp"
#include "pm/sim/world.hpp"
#include "match_test_scenes.hpp"

namespace {
using pm::match::MatchStatus;
using pm::match::PerfectMatcher;

using pm::match_test::rooms;
using pm::match_test::Rooms;

// Fraction of seeded trials ending within 1 cm / 0.2 deg of the truth.
double successRate(double max_offset_m, double max_offset_deg, int trials, std::uint32_t seed) {
  const Rooms& r = rooms();
  PerfectMatcher matcher;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> dir(-pm::kPi, pm::kPi), unit(0.0, 1.0);
  int ok = 0;
  for (int t = 0; t < trials; ++t) {
    pm::Pose2D truth = pm::sim::randomFreePose(r.world, rng);
    const pm::PointCloud pts = pm::sim::simulateScan(r.world, truth, {});
    // Offset of exactly the given size in a random direction and heading sign, so the
    // rate measures that radius, not an average over smaller ones.
    const double a = dir(rng);
    const double sign = unit(rng) < 0.5 ? -1.0 : 1.0;
    const pm::Pose2D start{truth.x + max_offset_m * std::cos(a),
                           truth.y + max_offset_m * std::sin(a),
                           truth.theta + sign * pm::deg2rad(max_offset_deg)};
    const auto res = matcher.match(r.field, pts, start);
    const double e = std::hypot(res.pose.x - truth.x, res.pose.y - truth.y);
    const double eth = std::abs(pm::wrapAngle(res.pose.theta - truth.theta));
    ok += res.ok() && e < 0.01 && eth < pm::deg2rad(0.2);
  }
  return static_cast<double>(ok) / trials;
}

TEST(Rprop, ConvergesFromOffsetsUpTo30cmAnd15Degrees) {
  const Rooms& r = rooms();
  PerfectMatcher matcher;
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> off(-1.0, 1.0);
  int ok = 0;
  const int trials = 200;
  for (int t = 0; t < trials; ++t) {
    const pm::Pose2D truth = pm::sim::randomFreePose(r.world, rng);
    const pm::PointCloud pts = pm::sim::simulateScan(r.world, truth, {});
    // Offsets uniformly inside the disc of 0.3 m and +-15 degrees.
    double dx, dy;
    do {
      dx = off(rng);
      dy = off(rng);
    } while (dx * dx + dy * dy > 1.0);
    const pm::Pose2D start{truth.x + 0.3 * dx, truth.y + 0.3 * dy,
                           truth.theta + pm::deg2rad(15.0) * off(rng)};
    const auto res = matcher.match(r.field, pts, start);
    const double e = std::hypot(res.pose.x - truth.x, res.pose.y - truth.y);
    const double eth = std::abs(pm::wrapAngle(res.pose.theta - truth.theta));
    ok += res.ok() && e < 0.01 && eth < pm::deg2rad(0.2);
  }
  EXPECT_GE(ok, 190) << ok << " of " << trials << " trials within 1 cm / 0.2 deg";
}

TEST(Rprop, BasinOfConvergenceReachesOneMetreInTheRoomsWorld) {
  // The basin docs/perfect-match.md states for this world (d_max = 2 m keeps a gradient
  // up to 2 m from the walls and the rooms are small): from exactly each offset radius,
  // in a random direction and 15 deg off in heading, at least 95 of 100 seeded trials end
  // within 1 cm / 0.2 deg of the truth, out to 1 m (the paper's basin is 0.35 m). 95, not
  // 100: from 0.7 m and 1 m one or two starts in a hundred end in another minimum (a
  // start that far off can be nearer other walls than the true ones), and the bound is
  // the basin's, not this seed's. The curve is printed for the documentation.
  std::printf("basin: offset_m offset_deg success_rate (100 trials each)\n");
  for (double off : {0.1, 0.2, 0.3, 0.4, 0.5, 0.7, 1.0}) {
    const double rate = successRate(off, 15.0, 100, 77);
    std::printf("basin: %.2f 15 %.2f\n", off, rate);
    EXPECT_GE(rate, 0.95) << "offset " << off << " m";
  }
}

TEST(Rprop, CorridorVarianceAlongIsTenTimesAcross) {
  const pm::sim::World world = pm::sim::corridorWorld(200.0, 2.0);
  const auto field = pm::field::GridField2D::build(pm::sim::rasterize(world, 0.05, 1.0), {2.0});
  PerfectMatcher matcher;
  pm::sim::ScanParams sp;
  sp.range_max_m = 20.0;  // the corridor's ends are far out of range
  const pm::Pose2D truth{100.0, 1.0, 0.0};
  const pm::PointCloud pts = pm::sim::simulateScan(world, truth, sp);
  const auto res = matcher.match(field, pts, {100.1, 1.05, 0.02});
  ASSERT_TRUE(res.ok()) << res.reason;
  EXPECT_NEAR(res.pose.y, truth.y, 0.01);
  const double var_along = res.covariance(0, 0), var_across = res.covariance(1, 1);
  EXPECT_GE(var_along, 10.0 * var_across) << var_along << " vs " << var_across;
  EXPECT_TRUE(res.covariance.allFinite());
}

TEST(Rprop, CovarianceIsFiniteAndPositive) {
  const Rooms& r = rooms();
  PerfectMatcher matcher;
  const pm::Pose2D truth{5.0, 4.0, 0.5};
  const auto res = matcher.match(r.field, pm::sim::simulateScan(r.world, truth, {}),
                                 {5.1, 3.9, 0.45});
  ASSERT_TRUE(res.ok());
  for (int j = 0; j < 3; ++j) {
    EXPECT_TRUE(std::isfinite(res.covariance(j, j)));
    EXPECT_GT(res.covariance(j, j), 0.0);
  }
  EXPECT_GT(res.inlier_fraction, 0.95);
  EXPECT_GT(res.iterations, 0);
}

void expectSaneFailure(const pm::match::MatchResult& res, MatchStatus status) {
  EXPECT_EQ(res.status, status) << pm::match::toString(res.status);
  EXPECT_FALSE(res.ok());
  EXPECT_FALSE(res.reason.empty());
  EXPECT_TRUE(std::isfinite(res.pose.x) && std::isfinite(res.pose.y) &&
              std::isfinite(res.pose.theta));
  EXPECT_TRUE(res.covariance.allFinite());
  EXPECT_TRUE(std::isfinite(res.cost));
}

TEST(RpropBadInput, EmptyPointSet) {
  PerfectMatcher matcher;
  expectSaneFailure(matcher.match(rooms().field, pm::PointCloud(3, 0), {5, 4, 0}),
                    MatchStatus::kNoValidPoints);
}

TEST(RpropBadInput, AllPointsOutsideTheMap) {
  PerfectMatcher matcher;
  pm::PointCloud pts = pm::PointCloud::Constant(3, 50, 1.0f);
  expectSaneFailure(matcher.match(rooms().field, pts, {500.0, -300.0, 0.0}),
                    MatchStatus::kOutsideMap);
}

TEST(RpropBadInput, NaNAndInfPointsAreDroppedOrRejected) {
  PerfectMatcher matcher;
  pm::PointCloud bad(3, 4);
  bad << NAN, INFINITY, 1.0f, -INFINITY,  //
      1.0f, 1.0f, NAN, 0.0f,              //
      0, 0, 0, 0;
  expectSaneFailure(matcher.match(rooms().field, bad, {5, 4, 0}), MatchStatus::kNoValidPoints);

  // Mixed: the finite points still give a good match.
  const pm::Pose2D truth{5.0, 4.0, 0.2};
  pm::PointCloud pts = pm::sim::simulateScan(rooms().world, truth, {});
  pts(0, 3) = NAN;
  pts(1, 10) = INFINITY;
  const auto res = matcher.match(rooms().field, pts, {5.05, 4.05, 0.2});
  ASSERT_TRUE(res.ok());
  EXPECT_EQ(res.points_used, static_cast<std::size_t>(pts.cols() - 2));
  EXPECT_NEAR(res.pose.x, truth.x, 0.01);
}

TEST(RpropBadInput, NonFiniteStartPose) {
  PerfectMatcher matcher;
  expectSaneFailure(matcher.match(rooms().field, pm::PointCloud::Ones(3, 5), {NAN, 0, 0}),
                    MatchStatus::kNoValidPoints);
}

TEST(RpropBadInput, ZeroSizeField) {
  PerfectMatcher matcher;
  const pm::field::GridField2D empty(pm::field::GridGeometry2D{0, 0, 0.05, 0, 0}, 2.0f, {});
  expectSaneFailure(matcher.match(empty, pm::PointCloud::Ones(3, 5), {0, 0, 0}),
                    MatchStatus::kOutsideMap);
}

}  // namespace
