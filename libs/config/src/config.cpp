#include "pm/config/config.hpp"

#include <string>

#include "pm/io/error.hpp"

namespace pm::config {
namespace {

// One reader per section: the keys with plain get / getDegrees (a missing key keeps the
// struct's default), then the struct's own validate() (pm/common/params.hpp), whose
// ParamError becomes a ConfigError at the key's line.

void readLog(io::ConfigReader& r, replay::ReplayParams& p) {
  const std::string s = "log";
  r.get(s, "sensor_label", p.sensor_label);
  r.get(s, "carmen_range_max_m", p.carmen_range_max_m);
  r.get(s, "max_time_backwards_s", p.max_time_backwards_s);
  r.get(s, "compass_label", p.compass_label);
  r.get(s, "scan_topic", p.scan_topic);
  r.get(s, "odom_topic", p.odom_topic);
  r.get(s, "odom_frame", p.odom_frame);
  r.get(s, "base_frame", p.base_frame);
  r.get(s, "camera_label", p.camera_label);
  r.get(s, "lidar_label", p.lidar_label);
  r.validate(s, [&] { p.validate(); });
}

void readLaser(io::ConfigReader& r, sensors::LaserToPointsParams& p) {
  r.get("laser", "range_min_m", p.range_min_m);
  r.get("laser", "decimation", p.decimation);
  r.validate("laser", [&] { p.validate(); });
}

// [tilting_laser]: read only when the section is there (its presence selects the stage).
void readTiltingLaser(io::ConfigReader& r, std::optional<sensors::TiltingLaserParams>& out) {
  const std::string s = "tilting_laser";
  if (!r.document().hasSection(s)) return;
  sensors::TiltingLaserParams p;
  r.get(s, "servo_x_m", p.servo_x_m);
  r.get(s, "servo_y_m", p.servo_y_m);
  r.get(s, "servo_z_m", p.servo_z_m);
  r.getDegrees(s, "servo_yaw_deg", p.servo_yaw_rad);
  r.get(s, "laser_x_m", p.laser_x_m);
  r.get(s, "laser_y_m", p.laser_y_m);
  r.get(s, "laser_z_m", p.laser_z_m);
  r.getDegrees(s, "tilt_min_deg", p.tilt_min_rad);
  r.getDegrees(s, "tilt_max_deg", p.tilt_max_rad);
  double rate_deg_s = rad2deg(p.sweep_rate_rad_s);
  r.get(s, "sweep_rate_deg_s", rate_deg_s);
  p.sweep_rate_rad_s = deg2rad(rate_deg_s);
  r.get(s, "beam_period_s", p.beam_period_s);
  r.getDegrees(s, "tilt_tolerance_deg", p.tilt_tolerance_rad);
  r.get(s, "z_min_m", p.z_min_m);
  r.get(s, "max_points", p.max_points);
  r.get(s, "range_min_m", p.range_min_m);
  r.get(s, "decimation", p.decimation);
  r.validate(s, [&] { p.validate(); });
  out = p;
}

// [lidar3d]: read only when the section is there (its presence selects the 3D lidar's
// stage, docs/lidar3d.md); not together with [tilting_laser].
void readLidar3D(io::ConfigReader& r, LocalizeConfig& c) {
  const std::string s = "lidar3d";
  if (!r.document().hasSection(s)) return;
  if (c.tilting) {
    throw io::ConfigError(r.document().name(), std::to_string(r.document().section(s)->line),
                          "[lidar3d] and [tilting_laser] both choose the sensor stage; keep one");
  }
  sensors::Lidar3DParams p;
  r.get(s, "z_min_m", p.z_min_m);
  r.get(s, "z_max_m", p.z_max_m);
  r.get(s, "range_min_m", p.range_min_m);
  r.get(s, "range_max_m", p.range_max_m);
  r.get(s, "voxel_m", p.voxel_m);
  r.get(s, "max_points", p.max_points);
  r.get(s, "deskew", p.deskew);
  r.get(s, "sweep_period_s", p.sweep_period_s);
  r.get(s, "stamp_at_fraction", p.stamp_at_fraction);
  r.validate(s, [&] { p.validate(); });
  c.lidar = p;
}

void readTracking(io::ConfigReader& r, track::TrackingParams& p) {
  const std::string s = "tracking";
  r.get(s, "init_sigma_xy_m", p.init_sigma_xy_m);
  r.getDegrees(s, "init_sigma_theta_deg", p.init_sigma_theta_rad);
  r.get(s, "no_odometry_sigma_xy_m", p.no_odometry_sigma_xy_m);
  r.getDegrees(s, "no_odometry_sigma_theta_deg", p.no_odometry_sigma_theta_rad);
  r.get(s, "min_points", p.min_points);
  r.get(s, "min_inlier_fraction", p.min_inlier_fraction);
  r.get(s, "max_correction_xy_m", p.max_correction_xy_m);
  r.getDegrees(s, "max_correction_theta_deg", p.max_correction_theta_rad);
  r.get(s, "large_correction_min_inlier_fraction", p.large_correction_min_inlier_fraction);
  r.get(s, "match_lc_m", p.match_lc_m);  // 0 = [match] lc_m
  r.get(s, "match_effective_points", p.match_effective_points);  // 0 = off
  r.validate(s, [&] { p.validate(); });
}

void readOdometry(io::ConfigReader& r, track::OdometryModelParams& p) {
  const std::string s = "odometry";
  r.get(s, "sigma_d_per_m", p.sigma_d_per_m);
  r.getDegrees(s, "sigma_dtheta_per_m_deg", p.sigma_dtheta_per_m);
  r.get(s, "sigma_theta_per_rad", p.sigma_theta_per_rad);
  r.get(s, "q_floor_xy_m2", p.q_floor_xy_m2);
  r.get(s, "q_floor_theta_rad2", p.q_floor_theta_rad2);
  r.get(s, "omnidirectional", p.omnidirectional);
  r.validate(s, [&] { p.validate(); });
}

// docs/odometry-faults.md
void readOdometryCheck(io::ConfigReader& r, track::OdometryCheckParams& p) {
  const std::string s = "odometry_check";
  r.get(s, "enabled", p.enabled);
  r.get(s, "max_speed_m_per_s", p.max_speed_m_per_s);
  r.getDegrees(s, "max_turn_rate_per_s_deg", p.max_turn_rate_rad_per_s);
  r.get(s, "min_step_dt_s", p.min_step_dt_s);
  r.get(s, "gate_chi2", p.gate_chi2);
  r.get(s, "still_xy_m", p.still_xy_m);
  r.getDegrees(s, "still_theta_deg", p.still_theta_rad);
  r.get(s, "stall_min_motion_xy_m", p.stall_min_motion_xy_m);
  r.getDegrees(s, "stall_min_motion_theta_deg", p.stall_min_motion_theta_rad);
  r.get(s, "recheck_min_xy_m", p.recheck_min_xy_m);
  r.getDegrees(s, "recheck_min_theta_deg", p.recheck_min_theta_rad);
  r.get(s, "recheck_cost_ratio", p.recheck_cost_ratio);
  r.get(s, "degraded_inlier_fraction", p.degraded_inlier_fraction);
  r.get(s, "gap_factor", p.gap_factor);
  r.get(s, "gap_search_xy_m", p.gap_search_xy_m);
  r.getDegrees(s, "gap_search_theta_deg", p.gap_search_theta_rad);
  r.get(s, "outlier_distance_m", p.outlier_distance_m);
  r.get(s, "outlier_max_fraction", p.outlier_max_fraction);
  r.validate(s, [&] { p.validate(); });
}

// [match] and [rprop]: MatchParams holds RpropParams, so it is checked after both.
void readMatch(io::ConfigReader& r, match::MatchParams& m) {
  const std::string s = "match";
  r.get(s, "lc_m", m.lc_m);
  r.get(s, "inlier_threshold_m", m.inlier_threshold_m);
  r.get(s, "k_xy", m.k_xy);
  r.get(s, "k_theta", m.k_theta);
  r.get(s, "hessian_step_xy_m", m.hessian_step_xy_m);
  r.get(s, "hessian_step_theta_rad", m.hessian_step_theta_rad);
  r.get(s, "variance_max_xy_m2", m.variance_max_xy_m2);
  r.get(s, "variance_max_theta_rad2", m.variance_max_theta_rad2);
  r.get(s, "variance_min_xy_m2", m.variance_min_xy_m2);
  r.get(s, "variance_min_theta_rad2", m.variance_min_theta_rad2);
  const std::string rp = "rprop";
  match::RpropParams& p = m.rprop;
  r.get(rp, "eta_plus", p.eta_plus);
  r.get(rp, "eta_minus", p.eta_minus);
  r.get(rp, "step_init_xy_m", p.step_init_xy_m);
  r.get(rp, "step_min_xy_m", p.step_min_xy_m);
  r.get(rp, "step_max_xy_m", p.step_max_xy_m);
  r.getDegrees(rp, "step_init_theta_deg", p.step_init_theta_rad);
  r.getDegrees(rp, "step_min_theta_deg", p.step_min_theta_rad);
  r.getDegrees(rp, "step_max_theta_deg", p.step_max_theta_rad);
  r.get(rp, "max_iterations", p.max_iterations);
  r.get(rp, "tolerance_xy_m", p.tolerance_xy_m);
  r.getDegrees(rp, "tolerance_theta_deg", p.tolerance_theta_rad);
  r.validate(s, [&] { m.validate(); });  // [rprop]'s errors name their own section
}

// METHOD §4, docs/global-localisation.md
void readGlobal(io::ConfigReader& r, global::GlobalParams& g) {
  const std::string s = "global";
  r.get(s, "grid_spacing_m", g.grid_spacing_m);
  r.get(s, "min_clearance_m", g.min_clearance_m);
  r.get(s, "prior_x_min_m", g.prior_x_min_m);
  r.get(s, "prior_x_max_m", g.prior_x_max_m);
  r.get(s, "prior_y_min_m", g.prior_y_min_m);
  r.get(s, "prior_y_max_m", g.prior_y_max_m);
  r.get(s, "prior_margin_m", g.prior_margin_m);
  r.get(s, "headings_without_compass", g.headings_without_compass);
  r.getDegrees(s, "alpha_lost_deg", g.alpha_lost_rad);
  r.get(s, "t_lost_s", g.t_lost_s);
  r.get(s, "compass_filter_tau_s", g.compass_filter_tau_s);
  r.get(s, "compass_max_age_s", g.compass_max_age_s);
  r.getDegrees(s, "compass_offset_deg", g.compass_offset_rad);
  r.get(s, "compass_wait_s", g.compass_wait_s);
  r.get(s, "d_merge_m", g.d_merge_m);
  r.getDegrees(s, "alpha_merge_deg", g.alpha_merge_rad);
  r.get(s, "t_conv_s", g.t_conv_s);
  r.get(s, "delta_h", g.delta_h);
  r.get(s, "convergence_counts_extensions", g.convergence_counts_extensions);
  r.get(s, "score_ratio", g.score_ratio);
  r.get(s, "h_score", g.h_score);
  r.get(s, "score_min_inlier_fraction", g.score_min_inlier_fraction);
  r.get(s, "score_rule", g.score_rule);
  r.get(s, "margin_rule", g.margin_rule);
  r.get(s, "margin_ratio", g.margin_ratio);
  r.get(s, "margin_window_s", g.margin_window_s);
  r.get(s, "margin_min_time_s", g.margin_min_time_s);
  r.get(s, "margin_hold_s", g.margin_hold_s);
  r.get(s, "margin_hold_ratio", g.margin_hold_ratio);
  r.get(s, "window_scans", g.window_scans);
  r.get(s, "window_max_age_s", g.window_max_age_s);
  r.get(s, "window_match", g.window_match);
  r.get(s, "polish_radius_m", g.polish_radius_m);
  r.get(s, "polish_step_m", g.polish_step_m);
  r.getDegrees(s, "polish_heading_deg", g.polish_heading_rad);
  r.getDegrees(s, "polish_heading_step_deg", g.polish_heading_step_rad);
  r.get(s, "polish_distinct_m", g.polish_distinct_m);
  r.getDegrees(s, "polish_distinct_deg", g.polish_distinct_rad);
  r.get(s, "decision_sigma_fraction", g.decision_sigma_fraction);
  r.get(s, "cycle_point_budget", g.cycle_point_budget);
  r.get(s, "min_points_per_hypothesis", g.min_points_per_hypothesis);
  r.get(s, "max_points_per_hypothesis", g.max_points_per_hypothesis);
  r.get(s, "max_iterations_per_cycle", g.max_iterations_per_cycle);
  r.get(s, "first_cycle_max_hypotheses", g.first_cycle_max_hypotheses);
  r.get(s, "first_cycle_screen_points", g.first_cycle_screen_points);
  r.get(s, "first_cycle_screen_resolution_m", g.first_cycle_screen_resolution_m);
  r.get(s, "first_cycle_region_m", g.first_cycle_region_m);
  r.get(s, "first_cycle_region_keep", g.first_cycle_region_keep);
  r.get(s, "cost_filter_tau_s", g.cost_filter_tau_s);
  r.get(s, "prune_cost_ratio", g.prune_cost_ratio);
  r.get(s, "prune_cost_margin", g.prune_cost_margin);
  r.get(s, "prune_time_s", g.prune_time_s);
  r.get(s, "off_free_time_s", g.off_free_time_s);
  r.get(s, "compass_attempt_timeout_s", g.compass_attempt_timeout_s);
  r.get(s, "threads", g.threads);
  r.validate(s, [&] { g.validate(); });
}

void readLost(io::ConfigReader& r, localize::LostParams& l) {
  const std::string s = "lost";
  r.get(s, "enabled", l.enabled);
  r.get(s, "min_inlier_fraction", l.min_inlier_fraction);
  r.get(s, "filter_tau_s", l.filter_tau_s);
  r.get(s, "time_s", l.time_s);
  r.get(s, "evidence_inlier_fraction", l.evidence_inlier_fraction);
  r.get(s, "evidence_limit", l.evidence_limit);
  r.get(s, "evidence_max_step_s", l.evidence_max_step_s);
  r.get(s, "evidence_min_scans", l.evidence_min_scans);
  r.get(s, "compass_trust_s", l.compass_trust_s);
  r.validate(s, [&] { l.validate(); });
}

// After [global]: the search's overrides are checked against the [global] they override.
void readBackground(io::ConfigReader& r, const global::GlobalParams& g,
                    localize::BackgroundParams& b) {
  const std::string s = "background";
  r.get(s, "enabled", b.enabled);
  r.get(s, "suspect_fit", b.suspect_fit);
  r.get(s, "calm_s", b.calm_s);
  r.get(s, "retry_s", b.retry_s);
  r.get(s, "fit_gain", b.fit_gain);
  r.get(s, "min_fit", b.min_fit);
  r.get(s, "max_ratio", b.max_ratio);
  r.get(s, "confirm_scans", b.confirm_scans);
  r.get(s, "min_distance_m", b.min_distance_m);
  r.getDegrees(s, "min_angle_deg", b.min_angle_rad);
  r.get(s, "min_points_per_hypothesis", b.min_points_per_hypothesis);
  r.get(s, "max_iterations_per_cycle", b.max_iterations_per_cycle);
  r.get(s, "headings_without_compass", b.headings_without_compass);
  r.validate(s, [&] {
    b.validate();
    localize::searchGlobalParams(g, b).validate();
  });
}

// [lut], [mirror], [scan]: an MSL camera (docs/msl.md), present with a [mirror] section.
void readCamera(io::ConfigReader& r, LocalizeConfig& c) {
  const io::IniDocument& doc = r.document();
  if (doc.hasSection("mirror")) {
    vision::VisionParams v;
    vision::readVisionParams(r, v);
    c.vision = v;
    c.replay.read_images = true;
  } else if (doc.hasSection("lut") || doc.hasSection("scan")) {
    const std::string s = doc.hasSection("lut") ? "lut" : "scan";
    throw io::ConfigError(
        doc.name(), "line " + std::to_string(doc.section(s)->line),
        "[" + s + "] without a [mirror] section: the camera needs its mirror calibration");
  }
}

}  // namespace

void readConfig(io::ConfigReader& r, LocalizeConfig& c) {
  readLog(r, c.replay);
  readLaser(r, c.laser);
  readTiltingLaser(r, c.tilting);
  readLidar3D(r, c);
  readTracking(r, c.localizer.tracking.tracking);
  readOdometry(r, c.localizer.tracking.odometry);
  readOdometryCheck(r, c.localizer.tracking.odometry_check);
  readMatch(r, c.localizer.tracking.match);
  readGlobal(r, c.localizer.global);
  readLost(r, c.localizer.lost);
  readBackground(r, c.localizer.global, c.localizer.background);
  readCamera(r, c);
}

LocalizeConfig loadLocalizeConfig(const std::string& path) {
  LocalizeConfig c;
  io::ConfigReader reader(io::IniDocument::load(path));
  readConfig(reader, c);
  reader.allowSection(kReferenceCompassSection);
  reader.rejectUnknown();
  return c;
}

}  // namespace pm::config
