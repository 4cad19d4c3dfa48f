#include "pm/localize/background_search.hpp"

#include <cmath>

#include "pm/common/params.hpp"

namespace pm::localize {

void BackgroundParams::validate() const {
  checkRange("suspect_fit", suspect_fit, 0.0, 1.0);
  checkRange("calm_s", calm_s, 0.0, 3600.0);
  checkRange("retry_s", retry_s, 0.0, 3600.0);
  checkRange("fit_gain", fit_gain, 0.0, 1.0);
  checkRange("min_fit", min_fit, 0.0, 1.0);
  checkRange("max_ratio", max_ratio, 0.0, 1.0);
  checkRange("confirm_scans", confirm_scans, 1, 1000);
  checkRange("min_distance_m", min_distance_m, 0.0, 1000.0);
  checkRange("min_angle_deg", rad2deg(min_angle_rad), 0.0, 180.0);
  checkRange("min_points_per_hypothesis", min_points_per_hypothesis, 0, 1000000);
  checkRange("max_iterations_per_cycle", max_iterations_per_cycle, 0, 100000);
  checkRange("headings_without_compass", headings_without_compass, 0, 3600);
}

global::GlobalParams searchGlobalParams(const global::GlobalParams& global,
                                        const BackgroundParams& background) {
  global::GlobalParams g = global;
  const auto over = [](int& value, int override_value) {
    if (override_value > 0) value = override_value;
  };
  over(g.min_points_per_hypothesis, background.min_points_per_hypothesis);
  over(g.max_iterations_per_cycle, background.max_iterations_per_cycle);
  over(g.headings_without_compass, background.headings_without_compass);
  return g;
}

double scanFit(match::PerfectMatcher& checker, const field::DistanceField& field,
               const PointCloud& points, const Pose2D& pose) {
  if (points.cols() == 0) return 0.0;
  const match::CostAndGradient at = checker.evaluate(field, points, pose, false);
  return static_cast<double>(at.inliers) / static_cast<double>(points.cols());
}

BackgroundSearch::BackgroundSearch(const field::DistanceField& field,
                                   const field::OccupancyGrid2D& occupancy,
                                   const BackgroundParams& params,
                                   const global::GlobalParams& global,
                                   const match::MatchParams& match,
                                   const track::OdometryModelParams& odometry)
    : field_(&field),
      occupancy_(&occupancy),
      params_(params),
      checker_(match),
      global_(field, global, match, odometry) {
  const global::GlobalParams without = searchGlobalParams(global, params);
  if (without.min_points_per_hypothesis != global.min_points_per_hypothesis ||
      without.max_iterations_per_cycle != global.max_iterations_per_cycle ||
      without.headings_without_compass != global.headings_without_compass) {
    without_compass_.emplace(field, without, match, odometry);
  }
}

void BackgroundSearch::addOdometry(double t, const Pose2D& odometry) {
  global_.addOdometry(t, odometry);
  if (without_compass_) without_compass_->addOdometry(t, odometry);
}

void BackgroundSearch::addCompass(double t, double heading_rad) {
  global_.addCompass(t, heading_rad);
  if (without_compass_) without_compass_->addCompass(t, heading_rad);
}

bool BackgroundSearch::far(const Pose2D& a, const Pose2D& b) const {
  return std::hypot(a.x - b.x, a.y - b.y) > params_.min_distance_m ||
         std::abs(wrapAngle(a.theta - b.theta)) > params_.min_angle_rad;
}

bool BackgroundSearch::beats(const PointCloud& points, const Pose2D& candidate,
                             BackgroundVerdict& v) {
  v.candidate = candidate;
  v.candidate_fit = scanFit(checker_, *field_, points, candidate);
  return v.candidate_fit >= params_.min_fit && v.candidate_fit >= v.tracked_fit + params_.fit_gain;
}

// The search stops once the tracked pose has fitted well for calm_s.
void BackgroundSearch::calmDown(double t, double tracked_fit) {
  if (tracked_fit < params_.suspect_fit) {
    calm_since_.reset();
    return;
  }
  if (!calm_since_) calm_since_ = t;
  if (t - *calm_since_ >= params_.calm_s) stop();
}

BackgroundVerdict BackgroundSearch::step(double t, const PointCloud& points, const Pose2D& tracked,
                                         double tracked_fit, bool use_compass) {
  BackgroundVerdict v;
  if (!params_.enabled || points.cols() == 0) return v;
  v.tracked_fit = tracked_fit;
  if (!running_) {
    if (v.tracked_fit >= params_.suspect_fit || (quiet_until_ && t < *quiet_until_)) return v;
    // The grid is the map's, laid once: a start walks the whole map.
    use_without_ = !use_compass && without_compass_.has_value();
    global::GlobalLocalizer& g = active();
    if (g.started()) {
      g.startAgain(tracked, use_compass);
    } else {
      g.start(*occupancy_, tracked, use_compass);
    }
    running_ = true;
    with_compass_ = use_compass;
    confirmed_ = 0;
    calm_since_.reset();
    ++starts_;
  }
  const global::GlobalCycle c = active().addScan(t, points);
  ++cycles_;
  if (c.decision) {
    // Its own rules chose: a place away from the tracked pose that beats it is the kidnap;
    // anything else confirms the tracked pose for now.
    if (far(c.decision->pose, tracked) && beats(points, c.decision->pose, v)) {
      v.kidnap = true;
      v.decision = c.decision;
    }
    stop();
    quiet_until_ = t + params_.retry_s;
    return v;
  }
  const bool better = c.margin && c.margin->ratio <= params_.max_ratio &&
                      far(c.margin->best_pose, tracked) && beats(points, c.margin->best_pose, v);
  confirmed_ = better ? confirmed_ + 1 : 0;
  if (confirmed_ >= params_.confirm_scans) {
    v.kidnap = true;
    return v;
  }
  calmDown(t, v.tracked_fit);
  return v;
}

void BackgroundSearch::stop() {
  running_ = false;
  confirmed_ = 0;
  calm_since_.reset();
}

}  // namespace pm::localize
