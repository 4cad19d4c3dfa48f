#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "canvas_impl.hpp"

namespace pm::plot {
namespace {

constexpr int kShift = 4;  // OpenCV fixed-point bits: 1/16 pixel
constexpr double kOne = 1 << kShift;

// Continuous coordinates (pixel centres at +0.5) -> OpenCV's fixed point (centres at
// integers), relative to the clip rectangle's corner.
cv::Point fixedPoint(Pixel p, const cv::Rect& clip) {
  return {static_cast<int>(std::lround((p.x - 0.5 - clip.x) * kOne)),
          static_cast<int>(std::lround((p.y - 0.5 - clip.y) * kOne))};
}

// Liang-Barsky: cuts segment a-b to the box; false when nothing is left. Keeps far-away
// points (a diverged trajectory) from overflowing the fixed-point coordinates.
bool clipSegment(Pixel& a, Pixel& b, double x0, double y0, double x1, double y1) {
  if (!std::isfinite(a.x) || !std::isfinite(a.y) || !std::isfinite(b.x) || !std::isfinite(b.y)) {
    return false;
  }
  double t0 = 0.0, t1 = 1.0;
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double p[4] = {-dx, dx, -dy, dy};
  const double q[4] = {a.x - x0, x1 - a.x, a.y - y0, y1 - a.y};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0.0) {
      if (q[i] < 0.0) return false;
      continue;
    }
    const double t = q[i] / p[i];
    if (p[i] < 0.0) {
      t0 = std::max(t0, t);
    } else {
      t1 = std::min(t1, t);
    }
    if (t0 > t1) return false;
  }
  const Pixel a0 = a;
  a = {a0.x + t0 * dx, a0.y + t0 * dy};
  b = {a0.x + t1 * dx, a0.y + t1 * dy};
  return true;
}

}  // namespace

double hersheyCapPx() {
  static const double px = [] {
    int baseline = 0;
    return double(cv::getTextSize("H", cv::FONT_HERSHEY_SIMPLEX, 1.0, 1, &baseline).height);
  }();
  return px;
}

std::string encodePng(const cv::Mat& img) {
  std::vector<uchar> png;
  if (!cv::imencode(".png", img, png)) throw std::runtime_error("PNG encoding failed");
  return std::string(png.begin(), png.end());
}

Canvas::Canvas(int width, int height, Color background) : impl_(std::make_unique<Impl>()) {
  if (width <= 0 || height <= 0) {
    throw std::invalid_argument("canvas size " + std::to_string(width) + " x " +
                                std::to_string(height) + ": expected positive");
  }
  impl_->img = cv::Mat(height, width, CV_8UC3, bgr(background));
  impl_->clip = cv::Rect(0, 0, width, height);
}

Canvas::Canvas(const Canvas& o) : impl_(std::make_unique<Impl>()) {
  impl_->img = o.impl_->img.clone();
  impl_->clip = o.impl_->clip;
}
Canvas::Canvas(Canvas&& o) noexcept = default;
Canvas& Canvas::operator=(const Canvas& o) {
  if (this != &o) *this = Canvas(o);
  return *this;
}
Canvas& Canvas::operator=(Canvas&& o) noexcept = default;
Canvas::~Canvas() = default;

int Canvas::width() const { return impl_->img.cols; }
int Canvas::height() const { return impl_->img.rows; }

Color Canvas::at(int col, int row) const {
  const cv::Vec3b& v = impl_->img.at<cv::Vec3b>(row, col);
  return {v[2], v[1], v[0]};
}

void Canvas::line(Pixel a, Pixel b, Color color, int thickness) {
  const cv::Rect& c = impl_->clip;
  if (c.area() == 0) return;
  const double m = thickness + 2.0;  // strokes just outside still reach in
  if (!clipSegment(a, b, c.x - m, c.y - m, c.x + c.width + m, c.y + c.height + m)) return;
  cv::Mat roi = impl_->img(c);
  cv::line(roi, fixedPoint(a, c), fixedPoint(b, c), bgr(color), std::max(1, thickness), cv::LINE_AA,
           kShift);
}

void Canvas::dashedLine(Pixel a, Pixel b, Color color, int thickness, double dash_px) {
  const double len = std::hypot(b.x - a.x, b.y - a.y);
  if (!(len > 0.0) || !(dash_px > 0.0)) return;
  const double ux = (b.x - a.x) / len, uy = (b.y - a.y) / len;
  for (double s = 0.0; s < len; s += 2.0 * dash_px) {
    const double e = std::min(len, s + dash_px);
    line({a.x + ux * s, a.y + uy * s}, {a.x + ux * e, a.y + uy * e}, color, thickness);
  }
}

void Canvas::polyline(const std::vector<Pixel>& points, Color color, int thickness) {
  for (std::size_t i = 1; i < points.size(); ++i) line(points[i - 1], points[i], color, thickness);
  if (points.size() == 1) line(points[0], points[0], color, thickness);
}

