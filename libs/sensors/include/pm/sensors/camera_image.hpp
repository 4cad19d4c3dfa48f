#pragma once
// A camera image as a log holds it, before any vision stage: the file of an externally
// stored image (MRPT's CObservationImage convention) or the pixels themselves (8-bit BGR).

#include <cstdint>
#include <string>
#include <vector>

namespace pm::sensors {

struct CameraImage {
  double t = 0.0;
  std::string label;
  std::string file;  // absolute or relative to the working folder; empty when embedded
  int width = 0, height = 0;
  std::vector<std::uint8_t> bgr;  // embedded: width x height x 3, row-major
};

}  // namespace pm::sensors
