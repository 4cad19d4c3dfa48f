#include "pm/sim_msl/render.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "pm/vision/colour_lut.hpp"

namespace pm::sim_msl {

using vision::ColourClass;

vision::MirrorParams defaultMirror() {
  vision::MirrorParams m;
  m.centre_x_px = 328;
  m.centre_y_px = 247;
  m.forward_angle_deg = 90;
  for (double r = 30; r <= 240; r += 15) {
    m.calibration_radius_px.push_back(r);
    m.calibration_distance_m.push_back(0.005 * r + 5e-7 * r * r * r);
  }
  m.polynomial_degree = 3;
  m.max_distance_m = 6.0;
  return m;
}

namespace {
enum Kind : std::uint8_t { kFloor = 0, kBody = 1, kRim = 2, kStrut = 3 };
const cv::Vec3f kGreen(45, 150, 55), kWhite(235, 240, 238), kOrange(0, 110, 250),
    kRobot(28, 26, 24), kConcrete(110, 112, 115), kNet(62, 60, 60), kBodyColour(30, 30, 30);
constexpr double kBallRadius = 0.11;
constexpr double kPostRadius = 0.06;
constexpr double kGoalHalfWidth = 1.0 + kPostRadius;  // 2 m between the posts
constexpr double kGoalDepth = 0.6;
}  // namespace

OmniRenderer::OmniRenderer(const mapbuild::MslFieldSpec& field, const vision::MirrorParams& mirror,
                           RenderParams params, unsigned seed)
    : field_(field), mirror_(mirror), params_(params) {
  lines_ = mapbuild::rasteriseMslField(field, field.line_width_m / 10.0);
  cv::RNG rng(seed);
  cv::Mat noise(512, 512, CV_32F);
  rng.fill(noise, cv::RNG::NORMAL, 0.0, 1.0);
  cv::Mat a, b;
  cv::GaussianBlur(noise, a, {0, 0}, 2.0, 0, cv::BORDER_REFLECT);
  cv::GaussianBlur(noise, b, {0, 0}, 12.0, 0, cv::BORDER_REFLECT);
  cv::Mat tex = a / 0.15 + b / 0.03;  // fine grain and large blotches, roughly unit each
  cv::Mat texture;
  cv::normalize(tex, texture, -1.0, 1.0, cv::NORM_MINMAX);
  // Uneven lighting: a slow wave across the hall, a bright and a dark patch.
  const double ext_x = field.length_m / 2 + field.border_m + 8, ext_y = field.width_m / 2 + field.border_m + 8;
  gain_origin_x_ = -ext_x;
  gain_origin_y_ = -ext_y;
  gain_carpet_.create(int(2 * ext_y / kGainRes) + 1, int(2 * ext_x / kGainRes) + 1, CV_32F);
  gain_line_.create(gain_carpet_.size(), CV_32F);
  for (int iy = 0; iy < gain_carpet_.rows; ++iy) {
    for (int ix = 0; ix < gain_carpet_.cols; ++ix) {
      const double px = gain_origin_x_ + (ix + 0.5) * kGainRes, py = gain_origin_y_ + (iy + 0.5) * kGainRes;
      const double light = 1.0 + 0.07 * std::sin(0.35 * px + 0.21 * py + 0.5) +
                           0.08 * std::exp(-((px - 3) * (px - 3) + (py - 2) * (py - 2)) / 10.0) -
                           0.07 * std::exp(-((px + 5) * (px + 5) + (py + 3) * (py + 3)) / 14.0);
      const float t = texture.at<float>(iy & 511, ix & 511);
      gain_carpet_.at<float>(iy, ix) = float(light * (1 + 0.07 * t));
      gain_line_.at<float>(iy, ix) = float(light * (1 + 0.02 * t));
    }
  }
  // Sensor noise: a bank twice the image size, cropped at a random place per frame.
  noise_.create(2 * kImageHeight, 2 * kImageWidth, CV_32FC3);
  rng.fill(noise_, cv::RNG::NORMAL, 0.0, params.noise_sigma);

  const int w = kImageWidth, h = kImageHeight, ss = std::max(1, params.supersampling);
  rays_.resize(std::size_t(w) * h * ss * ss);
  kind_.assign(std::size_t(w) * h, kRim);
  const double cx = mirror.centre_x_px, cy = mirror.centre_y_px;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::size_t i = std::size_t(y) * w + x;
      const double r = std::hypot(x - cx, cy - y);
      const double ang = rad2deg(std::atan2(cy - y, x - cx));
      double dang = std::remainder(ang - params.strut_angle_deg, 360.0);
      if (r < params.body_radius_px) {
        kind_[i] = kBody;
      } else if (r > mirror_.maxRadiusPx() - 0.5) {
        kind_[i] = kRim;
      } else if (std::abs(dang) < params.strut_half_width_deg) {
        kind_[i] = kStrut;
      } else {
        kind_[i] = kFloor;
      }
      for (int sy = 0; sy < ss; ++sy) {
        for (int sx = 0; sx < ss; ++sx) {
          const double px = x + (sx + 0.5) / ss - 0.5, py = y + (sy + 0.5) / ss - 0.5;
          const double rr = std::clamp(std::hypot(px - cx, cy - py), mirror_.minRadiusPx(),
                                       mirror_.maxRadiusPx());
          const double d = mirror_.distance(rr);
          const double dir = mirror_.robotAngle(std::atan2(cy - py, px - cx));
          rays_[i * ss * ss + std::size_t(sy * ss + sx)] = {float(d * std::cos(dir)), float(d * std::sin(dir)),
                                                        float(std::cos(dir)), float(std::sin(dir)), float(d)};
        }
      }
    }
  }
}

