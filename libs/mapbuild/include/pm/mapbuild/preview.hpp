#pragma once
// The picture a user looks at to see that the map is right (the paper's Fig. 4 / 8):
// distance field as a grey ramp (black on the obstacles, white at d_max), unknown cells
// tinted blue, occupied cells red, north up, and a metre scale bar. A 3D map is drawn
// as horizontal slices of its field.

#include <string>
#include <vector>

#include "pm/mapfile/pmmap.hpp"

namespace pm::mapbuild {

// PNG bytes. The grid is scaled by an integer factor so the picture is at least ~800
// pixels wide, or subsampled when it would exceed ~4000. A 3D map: the slice at height
// z_m (labelled), which must lie in the field's band.
std::string renderPreviewPng(const pm::mapfile::MapData& map, double z_m = 0.0);

// The file names writePreview writes: `path` for the first height; for each further one
// the same name with "_z<height>" before the extension (e.g. map_z2.40.png).
std::vector<std::string> previewPaths(const std::string& path, const std::vector<double>& z_m);

// renderPreviewPng written atomically; a 3D map once per height in z_m (empty = z_min).
std::vector<std::string> writePreview(const std::string& path, const pm::mapfile::MapData& map,
                                      std::vector<double> z_m = {});

}  // namespace pm::mapbuild
