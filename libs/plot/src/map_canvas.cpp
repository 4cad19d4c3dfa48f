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

// The scale bar and the line saying what the colours mean, in a box of its own.
struct ScaleBox {
  double bar_m = 1.0;
  int bar_px = 1;
  double font = 0.4;
  std::string legend;
  cv::Size legend_size, bar_text;
  bool with_bar = true, with_legend = true;
  int width() const {
    return std::max(with_bar ? bar_px + bar_text.width + 36 : 0, legend_size.width + 20);
  }
  int height() const {
    return legend_size.height + bar_text.height + (with_bar && with_legend ? 40 : 28);
  }
};

ScaleBox measureScaleBox(int map_width_px, double px_per_m, float d_max, bool with_bar,
                         bool with_legend) {
  ScaleBox b;
  b.with_bar = with_bar;
  b.with_legend = with_legend;
  b.bar_m = niceLength(0.25 * map_width_px / px_per_m);
  b.bar_px = std::max(1, int(std::lround(b.bar_m * px_per_m)));
  b.font = annotationScale(map_width_px);
  char legend[128];
  std::snprintf(legend, sizeof(legend), "D: black 0 .. white %.2f m; red occupied, blue unknown",
                d_max);
  b.legend = legend;
  int baseline = 0;
  if (with_legend) {
    b.legend_size = cv::getTextSize(legend, cv::FONT_HERSHEY_SIMPLEX, b.font * 0.8, 2, &baseline);
  }
  if (with_bar)
    b.bar_text = cv::getTextSize(metres(b.bar_m), cv::FONT_HERSHEY_SIMPLEX, b.font, 2, &baseline);
  return b;
}

void drawScaleBox(cv::Mat& img, const ScaleBox& b, cv::Point corner) {
  const cv::Rect box(corner.x, corner.y, b.width(), b.height());
  img(box).setTo(cv::Scalar(255, 255, 255));
  cv::rectangle(img, box, cv::Scalar(0, 0, 0), 1);
  const int x0 = box.x + 10;
  if (b.with_bar) {
    const int y_bar = box.y + box.height - 12;
    cv::rectangle(img, cv::Rect(x0, y_bar - 6, b.bar_px, 6), cv::Scalar(0, 0, 0), cv::FILLED);
    cv::line(img, {x0, y_bar - 14}, {x0, y_bar}, cv::Scalar(0, 0, 0), 2);
    cv::line(img, {x0 + b.bar_px, y_bar - 14}, {x0 + b.bar_px, y_bar}, cv::Scalar(0, 0, 0), 2);
    boxLabel(img, metres(b.bar_m), {x0 + b.bar_px + 8, y_bar}, b.font);
  }
  if (b.with_legend) boxLabel(img, b.legend, {x0, box.y + 10 + b.legend_size.height}, b.font * 0.8);
}

// The trajectory legend's layout: one coloured stroke and label per entry.
struct LegendBox {
  double size = 10, stroke = 25, gap = 6, row = 18, text_w = 0;
  int weight = 2;
  int width() const { return int(std::ceil(stroke + 3 * gap + text_w + gap)); }
  int height(std::size_t entries) const { return int(std::ceil(row * entries + gap)); }
};

LegendBox measureLegend(const Canvas& c, const std::vector<LegendEntry>& entries,
                        int map_width_px) {
  LegendBox b;
  const double scale = 0.8 * annotationScale(map_width_px);
  b.size = scale * hersheyCapPx();
  b.weight = scale < 0.7 ? 1 : 2;  // bold small text runs together
  b.stroke = 2.5 * b.size;
  b.gap = 0.6 * b.size;
  b.row = 1.8 * b.size;
  for (const LegendEntry& e : entries)
    b.text_w = std::max(b.text_w, c.textSize(e.label, b.size, b.weight).x);
  return b;
}

void drawLegend(Canvas& out, const LegendBox& b, const std::vector<LegendEntry>& entries,
                Pixel corner) {
  const Pixel far{corner.x + b.width(), corner.y + b.height(entries.size())};
  out.rectangle(corner, far, kWhite, -1);
  out.rectangle(corner, far, kBlack, 1);
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const double y = corner.y + b.gap + b.row * i + 0.5 * b.row;  // middle of the row
    const double x = corner.x + b.gap;
    out.line({x, y - 0.3 * b.size}, {x + b.stroke, y - 0.3 * b.size}, entries[i].color, 3);
    out.text(entries[i].label, {x + b.stroke + b.gap, y + 0.2 * b.size}, b.size, kBlack,
             Align::kLeft, b.weight);
  }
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
  if (occupancy.state.size() != g.cells() || field.geometry().cells() != g.cells()) {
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
  const int sub = std::max(1, (side + max_side - 1) / max_side);  // cells per pixel
  // Pixels per cell: the integer factor that brings the longer side nearest to min_side_px
  // (a 500-cell grid is drawn at 1000 px, not left at 500 by an integer division).
  const int up = std::max(
      1, static_cast<int>(std::lround(double(params.min_side_px) / std::max(1, side / sub))));
  const int w = (cw / sub) * up, h = (ch / sub) * up;
  canvas_ = Canvas(std::max(w, 1), std::max(h, 1), kWhite);
  cv::Mat& img = canvas_.impl().img;

  // North up: image row 0 is the top of the map (largest y).
  for (int r = 0; r < ch / sub; ++r) {
    for (int c = 0; c < cw / sub; ++c) {
      const int ix = cx0 + c * sub, iy = cy1 - 1 - r * sub;
      const std::size_t i = g.index(ix, iy);
      const double t = std::clamp(field.cellAt(i).d / d_max_, 0.0f, 1.0f);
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

// The scale box and the legend go in a white strip below the map, side by side when the
// map is wide enough and one above the other otherwise, so neither hides a part of it.
std::string MapCanvas::png() const {
  const int map_w = canvas_.width(), map_h = canvas_.height();
  const bool boxed = params_.scale_bar || params_.map_legend;
  const ScaleBox scale =
      measureScaleBox(map_w, px_per_m_, d_max_, params_.scale_bar, params_.map_legend);
  const LegendBox legend = measureLegend(canvas_, legend_, map_w);
  constexpr int kMargin = 8;
  const int scale_w = boxed ? scale.width() : 0, scale_h = boxed ? scale.height() : 0;
  const int legend_w = legend_.empty() ? 0 : legend.width();
  const int legend_h = legend_.empty() ? 0 : legend.height(legend_.size());
  const bool side_by_side =
      scale_w + legend_w + 3 * kMargin <= map_w || scale_w == 0 || legend_w == 0;
  const int strip_h = scale_h + legend_h == 0 ? 0
                      : side_by_side          ? std::max(scale_h, legend_h) + 2 * kMargin
                                              : scale_h + legend_h + 3 * kMargin;
  const int width = std::max({map_w, scale_w + 2 * kMargin, legend_w + 2 * kMargin});
  Canvas out(width, map_h + strip_h, kWhite);
  cv::Mat& img = out.impl().img;
  canvas_.impl().img.copyTo(img(cv::Rect(0, 0, map_w, map_h)));
  if (boxed) drawScaleBox(img, scale, {kMargin, map_h + kMargin});
  if (!legend_.empty()) {
    const Pixel corner = side_by_side
                             ? Pixel{double(width - kMargin - legend_w), double(map_h + kMargin)}
                             : Pixel{double(kMargin), double(map_h + 2 * kMargin + scale_h)};
    drawLegend(out, legend, legend_, corner);
  }
  return encodePng(img);
}

}  // namespace pm::plot
