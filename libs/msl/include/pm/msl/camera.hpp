#pragma once
// The MSL camera stage (METHOD §5): a camera image -> line points in the robot frame,
// through the colour table and the scan lines. Built for the first image's size.
#include <memory>
#include <optional>

#include "pm/vision/vision.hpp"

namespace pm::msl {

class MslCamera {
 public:
  MslCamera(vision::VisionParams params, vision::ColourLut lut);
  // Throws std::invalid_argument for an image of another size or type than the first.
  const vision::ScanResult& process(const cv::Mat& bgr);
  const vision::ColourLut& lut() const { return lut_; }
  const vision::ScanLines* scanLines() const { return scan_ ? &*scan_ : nullptr; }

 private:
  vision::VisionParams params_;
  vision::ColourLut lut_;
  vision::MirrorModel mirror_;
  std::optional<vision::ScanLines> scan_;
  vision::ScanResult last_;
};

}  // namespace pm::msl
