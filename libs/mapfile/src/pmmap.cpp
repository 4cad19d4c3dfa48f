#include "pm/mapfile/pmmap.hpp"

#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "pm/io/atomic_file.hpp"
#include "pm/io/error.hpp"

namespace pm::mapfile {
namespace {

// "PMMAP" then CR LF SUB, like PNG: a text-mode transfer or a `type` on Windows shows up
// as a wrong magic, not as a checksum error deep in the file.
constexpr char kMagic[8] = {'P', 'M', 'M', 'A', 'P', '\r', '\n', '\x1a'};
constexpr std::uint32_t kCellRecordBytes = 16;  // FieldCell: d, gx, gy, pad (float32 LE)
constexpr std::size_t kChecksumBytes = 4;

// Header field offsets (docs/pmmap-format.md).
enum Offset : std::size_t {
  kOffMagic = 0,
  kOffVersion = 8,
  kOffDimensions = 12,
  kOffWidth = 16,
  kOffHeight = 20,
  kOffDepth = 24,
  kOffCellBytes = 28,
  kOffResolution = 32,
  kOffOriginX = 40,
  kOffOriginY = 48,
  kOffOriginZ = 56,
  kOffZMin = 64,
  kOffDMax = 72,
  kOffFlags = 76,
  kOffTextBytes = 80,
  kOffCellCount = 88,
};
static_assert(kOffCellCount + 8 == kHeaderBytes);
static_assert(sizeof(pm::field::FieldCell) == kCellRecordBytes);

bool hostIsLittleEndian() {
  const std::uint32_t one = 1;
  unsigned char b;
  std::memcpy(&b, &one, 1);
  return b == 1;
}

template <typename T>
void put(std::string& buf, std::size_t off, T v) {
  static_assert(std::is_trivially_copyable_v<T>);
  unsigned char raw[sizeof(T)];
  std::memcpy(raw, &v, sizeof(T));
  for (std::size_t i = 0; i < sizeof(T); ++i) {
    buf[off + i] = static_cast<char>(raw[hostIsLittleEndian() ? i : sizeof(T) - 1 - i]);
  }
}

template <typename T>
T get(const std::string& buf, std::size_t off) {
  unsigned char raw[sizeof(T)];
  for (std::size_t i = 0; i < sizeof(T); ++i) {
    raw[hostIsLittleEndian() ? i : sizeof(T) - 1 - i] = static_cast<unsigned char>(buf[off + i]);
  }
  T v;
  std::memcpy(&v, raw, sizeof(T));
  return v;
}

std::uint32_t crc32Of(const char* data, std::size_t n) {
  uLong crc = crc32(0L, Z_NULL, 0);
  while (n > 0) {  // zlib takes uInt lengths
    const uInt chunk = static_cast<uInt>(std::min<std::size_t>(n, 1u << 30));
    crc = crc32(crc, reinterpret_cast<const Bytef*>(data), chunk);
    data += chunk;
    n -= chunk;
  }
  return static_cast<std::uint32_t>(crc);
}

std::string oneLine(std::string s) {
  for (char& c : s) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return s;
}

std::string encodeText(const MapMetadata& meta) {
  std::string text = "source=" + oneLine(meta.source) + "\n";
  for (const auto& [key, value] : meta.parameters) {
    text += oneLine(key) + "=" + oneLine(value) + "\n";
  }
  return text;
}

void decodeText(const std::string& text, MapMetadata& meta, const std::string& name) {
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    const std::size_t eq = line.find('=');
    if (eq == std::string::npos) {
      throw pm::io::InputError(name, "byte " + std::to_string(kHeaderBytes),
                               "text block line without '=': \"" + line + "\"");
    }
    std::string key = line.substr(0, eq), value = line.substr(eq + 1);
    if (key == "source") {
      meta.source = value;
    } else {
      meta.parameters.emplace_back(std::move(key), std::move(value));
    }
  }
}

std::string at(std::size_t off) { return "byte " + std::to_string(off); }

}  // namespace

