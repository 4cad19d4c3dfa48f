#include "pm/mapbuild/preview.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "pm/io/atomic_file.hpp"

namespace pm::mapbuild {
namespace {

constexpr int kMinSidePx = 800;
constexpr int kMaxSidePx = 4000;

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

void label(cv::Mat& img, const std::string& text, cv::Point at, double scale) {
  cv::putText(img, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(0, 0, 0), 2,
              cv::LINE_AA);
}

}  // namespace

std::string renderPreviewPng(const pm::mapfile::MapData& map) {
  const pm::field::GridGeometry2D& g = map.field.geometry();
  const int side = std::max(g.width, g.height);
  const int sub = std::max(1, (side + kMaxSidePx - 1) / kMaxSidePx);  // cells per pixel
  const int up = std::max(1, kMinSidePx / std::max(1, side / sub));     // pixels per cell
  const int w = (g.width / sub) * up, h = (g.height / sub) * up;
  const float d_max = map.field.dMax();

  // North up: image row 0 is the top of the map (largest y).
  cv::Mat img(std::max(h, 1), std::max(w, 1), CV_8UC3, cv::Scalar(255, 255, 255));
  for (int r = 0; r < g.height / sub; ++r) {
    for (int c = 0; c < g.width / sub; ++c) {
      const int ix = c * sub, iy = g.height - 1 - r * sub;
      const std::size_t i = g.index(ix, iy);
      const double t = std::clamp(map.field.cells()[i].d / d_max, 0.0f, 1.0f);
      const double v = 30.0 + 225.0 * std::sqrt(t);  // sqrt: detail near the walls
      cv::Vec3b px(cv::saturate_cast<uchar>(v), cv::saturate_cast<uchar>(v),
                   cv::saturate_cast<uchar>(v));
      const std::uint8_t s = map.occupancy.state[i];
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

  // Scale bar and legend in a white box at the bottom left.
  const double px_per_m = up / (g.resolution * sub);
  const double bar_m = niceLength(0.25 * w / px_per_m);
  const int bar_px = std::max(1, int(std::lround(bar_m * px_per_m)));
  const double font = std::clamp(w / 1600.0, 0.4, 1.5);
  char legend[128];
  std::snprintf(legend, sizeof(legend), "D: black 0 .. white %.2f m; red occupied, blue unknown",
                d_max);
  int baseline = 0;
  const cv::Size legend_size =
      cv::getTextSize(legend, cv::FONT_HERSHEY_SIMPLEX, font * 0.8, 2, &baseline);
  const cv::Size bar_text = cv::getTextSize(metres(bar_m), cv::FONT_HERSHEY_SIMPLEX, font, 2,
                                            &baseline);
  const int box_w = std::max(bar_px + bar_text.width + 36, legend_size.width + 20);
  const int box_h = legend_size.height + bar_text.height + 40;
  const cv::Rect box(8, std::max(0, img.rows - box_h - 8), std::min(box_w, img.cols - 16),
                     std::min(box_h, img.rows - 16));
  if (box.width > 0 && box.height > 0) {
    img(box).setTo(cv::Scalar(255, 255, 255));
    cv::rectangle(img, box, cv::Scalar(0, 0, 0), 1);
    const int y_bar = box.y + box.height - 12;
    const int x0 = box.x + 10;
    cv::rectangle(img, cv::Rect(x0, y_bar - 6, bar_px, 6), cv::Scalar(0, 0, 0), cv::FILLED);
    cv::line(img, {x0, y_bar - 14}, {x0, y_bar}, cv::Scalar(0, 0, 0), 2);
    cv::line(img, {x0 + bar_px, y_bar - 14}, {x0 + bar_px, y_bar}, cv::Scalar(0, 0, 0), 2);
    label(img, metres(bar_m), {x0 + bar_px + 8, y_bar}, font);
    label(img, legend, {x0, box.y + 10 + legend_size.height}, font * 0.8);
  }
  std::vector<uchar> png;
  cv::imencode(".png", img, png);
  return std::string(png.begin(), png.end());
}

void writePreview(const std::string& path, const pm::mapfile::MapData& map) {
  pm::io::writeFileAtomically(path, renderPreviewPng(map));
}

}  // namespace pm::mapbuild
