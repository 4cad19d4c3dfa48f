#pragma once
// The types of Initial Position Computation (METHOD §4): its parameters (the [global]
// section), a hypothesis, what a cycle reports, and the decision.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "pm/common/pose.hpp"

namespace pm::global {

// [global] section of the config; keys are the field names (angles as *_deg in the file,
// converted by the loader). Defaults are the paper's where the paper gives one.
struct GlobalParams {
  // METHOD §4.1: hypotheses on a regular grid over the free part of the map. Each grid
  // block of grid_spacing_m x grid_spacing_m holds one hypothesis, at the free cell nearest
  // the block centre that is at least min_clearance_m from an obstacle (so a corridor
  // narrower than the spacing is never missed between two grid lines).
  double grid_spacing_m = 2.0;
  double min_clearance_m = 0.2;
  // Extension (issue 26): an optional prior region, for the operator who knows which part
  // of a large site the robot is in: only positions inside the rectangle
  // [prior_x_min_m, prior_x_max_m) x [prior_y_min_m, prior_y_max_m) (map frame) get
  // hypotheses. All four 0 (the default) = the whole map; otherwise min < max on each axis.
  double prior_x_min_m = 0.0;
  double prior_x_max_m = 0.0;
  double prior_y_min_m = 0.0;
  double prior_y_max_m = 0.0;
  bool hasPriorRegion() const {
    return prior_x_min_m != 0.0 || prior_x_max_m != 0.0 || prior_y_min_m != 0.0 ||
           prior_y_max_m != 0.0;
  }
  // The region says where the robot was when the hypotheses were laid (issue 27): a
  // hypothesis whose pose, taken back along the odometry since then, lies farther than
  // prior_margin_m outside it dies (kill reason "outside_prior"). A hypothesis laid inside
  // can slide out onto another place's trajectory; on the symmetric MSL field with the own
  // half as the region, that is the twin (docs/msl.md, "Field symmetry").
  double prior_margin_m = 1.0;
  // How far (x, y) lies outside the prior region, 0 inside or without one.
  double outsidePriorRegion(double x, double y) const {
    if (!hasPriorRegion()) return 0.0;
    const double dx = std::max({prior_x_min_m - x, 0.0, x - prior_x_max_m});
    const double dy = std::max({prior_y_min_m - y, 0.0, y - prior_y_max_m});
    return std::hypot(dx, dy);
  }
  // A robot that started at (x, y) is ruled out by the region: more than prior_margin_m
  // outside it (never without one).
  bool priorRulesOutStart(double x, double y) const {
    return outsidePriorRegion(x, y) > prior_margin_m;
  }
  // Inside the prior region (half-open, like the grid's blocks: a region on block edges
  // cuts no block); everywhere without one.
  bool inPriorRegion(double x, double y) const {
    return !hasPriorRegion() || (x >= prior_x_min_m && x < prior_x_max_m && y >= prior_y_min_m &&
                                 y < prior_y_max_m);
  }
  // Without a compass (METHOD §4, last paragraph): this many headings per grid point,
  // evenly spaced, and no compass kill rule.
  int headings_without_compass = 12;

  // METHOD §4.2.1 kill rule: the low-pass-filtered |heading - compass| above alpha_lost for
  // at least t_lost kills a hypothesis. The paper gives no filter constant: first order,
  // time constant compass_filter_tau_s.
  double alpha_lost_rad = 0.785398163397448;  // 45 degrees (alpha_lost_deg in the file)
  double t_lost_s = 4.0;
  double compass_filter_tau_s = 1.0;
  // A compass reading older than this (log time) is not used: the kill rule pauses.
  double compass_max_age_s = 1.0;
  // Map heading = compass reading + compass_offset_rad (magnetic north vs the map's x axis).
  double compass_offset_rad = 0.0;
  // With the compass asked for but no reading this long after start(), the attempt runs
  // without the compass (and says so): a compass that never reports is not a dead end.
  double compass_wait_s = 2.0;

  // METHOD §4.2.3 merge: closer than d_merge and heading difference below alpha_merge
  // become one, the lower-cost one is kept. d_merge = 2 x the 0.35 m RPROP basin.
  double d_merge_m = 0.7;
  double alpha_merge_rad = 0.785398163397448;  // 45 degrees (alpha_merge_deg)

