#include "pm/config/config.hpp"

#include <algorithm>
#include <cctype>
#include <sstream>

#include "pm/io/error.hpp"
#include "pm/io/number.hpp"

namespace pm::config {
namespace {

// "start_s:duration_s:offset_deg, ..." of [compass] bursts.
std::vector<evaluation::CompassBurst> parseBursts(const io::ConfigReader& r, const std::string& text) {
  std::vector<evaluation::CompassBurst> out;
  std::string compact = text;  // "10:5:60, 40 : 2 : -30" -> "10:5:60,40:2:-30"
  compact.erase(std::remove_if(compact.begin(), compact.end(),
                               [](unsigned char c) { return std::isspace(c) != 0; }),
                compact.end());
  std::stringstream list(compact);
  std::string item;
  while (std::getline(list, item, ',')) {
    double v[3] = {0.0, 0.0, 0.0};
    std::stringstream fields(item);
    std::string f;
    int n = 0;
    bool ok = true;
    while (std::getline(fields, f, ':')) {
      ok = ok && n < 3 && io::parseFinite(f, v[n]);
      ++n;
    }
    if (!ok || n != 3 || !(v[1] >= 0)) {
      const io::IniDocument::Entry* e = r.document().find("compass", "bursts");
      throw io::ConfigError(r.document().name(), e ? std::to_string(e->line) : "",
                            "[compass] bursts: '" + item +
                                "' is not start_s:duration_s:offset_deg (duration >= 0)");
    }
    out.push_back({v[0], v[1], deg2rad(v[2])});
  }
  return out;
}

// [tilting_laser]: read only when the section is there (its presence selects the stage),
// then checked; a value out of range names its line and the allowed range.
void readTiltingLaser(io::ConfigReader& r, std::optional<sensors::TiltingLaserParams>& out) {
  if (!r.document().hasSection("tilting_laser")) return;
  sensors::TiltingLaserParams p;
  const std::string s = "tilting_laser";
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
  if (const auto bad = sensors::validate(p)) {
    const io::IniDocument::Entry* e = r.document().find(s, bad->key);
    throw io::ConfigError(r.document().name(), e ? std::to_string(e->line) : "",
                          "[" + s + "] " + bad->key + " " + bad->message);
  }
  out = p;
}

}  // namespace

void readConfig(io::ConfigReader& r, LocalizeConfig& c) {
  replay::ReplayParams& lg = c.replay;
  r.get("log", "sensor_label", lg.sensor_label);
  r.getInRange("log", "carmen_range_max_m", lg.carmen_range_max_m, 0.1, 1000);
  r.getInRange("log", "max_time_backwards_s", lg.max_time_backwards_s, 0, 3600);
  r.get("log", "compass_label", lg.compass_label);
  r.get("log", "scan_topic", lg.scan_topic);
  r.get("log", "odom_topic", lg.odom_topic);
  r.get("log", "odom_frame", lg.odom_frame);
  r.get("log", "base_frame", lg.base_frame);
  r.get("log", "camera_label", lg.camera_label);

  r.getInRange("laser", "range_min_m", c.laser.range_min_m, 0, 100);
  r.getInRange("laser", "decimation", c.laser.decimation, 1, 1000);
  readTiltingLaser(r, c.tilting);

  track::TrackingParams& t = c.localizer.tracking.tracking;
  r.getInRange("tracking", "init_sigma_xy_m", t.init_sigma_xy_m, 0.0001, 100);
  r.getDegreesInRange("tracking", "init_sigma_theta_deg", t.init_sigma_theta_rad, 0.001, 180);
  r.getInRange("tracking", "no_odometry_sigma_xy_m", t.no_odometry_sigma_xy_m, 0.0001, 100);
  r.getDegreesInRange("tracking", "no_odometry_sigma_theta_deg", t.no_odometry_sigma_theta_rad, 0.001, 180);
  r.getInRange("tracking", "min_points", t.min_points, 1, 1000000);
  r.getInRange("tracking", "min_inlier_fraction", t.min_inlier_fraction, 0, 1);
  r.getInRange("tracking", "max_correction_xy_m", t.max_correction_xy_m, 0, 100);
  r.getDegreesInRange("tracking", "max_correction_theta_deg", t.max_correction_theta_rad, 0, 180);
  r.getInRange("tracking", "large_correction_min_inlier_fraction", t.large_correction_min_inlier_fraction, 0, 1);
  r.getInRange("tracking", "match_lc_m", t.match_lc_m, 0, 100);  // 0 = [match] lc_m

  track::OdometryModelParams& o = c.localizer.tracking.odometry;
  r.getInRange("odometry", "sigma_d_per_m", o.sigma_d_per_m, 0, 10);
  r.getDegreesInRange("odometry", "sigma_dtheta_per_m_deg", o.sigma_dtheta_per_m, 0, 360);
  r.getInRange("odometry", "sigma_theta_per_rad", o.sigma_theta_per_rad, 0, 10);
  r.getInRange("odometry", "q_floor_xy_m2", o.q_floor_xy_m2, 0, 1);
  r.getInRange("odometry", "q_floor_theta_rad2", o.q_floor_theta_rad2, 0, 1);
  r.get("odometry", "omnidirectional", o.omnidirectional);

  // docs/odometry-faults.md
  track::OdometryCheckParams& oc = c.localizer.tracking.odometry_check;
  r.get("odometry_check", "enabled", oc.enabled);
  r.getInRange("odometry_check", "max_speed_m_per_s", oc.max_speed_m_per_s, 0.01, 100.0);
  r.getDegreesInRange("odometry_check", "max_turn_rate_per_s_deg", oc.max_turn_rate_rad_per_s,
                      1.0, 7200.0);
  r.getInRange("odometry_check", "min_step_dt_s", oc.min_step_dt_s, 1e-3, 10.0);
  r.getInRange("odometry_check", "gate_chi2", oc.gate_chi2, 0.1, 1e6);
  r.getInRange("odometry_check", "still_xy_m", oc.still_xy_m, 0.0, 1.0);
  r.getDegreesInRange("odometry_check", "still_theta_deg", oc.still_theta_rad, 0.0, 90.0);
  r.getInRange("odometry_check", "stall_min_motion_xy_m", oc.stall_min_motion_xy_m, 0.0, 10.0);
  r.getDegreesInRange("odometry_check", "stall_min_motion_theta_deg",
                      oc.stall_min_motion_theta_rad, 0.0, 180.0);
  r.getInRange("odometry_check", "recheck_min_xy_m", oc.recheck_min_xy_m, 0.0, 10.0);
  r.getDegreesInRange("odometry_check", "recheck_min_theta_deg", oc.recheck_min_theta_rad, 0.0,
                      180.0);
  r.getInRange("odometry_check", "recheck_cost_ratio", oc.recheck_cost_ratio, 0.01, 1.0);
  r.getInRange("odometry_check", "degraded_inlier_fraction", oc.degraded_inlier_fraction, 0.0,
               1.0);
  r.getInRange("odometry_check", "degraded_cost_ratio", oc.degraded_cost_ratio, 0.0, 1e6);
  r.getInRange("odometry_check", "typical_cost_tau_s", oc.typical_cost_tau_s, 0.01, 3600.0);
  r.getInRange("odometry_check", "gap_factor", oc.gap_factor, 1.0, 1e6);
  r.getInRange("odometry_check", "gap_search_xy_m", oc.gap_search_xy_m, 0.0, 10.0);
  r.getDegreesInRange("odometry_check", "gap_search_theta_deg", oc.gap_search_theta_rad, 0.0,
                      90.0);
  r.getInRange("odometry_check", "outlier_distance_m", oc.outlier_distance_m, 0.0, 100.0);
  r.getInRange("odometry_check", "outlier_max_fraction", oc.outlier_max_fraction, 0.0, 1.0);

  match::MatchParams& m = c.localizer.tracking.match;
  r.getInRange("match", "lc_m", m.lc_m, 0.01, 100);
  r.getInRange("match", "inlier_threshold_m", m.inlier_threshold_m, 0.0001, 10);
  r.getInRange("match", "k_xy", m.k_xy, 1e-12, 1000.0);
  r.getInRange("match", "k_theta", m.k_theta, 1e-12, 1000.0);
  r.getInRange("match", "hessian_step_xy_m", m.hessian_step_xy_m, 1e-05, 1);
  r.getInRange("match", "hessian_step_theta_rad", m.hessian_step_theta_rad, 1e-06, 1);
  r.getInRange("match", "variance_max_xy_m2", m.variance_max_xy_m2, 1e-09, 1000000.0);
  r.getInRange("match", "variance_max_theta_rad2", m.variance_max_theta_rad2, 1e-09, 1000.0);
  r.getInRange("match", "variance_min_xy_m2", m.variance_min_xy_m2, 0.0, 1.0);
  r.getInRange("match", "variance_min_theta_rad2", m.variance_min_theta_rad2, 0.0, 1.0);

  match::RpropParams& p = m.rprop;
  r.getInRange("rprop", "eta_plus", p.eta_plus, 1.0001, 10);
  r.getInRange("rprop", "eta_minus", p.eta_minus, 0.01, 0.9999);
  r.getInRange("rprop", "step_init_xy_m", p.step_init_xy_m, 1e-06, 10);
  r.getInRange("rprop", "step_min_xy_m", p.step_min_xy_m, 0, 1);
  r.getInRange("rprop", "step_max_xy_m", p.step_max_xy_m, 1e-06, 100);
  r.getDegreesInRange("rprop", "step_init_theta_deg", p.step_init_theta_rad, 1e-06, 180);
  r.getDegreesInRange("rprop", "step_min_theta_deg", p.step_min_theta_rad, 0, 180);
  r.getDegreesInRange("rprop", "step_max_theta_deg", p.step_max_theta_rad, 1e-06, 180);
  r.getInRange("rprop", "max_iterations", p.max_iterations, 1, 100000);
  r.getInRange("rprop", "tolerance_xy_m", p.tolerance_xy_m, 0, 1);
  r.getDegreesInRange("rprop", "tolerance_theta_deg", p.tolerance_theta_rad, 0, 90);

  global::GlobalParams& g = c.localizer.global;  // METHOD §4, docs/global-localisation.md
  r.getInRange("global", "grid_spacing_m", g.grid_spacing_m, 0.05, 100);
  r.getInRange("global", "min_clearance_m", g.min_clearance_m, 0, 10);
  r.getInRange("global", "headings_without_compass", g.headings_without_compass, 1, 3600);
  r.getDegreesInRange("global", "alpha_lost_deg", g.alpha_lost_rad, 0, 180);
  r.getInRange("global", "t_lost_s", g.t_lost_s, 0, 3600);
  r.getInRange("global", "compass_filter_tau_s", g.compass_filter_tau_s, 0, 3600);
  r.getInRange("global", "compass_max_age_s", g.compass_max_age_s, 0, 3600);
  r.getDegreesInRange("global", "compass_offset_deg", g.compass_offset_rad, -360, 360);
  r.getInRange("global", "compass_wait_s", g.compass_wait_s, 0, 3600);
  r.getInRange("global", "d_merge_m", g.d_merge_m, 0, 100);
  r.getDegreesInRange("global", "alpha_merge_deg", g.alpha_merge_rad, 0, 180);
  r.getInRange("global", "t_conv_s", g.t_conv_s, 0, 3600);
  r.getInRange("global", "delta_h", g.delta_h, 0, 1000000);
  r.get("global", "convergence_counts_extensions", g.convergence_counts_extensions);
  r.getInRange("global", "score_ratio", g.score_ratio, 0, 1);
  r.getInRange("global", "h_score", g.h_score, 0, 1000000);
  r.getInRange("global", "score_min_inlier_fraction", g.score_min_inlier_fraction, 0, 1);
  r.getInRange("global", "polish_radius_m", g.polish_radius_m, 0, 5);
  r.getInRange("global", "polish_step_m", g.polish_step_m, 0.001, 5);
  r.getDegreesInRange("global", "polish_heading_deg", g.polish_heading_rad, 0, 180);
  r.getDegreesInRange("global", "polish_heading_step_deg", g.polish_heading_step_rad, 0.01, 180);
  r.getInRange("global", "polish_distinct_m", g.polish_distinct_m, 0, 100);
  r.getDegreesInRange("global", "polish_distinct_deg", g.polish_distinct_rad, 0, 180);
  r.getInRange("global", "decision_sigma_fraction", g.decision_sigma_fraction, 0, 100);
  r.getInRange("global", "cycle_point_budget", g.cycle_point_budget, 1, 1000000000);
  r.getInRange("global", "min_points_per_hypothesis", g.min_points_per_hypothesis, 1, 1000000);
  r.getInRange("global", "max_points_per_hypothesis", g.max_points_per_hypothesis, 1, 1000000);
  r.getInRange("global", "max_iterations_per_cycle", g.max_iterations_per_cycle, 1, 100000);
  r.getInRange("global", "cost_filter_tau_s", g.cost_filter_tau_s, 0, 3600);
  r.getInRange("global", "prune_cost_ratio", g.prune_cost_ratio, 1, 1000);
  r.getInRange("global", "prune_cost_margin", g.prune_cost_margin, 0, 1000000);
  r.getInRange("global", "prune_time_s", g.prune_time_s, 0, 3600);
  r.getInRange("global", "off_free_time_s", g.off_free_time_s, 0, 3600);
  r.getInRange("global", "compass_attempt_timeout_s", g.compass_attempt_timeout_s, 0, 1000000);
  r.getInRange("global", "threads", g.threads, 0, 256);

  localize::LostParams& l = c.localizer.lost;
  r.get("lost", "enabled", l.enabled);
  r.getInRange("lost", "min_inlier_fraction", l.min_inlier_fraction, 0, 1);
  r.getInRange("lost", "filter_tau_s", l.filter_tau_s, 0, 3600);
  r.getInRange("lost", "time_s", l.time_s, 0, 3600);
  r.getInRange("lost", "evidence_inlier_fraction", l.evidence_inlier_fraction, 0, 1);
  r.getInRange("lost", "evidence_limit", l.evidence_limit, 0, 3600);
  r.getInRange("lost", "evidence_max_step_s", l.evidence_max_step_s, 0.001, 3600);
  r.getInRange("lost", "evidence_min_scans", l.evidence_min_scans, 1, 1000000);
  r.getInRange("lost", "compass_trust_s", l.compass_trust_s, 0, 1000000);

  evaluation::ReferenceCompassParams& rc = c.compass;
  r.getDegreesInRange("compass", "sigma_deg", rc.sigma_rad, 0, 180);
  r.getDegreesInRange("compass", "bias_deg", rc.bias_rad, -180, 180);
  int seed = static_cast<int>(rc.seed);
  r.get("compass", "seed", seed);
  rc.seed = static_cast<std::uint32_t>(seed);
  r.getInRange("compass", "max_gap_s", rc.max_gap_s, 0, 1000000);
  std::string bursts;
  r.get("compass", "bursts", bursts);
  if (!bursts.empty()) rc.bursts = parseBursts(r, bursts);

  const io::IniDocument& doc = r.document();
  if (doc.hasSection("mirror")) {
    vision::VisionParams v;
    vision::readVisionParams(r, v);
    c.vision = v;
    lg.read_images = true;
  } else if (doc.hasSection("lut") || doc.hasSection("scan")) {
    const std::string s = doc.hasSection("lut") ? "lut" : "scan";
    throw io::ConfigError(doc.name(), "line " + std::to_string(doc.section(s)->line),
                          "[" + s + "] without a [mirror] section: the camera needs its mirror calibration");
  }
}

LocalizeConfig loadLocalizeConfig(const std::string& path) {
  LocalizeConfig c;
  io::ConfigReader reader(io::IniDocument::load(path));
  readConfig(reader, c);
  reader.rejectUnknown();
  return c;
}

}  // namespace pm::config