std::string MapMetadata::parameter(const std::string& key) const {
  for (const auto& [k, v] : parameters) {
    if (k == key) return v;
  }
  return "";
}

std::string encodePmMap(const MapData& map) {
  const pm::field::GridGeometry2D& g = map.field.geometry();
  if (!(map.occupancy.geometry == g) || map.occupancy.state.size() != g.cells() ||
      map.field.cells().size() != g.cells()) {
    throw std::invalid_argument("encodePmMap: occupancy and field geometry differ");
  }
  const std::string text = encodeText(map.meta);
  const std::size_t n = g.cells();
  const std::size_t cells_off = kHeaderBytes + text.size();
  const std::size_t occ_off = cells_off + n * kCellRecordBytes;
  const std::size_t crc_off = occ_off + n;
  std::string buf(crc_off + kChecksumBytes, '\0');

  std::memcpy(&buf[kOffMagic], kMagic, sizeof(kMagic));
  put<std::uint32_t>(buf, kOffVersion, kFormatVersion);
  put<std::uint32_t>(buf, kOffDimensions, 2);
  put<std::uint32_t>(buf, kOffWidth, static_cast<std::uint32_t>(g.width));
  put<std::uint32_t>(buf, kOffHeight, static_cast<std::uint32_t>(g.height));
  put<std::uint32_t>(buf, kOffDepth, 1);
  put<std::uint32_t>(buf, kOffCellBytes, kCellRecordBytes);
  put<double>(buf, kOffResolution, g.resolution);
  put<double>(buf, kOffOriginX, g.origin_x);
  put<double>(buf, kOffOriginY, g.origin_y);
  put<double>(buf, kOffOriginZ, map.meta.origin_z_m);
  put<double>(buf, kOffZMin, map.meta.z_min_m);
  put<float>(buf, kOffDMax, map.field.dMax());
  put<std::uint32_t>(buf, kOffFlags, 0);
  put<std::uint64_t>(buf, kOffTextBytes, text.size());
  put<std::uint64_t>(buf, kOffCellCount, n);
  std::memcpy(&buf[kHeaderBytes], text.data(), text.size());

  const std::vector<pm::field::FieldCell>& cells = map.field.cells();
  if (hostIsLittleEndian()) {
    std::memcpy(&buf[cells_off], cells.data(), n * kCellRecordBytes);
  } else {
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t o = cells_off + i * kCellRecordBytes;
      put<float>(buf, o, cells[i].d);
      put<float>(buf, o + 4, cells[i].gx);
      put<float>(buf, o + 8, cells[i].gy);
      put<float>(buf, o + 12, 0.0f);
    }
  }
  std::memcpy(&buf[occ_off], map.occupancy.state.data(), n);
  put<std::uint32_t>(buf, crc_off, crc32Of(buf.data(), crc_off));
  return buf;
}