  // METHOD §4.2.4 convergence: for t_conv at most delta_h killed or merged. The count
  // holds the paper's removals (compass kills, merges); with convergence_counts_extensions
  // the kills of the extension rules below (cost, off free, outside the map) count too.
  // That is the default: counting the paper's alone decided sooner, but twice in 548
  // Radish starts on a self-similar place before the robot had seen enough.
  double t_conv_s = 4.0;
  int delta_h = 10;
  bool convergence_counts_extensions = true;

  // METHOD §4.2.5 scoring: a point in a cycle where the cost is at most score_ratio times
  // the cost of every other live hypothesis; the first to h_score points is chosen.
  double score_ratio = 0.5;
  int h_score = 9;
  // Extension (no silent lock on a wrong pose): a hypothesis scores only if its inlier
  // fraction in that cycle is at least this, so a best-of-bad pose is never chosen.
  double score_min_inlier_fraction = 0.7;

  // Extension (issue 27), the margin rule: a decision as soon as one hypothesis is
  // clearly the best over a short window of scans, instead of waiting out METHOD §4.2.4's
  // convergence and §4.2.5's h_score points. Every cycle, every hypothesis' per-point cost
  // (each propagated by the odometry and matched to every scan) is low-pass filtered with
  // time constant margin_window_s; the best is chosen when its windowed cost is at most
  // margin_ratio x the windowed cost of every other live hypothesis, its inlier fraction
  // at least score_min_inlier_fraction, and at least margin_min_time_s have passed since
  // the hypotheses were laid. The polish and local check below apply as before.
  // METHOD's convergence and scoring (score_rule) run beside it: whichever chooses first
  // decides (each alone was right on every Radish start measured; together they are
  // faster in the tail than either). score_rule alone is the rule before issue 27; at
  // least one of the two must be on.
  // The values: bench/decide/decision_times --trace on the Radish logs, 200 starts
  // (docs/global-localisation.md, "The margin rule"): no wrong best came below 0.28
  // from 2 s on before a right one crossed 0.25.
  bool score_rule = true;
  bool margin_rule = true;
  double margin_ratio = 0.25;
  double margin_window_s = 1.0;
  double margin_min_time_s = 2.0;
  // The margin held (issue 27): the best is chosen too once it has stayed within
  // margin_hold_ratio of every other for margin_hold_s, the same hypothesis in every cycle
  // (0 s: off). The ratio is METHOD §4.2.5's score_ratio, held in time instead of counted in
  // points after convergence: FR079's slow starts are those where the right hypothesis is
  // the best by a factor 2-4 for seconds while the convergence of §4.2.4 waits for
  // far-away hypotheses to die (docs/global-localisation.md, "The margin held").
  double margin_hold_s = 2.0;
  double margin_hold_ratio = 0.5;

  // Extension (issue 27), a window of scans: the hypotheses' match and costs use the
  // last window_scans scans at once, not the current one alone. Each older scan's points
  // (evenly subsampled like the current scan's, the same count) are composed into the
  // current robot frame by the odometry between the two scans and put beside the current
  // scan's, so that a hypothesis that fits this scan but not where the robot was a moment
  // ago loses: a few seconds of driving separate look-alike places in one cycle instead
  // of over many. Scans older than window_max_age_s (log time) are left out (odometry
  // drifts; a log may pause). The match uses the current scan alone and the costs (and
  // inlier fraction) the window, at the matched pose; window_match = true matches on the
  // window too (measured slower and costlier, see the docs). The polish and local check of a
  // decision use every point of the window. 1 = the current scan alone (the cycle before
  // issue 27's window, bit for bit). The window starts empty at start() and holds only
  // scans with odometry (without it, the current scan alone).
  // The values: bench/decide (docs/global-localisation.md, "Scoring a window of scans").
  int window_scans = 1;
  double window_max_age_s = 3.0;
  bool window_match = false;

  // Extension, polish and local check of the winner. A grid hypothesis stands for its
  // whole neighbourhood but may sit in a neighbouring, worse minimum, and a scan may not
  // fix the pose at all along a corridor. When a hypothesis reaches h_score, Perfect Match
  // (all points, the tracker's iteration budget) runs from offsets on a polish_step_m
  // grid within polish_radius_m and headings every polish_heading_step_rad within
  // +-polish_heading_rad. The lowest cost becomes the hypothesis' pose. Any other result
  // at least polish_distinct_m (or polish_distinct_rad) from it is a rival minimum the
  // grid did not hold: if the best's cost is not at most score_ratio x the rival's, METHOD
  // §4.2.5's condition fails locally and the decision is held to a later cycle.
  // polish_radius_m = 0: one full match from the winner's pose.
  double polish_radius_m = 1.0;
  double polish_step_m = 0.5;
  double polish_heading_rad = 0.349065850398866;       // 20 degrees (polish_heading_deg)
  double polish_heading_step_rad = 0.174532925199433;  // 10 degrees
  double polish_distinct_m = 0.2;
  double polish_distinct_rad = 0.174532925199433;  // 10 degrees (polish_distinct_deg)

