#include "pm/localize/lost_rules.hpp"

#include <algorithm>

#include "pm/global/rules.hpp"
#include "pm/localize/localizer.hpp"

namespace pm::localize {

std::size_t InliersAtEstimate::count() {
  if (!count_) count_ = checker_->evaluate(*field_, *points_, step_->state.pose, false).inliers;
  return *count_;
}

double InliersAtEstimate::fastRuleFit() {
  const std::size_t n = step_->match.points_used > 0 ? step_->match.points_used
                                                     : static_cast<std::size_t>(points_->cols());
  return n > 0 ? static_cast<double>(count()) / static_cast<double>(n) : 0.0;
}

double InliersAtEstimate::scanFit() {
  const auto n = static_cast<std::size_t>(points_->cols());
  return n > 0 ? static_cast<double>(count()) / static_cast<double>(n) : 0.0;
}

double fitAtEstimate(match::PerfectMatcher& checker, const field::DistanceField& field,
                     const PointCloud& points, const track::StepResult& step) {
  return InliersAtEstimate(checker, field, points, step).fastRuleFit();
}

void InlierWindow::add(double t, double dt, double inlier_fraction, const LostParams& p) {
  filtered_ += global::lowPassGain(dt, p.filter_tau_s) * (inlier_fraction - filtered_);
  if (good(p)) {
    bad_since_.reset();
  } else if (!bad_since_) {
    bad_since_ = t;
  }
}

bool InlierWindow::good(const LostParams& p) const { return filtered_ >= p.min_inlier_fraction; }

bool InlierWindow::lost(double t, const LostParams& p) const {
  return bad_since_ && t - *bad_since_ >= p.time_s;
}

bool LostEvidence::add(double fit, double dt, bool match_used, const LostParams& p) {
  // Grows only while no match explains the scan from the prediction and the estimate
  // explains little of it; any step whose estimate explains enough drains it.
  const double e = (p.evidence_inlier_fraction - fit) * std::min(dt, p.evidence_max_step_s);
  if (e < 0.0 || !match_used) sum_ = std::max(0.0, sum_ + e);
  rejected_run_ = match_used ? 0 : rejected_run_ + 1;
  return sum_ > p.evidence_limit && rejected_run_ >= p.evidence_min_scans;
}

std::optional<Pose2D> GoodPose::carriedTo(const std::optional<Pose2D>& odometry_now) const {
  std::optional<Pose2D> seed = pose_;
  if (seed && odometry_ && odometry_now) seed = compose(*seed, between(*odometry_, *odometry_now));
  return seed;
}

bool CompassTrust::distrusted(double t, const LostParams& p) const {
  return with_compass_ && decided_at_ && t - *decided_at_ < p.compass_trust_s;
}

}  // namespace pm::localize
