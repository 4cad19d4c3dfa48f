#include "pm/sim_msl/simulator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace pm::sim_msl {

namespace {
constexpr double kDt = 0.002;  // integration step (s)
}

MslSimulator::MslSimulator(const mapbuild::MslFieldSpec& field, const vision::MirrorParams& mirror,
                           MslSimParams params)
    : params_(params), renderer_(field, mirror, params.render, params.seed), rng_(params.seed) {
  if (!(params.seconds > 0) || !(params.frame_rate_hz > 0) || !(params.max_speed_mps > 0)) {
    throw std::invalid_argument("MSL simulator: seconds, frame_rate_hz and max_speed_mps must be > 0");
  }
  std::uniform_real_distribution<double> ux(-field.length_m / 2 + params.margin_m,
                                            field.length_m / 2 - params.margin_m),
      uy(-field.width_m / 2 + params.margin_m, field.width_m / 2 - params.margin_m),
      ua(-kPi, kPi);
  pose_ = {ux(rng_), uy(rng_), ua(rng_)};
  target_heading_ = pose_.theta;
  std::normal_distribution<double> n(0, 1);
  scale_x_ = 1 + params.odom_scale_error * n(rng_);
  scale_y_ = 1 + params.odom_scale_error * n(rng_);
  scale_w_ = 1 + params.odom_yaw_scale_error * n(rng_);
  for (int i = 0; i < params.robots; ++i) {
    Obstacle o;
    for (int tries = 0; tries < 100; ++tries) {
      o.position = {ux(rng_), uy(rng_)};
      if ((o.position - Eigen::Vector2d(pose_.x, pose_.y)).norm() > 1.5) break;
    }
    scene_.robots.push_back(o);
    robot_vel_.push_back(Eigen::Vector2d(n(rng_), n(rng_)) * 0.3);
  }
  scene_.ball = {ux(rng_), uy(rng_)};
  newWaypoint();
}

std::size_t MslSimulator::frameCount() const {
  return std::size_t(std::floor(params_.seconds * params_.frame_rate_hz)) + 1;
}

void MslSimulator::newWaypoint() {
  const auto& f = renderer_.field();
  std::uniform_real_distribution<double> ux(-f.length_m / 2 + params_.margin_m, f.length_m / 2 - params_.margin_m),
      uy(-f.width_m / 2 + params_.margin_m, f.width_m / 2 - params_.margin_m);
  for (int tries = 0; tries < 50; ++tries) {  // far enough to reach full speed
    waypoint_ = {ux(rng_), uy(rng_)};
    if ((waypoint_ - Eigen::Vector2d(pose_.x, pose_.y)).norm() > 4.0) break;
  }
}

void MslSimulator::stepTo(double t_end) {
  std::normal_distribution<double> n(0, 1);
  std::uniform_real_distribution<double> u01(0, 1);
  const auto& f = renderer_.field();
  while (t_ + 1e-12 < t_end) {
    const double dt = std::min(kDt, t_end - t_);
    // Translation: toward the waypoint, braking to arrive, limited acceleration.
    const Eigen::Vector2d to = waypoint_ - Eigen::Vector2d(pose_.x, pose_.y);
    const double dist = to.norm();
    if (dist < 0.3) newWaypoint();
    const double v_max = std::min(params_.max_speed_mps, std::sqrt(2 * params_.max_accel_mps2 * dist));
    const Eigen::Vector2d v_want = dist > 1e-9 ? Eigen::Vector2d(to / dist * v_max) : Eigen::Vector2d::Zero();
    Eigen::Vector2d dv = v_want - vel_;
    const double dv_max = params_.max_accel_mps2 * dt;
    if (dv.norm() > dv_max) dv *= dv_max / dv.norm();
    vel_ += dv;
    // Rotation: toward a heading that changes every 1-3 s.
    if (t_ >= next_heading_change_) {
      target_heading_ = wrapAngle(pose_.theta + (u01(rng_) * 2 - 1) * kPi);
      next_heading_change_ = t_ + 1.0 + 2.0 * u01(rng_);
    }
    const double err = wrapAngle(target_heading_ - pose_.theta);
    const double w_want = std::clamp(3.0 * err, -params_.max_yaw_rate_radps, params_.max_yaw_rate_radps);
    yaw_rate_ += std::clamp(w_want - yaw_rate_, -params_.max_yaw_accel_radps2 * dt,
                            params_.max_yaw_accel_radps2 * dt);
    // Odometry: the body-frame motion as the wheels measure it.
    const double c = std::cos(pose_.theta), s = std::sin(pose_.theta);
    const double bx = c * vel_.x() + s * vel_.y(), by = -s * vel_.x() + c * vel_.y();
    if (slip_until_ < t_ && u01(rng_) < params_.slip_rate_hz * dt) slip_until_ = t_ + params_.slip_duration_s;
    const double slip = t_ < slip_until_ ? 1 + params_.slip_fraction : 1.0;
    const double sdt = std::sqrt(dt);
    const double mx = (bx * scale_x_ * slip) * dt + params_.odom_noise_mps * sdt * n(rng_) * 0.1;
    const double my = (by * scale_y_ * slip) * dt + params_.odom_noise_mps * sdt * n(rng_) * 0.1;
    const double mw = (yaw_rate_ * scale_w_ * slip) * dt + params_.odom_yaw_noise_radps * sdt * n(rng_) * 0.1;
    odom_ = compose(odom_, Pose2D{mx, my, mw});
    // True motion.
    pose_.x += vel_.x() * dt;
    pose_.y += vel_.y() * dt;
    pose_.theta = wrapAngle(pose_.theta + yaw_rate_ * dt);
    // The other robots wander and bounce off the field's edge.
    for (std::size_t i = 0; i < scene_.robots.size(); ++i) {
      Eigen::Vector2d& p = scene_.robots[i].position;
      p += robot_vel_[i] * dt;
      if (std::abs(p.x()) > f.length_m / 2) robot_vel_[i].x() *= -1;
      if (std::abs(p.y()) > f.width_m / 2) robot_vel_[i].y() *= -1;
    }
    t_ += dt;
  }
}

SimFrame MslSimulator::frame(std::size_t k, bool with_classes) {
  if (k != next_frame_) throw std::logic_error("MslSimulator::frame: frames must be asked for in order");
  ++next_frame_;
  stepTo(double(k) / params_.frame_rate_hz);
  SimFrame fr;
  fr.t = t_;
  fr.truth = pose_;
  fr.odometry = odom_;
  fr.velocity = vel_;
  fr.yaw_rate = yaw_rate_;
  std::normal_distribution<double> n(0, 1);
  const double a = renderer_.field().length_m / 2;
  const double dist = std::hypot(pose_.x - a, pose_.y);  // disturbance at the +x goal
  const double r = params_.compass_disturbance_radius_m;
  fr.compass_rad = wrapAngle(pose_.theta + deg2rad(params_.compass_sigma_deg) * n(rng_) +
                             deg2rad(params_.compass_disturbance_deg) * std::exp(-dist * dist / (2 * r * r)));
  fr.image = renderer_.render(pose_, vel_, yaw_rate_, scene_, rng_, with_classes ? &fr.classes : nullptr);
  return fr;
}

}  // namespace pm::sim_msl
