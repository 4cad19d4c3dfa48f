#pragma once
// The camera the vision tests use: a 656 x 494 image whose mirror maps radius r (px) to
// floor distance d = 0.005 r + 5e-7 r^3 (m), the ground truth the marks are taken from.

#include <cmath>

#include "pm/vision/mirror.hpp"

namespace pm::vision::test {

inline double trueDistance(double r) { return 0.005 * r + 5e-7 * r * r * r; }

inline MirrorParams testMirror() {
  MirrorParams m;
  m.centre_x_px = 328;
  m.centre_y_px = 247;
  for (double r = 30; r <= 240; r += 15) {
    m.calibration_radius_px.push_back(r);
    m.calibration_distance_m.push_back(trueDistance(r));
  }
  m.polynomial_degree = 3;
  m.max_distance_m = 6.0;
  return m;
}

}  // namespace pm::vision::test
