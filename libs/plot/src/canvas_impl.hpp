#pragma once
// What a Canvas is inside pm::plot: a BGR OpenCV image and the clip rectangle.

#include <opencv2/core.hpp>
#include <string>

#include "pm/plot/canvas.hpp"

namespace pm::plot {

struct Canvas::Impl {
  cv::Mat img;    // CV_8UC3, BGR
  cv::Rect clip;  // drawing is limited to img(clip)
};

inline cv::Scalar bgr(Color c) { return cv::Scalar(c.b, c.g, c.r); }

// OpenCV's Hershey simplex font at scale 1: the height of a capital, in pixels.
double hersheyCapPx();
inline double fontScale(double size_px) { return size_px / hersheyCapPx(); }

std::string encodePng(const cv::Mat& img);

}  // namespace pm::plot