MapData decodePmMap(const std::string& bytes, const std::string& name) {
  using pm::io::InputError;
  // Magic first: a short file that is not a .pmmap at all should say so.
  if (bytes.empty() ||
      std::memcmp(bytes.data(), kMagic, std::min(bytes.size(), sizeof(kMagic))) != 0) {
    throw InputError(name, at(0), "wrong magic: not a .pmmap file (expected \"PMMAP\\r\\n\\x1a\")");
  }
  if (bytes.size() < kHeaderBytes) {
    throw InputError(name, at(bytes.size()),
                     "truncated: a .pmmap header needs " + std::to_string(kHeaderBytes) +
                         " bytes, the file has " + std::to_string(bytes.size()));
  }
  const auto version = get<std::uint32_t>(bytes, kOffVersion);
  if (version != kFormatVersion) {
    throw InputError(name, at(kOffVersion),
                     "unknown format version " + std::to_string(version) +
                         " (this build reads version " + std::to_string(kFormatVersion) + ")");
  }
  const auto dims = get<std::uint32_t>(bytes, kOffDimensions);
  if (dims != 2 && dims != 3) {
    throw InputError(name, at(kOffDimensions),
                     "dimensions is " + std::to_string(dims) + ", expected 2 or 3");
  }
  const auto width = get<std::uint32_t>(bytes, kOffWidth);
  const auto height = get<std::uint32_t>(bytes, kOffHeight);
  const auto depth = get<std::uint32_t>(bytes, kOffDepth);
  const auto cell_bytes = get<std::uint32_t>(bytes, kOffCellBytes);
  const auto text_bytes = get<std::uint64_t>(bytes, kOffTextBytes);
  const auto count = get<std::uint64_t>(bytes, kOffCellCount);
  const double res = get<double>(bytes, kOffResolution);
  const float d_max = get<float>(bytes, kOffDMax);

  // Sizes first (a bad header must not make us index past the buffer), then checksum.
  constexpr std::uint64_t kMaxSide = 1u << 20;  // keeps every product below 2^64
  if (width == 0 || height == 0 || depth == 0 || width > kMaxSide || height > kMaxSide ||
      depth > kMaxSide) {
    throw InputError(name, at(kOffWidth),
                     "bad grid size " + std::to_string(width) + " x " + std::to_string(height) +
                         " x " + std::to_string(depth) + " (each side must be 1.." +
                         std::to_string(kMaxSide) + ")");
  }
  if (dims == 2 && depth != 1) {
    throw InputError(name, at(kOffDepth),
                     "a 2D map must have depth 1, the header says " + std::to_string(depth));
  }
  if (std::uint64_t(width) * height * depth != count) {
    throw InputError(name, at(kOffCellCount),
                     "cell count " + std::to_string(count) + " does not match width x height x " +
                         "depth = " + std::to_string(std::uint64_t(width) * height * depth));
  }
  if (cell_bytes != kCellRecordBytes) {
    throw InputError(name, at(kOffCellBytes),
                     "cell record size " + std::to_string(cell_bytes) + ", expected " +
                         std::to_string(kCellRecordBytes));
  }
  if (count > bytes.size() || text_bytes > bytes.size()) {
    throw InputError(name, at(kOffTextBytes),
                     "truncated: " + std::to_string(count) + " cells and a text block of " +
                         std::to_string(text_bytes) + " bytes announced, the file has " +
                         std::to_string(bytes.size()) + " bytes");
  }
  const std::uint64_t expected =
      kHeaderBytes + text_bytes + count * (kCellRecordBytes + 1) + kChecksumBytes;
  if (bytes.size() < expected) {
    throw InputError(name, at(bytes.size()),
                     "truncated: the header announces " + std::to_string(expected) +
                         " bytes, the file has " + std::to_string(bytes.size()));
  }
  if (bytes.size() > expected) {
    throw InputError(name, at(expected),
                     std::to_string(bytes.size() - expected) +
                         " unexpected bytes after the checksum (expected " +
                         std::to_string(expected) + " bytes in all)");
  }
  const std::size_t crc_off = expected - kChecksumBytes;
  const auto stored_crc = get<std::uint32_t>(bytes, crc_off);
  const std::uint32_t actual_crc = crc32Of(bytes.data(), crc_off);
  if (stored_crc != actual_crc) {
    std::ostringstream msg;
    msg << std::hex << "checksum mismatch: stored CRC-32 0x" << stored_crc << ", computed 0x"
        << actual_crc << " (the file is corrupt)";
    throw InputError(name, at(crc_off), msg.str());
  }
  if (dims == 3) {
    throw InputError(name, at(kOffDimensions),
                     "holds a 3D field; this version of pm-localize reads only 2D maps");
  }
  if (!(res > 0.0) || !std::isfinite(res)) {
    throw InputError(name, at(kOffResolution),
                     "resolution must be > 0, got " + std::to_string(res));
  }
  if (!(d_max > 0.0f) || !std::isfinite(d_max)) {
    throw InputError(name, at(kOffDMax), "d_max must be > 0, got " + std::to_string(d_max));
  }

  MapData map;
  pm::field::GridGeometry2D g;
  g.width = static_cast<int>(width);
  g.height = static_cast<int>(height);
  g.resolution = res;
  g.origin_x = get<double>(bytes, kOffOriginX);
  g.origin_y = get<double>(bytes, kOffOriginY);
  map.meta.origin_z_m = get<double>(bytes, kOffOriginZ);
  map.meta.z_min_m = get<double>(bytes, kOffZMin);
  decodeText(bytes.substr(kHeaderBytes, text_bytes), map.meta, name);

  const std::size_t n = count;
  const std::size_t cells_off = kHeaderBytes + text_bytes;
  const std::size_t occ_off = cells_off + n * kCellRecordBytes;
  std::vector<pm::field::FieldCell> cells(n);
  if (hostIsLittleEndian()) {
    std::memcpy(cells.data(), &bytes[cells_off], n * kCellRecordBytes);
  } else {
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t o = cells_off + i * kCellRecordBytes;
      cells[i] = {get<float>(bytes, o), get<float>(bytes, o + 4), get<float>(bytes, o + 8), 0.0f};
    }
  }
  map.occupancy.geometry = g;
  map.occupancy.state.assign(bytes.begin() + occ_off, bytes.begin() + occ_off + n);
  for (std::size_t i = 0; i < n; ++i) {
    if (map.occupancy.state[i] > pm::field::kOccupied) {
      throw InputError(name, at(occ_off + i),
                       "cell state " + std::to_string(map.occupancy.state[i]) +
                           ", expected 0 (unknown), 1 (free) or 2 (occupied)");
    }
  }
  map.field = pm::field::GridField2D(g, d_max, std::move(cells));
  return map;
}

