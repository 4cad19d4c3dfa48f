#include "pm/mapbuild/preview.hpp"

#include "pm/io/atomic_file.hpp"
#include "pm/plot/map_canvas.hpp"

namespace pm::mapbuild {

std::string renderPreviewPng(const pm::mapfile::MapData& map) {
  return pm::plot::MapCanvas(map.occupancy, map.field).png();
}

void writePreview(const std::string& path, const pm::mapfile::MapData& map) {
  pm::io::writeFileAtomically(path, renderPreviewPng(map));
}

}  // namespace pm::mapbuild
