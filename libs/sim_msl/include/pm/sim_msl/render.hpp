#pragma once
// Omnidirectional camera images of an MSL field, rendered through the vision's mirror
// model (pm/vision/mirror.hpp): each pixel sees the floor point the model maps it to.
// Green carpet with texture and uneven lighting, white lines of the field INI's width
// (rasterised by pm-map-build's MSL code at 1/10 of the line width), goals with white
// posts, black robots hiding what is behind them, an orange ball, vignetting, sensor
// noise, and motion blur (the exposure integrated over sub-frames) when moving or
// turning fast. Also the true class of every pixel, for labelled LUT samples.

#include <random>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "pm/common/pose.hpp"
#include "pm/field/grid2d.hpp"
#include "pm/mapbuild/msl_field.hpp"
#include "pm/vision/mirror.hpp"

namespace pm::sim_msl {

// The camera of the simulated robot: 656 x 494 (the paper's Merlin F033C), its mirror
// mapping radius r (px) to floor distance 0.005 r + 5e-7 r^3 (m), marks every 15 px.
// configs/msl.ini's [mirror] section holds the same marks.
vision::MirrorParams defaultMirror();
constexpr int kImageWidth = 656;
constexpr int kImageHeight = 494;

struct RenderParams {
  double body_radius_px = 40.0;     // the robot's own body, black in the image
  double strut_angle_deg = 270.0;   // mirror mount, a dark bar (image angle)
  double strut_half_width_deg = 3.0;
  double camera_height_m = 0.7;     // for what a robot or a post hides
  double exposure_s = 0.008;        // motion blur integrates over this
  double noise_sigma = 3.0;         // per channel, 8-bit units
  double vignetting = 0.12;         // brightness loss at the outer radius
  int supersampling = 1;            // per axis (the classes are binary per pixel anyway)
};

struct Obstacle {
  Eigen::Vector2d position;  // world (m)
  double radius_m = 0.26;
};

struct SceneState {
  Eigen::Vector2d ball{1.0, 1.0};
  std::vector<Obstacle> robots;
};

class OmniRenderer {
 public:
  OmniRenderer(const mapbuild::MslFieldSpec& field, const vision::MirrorParams& mirror,
               RenderParams params = {}, unsigned seed = 1);

  // The camera image (CV_8UC3) with the robot at `pose`, moving with (vx, vy) in the world
  // and turning at yaw_rate during the exposure. `classes` (optional) gets the true class
  // per pixel (CV_8UC1, ColourClass values) at the central instant.
  cv::Mat render(const Pose2D& pose, const Eigen::Vector2d& velocity, double yaw_rate,
                 const SceneState& scene, std::mt19937& rng, cv::Mat* classes = nullptr) const;

  const vision::MirrorModel& mirror() const { return mirror_; }
  const mapbuild::MslFieldSpec& field() const { return field_; }

 private:
  struct Ray {
    float u, v;      // floor point in the robot frame
    float cu, su;    // robot-frame direction (unit vector)
    float dist;      // floor distance
  };
  // Colour (BGR, float) and class of a world floor point seen along a robot-frame ray.
  cv::Vec3f shade(const Pose2D& pose, const Ray& ray, const SceneState& scene,
                  std::uint8_t* cls) const;

  mutable double cos_ = 1, sin_ = 0;  // of the sub-frame's heading (render is single-threaded)
  mapbuild::MslFieldSpec field_;
  vision::MirrorModel mirror_;
  RenderParams params_;
  pm::field::OccupancyGrid2D lines_;  // occupied = white line
  static constexpr double kGainRes = 0.02;  // m per cell of the gain maps
  cv::Mat gain_carpet_, gain_line_;         // CV_32F lighting x texture over the hall
  double gain_origin_x_ = 0, gain_origin_y_ = 0;
  cv::Mat noise_;                           // CV_32FC3 noise bank
  // Per pixel and sub-sample: the ray, or body / rim / strut (kind).
  std::vector<Ray> rays_;
  std::vector<std::uint8_t> kind_;  // per pixel: 0 floor, 1 body, 2 outside the mirror, 3 strut
};

}  // namespace pm::sim_msl