  // Position Tracking starts from the chosen pose with sigma = this fraction of the merge
  // radius (x, y) and of the merge angle (theta): the hypothesis is known to that extent.
  double decision_sigma_fraction = 0.5;

  // Speed (the paper's scenarios had few hypotheses). Every hypothesis of a cycle is
  // matched with the same evenly subsampled points: cycle_point_budget / live points each,
  // clamped to [min, max] (max 0 = no cap, the default; otherwise min <= max). Per-cycle
  // CPU is then bounded by
  // max(budget, live * min) * max_iterations_per_cycle point lookups.
  int cycle_point_budget = 6000;
  int min_points_per_hypothesis = 24;
  int max_points_per_hypothesis = 0;
  // RPROP iterations per hypothesis per cycle (a hypothesis continues next cycle).
  int max_iterations_per_cycle = 25;

  // Extension (issue 26), the first cycle on a large map: when more than
  // first_cycle_max_hypotheses would be laid (grid positions x headings), every one of
  // them is first ranked by its cost at the laid pose (no RPROP) with
  // first_cycle_screen_points evenly subsampled points of the scan, and only the best
  // first_cycle_max_hypotheses are laid and matched as usual (the seed always is). A cost
  // lookup per point is a few ns, a hypothesis' match about 9 us: the first cycle then
  // costs N x screen + K x match instead of N x match. 0 = never screen (lay them all).
  // The default: docs/performance.md "Scaling" (global localisation); it is above the
  // Radish maps' counts, so their hypotheses and decisions are as before.
  // The ranking's costs are looked up on a coarse field of first_cycle_screen_resolution_m
  // cells (the distance at each cell's centre, a byte a cell: small enough for the caches,
  // where the full field's lookups across a large map are cache misses); 0 = on the map's
  // field itself (a 3D field always is).
  int first_cycle_max_hypotheses = 20000;
  int first_cycle_screen_points = 24;
  double first_cycle_screen_resolution_m = 0.25;
  // A cost at the laid pose favours cluttered places (any pose there finds a wall near
  // every point), so besides the best first_cycle_max_hypotheses overall, the best
  // first_cycle_region_keep of every first_cycle_region_m x first_cycle_region_m square
  // (world-aligned) are laid too: candidates everywhere, the robot's sparse surroundings
  // included. 0 = no quota.
  double first_cycle_region_m = 10.0;
  int first_cycle_region_keep = 2;

  // Extension, pruning by cost: the per-point cost, low-pass filtered with time constant
  // cost_filter_tau_s, is compared with the best live hypothesis'. Above
  // prune_cost_ratio x best + prune_cost_margin for at least prune_time_s kills it.
  double cost_filter_tau_s = 1.0;
  double prune_cost_ratio = 2.0;
  double prune_cost_margin = 0.05;
  double prune_time_s = 1.0;
  // Extension: a hypothesis whose position is not on a free cell of the map (in a wall,
  // in unknown space) for at least off_free_time_s is killed (only when start() was given
  // an occupancy grid). <= 0 disables the rule.
  double off_free_time_s = 1.0;

  // Restarts. An attempt with the compass that has not decided after
  // compass_attempt_timeout_s, or whose hypotheses all died, is followed by one without the
  // compass (a compass wrong all the time then cannot hold the robot hostage). An attempt
  // whose hypotheses all died restarts at once.
  double compass_attempt_timeout_s = 30.0;

  // Speed: the hypotheses of a cycle (and the polish's starts) are independent, so their
  // matches run on this many threads, one matcher each; 0 = one per core
  // (std::thread::hardware_concurrency). The result is the same bit for bit whatever the
  // count: each hypothesis is matched alone, and the cycle's rules then run in order.
  int threads = 0;

