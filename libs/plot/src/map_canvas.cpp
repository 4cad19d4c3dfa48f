#include "pm/plot/map_canvas.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "canvas_impl.hpp"

namespace pm::plot {
namespace {

// Largest 1-2-5 length that fits in `max_m`.
double niceLength(double max_m) {
  double best = 0.01;
  for (double decade = 0.01; decade <= 1e5; decade *= 10) {
    for (const double m : {1.0, 2.0, 5.0}) {
      if (decade * m <= max_m) best = decade * m;
    }
  }
  return best;
}

std::string metres(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), v >= 1 ? "%.0f m" : "%.2g m", v);
  return buf;
}

void boxLabel(cv::Mat& img, const std::string& text, cv::Point at, double scale) {
  cv::putText(img, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(0, 0, 0), 2, cv::LINE_AA);
}

// OpenCV font scale of the picture's annotations: readable from 800 to 4000 pixels.
double annotationScale(int width_px) { return std::clamp(width_px / 1600.0, 0.4, 1.5); }

// Scale bar and colour legend in a white box at the bottom left.
void drawScaleBox(cv::Mat& img, double px_per_m, float d_max, bool with_bar, bool with_legend) {
  const int w = img.cols;
  const double bar_m = niceLength(0.25 * w / px_per_m);
  const int bar_px = std::max(1, int(std::lround(bar_m * px_per_m)));
  const double font = annotationScale(w);
  char legend[128];
  std::snprintf(legend, sizeof(legend), "D: black 0 .. white %.2f m; red occupied, blue unknown",
                d_max);
  int baseline = 0;
  const cv::Size legend_size =
      with_legend ? cv::getTextSize(legend, cv::FONT_HERSHEY_SIMPLEX, font * 0.8, 2, &baseline)
                  : cv::Size(0, 0);
  const cv::Size bar_text =
      with_bar ? cv::getTextSize(metres(bar_m), cv::FONT_HERSHEY_SIMPLEX, font, 2, &baseline)
               : cv::Size(0, 0);
  const int box_w = std::max(with_bar ? bar_px + bar_text.width + 36 : 0, legend_size.width + 20);
  const int box_h = legend_size.height + bar_text.height + (with_bar && with_legend ? 40 : 28);
  const cv::Rect box(8, std::max(0, img.rows - box_h - 8), std::min(box_w, img.cols - 16),
                     std::min(box_h, img.rows - 16));
  if (box.width <= 0 || box.height <= 0) return;
  img(box).setTo(cv::Scalar(255, 255, 255));
  cv::rectangle(img, box, cv::Scalar(0, 0, 0), 1);
  const int x0 = box.x + 10;
  if (with_bar) {
    const int y_bar = box.y + box.height - 12;
    cv::rectangle(img, cv::Rect(x0, y_bar - 6, bar_px, 6), cv::Scalar(0, 0, 0), cv::FILLED);
    cv::line(img, {x0, y_bar - 14}, {x0, y_bar}, cv::Scalar(0, 0, 0), 2);
    cv::line(img, {x0 + bar_px, y_bar - 14}, {x0 + bar_px, y_bar}, cv::Scalar(0, 0, 0), 2);
    boxLabel(img, metres(bar_m), {x0 + bar_px + 8, y_bar}, font);
  }
  if (with_legend) boxLabel(img, legend, {x0, box.y + 10 + legend_size.height}, font * 0.8);
}

}  // namespace

WorldBox WorldBox::around(const std::vector<Pose2D>& poses) {
  if (poses.empty()) return {};
  WorldBox b{poses[0].x, poses[0].y, poses[0].x, poses[0].y};
  for (const Pose2D& p : poses) {
    b.x_min = std::min(b.x_min, p.x);
    b.y_min = std::min(b.y_min, p.y);
    b.x_max = std::max(b.x_max, p.x);
    b.y_max = std::max(b.y_max, p.y);
  }
  return b;
}

WorldBox WorldBox::united(const WorldBox& o) const {
  return {std::min(x_min, o.x_min), std::min(y_min, o.y_min), std::max(x_max, o.x_max),
          std::max(y_max, o.y_max)};
}

