#pragma once
// The MSL camera stage (METHOD §5): a camera image -> line points in the robot frame,
// through the colour table and the scan lines. Built for the first image's size.
#include <memory>
#include <optional>
#include <string>

#include "pm/sensors/camera_image.hpp"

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

// A camera frame from a log (a CObservationImage event): the external file it names, or
// the pixels it holds, as the 8-bit BGR image MslCamera::process takes. Throws
// io::InputError naming `log` and `where` when the file is missing or not an image.
cv::Mat logFrame(const sensors::CameraImage& image, const std::string& log, const std::string& where);

}  // namespace pm::msl
