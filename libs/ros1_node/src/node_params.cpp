#include "pm/ros1_node/node_params.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "pm/common/params.hpp"

namespace pm::ros1_node {
namespace {

std::string typeName(const ParamValue& v) {
  if (std::holds_alternative<bool>(v)) return "a boolean";
  if (std::holds_alternative<int>(v)) return "an integer";
  if (std::holds_alternative<double>(v)) return "a number";
  if (std::holds_alternative<std::string>(v)) return "a string";
  return std::get<OtherValue>(v).type;
}

double asDouble(const std::string& key, const ParamValue& v) {
  if (const auto* d = std::get_if<double>(&v)) return *d;
  if (const auto* i = std::get_if<int>(&v)) return *i;
  throw ParamError(key, "a number", typeName(v));
}

bool asBool(const std::string& key, const ParamValue& v) {
  if (const auto* b = std::get_if<bool>(&v)) return *b;
  throw ParamError(key, "true or false", typeName(v));
}

// tf2 frame ids carry no leading '/' (AMCL strips it as well).
std::string asFrame(const std::string& key, const ParamValue& v) {
  const auto* s = std::get_if<std::string>(&v);
  if (!s) throw ParamError(key, "a frame name", typeName(v));
  std::string f = *s;
  if (!f.empty() && f[0] == '/') f.erase(0, 1);
  return f;
}

std::string asString(const std::string& key, const ParamValue& v) {
  if (const auto* s = std::get_if<std::string>(&v)) return *s;
  throw ParamError(key, "a string", typeName(v));
}

using Setter = std::function<void(const std::string&, const ParamValue&, NodeParams&)>;

const std::map<std::string, Setter>& setters() {
  static const std::map<std::string, Setter> s = {
      {"global_frame_id",
       [](auto& k, auto& v, NodeParams& p) { p.global_frame_id = asFrame(k, v); }},
      {"odom_frame_id", [](auto& k, auto& v, NodeParams& p) { p.odom_frame_id = asFrame(k, v); }},
      {"base_frame_id", [](auto& k, auto& v, NodeParams& p) { p.base_frame_id = asFrame(k, v); }},
      {"tf_broadcast", [](auto& k, auto& v, NodeParams& p) { p.tf_broadcast = asBool(k, v); }},
      {"transform_tolerance",
       [](auto& k, auto& v, NodeParams& p) { p.transform_tolerance = asDouble(k, v); }},
      {"config", [](auto& k, auto& v, NodeParams& p) { p.config = asString(k, v); }},
      {"map_file", [](auto& k, auto& v, NodeParams& p) { p.map_file = asString(k, v); }},
      {"use_map_topic", [](auto& k, auto& v, NodeParams& p) { p.use_map_topic = asBool(k, v); }},
      {"first_map_only", [](auto& k, auto& v, NodeParams& p) { p.first_map_only = asBool(k, v); }},
      {"save_pose_rate",
       [](auto& k, auto& v, NodeParams& p) { p.save_pose_rate = asDouble(k, v); }},
      {"use_imu", [](auto& k, auto& v, NodeParams& p) { p.use_imu = asBool(k, v); }},
      {"smooth_corrections_s",
       [](auto& k, auto& v, NodeParams& p) { p.smooth_corrections_s = asDouble(k, v); }},
  };
  return s;
}

const std::vector<std::string> kInitialKeys = {"initial_pose_x", "initial_pose_y",
                                               "initial_pose_a", "initial_cov_xx",
                                               "initial_cov_yy", "initial_cov_aa"};

void readInitialPose(const ParamMap& values, NodeParams& p) {
  double v[6] = {0, 0, 0, kAmclInitialCovXY, kAmclInitialCovXY, kAmclInitialCovA};
  bool any = false;
  for (std::size_t i = 0; i < kInitialKeys.size(); ++i) {
    const auto it = values.find(kInitialKeys[i]);
    if (it == values.end()) continue;
    v[i] = asDouble(kInitialKeys[i], it->second);
    any = true;
  }
  if (!any) return;
  command::PoseWithCovariance pose;
  pose.pose = {v[0], v[1], v[2]};
  pose.covariance = Eigen::Vector3d(v[3], v[4], v[5]).asDiagonal();
  p.initial_pose = pose;
}

}  // namespace

const std::vector<std::string>& amclParamsWithoutEquivalent() {
  static const std::vector<std::string> names = {"min_particles",
                                                 "max_particles",
                                                 "kld_err",
                                                 "kld_z",
                                                 "update_min_d",
                                                 "update_min_a",
                                                 "resample_interval",
                                                 "recovery_alpha_slow",
                                                 "recovery_alpha_fast",
                                                 "gui_publish_rate",
                                                 "selective_resampling",
                                                 "laser_min_range",
                                                 "laser_max_range",
                                                 "laser_max_beams",
                                                 "laser_z_hit",
                                                 "laser_z_short",
                                                 "laser_z_max",
                                                 "laser_z_rand",
                                                 "laser_sigma_hit",
                                                 "laser_lambda_short",
                                                 "laser_likelihood_max_dist",
                                                 "laser_model_type",
                                                 "do_beamskip",
                                                 "beam_skip_distance",
                                                 "beam_skip_threshold",
                                                 "beam_skip_error_threshold",
                                                 "odom_model_type",
                                                 "odom_alpha1",
                                                 "odom_alpha2",
                                                 "odom_alpha3",
                                                 "odom_alpha4",
                                                 "odom_alpha5",
                                                 "restore_defaults",
                                                 // AMCL 1.17.3: a filter update forced after
                                                 // initialpose / set_map
                                                 "force_update_after_initialpose",
                                                 "force_update_after_set_map"};
  return names;
}

void NodeParams::validate() const {
  checkThat(!global_frame_id.empty(), "global_frame_id", "a frame name");
  checkThat(!odom_frame_id.empty(), "odom_frame_id", "a frame name");
  checkThat(!base_frame_id.empty(), "base_frame_id", "a frame name");
  checkThat(global_frame_id != odom_frame_id && odom_frame_id != base_frame_id &&
                global_frame_id != base_frame_id,
            "odom_frame_id", "three different frames for global, odometry and base");
  checkRange("transform_tolerance", transform_tolerance, 0.0, 2.0);  // AMCL's reconfigure range
  checkThat(save_pose_rate == -1.0 || (save_pose_rate > 0.0 && save_pose_rate <= 10.0),
            "save_pose_rate", "-1 (never) or a rate in (0, 10] Hz");
  checkRange("smooth_corrections_s", smooth_corrections_s, 0.0, 10.0);
  checkThat(!config.empty(), "config", "the pm INI file (e.g. configs/radish.ini)");
  checkThat(use_map_topic || !map_file.empty(), "map_file",
            "a .pmmap file, or use_map_topic = true");
  if (initial_pose) {
    const Pose2D& x = initial_pose->pose;
    checkRange("initial_pose_x", x.x, -command::kMaxPositionM, command::kMaxPositionM);
    checkRange("initial_pose_y", x.y, -command::kMaxPositionM, command::kMaxPositionM);
    checkRange("initial_pose_a", x.theta, -command::kMaxAngleRad, command::kMaxAngleRad);
    const Eigen::Matrix3d& c = initial_pose->covariance;
    for (int i = 0; i < 3; ++i) {
      const char* key = i == 0 ? "initial_cov_xx" : (i == 1 ? "initial_cov_yy" : "initial_cov_aa");
      checkRange(key, c(i, i), std::numeric_limits<double>::min(), 1e6);  // positive definite
    }
  }
}

ReadParams readNodeParams(const ParamMap& values) {
  ReadParams out;
  const auto& ignored = amclParamsWithoutEquivalent();
  for (const auto& [key, value] : values) {
    if (const auto it = setters().find(key); it != setters().end()) {
      it->second(key, value, out.params);
    } else if (std::find(ignored.begin(), ignored.end(), key) != ignored.end()) {
      out.ignored.push_back(key);
    } else if (std::find(kInitialKeys.begin(), kInitialKeys.end(), key) == kInitialKeys.end()) {
      throw ParamError(key, "a parameter of pm_localize_node or of AMCL (docs/ros.md)");
    }
  }
  readInitialPose(values, out.params);
  out.params.validate();
  return out;
}

}  // namespace pm::ros1_node