void writePmMap(const std::string& path, const MapData& map) {
  pm::io::writeFileAtomically(path, encodePmMap(map));
}

MapData readPmMap(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw pm::io::InputError(path, "", "cannot open the file for reading");
  const std::streamoff size = in.tellg();
  if (size < 0) throw pm::io::InputError(path, "", "cannot determine the file size");
  std::string bytes(static_cast<std::size_t>(size), '\0');
  in.seekg(0);
  if (!in.read(bytes.data(), size)) {
    throw pm::io::InputError(path, "", "read failed after " + std::to_string(in.gcount()) +
                                           " of " + std::to_string(size) + " bytes");
  }
  return decodePmMap(bytes, path);
}

std::string describeMap(const MapData& map) {
  const pm::field::GridGeometry2D& g = map.field.geometry();
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(3);
  out << "format: pmmap version " << kFormatVersion << "\n"
      << "dimensions: 2\n"
      << "size: " << g.width << " x " << g.height << " cells\n"
      << "resolution: " << g.resolution << " m\n"
      << "origin: " << g.origin_x << ", " << g.origin_y << " m\n"
      << "extent: x " << g.origin_x << " .. " << g.origin_x + g.width * g.resolution << ", y "
      << g.origin_y << " .. " << g.origin_y + g.height * g.resolution << " m\n"
      << "d_max: " << map.field.dMax() << " m\n"
      << "cells: occupied " << map.occupancy.count(pm::field::kOccupied) << ", free "
      << map.occupancy.count(pm::field::kFree) << ", unknown "
      << map.occupancy.count(pm::field::kUnknown) << "\n"
      << "memory: " << (g.cells() * (kCellRecordBytes + 1) + (1 << 19)) / (1 << 20) << " MB\n"
      << "source: " << map.meta.source << "\n";
  for (const auto& [k, v] : map.meta.parameters) out << "parameter " << k << ": " << v << "\n";
  return out.str();
}

}  // namespace pm::mapfile
