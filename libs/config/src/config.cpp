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

}  // namespace

void readConfig(io::ConfigReader& r, LocalizeConfig& c) {
  replay::ReplayParams& lg = c.replay;
  r.get("log", "sensor_label", lg.sensor_label);
  r.get("log", "carmen_range_max_m", lg.carmen_range_max_m);
  r.get("log", "max_time_backwards_s", lg.max_time_backwards_s);
  r.get("log", "compass_label", lg.compass_label);
  r.get("log", "camera_label", lg.camera_label);

  r.get("laser", "range_min_m", c.laser.range_min_m);
  r.get("laser", "decimation", c.laser.decimation);

  track::TrackingParams& t = c.localizer.tracking.tracking;
  r.get("tracking", "init_sigma_xy_m", t.init_sigma_xy_m);
  r.getDegrees("tracking", "init_sigma_theta_deg", t.init_sigma_theta_rad);
  r.get("tracking", "no_odometry_sigma_xy_m", t.no_odometry_sigma_xy_m);
  r.getDegrees("tracking", "no_odometry_sigma_theta_deg", t.no_odometry_sigma_theta_rad);
  r.get("tracking", "min_points", t.min_points);
  r.get("tracking", "min_inlier_fraction", t.min_inlier_fraction);
  r.get("tracking", "max_correction_xy_m", t.max_correction_xy_m);
  r.getDegrees("tracking", "max_correction_theta_deg", t.max_correction_theta_rad);
  r.get("tracking", "large_correction_min_inlier_fraction",
        t.large_correction_min_inlier_fraction);

  track::OdometryModelParams& o = c.localizer.tracking.odometry;
  r.get("odometry", "sigma_d_per_m", o.sigma_d_per_m);
  r.getDegrees("odometry", "sigma_dtheta_per_m_deg", o.sigma_dtheta_per_m);
  r.get("odometry", "sigma_theta_per_rad", o.sigma_theta_per_rad);
  r.get("odometry", "q_floor_xy_m2", o.q_floor_xy_m2);
  r.get("odometry", "q_floor_theta_rad2", o.q_floor_theta_rad2);
  r.get("odometry", "omnidirectional", o.omnidirectional);

  match::MatchParams& m = c.localizer.tracking.match;
  r.get("match", "lc_m", m.lc_m);
  r.get("match", "inlier_threshold_m", m.inlier_threshold_m);
  r.get("match", "k_xy", m.k_xy);
  r.get("match", "k_theta", m.k_theta);
  r.get("match", "hessian_step_xy_m", m.hessian_step_xy_m);
  r.get("match", "hessian_step_theta_rad", m.hessian_step_theta_rad);
  r.get("match", "variance_max_xy_m2", m.variance_max_xy_m2);
  r.get("match", "variance_max_theta_rad2", m.variance_max_theta_rad2);

  match::RpropParams& p = m.rprop;
  r.get("rprop", "eta_plus", p.eta_plus);
  r.get("rprop", "eta_minus", p.eta_minus);
  r.get("rprop", "step_init_xy_m", p.step_init_xy_m);
  r.get("rprop", "step_min_xy_m", p.step_min_xy_m);
  r.get("rprop", "step_max_xy_m", p.step_max_xy_m);
  r.getDegrees("rprop", "step_init_theta_deg", p.step_init_theta_rad);
  r.getDegrees("rprop", "step_min_theta_deg", p.step_min_theta_rad);
  r.getDegrees("rprop", "step_max_theta_deg", p.step_max_theta_rad);
  r.get("rprop", "max_iterations", p.max_iterations);
  r.get("rprop", "tolerance_xy_m", p.tolerance_xy_m);
  r.getDegrees("rprop", "tolerance_theta_deg", p.tolerance_theta_rad);

  global::GlobalParams& g = c.localizer.global;  // METHOD §4, docs/global-localisation.md
  r.get("global", "grid_spacing_m", g.grid_spacing_m);
  r.get("global", "min_clearance_m", g.min_clearance_m);
  r.get("global", "headings_without_compass", g.headings_without_compass);
  r.getDegrees("global", "alpha_lost_deg", g.alpha_lost_rad);
  r.get("global", "t_lost_s", g.t_lost_s);
  r.get("global", "compass_filter_tau_s", g.compass_filter_tau_s);
  r.get("global", "compass_max_age_s", g.compass_max_age_s);
  r.getDegrees("global", "compass_offset_deg", g.compass_offset_rad);
  r.get("global", "compass_wait_s", g.compass_wait_s);
  r.get("global", "d_merge_m", g.d_merge_m);
  r.getDegrees("global", "alpha_merge_deg", g.alpha_merge_rad);
  r.get("global", "t_conv_s", g.t_conv_s);
  r.get("global", "delta_h", g.delta_h);
  r.get("global", "convergence_counts_extensions", g.convergence_counts_extensions);
  r.get("global", "score_ratio", g.score_ratio);
  r.get("global", "h_score", g.h_score);
  r.get("global", "score_min_inlier_fraction", g.score_min_inlier_fraction);
  r.get("global", "polish_radius_m", g.polish_radius_m);
  r.get("global", "polish_step_m", g.polish_step_m);
  r.getDegrees("global", "polish_heading_deg", g.polish_heading_rad);
  r.getDegrees("global", "polish_heading_step_deg", g.polish_heading_step_rad);
  r.get("global", "polish_distinct_m", g.polish_distinct_m);
  r.getDegrees("global", "polish_distinct_deg", g.polish_distinct_rad);
  r.get("global", "decision_sigma_fraction", g.decision_sigma_fraction);
  r.get("global", "cycle_point_budget", g.cycle_point_budget);
  r.get("global", "min_points_per_hypothesis", g.min_points_per_hypothesis);
  r.get("global", "max_points_per_hypothesis", g.max_points_per_hypothesis);
  r.get("global", "max_iterations_per_cycle", g.max_iterations_per_cycle);
  r.get("global", "cost_filter_tau_s", g.cost_filter_tau_s);
  r.get("global", "prune_cost_ratio", g.prune_cost_ratio);
  r.get("global", "prune_cost_margin", g.prune_cost_margin);
  r.get("global", "prune_time_s", g.prune_time_s);
  r.get("global", "off_free_time_s", g.off_free_time_s);
  r.get("global", "compass_attempt_timeout_s", g.compass_attempt_timeout_s);

  localize::LostParams& l = c.localizer.lost;
  r.get("lost", "enabled", l.enabled);
  r.get("lost", "min_inlier_fraction", l.min_inlier_fraction);
  r.get("lost", "filter_tau_s", l.filter_tau_s);
  r.get("lost", "time_s", l.time_s);
  r.get("lost", "compass_trust_s", l.compass_trust_s);

  evaluation::ReferenceCompassParams& rc = c.compass;
  r.getDegrees("compass", "sigma_deg", rc.sigma_rad);
  r.getDegrees("compass", "bias_deg", rc.bias_rad);
  int seed = static_cast<int>(rc.seed);
  r.get("compass", "seed", seed);
  rc.seed = static_cast<std::uint32_t>(seed);
  r.get("compass", "max_gap_s", rc.max_gap_s);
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