MapCanvas::MapCanvas(const pm::field::OccupancyGrid2D& occupancy,
                     const pm::field::GridField2D& field, const MapViewParams& params)
    : canvas_(1, 1), params_(params), d_max_(field.dMax()) {
  const pm::field::GridGeometry2D& g = field.geometry();
  if (occupancy.state.size() != g.cells() || field.cells().size() != g.cells()) {
    throw std::invalid_argument("map occupancy and field disagree on the number of cells");
  }
  int cx0 = 0, cx1 = g.width, cy0 = 0, cy1 = g.height;  // the cells shown: [c0, c1)
  if (params.crop && g.resolution > 0) {
    const WorldBox& b = *params.crop;
    const auto cell = [&](double v, double origin, int n, bool up) {
      const double c = (v - origin) / g.resolution;
      const double r = up ? std::ceil(c) : std::floor(c);
      return static_cast<int>(std::clamp(r, 0.0, double(n)));
    };
    const int x0 = cell(b.x_min, g.origin_x, g.width, false);
    const int x1 = cell(b.x_max, g.origin_x, g.width, true);
    const int y0 = cell(b.y_min, g.origin_y, g.height, false);
    const int y1 = cell(b.y_max, g.origin_y, g.height, true);
    if (x1 > x0 && y1 > y0) {
      cx0 = x0, cx1 = x1, cy0 = y0, cy1 = y1;
    }
  }
  const int cw = cx1 - cx0, ch = cy1 - cy0;
  const int side = std::max(cw, ch);
  const int max_side = std::max(1, params.max_side_px);
  const int sub = std::max(1, (side + max_side - 1) / max_side);             // cells per pixel
  const int up = std::max(1, params.min_side_px / std::max(1, side / sub));  // pixels per cell
  const int w = (cw / sub) * up, h = (ch / sub) * up;
  canvas_ = Canvas(std::max(w, 1), std::max(h, 1), kWhite);
  cv::Mat& img = canvas_.impl().img;

  // North up: image row 0 is the top of the map (largest y).
  for (int r = 0; r < ch / sub; ++r) {
    for (int c = 0; c < cw / sub; ++c) {
      const int ix = cx0 + c * sub, iy = cy1 - 1 - r * sub;
      const std::size_t i = g.index(ix, iy);
      const double t = std::clamp(field.cells()[i].d / d_max_, 0.0f, 1.0f);
      const double v = 30.0 + 225.0 * std::sqrt(t);  // sqrt: detail near the walls
      cv::Vec3b px(cv::saturate_cast<uchar>(v), cv::saturate_cast<uchar>(v),
                   cv::saturate_cast<uchar>(v));
      const std::uint8_t s = occupancy.state[i];
      if (s == pm::field::kOccupied) {
        px = cv::Vec3b(30, 30, 220);
      } else if (s == pm::field::kUnknown) {  // blue tint (BGR)
        px = cv::Vec3b(cv::saturate_cast<uchar>(0.55 * v + 110),
                       cv::saturate_cast<uchar>(0.55 * v + 60),
                       cv::saturate_cast<uchar>(0.55 * v + 30));
      }
      img(cv::Rect(c * up, r * up, up, up)).setTo(cv::Scalar(px[0], px[1], px[2]));
    }
  }
  px_per_m_ = up / (g.resolution * sub);
  left_x_ = g.origin_x + cx0 * g.resolution;
  top_y_ = g.origin_y + cy1 * g.resolution;
}

Pixel MapCanvas::toPixel(double x, double y) const {
  return {(x - left_x_) * px_per_m_, (top_y_ - y) * px_per_m_};
}

WorldBox MapCanvas::shown() const {
  return {left_x_, top_y_ - canvas_.height() / px_per_m_, left_x_ + canvas_.width() / px_per_m_,
          top_y_};
}

void MapCanvas::polyline(const std::vector<Pose2D>& poses, Color color, int thickness) {
  std::vector<Pixel> px;
  px.reserve(poses.size());
  for (const Pose2D& p : poses) px.push_back(toPixel(p.x, p.y));
  canvas_.polyline(px, color, thickness);
}

void MapCanvas::pose(const Pose2D& p, Color color, double radius_px, int thickness) {
  const Pixel c = toPixel(p.x, p.y);
  canvas_.circle(c, radius_px, color, thickness);
  // Image rows grow downwards, world y upwards.
  const double tick = 1.8 * radius_px;
  canvas_.line(c, {c.x + tick * std::cos(p.theta), c.y - tick * std::sin(p.theta)}, color,
               thickness);
}

void MapCanvas::label(double x, double y, const std::string& text, Color color, double size_px) {
  if (size_px <= 0) size_px = 0.8 * annotationScale(canvas_.width()) * hersheyCapPx();
  const Pixel c = toPixel(x, y);
  canvas_.text(text, {c.x + 0.5 * size_px, c.y - 0.5 * size_px}, size_px, color, Align::kLeft, 2);
}

std::string MapCanvas::png() const {
  Canvas out = canvas_;
  out.resetClip();
  cv::Mat& img = out.impl().img;
  if (!legend_.empty()) {
    const double scale = 0.8 * annotationScale(img.cols);
    const double size = scale * hersheyCapPx();
    const int weight = scale < 0.7 ? 1 : 2;  // bold small text runs together
    const double stroke = 2.5 * size, gap = 0.6 * size, row = 1.8 * size;
    double text_w = 0.0;
    for (const LegendEntry& e : legend_) {
      text_w = std::max(text_w, out.textSize(e.label, size, weight).x);
    }
    const double box_w = stroke + 3 * gap + text_w + gap, box_h = row * legend_.size() + gap;
    const Pixel corner{img.cols - 8 - box_w, 8};
    out.rectangle(corner, {corner.x + box_w, corner.y + box_h}, kWhite, -1);
    out.rectangle(corner, {corner.x + box_w, corner.y + box_h}, kBlack, 1);
    for (std::size_t i = 0; i < legend_.size(); ++i) {
      const double y = corner.y + gap + row * i + 0.5 * row;  // middle of the row
      const double x = corner.x + gap;
      out.line({x, y - 0.3 * size}, {x + stroke, y - 0.3 * size}, legend_[i].color, 3);
      out.text(legend_[i].label, {x + stroke + gap, y + 0.2 * size}, size, kBlack, Align::kLeft,
               weight);
    }
  }
  if (params_.scale_bar || params_.map_legend) {
    drawScaleBox(img, px_per_m_, d_max_, params_.scale_bar, params_.map_legend);
  }
  return encodePng(img);
}

}  // namespace pm::plot