  // ParamError for the first value out of range (pm/common/params.hpp); the ranges are
  // the [global] section's. Called by GlobalLocalizer's constructor and the INI loader.
  void validate() const;
};

enum class HypothesisState : std::uint8_t { kAlive, kKilled, kMerged, kChosen };
const char* toString(HypothesisState s);

// Why a hypothesis died.
enum class KillReason : std::uint8_t {
  kNone,
  kCompass,     // METHOD §4.2.1
  kCost,        // pruning by cost (extension)
  kOffFree,     // left the free space of the map (extension)
  kOutsideMap,  // no scan point inside the map at its pose
  kOutsidePrior,  // its start lies outside the prior region (extension, issue 27)
};
const char* toString(KillReason r);

// One hypothesis: a pose and a few numbers (80 bytes), so thousands are cheap.
struct Hypothesis {
  Pose2D pose;
  double cost = 0.0;  // E of the last cycle (the same points for every hypothesis)
  // Log times a kill rule's condition started to hold, NaN while it does not.
  double compass_since = std::numeric_limits<double>::quiet_NaN();
  double cost_since = std::numeric_limits<double>::quiet_NaN();
  double off_free_since = std::numeric_limits<double>::quiet_NaN();
  float compass_diff_filtered = 0.0f;  // rad
  float mean_cost_filtered = -1.0f;    // per point; < 0 before the first cycle
  float inlier_fraction = 0.0f;
  float window_cost = -1.0f;           // per point, filtered over margin_window_s; < 0 before
  std::uint32_t id = 0;
  std::uint16_t score = 0;
  HypothesisState state = HypothesisState::kAlive;
  KillReason reason = KillReason::kNone;
};

// What a tool writes per hypothesis and cycle (HYP.csv, plots).
struct HypothesisSnapshot {
  std::uint32_t id = 0;
  Pose2D pose;
  double cost = 0.0;
  double inlier_fraction = 0.0;
  int score = 0;
  HypothesisState state = HypothesisState::kAlive;
  KillReason reason = KillReason::kNone;  // for kKilled
  std::uint32_t merged_into = 0;          // for kMerged
};

struct GlobalDecision {
  Pose2D pose;                                                 // after the polish
  Pose2D hypothesis_pose;                                      // the chosen hypothesis as it was
  // `pose` taken back along the odometry to when the hypotheses were laid: where the robot
  // started, by this decision (with a prior region, what it is checked against).
  Pose2D start_pose;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();    // for the tracker's start
  Eigen::Matrix3d match_covariance = Eigen::Matrix3d::Zero();  // P_match of the polish
  std::uint32_t hypothesis_id = 0;
  int score = 0;
  double cost = 0.0;
  double inlier_fraction = 0.0;
  int survivors = 0;  // live hypotheses when chosen
  int held = 0;       // cycles the local check held the decision back
};

enum class GlobalPhase : std::uint8_t {
  kNotStarted,         // start() not called
  kWaitingForCompass,  // compass asked for, no reading yet (at most compass_wait_s)
  kConverging,         // METHOD §4.2.1-4
  kScoring,            // METHOD §4.2.5, after convergence
  kDecided,            // a hypothesis was chosen; further scans change nothing
};
const char* toString(GlobalPhase p);

struct GlobalCycle {
  double t = 0.0;
  GlobalPhase phase = GlobalPhase::kNotStarted;
  bool with_compass = false;  // this attempt uses the compass
  int attempt = 0;            // 0 for the first attempt after start(), +1 per restart
  std::size_t live = 0;       // after this cycle
  std::size_t killed = 0;     // this cycle
  std::size_t merged = 0;     // this cycle
  bool converged = false;
  std::size_t points = 0;  // scan points given to each hypothesis this cycle
  std::optional<GlobalDecision> decision;
  // The margin rule's view of this cycle (whichever rule decides): the live hypothesis
  // with the lowest windowed cost and the ratio of its windowed cost to the next lowest
  // (0 when it is the only one). Empty before the first match or with no live hypothesis.
  struct Margin {
    std::uint32_t best_id = 0;
    Pose2D best_pose;
    double ratio = 0.0;
    double inlier_fraction = 0.0;
  };
  std::optional<Margin> margin;
  // Every hypothesis alive at the start of the cycle, with its state at the end (killed,
  // merged, chosen or alive), and the hypotheses laid by a (re)start in this cycle.
  std::vector<HypothesisSnapshot> hypotheses;
  bool restarted = false;  // hypotheses were (re)laid in this cycle; note says why
  std::string note;
};

}  // namespace pm::global