cv::Vec3f OmniRenderer::shade(const Pose2D& pose, const Ray& ray, const SceneState& scene,
                              std::uint8_t* cls) const {
  const double c = cos_, s = sin_;
  const double px = pose.x + c * ray.u - s * ray.v, py = pose.y + s * ray.u + c * ray.v;
  const double wx = c * ray.cu - s * ray.su, wy = s * ray.cu + c * ray.su;
  // What stands on the floor, nearest first is not needed: anything hiding the point does.
  auto hides = [&](const Eigen::Vector2d& o, double radius, double* s0) {
    const double rx = o.x() - pose.x, ry = o.y() - pose.y;
    const double along = rx * wx + ry * wy;
    if (along <= 0) return false;
    const double perp = std::abs(rx * wy - ry * wx);
    if (perp >= radius) return false;
    *s0 = along - std::sqrt(radius * radius - perp * perp);
    return true;
  };
  double s0 = 0;
  for (const Obstacle& o : scene.robots) {
    if (hides(o.position, o.radius_m, &s0) && ray.dist > s0) {  // taller than the camera
      *cls = std::uint8_t(ColourClass::kBlack);
      return kRobot;
    }
  }
  const double a = field_.length_m / 2, b = field_.width_m / 2;
  for (const double gx : {-a - kPostRadius, a + kPostRadius}) {
    for (const double gy : {-kGoalHalfWidth, kGoalHalfWidth}) {
      if (hides({gx, gy}, kPostRadius, &s0) && ray.dist > s0) {  // 1 m posts
        *cls = std::uint8_t(ColourClass::kWhite);
        return kWhite * 0.95f;
      }
    }
  }
  if (hides(scene.ball, kBallRadius, &s0)) {
    // The ball is lower than the camera: it hides the floor up to where the line of
    // sight clears its top.
    const double h = params_.camera_height_m, top = 2 * kBallRadius;
    const double far = (s0 + 2 * kBallRadius) * h / (h - top);
    if (ray.dist >= s0 && ray.dist <= far) {
      *cls = std::uint8_t(ColourClass::kOrange);
      return kOrange;
    }
  }
  // Lighting and carpet texture, precomputed per 2 cm of floor (constructor).
  const int gx = std::clamp(int((px - gain_origin_x_) / kGainRes), 0, gain_carpet_.cols - 1);
  const int gy = std::clamp(int((py - gain_origin_y_) / kGainRes), 0, gain_carpet_.rows - 1);
  const float carpet = gain_carpet_.at<float>(gy, gx), lineg = gain_line_.at<float>(gy, gx);
  if (std::abs(px) > a && std::abs(px) < a + kGoalDepth && std::abs(py) < kGoalHalfWidth) {
    *cls = std::uint8_t(ColourClass::kUnknown);
    return kNet * lineg;
  }
  if (std::abs(px) > a + field_.border_m || std::abs(py) > b + field_.border_m) {
    *cls = std::uint8_t(ColourClass::kUnknown);
    return kConcrete * carpet;
  }
  const auto& g = lines_.geometry;
  const int ix = int(std::floor((px - g.origin_x) / g.resolution)),
            iy = int(std::floor((py - g.origin_y) / g.resolution));
  const bool line = ix >= 0 && iy >= 0 && ix < g.width && iy < g.height && lines_.isOccupied(ix, iy);
  if (line) {
    *cls = std::uint8_t(ColourClass::kWhite);
    return kWhite * lineg;
  }
  *cls = std::uint8_t(ColourClass::kGreen);
  return kGreen * carpet;
}

