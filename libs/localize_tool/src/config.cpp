#include "pm/localize_tool/config.hpp"

namespace pm::localize_tool {

void readConfig(io::ConfigReader& r, LocalizeConfig& c) {
  ReplayParams& lg = c.replay;
  r.get("log", "sensor_label", lg.sensor_label);
  r.get("log", "carmen_range_max_m", lg.carmen_range_max_m);
  r.get("log", "max_time_backwards_s", lg.max_time_backwards_s);

  r.get("laser", "range_min_m", c.laser.range_min_m);
  r.get("laser", "decimation", c.laser.decimation);

  localize::TrackingParams& t = c.localizer.tracking;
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

  track::OdometryModelParams& o = c.localizer.odometry;
  r.get("odometry", "sigma_d_per_m", o.sigma_d_per_m);
  r.getDegrees("odometry", "sigma_dtheta_per_m_deg", o.sigma_dtheta_per_m);
  r.get("odometry", "sigma_theta_per_rad", o.sigma_theta_per_rad);
  r.get("odometry", "q_floor_xy_m2", o.q_floor_xy_m2);
  r.get("odometry", "q_floor_theta_rad2", o.q_floor_theta_rad2);

  match::MatchParams& m = c.localizer.match;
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
}

LocalizeConfig loadLocalizeConfig(const std::string& path) {
  LocalizeConfig c;
  io::ConfigReader reader(io::IniDocument::load(path));
  readConfig(reader, c);
  reader.rejectUnknown();
  return c;
}

}  // namespace pm::localize_tool
