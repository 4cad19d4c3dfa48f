#include "pm/msl/camera.hpp"

namespace pm::msl {

MslCamera::MslCamera(vision::VisionParams params, vision::ColourLut lut)
    : params_(std::move(params)), lut_(std::move(lut)), mirror_(params_.mirror) {}

const vision::ScanResult& MslCamera::process(const cv::Mat& bgr) {
  if (!scan_) scan_.emplace(params_.scan, mirror_, bgr.size());
  last_ = scan_->detect(bgr, lut_);
  return last_;
}

}  // namespace pm::msl
