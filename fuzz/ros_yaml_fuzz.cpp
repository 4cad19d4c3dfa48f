// ROS map_server yaml reader: parse, then what pm-map-build does with the numbers before
// it reads the image (the placed geometry and the memory check), on a small image.
#include <stdexcept>

#include "fuzz_util.hpp"
#include "pm/io/error.hpp"
#include "pm/mapbuild/build.hpp"
#include "pm/mapbuild/image_grid.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace pm::mapbuild;
  try {
    const RosMapYaml y = parseRosMapYaml(pm::fuzz::asString(data, size), "fuzz.yaml");
    GreyImage im;
    im.width = 7;
    im.height = 5;
    for (int i = 0; i < im.width * im.height; ++i) {
      im.grey.push_back(static_cast<std::uint8_t>(i * 37));
    }
    BuildParams p;
    p.max_memory_mb = 16.0;
    const auto g = placedGeometry(im.width, im.height, y.resolution, y.origin, y.resolution);
    checkMemory(g, p, "fuzz.yaml");
    const auto grid =
        placeLocalGrid(classifyPixels(im, y), im.width, im.height, y.resolution, y.origin,
                       y.resolution);
    (void)grid.count(pm::field::kOccupied);
  } catch (const pm::io::InputError&) {
  } catch (const MemoryLimitError&) {
  }
  return 0;
}