cv::Mat OmniRenderer::render(const Pose2D& pose, const Eigen::Vector2d& velocity, double yaw_rate,
                             const SceneState& scene, std::mt19937& rng, cv::Mat* classes) const {
  const int w = kImageWidth, h = kImageHeight, ss = std::max(1, params_.supersampling);
  const double blur_px = std::abs(yaw_rate) * params_.exposure_s * mirror_.maxRadiusPx();
  const int sub = std::clamp(int(std::ceil(blur_px / 1.5)), 1, 4);
  std::vector<Pose2D> poses;
  for (int k = 0; k < sub; ++k) {
    const double tau = sub == 1 ? 0.0 : params_.exposure_s * ((k + 0.5) / sub - 0.5);
    poses.push_back({pose.x + velocity.x() * tau, pose.y + velocity.y() * tau, pose.theta + yaw_rate * tau});
  }
  cv::Mat img(h, w, CV_32FC3);
  if (classes) classes->create(h, w, CV_8UC1);
  const double cx = mirror_.params().centre_x_px, cy = mirror_.params().centre_y_px,
               rmax = mirror_.maxRadiusPx();
  const float norm = 1.0f / float(ss * ss * sub);
  for (int y = 0; y < h; ++y) {
    auto* o = img.ptr<cv::Vec3f>(y);
    std::uint8_t* oc = classes ? classes->ptr<std::uint8_t>(y) : nullptr;
    for (int x = 0; x < w; ++x) {
      const std::size_t i = std::size_t(y) * w + x;
      std::uint8_t cls = std::uint8_t(ColourClass::kBlack);
      cv::Vec3f col;
      switch (kind_[i]) {
        case kBody: col = kBodyColour; break;
        case kRim: col = cv::Vec3f(8, 8, 8); break;
        case kStrut: col = cv::Vec3f(20, 20, 22); break;
        default: {
          cv::Vec3f acc(0, 0, 0);
          for (std::size_t k = 0; k < poses.size(); ++k) {
            cos_ = std::cos(poses[k].theta);
            sin_ = std::sin(poses[k].theta);
            for (int q = 0; q < ss * ss; ++q) {
              std::uint8_t c = 0;
              acc += shade(poses[k], rays_[i * ss * ss + std::size_t(q)], scene, &c);
              if (k == poses.size() / 2 && q == 0) cls = c;
            }
          }
          const double r = std::hypot(x - cx, cy - y) / rmax;
          col = acc * norm * float(1.0 - params_.vignetting * r * r);
        }
      }
      o[x] = col;
      if (oc) oc[x] = cls;
    }
  }
  cv::GaussianBlur(img, img, {3, 3}, 0.6);  // optics
  std::uniform_int_distribution<int> ox(0, w - 1), oy(0, h - 1);
  img += noise_(cv::Rect(ox(rng), oy(rng), w, h));
  cv::Mat out;
  img.convertTo(out, CV_8UC3);  // saturating
  return out;
}

}  // namespace pm::sim_msl
