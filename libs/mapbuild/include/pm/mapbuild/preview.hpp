#pragma once
// The picture a user looks at to see that the map is right (the paper's Fig. 4 / 8):
// distance field as a grey ramp (black on the obstacles, white at d_max), unknown cells
// tinted blue, occupied cells red, north up, and a metre scale bar.

#include <string>

#include "pm/mapfile/pmmap.hpp"

namespace pm::mapbuild {

// PNG bytes. The grid is scaled by an integer factor so the picture is at least ~800
// pixels wide, or subsampled when it would exceed ~4000.
std::string renderPreviewPng(const pm::mapfile::MapData& map);

// renderPreviewPng written atomically.
void writePreview(const std::string& path, const pm::mapfile::MapData& map);

}  // namespace pm::mapbuild
