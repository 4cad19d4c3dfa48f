#pragma once
// A simulated MSL robot run: an omnidirectional-drive robot driving between random
// waypoints at up to max_speed_mps while turning independently, wheel odometry with
// scale errors, noise and slip, a compass with noise and a local magnetic disturbance,
// moving black robots and a ball; one camera image per frame (render.hpp) with the true
// pose. Deterministic for a seed. No file I/O (rawlog_writer.hpp writes a run).

#include <random>
#include <vector>

#include "pm/common/pose.hpp"
#include "pm/sim_msl/render.hpp"

namespace pm::sim_msl {

struct MslSimParams {
  double seconds = 10.0;
  unsigned seed = 1;
  double frame_rate_hz = 25.0;      // camera; odometry and compass come with every frame
  double max_speed_mps = 3.0;
  double max_accel_mps2 = 3.0;
  double max_yaw_rate_radps = 3.0;
  double max_yaw_accel_radps2 = 6.0;
  double margin_m = 0.6;            // waypoints stay this far inside the outer lines
  // Odometry (omni wheels): per-axis scale errors, white noise on the body velocity,
  // and slip: with rate slip_rate_hz, for slip_duration_s the wheels report
  // (1 + slip_fraction) x the motion.
  double odom_scale_error = 0.02;
  double odom_yaw_scale_error = 0.015;
  double odom_noise_mps = 0.03;
  double odom_yaw_noise_radps = 0.02;
  double slip_rate_hz = 0.3;
  double slip_fraction = 0.15;
  double slip_duration_s = 0.3;
  // Compass (magnetometer): noise, and a disturbance near one goal (steel in the stand)
  // of compass_disturbance_deg at its centre, falling off over compass_disturbance_radius_m.
  double compass_sigma_deg = 2.0;
  double compass_disturbance_deg = 12.0;
  double compass_disturbance_radius_m = 2.0;
  int robots = 4;  // other (black) robots, wandering slowly
  RenderParams render;
};

struct SimFrame {
  double t = 0.0;          // seconds from the start of the run
  Pose2D truth;            // world frame (origin centre spot, x along the field)
  Pose2D odometry;         // cumulative, in the odometry's own frame (starts at 0)
  double compass_rad = 0;  // heading in the world frame, as the magnetometer reports it
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();  // world (m/s)
  double yaw_rate = 0.0;
  cv::Mat image;   // CV_8UC3
  cv::Mat classes; // true class per pixel (only when asked for)
};

class MslSimulator {
 public:
  MslSimulator(const mapbuild::MslFieldSpec& field, const vision::MirrorParams& mirror,
               MslSimParams params);
  // The run: frames at frame_rate_hz for `seconds`. with_classes: every frame_classes_every-th
  // frame also carries the true class image (0 = none).
  std::size_t frameCount() const;
  SimFrame frame(std::size_t k, bool with_classes = false);  // in order, k = 0, 1, ...
  const OmniRenderer& renderer() const { return renderer_; }
  const MslSimParams& params() const { return params_; }

 private:
  void stepTo(double t);
  void newWaypoint();

  MslSimParams params_;
  OmniRenderer renderer_;
  std::mt19937 rng_;
  double t_ = 0.0;
  Pose2D pose_;
  Eigen::Vector2d vel_ = Eigen::Vector2d::Zero();
  double yaw_rate_ = 0.0;
  Eigen::Vector2d waypoint_ = Eigen::Vector2d::Zero();
  double target_heading_ = 0.0;
  double next_heading_change_ = 0.0;
  Pose2D odom_;
  double scale_x_ = 1, scale_y_ = 1, scale_w_ = 1;
  double slip_until_ = -1.0;
  SceneState scene_;
  std::vector<Eigen::Vector2d> robot_vel_;
  std::size_t next_frame_ = 0;
};

}  // namespace pm::sim_msl
