// .pmmap loader: decodePmMap on the bytes as given, and once more with the CRC-32 made
// right, so that the fuzzer gets past the checksum into the size and cell checks.
#include <zlib.h>

#include <cstring>

#include "fuzz_util.hpp"
#include "pm/io/error.hpp"
#include "pm/mapfile/pmmap.hpp"

namespace {

void decode(const std::string& bytes) {
  try {
    const pm::mapfile::MapData map = pm::mapfile::decodePmMap(bytes, "fuzz.pmmap");
    // A map that loads must be usable: look every cell up and describe it.
    const auto& g = map.field.geometry();
    float sum = 0.0f;
    for (int iy = 0; iy < g.height; ++iy) {
      for (int ix = 0; ix < g.width; ++ix) sum += map.field.cell(ix, iy).d;
    }
    (void)sum;
    (void)pm::mapfile::describeMap(map);
  } catch (const pm::io::InputError&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string bytes = pm::fuzz::asString(data, size);
  decode(bytes);
  if (bytes.size() >= pm::mapfile::kHeaderBytes + 4) {
    const std::size_t crc_off = bytes.size() - 4;
    const auto crc = static_cast<std::uint32_t>(
        crc32(crc32(0L, Z_NULL, 0), reinterpret_cast<const Bytef*>(bytes.data()),
              static_cast<uInt>(crc_off)));
    for (std::size_t i = 0; i < 4; ++i) {
      bytes[crc_off + i] = static_cast<char>((crc >> (8 * i)) & 0xffu);  // little endian
    }
    decode(bytes);
  }
  return 0;
}
