#pragma once
// The rules that take the Localizer from TRACKING to LOST ([lost], LostParams in
// localizer.hpp; docs/global-localisation.md), each a small object with the state it
// keeps, checked on its own in libs/localize/tests/lost_rules_test.cpp:
//   InlierWindow    the tracker's inlier fraction, low-pass filtered, below
//                   min_inlier_fraction for time_s
//   LostEvidence    the fast rule: a CUSUM of how little of the scan the estimate
//                   explains, over steps whose match the tracker could not use
//   GoodPose        the last pose the tracker confirmed, carried on by the odometry since:
//                   the seed of the restart
//   CompassTrust    a LOST soon after a decision made with the compass restarts without it
// No I/O, no clock: times are the log's.

#include <cstddef>
#include <optional>

#include "pm/common/pose.hpp"
#include "pm/field/distance_field.hpp"
#include "pm/match/perfect_match.hpp"
#include "pm/track/tracker.hpp"

namespace pm::localize {

struct LostParams;

// The scan's points that fit the map (D < [match] inlier_threshold_m) at the step's
// estimate, the pose this step outputs, counted once however many rules ask (the fast
// rule and the background search, every tracking step).
class InliersAtEstimate {
 public:
  // All must outlive it.
  InliersAtEstimate(match::PerfectMatcher& checker, const field::DistanceField& field,
                    const PointCloud& points, const track::StepResult& step)
      : checker_(&checker), field_(&field), points_(&points), step_(&step) {}
  std::size_t count();
  // f of the fast rule: a match that explains the scan somewhere else, and was rejected,
  // does not vouch for the estimate. Of the points the matcher used (all of them when it
  // used none).
  double fastRuleFit();
  // Of all the scan's points (0 for an empty scan), as the background search compares.
  double scanFit();

 private:
  match::PerfectMatcher* checker_;
  const field::DistanceField* field_;
  const PointCloud* points_;
  const track::StepResult* step_;
  std::optional<std::size_t> count_;
};

// f of the fast rule on its own (InliersAtEstimate::fastRuleFit).
double fitAtEstimate(match::PerfectMatcher& checker, const field::DistanceField& field,
                     const PointCloud& points, const track::StepResult& step);

// The window rule: f (the match's inlier fraction, 0 for a failed match) low-pass
// filtered with time constant filter_tau_s; LOST once the filtered value has stayed
// below min_inlier_fraction for time_s.
class InlierWindow {
 public:
  // A new track whose fit is `filtered` (1 from a given pose, the decision's inlier
  // fraction after global localisation).
  void reset(double filtered) {
    filtered_ = filtered;
    bad_since_.reset();
  }
  // Forgets a bad run without touching the filter (a restart of global localisation).
  void clearBadRun() { bad_since_.reset(); }
  // One tracking step at time t, dt after the previous one.
  void add(double t, double dt, double inlier_fraction, const LostParams& params);
  // The filtered fraction is at least min_inlier_fraction.
  bool good(const LostParams& params) const;
  // It has been below min_inlier_fraction for at least time_s at t.
  bool lost(double t, const LostParams& params) const;
  double filtered() const { return filtered_; }
  // Start of the current bad run.
  const std::optional<double>& badSince() const { return bad_since_; }

 private:
  double filtered_ = 1.0;
  std::optional<double> bad_since_;
};

// The fast rule (a CUSUM test): a step whose match the tracker could not use adds
// (evidence_inlier_fraction - f) x dt when f is below evidence_inlier_fraction, where f
// is the fraction of the scan the step's estimate explains (fitAtEstimate); any step
// with f above it drains the sum by as much; the sum stays >= 0, dt is capped at
// evidence_max_step_s. LOST when the sum exceeds evidence_limit and the last
// evidence_min_scans matches in a row were not used (a log of one scan a second must not
// go LOST on two bad scans). A used match on a poor scan (phantom returns, people: the
// tracker's rules handled it) adds nothing.
class LostEvidence {
 public:
  void reset() {
    sum_ = 0.0;
    rejected_run_ = 0;
  }
  // One informative step; returns whether the rule holds LOST.
  bool add(double fit, double dt, bool match_used, const LostParams& params);
  double sum() const { return sum_; }

 private:
  double sum_ = 0.0;
  int rejected_run_ = 0;  // consecutive steps whose match was not used
};

// The last pose the tracker confirmed, with the odometry then, so that a restart can be
// seeded with it carried to now.
class GoodPose {
 public:
  void set(const Pose2D& pose, const std::optional<Pose2D>& odometry) {
    pose_ = pose;
    odometry_ = odometry;
  }
  // The pose moved on by the odometry since it was set (as it was, without odometry).
  std::optional<Pose2D> carriedTo(const std::optional<Pose2D>& odometry_now) const;

 private:
  std::optional<Pose2D> pose_;
  std::optional<Pose2D> odometry_;
};

// compass_trust_s: a compass that is wrong all the time leads to wrong decisions that do
// not hold; a LOST within compass_trust_s of a decision made with the compass restarts
// without it, so it cannot lead to the same one again.
class CompassTrust {
 public:
  void decided(double t, bool with_compass) {
    decided_at_ = t;
    with_compass_ = with_compass;
  }
  void reset() { decided_at_.reset(); }
  bool distrusted(double t, const LostParams& params) const;
  // Time since the decision (0 without one).
  double since(double t) const { return decided_at_ ? t - *decided_at_ : 0.0; }

 private:
  std::optional<double> decided_at_;
  bool with_compass_ = false;
};

}  // namespace pm::localize
