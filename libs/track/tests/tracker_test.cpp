// Position Tracking end to end on the simulator: drifting odometry corrected by the map.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <utility>
#include <vector>
#include <random>

#include "pm/common/params.hpp"
#include "pm/track/tracker.hpp"
#include "pm/sim/world.hpp"

namespace {

struct DriveResult {
  double mean_error = 0.0, max_error = 0.0, max_heading_error = 0.0;
  int tracking_steps = 0, steps = 0;
};

// The rooms world with eight 0.4 m boxes the map does not have (people, furniture moved
// since the map was made), all off the route below.
pm::sim::World clutteredRoomsWorld() {
  pm::sim::World w = pm::sim::roomsWorld();
  for (const auto& [x, y] : std::vector<std::pair<double, double>>{
           {0.3, 3.0}, {5.0, 5.5}, {10.8, 6.0}, {2.6, 0.4}, {8.6, 1.0}, {5.2, 7.2}, {0.5, 7.0},
           {6.8, 2.0}}) {
    w.addBox(x, y, x + 0.4, y + 0.4);
  }
  return w;
}

// A loop through the rooms world; odometry has a 3 % scale error and 2 deg/m heading drift.
// The map is always the plain rooms world; the scans see `seen` (the same world by
// default). tracking_lc_m: [tracking] match_lc_m (0 = the matcher's own Lc, 1 m).
DriveResult drive(bool with_odometry, std::uint32_t seed, const pm::sim::World* seen = nullptr,
                  double tracking_lc_m = 0.0) {
  const pm::sim::World map_world = pm::sim::roomsWorld();
  const pm::sim::World& world = seen ? *seen : map_world;
  const auto field = pm::field::GridField2D::build(pm::sim::rasterize(map_world, 0.05, 1.0), {2.0});
  pm::track::TrackerParams params;
  params.tracking.match_lc_m = tracking_lc_m;
  pm::track::Tracker tracker(field, params);
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  const std::vector<Eigen::Vector2d> way = {{1.5, 1.5}, {3.0, 4.0}, {6.0, 4.0}, {7.0, 6.5},
                                            {10.5, 3.5}, {6.0, 3.0}, {1.5, 1.5}};
  pm::Pose2D truth{1.5, 1.5, std::atan2(2.5, 1.5)};
  pm::Pose2D odom{0.0, 0.0, 0.0};  // odometry frame differs from the map frame
  tracker.reset(truth);
  if (with_odometry) tracker.addOdometry(0.0, odom);
  pm::sim::ScanParams sp;
  sp.range_noise_sigma_m = 0.01;
  DriveResult r;
  double t = 0.0;
  for (std::size_t w = 1; w < way.size(); ++w) {
    while ((way[w] - Eigen::Vector2d(truth.x, truth.y)).norm() > 0.1) {
      const Eigen::Vector2d to = way[w] - Eigen::Vector2d(truth.x, truth.y);
      const double dth = std::clamp(pm::wrapAngle(std::atan2(to.y(), to.x()) - truth.theta),
                                    -0.15, 0.15);
      const double d = std::min(0.1, to.norm());
      truth.theta = pm::wrapAngle(truth.theta + dth);
      truth.x += d * std::cos(truth.theta);
      truth.y += d * std::sin(truth.theta);
      // Odometry: scaled, drifting, noisy increments.
      const double od = d * 1.03 + 0.002 * n(rng);
      const double oth = dth + pm::deg2rad(2.0) * d + 0.002 * n(rng);
      odom.theta = pm::wrapAngle(odom.theta + oth);
      odom.x += od * std::cos(odom.theta);
      odom.y += od * std::sin(odom.theta);
      t += 0.1;
      if (with_odometry) tracker.addOdometry(t, odom);
      sp.seed = static_cast<std::uint32_t>(seed * 1000 + r.steps);
      const auto step = tracker.addScan(t, pm::sim::simulateScan(world, truth, sp));
      const double e = std::hypot(step.state.pose.x - truth.x, step.state.pose.y - truth.y);
      r.mean_error += e;
      r.max_error = std::max(r.max_error, e);
      r.max_heading_error = std::max(
          r.max_heading_error, std::abs(pm::wrapAngle(step.state.pose.theta - truth.theta)));
      r.tracking_steps += step.step_state == pm::track::StepState::kTracking;
      ++r.steps;
    }
  }
  r.mean_error /= std::max(r.steps, 1);
  return r;
}

TEST(Tracker, CorrectsDriftingOdometryInTheRoomsWorld) {
  const DriveResult r = drive(true, 1);
  EXPECT_GT(r.steps, 200);
  EXPECT_EQ(r.tracking_steps, r.steps);
  EXPECT_LT(r.mean_error, 0.02);
  EXPECT_LT(r.max_error, 0.06);
  EXPECT_LT(r.max_heading_error, pm::deg2rad(1.0));
}

TEST(Tracker, TracksWithTheMatcherAloneWithoutOdometry) {
  const DriveResult r = drive(false, 2);
  EXPECT_EQ(r.tracking_steps, r.steps);
  EXPECT_LT(r.mean_error, 0.03);
  EXPECT_LT(r.max_error, 0.10);
}

// docs/accuracy.md (ablation): a small Lc for the tracker's matches lets what the map
// does not have pull less. Exact truth from the simulator; the same seeds for both.
TEST(Tracker, SmallTrackingLcIsMoreAccurateAmongUnmappedObjects) {
  const pm::sim::World seen = clutteredRoomsWorld();
  const DriveResult lc1 = drive(true, 3, &seen, 0.0);
  const DriveResult lc03 = drive(true, 3, &seen, 0.3);
  std::printf("unmapped boxes: mean %.4f m (Lc 1 m) against %.4f m (tracking Lc 0.3 m), "
              "max %.4f against %.4f m\n", lc1.mean_error, lc03.mean_error, lc1.max_error,
              lc03.max_error);
  EXPECT_EQ(lc03.tracking_steps, lc03.steps);
  EXPECT_LT(lc03.mean_error, lc1.mean_error);
  EXPECT_LT(lc03.max_error, 0.06);
}

TEST(Tracker, SmallTrackingLcTracksTheCleanWorldAsWell) {
  const DriveResult lc1 = drive(true, 1);
  const DriveResult lc03 = drive(true, 1, nullptr, 0.3);
  std::printf("clean world: mean %.4f m (Lc 1 m) against %.4f m (tracking Lc 0.3 m)\n",
              lc1.mean_error, lc03.mean_error);
  EXPECT_EQ(lc03.tracking_steps, lc03.steps);
  EXPECT_LT(lc03.mean_error, 0.02);  // the bar CorrectsDriftingOdometryInTheRoomsWorld sets
  EXPECT_LT(lc03.max_error, 0.06);
}

TEST(Tracker, ScanWithNoValidPointIsPredictionOnly) {
  const pm::sim::World world = pm::sim::roomsWorld();
  const auto field = pm::field::GridField2D::build(pm::sim::rasterize(world, 0.05, 1.0), {2.0});
  pm::track::Tracker tracker(field, {});
  tracker.reset(pm::Pose2D{5.0, 4.0, 0.0});
  tracker.addOdometry(0.0, {0.0, 0.0, 0.0});
  tracker.addOdometry(0.1, {0.2, 0.0, 0.0});
  pm::PointCloud nan_points = pm::PointCloud::Constant(3, 10, NAN);
  const auto step = tracker.addScan(0.1, nan_points);
  EXPECT_EQ(step.step_state, pm::track::StepState::kPredictOnly);
  EXPECT_FALSE(step.note.empty());
  EXPECT_NEAR(step.state.pose.x, 5.2, 1e-9);  // odometry was applied
  EXPECT_GT(step.state.covariance(0, 0), 0.2 * 0.2);
}

// [tracking] match_effective_points: the step's match is the matcher's own from the
// prediction with P_match scaled by inliers / count, and the EKF update uses that
// covariance (oracle: the matcher and update() of pm/track/ekf.hpp run by hand).
TEST(Tracker, EffectivePointsScalesTheMatchCovarianceTheUpdateUses) {
  const pm::sim::World world = pm::sim::roomsWorld();
  const auto field = pm::field::GridField2D::build(pm::sim::rasterize(world, 0.05, 1.0), {2.0});
  pm::track::TrackerParams params;
  params.tracking.match_effective_points = 20.0;
  pm::track::Tracker tracker(field, params);
  const pm::Pose2D truth{5.0, 4.0, 0.3};
  const pm::Pose2D start{5.03, 3.98, 0.31};
  tracker.reset(start);  // no odometry: the prediction stays at the start
  pm::sim::ScanParams sp;
  sp.range_noise_sigma_m = 0.01;
  sp.seed = 7;
  const pm::PointCloud scan = pm::sim::simulateScan(world, truth, sp);
  const auto step = tracker.addScan(0.1, scan);
  ASSERT_EQ(step.step_state, pm::track::StepState::kTracking) << step.note;

  pm::match::PerfectMatcher matcher(params.match);
  const pm::match::MatchResult own = matcher.match(field, scan, start);
  const double inliers = own.inlier_fraction * static_cast<double>(own.points_used);
  ASSERT_GT(inliers, 40.0);  // well past the count, so the scaling shows
  EXPECT_NEAR(step.match.pose.x, own.pose.x, 1e-12);
  EXPECT_TRUE(step.match.covariance.isApprox(own.covariance * (inliers / 20.0), 1e-12))
      << step.match.covariance << "\nagainst\n" << own.covariance;
  const double sxy = params.tracking.init_sigma_xy_m, sth = params.tracking.init_sigma_theta_rad;
  pm::track::EkfState expected;
  expected.pose = start;
  expected.covariance = Eigen::Vector3d(sxy * sxy, sxy * sxy, sth * sth).asDiagonal();
  pm::track::predictStatic(expected,
                           pm::track::noOdometryVariances(params.tracking).asDiagonal());
  pm::track::update(expected, own.pose, own.covariance * (inliers / 20.0));
  EXPECT_NEAR(step.state.pose.x, expected.pose.x, 1e-12);
  EXPECT_NEAR(step.state.pose.theta, expected.pose.theta, 1e-12);
  EXPECT_TRUE(step.state.covariance.isApprox(expected.covariance, 1e-9));
}

// CONVENTIONS §11: the Tracker checks its params where it is made. What it throws names
// the INI section and key, and the range in the file's units.
std::string constructorError(const pm::track::TrackerParams& params) {
  static const auto field =
      pm::field::GridField2D::build(pm::sim::rasterize(pm::sim::roomsWorld(), 0.05, 1.0), {2.0});
  try {
    pm::track::Tracker tracker(field, params);
  } catch (const pm::ParamError& e) {
    return e.what();
  }
  return "";
}

TEST(TrackerParams, EachPartOutOfRangeThrowsFromTheConstructorWithItsSectionAndKey) {
  EXPECT_EQ(constructorError({}), "");
  pm::track::TrackerParams p;
  p.tracking.min_points = 0;
  EXPECT_EQ(constructorError(p),
            "[tracking] min_points = 0: expected an integer in [1, 1000000]");
  p = {};
  p.tracking.init_sigma_theta_rad = pm::deg2rad(200.0);
  EXPECT_EQ(constructorError(p),
            "[tracking] init_sigma_theta_deg = 200: expected a value in [0.001, 180] degrees");
  p = {};
  p.odometry.q_floor_xy_m2 = 2.0;
  EXPECT_EQ(constructorError(p), "[odometry] q_floor_xy_m2 = 2: expected a value in [0, 1]");
  p = {};
  p.odometry_check.gate_chi2 = 0.0;
  EXPECT_EQ(constructorError(p),
            "[odometry_check] gate_chi2 = 0: expected a value in [0.0001, 1000000]");
  p = {};
  p.match.lc_m = 0.0;
  EXPECT_EQ(constructorError(p), "[match] lc_m = 0: expected a value in [0.01, 100]");
  p = {};
  p.match.rprop.max_iterations = 0;
  EXPECT_EQ(constructorError(p),
            "[rprop] max_iterations = 0: expected an integer in [1, 100000]");
}

// Pairs of fields that silently meant something else.
TEST(TrackerParams, CrossFieldConditionsNameTheKeyThatBreaksThem) {
  pm::track::TrackerParams p;
  p.tracking.min_inlier_fraction = 0.9;  // above the 0.85 that exempts large corrections
  EXPECT_EQ(constructorError(p),
            "[tracking] large_correction_min_inlier_fraction: expected a value >= "
            "min_inlier_fraction (0.900000)");
  p = {};
  p.tracking.match_lc_m = 0.005;  // in [0, 100] but below the matcher's 0.01
  EXPECT_EQ(constructorError(p),
            "[tracking] match_lc_m: expected 0 (the [match] lc_m) or a value in [0.01, 100]");
  p = {};
  p.tracking.match_effective_points = 0.5;  // would scale every match up
  EXPECT_EQ(constructorError(p),
            "[tracking] match_effective_points: expected 0 (off) or a value in [1, 1e6]");
}

}  // namespace