void Canvas::circle(Pixel centre, double radius_px, Color color, int thickness) {
  const cv::Rect& c = impl_->clip;
  if (c.area() == 0) return;
  if (!std::isfinite(centre.x) || !std::isfinite(centre.y) || !(radius_px >= 0.0)) return;
  const double reach = radius_px + std::abs(thickness) + 2.0;
  if (centre.x < c.x - reach || centre.x > c.x + c.width + reach || centre.y < c.y - reach ||
      centre.y > c.y + c.height + reach) {
    return;
  }
  cv::Mat roi = impl_->img(c);
  cv::circle(roi, fixedPoint(centre, c), static_cast<int>(std::lround(radius_px * kOne)),
             bgr(color), thickness < 0 ? cv::FILLED : std::max(1, thickness), cv::LINE_AA, kShift);
}

void Canvas::rectangle(Pixel corner, Pixel opposite, Color color, int thickness) {
  // Axis-aligned, so whole pixels: columns [x0, x1) and rows [y0, y1).
  const auto px = [](double v) { return static_cast<int>(std::lround(std::clamp(v, -1e6, 1e6))); };
  const int x0 = px(std::min(corner.x, opposite.x)), x1 = px(std::max(corner.x, opposite.x));
  const int y0 = px(std::min(corner.y, opposite.y)), y1 = px(std::max(corner.y, opposite.y));
  if (x1 <= x0 || y1 <= y0) return;
  const cv::Rect& c = impl_->clip;
  if (c.area() == 0) return;
  cv::Mat roi = impl_->img(c);
  const cv::Rect r(x0 - c.x, y0 - c.y, x1 - x0, y1 - y0);
  if (thickness < 0) {
    const cv::Rect in = r & cv::Rect(0, 0, c.width, c.height);
    if (in.area() > 0) roi(in).setTo(bgr(color));
    return;
  }
  cv::rectangle(roi, r, bgr(color), std::max(1, thickness), cv::LINE_8);
}

Pixel Canvas::textSize(const std::string& s, double size_px, int thickness) const {
  int baseline = 0;
  const cv::Size sz =
      cv::getTextSize(s, cv::FONT_HERSHEY_SIMPLEX, fontScale(size_px), thickness, &baseline);
  return {double(sz.width), double(sz.height)};
}

void Canvas::text(const std::string& s, Pixel anchor, double size_px, Color color, Align align,
                  int thickness) {
  if (s.empty() || !std::isfinite(anchor.x) || !std::isfinite(anchor.y)) return;
  const double w = textSize(s, size_px, thickness).x;
  double x = anchor.x;
  if (align == Align::kCenter) x -= 0.5 * w;
  if (align == Align::kRight) x -= w;
  const cv::Rect& c = impl_->clip;
  if (c.area() == 0 || std::abs(x) > 1e6 || std::abs(anchor.y) > 1e6) return;
  cv::Mat roi = impl_->img(c);
  cv::putText(roi, s, cv::Point(int(std::lround(x)) - c.x, int(std::lround(anchor.y)) - c.y),
              cv::FONT_HERSHEY_SIMPLEX, fontScale(size_px), bgr(color), thickness, cv::LINE_AA);
}

void Canvas::verticalText(const std::string& s, Pixel centre, double size_px, Color color,
                          int thickness) {
  if (s.empty()) return;
  int baseline = 0;
  const cv::Size sz =
      cv::getTextSize(s, cv::FONT_HERSHEY_SIMPLEX, fontScale(size_px), thickness, &baseline);
  const int pad = 2;
  const int tw = sz.width + 2 * pad, th = sz.height + baseline + 2 * pad;  // upright patch
  // On the canvas the patch is th wide and tw tall; it is moved inside the clip if needed.
  const cv::Rect& c = impl_->clip;
  if (th > c.width || tw > c.height) return;
  const int x0 = std::clamp(int(std::lround(centre.x - 0.5 * th)), c.x, c.x + c.width - th);
  const int y0 = std::clamp(int(std::lround(centre.y - 0.5 * tw)), c.y, c.y + c.height - tw);
  cv::Mat region = impl_->img(cv::Rect(x0, y0, th, tw));
  // Turn what is there upright, write on it, turn it back: the background stays.
  cv::Mat upright;
  cv::rotate(region, upright, cv::ROTATE_90_CLOCKWISE);
  cv::putText(upright, s, cv::Point(pad, pad + sz.height), cv::FONT_HERSHEY_SIMPLEX,
              fontScale(size_px), bgr(color), thickness, cv::LINE_AA);
  cv::Mat back;
  cv::rotate(upright, back, cv::ROTATE_90_COUNTERCLOCKWISE);
  back.copyTo(region);
}

void Canvas::setClip(Pixel corner, Pixel opposite) {
  const auto px = [](double v) { return static_cast<int>(std::lround(std::clamp(v, -1e6, 1e6))); };
  const int x0 = px(std::min(corner.x, opposite.x)), x1 = px(std::max(corner.x, opposite.x));
  const int y0 = px(std::min(corner.y, opposite.y)), y1 = px(std::max(corner.y, opposite.y));
  impl_->clip = cv::Rect(x0, y0, x1 - x0, y1 - y0) & cv::Rect(0, 0, width(), height());
}

void Canvas::resetClip() { impl_->clip = cv::Rect(0, 0, width(), height()); }

std::string Canvas::png() const { return encodePng(impl_->img); }

}  // namespace pm::plot
