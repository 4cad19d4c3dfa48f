#include "pm/common/params.hpp"
#include "pm/global/types.hpp"

namespace pm::global {

void GlobalParams::validate() const {
  checkRange("grid_spacing_m", grid_spacing_m, 0.05, 100.0);
  checkRange("min_clearance_m", min_clearance_m, 0.0, 10.0);
  for (const auto& [key, v] : {std::pair{"prior_x_min_m", prior_x_min_m}, {"prior_x_max_m", prior_x_max_m},
                               {"prior_y_min_m", prior_y_min_m}, {"prior_y_max_m", prior_y_max_m}}) {
    checkRange(key, v, -1e9, 1e9);
  }
  checkThat(!hasPriorRegion() || (prior_x_min_m < prior_x_max_m && prior_y_min_m < prior_y_max_m),
            "prior_x_max_m", "a prior region with prior_x_min_m < prior_x_max_m and prior_y_min_m < "
            "prior_y_max_m (or all four 0: no prior region)");
  checkRange("headings_without_compass", headings_without_compass, 1, 3600);
  checkDegrees("alpha_lost_deg", alpha_lost_rad, 0.0, 180.0);
  checkRange("t_lost_s", t_lost_s, 0.0, 3600.0);
  checkRange("compass_filter_tau_s", compass_filter_tau_s, 0.0, 3600.0);
  checkRange("compass_max_age_s", compass_max_age_s, 0.0, 3600.0);
  checkDegrees("compass_offset_deg", compass_offset_rad, -360.0, 360.0);
  checkRange("compass_wait_s", compass_wait_s, 0.0, 3600.0);
  checkRange("d_merge_m", d_merge_m, 0.0, 100.0);
  checkDegrees("alpha_merge_deg", alpha_merge_rad, 0.0, 180.0);
  checkRange("t_conv_s", t_conv_s, 0.0, 3600.0);
  checkRange("delta_h", delta_h, 0, 1000000);
  checkRange("score_ratio", score_ratio, 0.0, 1.0);
  checkRange("h_score", h_score, 0, 1000000);
  checkRange("score_min_inlier_fraction", score_min_inlier_fraction, 0.0, 1.0);
  checkThat(score_rule || margin_rule, "margin_rule",
            "true when score_rule is false (one decision rule at least)");
  checkRange("margin_ratio", margin_ratio, 0.0, 1.0);
  checkRange("margin_window_s", margin_window_s, 0.0, 3600.0);
  checkRange("margin_min_time_s", margin_min_time_s, 0.0, 3600.0);
  checkRange("prior_margin_m", prior_margin_m, 0.0, 100000.0);
  checkRange("margin_hold_s", margin_hold_s, 0.0, 3600.0);
  checkRange("margin_hold_ratio", margin_hold_ratio, 0.0, 1.0);
  checkRange("window_scans", window_scans, 1, 100);
  checkRange("window_max_age_s", window_max_age_s, 0.0, 60.0);
  checkRange("polish_radius_m", polish_radius_m, 0.0, 5.0);
  checkRange("polish_step_m", polish_step_m, 0.001, 5.0);
  checkDegrees("polish_heading_deg", polish_heading_rad, 0.0, 180.0);
  checkDegrees("polish_heading_step_deg", polish_heading_step_rad, 0.01, 180.0);
  checkRange("polish_distinct_m", polish_distinct_m, 0.0, 100.0);
  checkDegrees("polish_distinct_deg", polish_distinct_rad, 0.0, 180.0);
  checkRange("decision_sigma_fraction", decision_sigma_fraction, 0.0, 100.0);
  checkRange("cycle_point_budget", cycle_point_budget, 1, 1000000000);
  checkRange("min_points_per_hypothesis", min_points_per_hypothesis, 1, 1000000);
  // 0 is the default: no cap.
  checkRange("max_points_per_hypothesis", max_points_per_hypothesis, 0, 1000000);
  // A cap below the minimum would quietly win over it (the cap is applied last).
  checkThat(max_points_per_hypothesis == 0 ||
                min_points_per_hypothesis <= max_points_per_hypothesis,
            "max_points_per_hypothesis", "0 (no cap) or a value >= min_points_per_hypothesis");
  checkRange("max_iterations_per_cycle", max_iterations_per_cycle, 1, 100000);
  // 0 = never screen the first cycle.
  checkRange("first_cycle_max_hypotheses", first_cycle_max_hypotheses, 0, 1000000000);
  checkRange("first_cycle_screen_points", first_cycle_screen_points, 1, 1000000);
  // 0 = the map's own field; a finer coarse field would be larger than the map's.
  checkRange("first_cycle_screen_resolution_m", first_cycle_screen_resolution_m, 0.0, 5.0);
  checkThat(first_cycle_screen_resolution_m == 0.0 || first_cycle_screen_resolution_m >= 0.05,
            "first_cycle_screen_resolution_m", "0 (the map's field) or a value in [0.05, 5]");
  checkRange("first_cycle_region_m", first_cycle_region_m, 0.5, 100000.0);
  checkRange("first_cycle_region_keep", first_cycle_region_keep, 0, 1000000);
  checkRange("cost_filter_tau_s", cost_filter_tau_s, 0.0, 3600.0);
  checkRange("prune_cost_ratio", prune_cost_ratio, 1.0, 1000.0);
  checkRange("prune_cost_margin", prune_cost_margin, 0.0, 1000000.0);
  checkRange("prune_time_s", prune_time_s, 0.0, 3600.0);
  checkRange("off_free_time_s", off_free_time_s, 0.0, 3600.0);
  checkRange("compass_attempt_timeout_s", compass_attempt_timeout_s, 0.0, 1000000.0);
  checkRange("threads", threads, 0, 256);
}

}  // namespace pm::global
