#pragma once
// MSL omnidirectional vision (METHOD §5): camera image -> colour classes (look-up table)
// -> green-white-green transitions on radial scan lines -> floor points in the robot
// frame through the calibrated mirror model. No file I/O. docs/msl.md.

#include "pm/vision/colour_lut.hpp"
#include "pm/vision/debug_draw.hpp"
#include "pm/vision/mirror.hpp"
#include "pm/vision/params.hpp"
#include "pm/vision/scan_lines.hpp"
