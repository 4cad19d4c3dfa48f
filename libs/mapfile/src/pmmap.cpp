#include "pm/mapfile/pmmap.hpp"

#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "pm/io/atomic_file.hpp"
#include "pm/io/error.hpp"
#include "pm/io/number.hpp"
#include "pmmap_bytes.hpp"
#include "pmmap_v3.hpp"

namespace pm::mapfile {
using namespace detail;  // NOLINT(google-build-using-namespace): the file's own pieces
namespace {

// The file's bytes in memory, placed so that the cell array (at `cells_off`) starts on a
// cache line: the fields read their cells from here without a copy.
struct FileBuffer {
  std::unique_ptr<char[]> storage;
  char* data = nullptr;
  std::size_t size = 0;
  FileBuffer(std::size_t n, std::size_t cells_off) : storage(new char[n + 64]), size(n) {
    const auto base = reinterpret_cast<std::uintptr_t>(storage.get());
    const std::size_t shift = (64 - (base + cells_off) % 64) % 64;
    data = storage.get() + shift;
  }
};

// Where the cells begin, from a header (0 when the bytes are too short to say). Only its
// value modulo 64 is used (to place the buffer), so a corrupt header does no harm here;
// decodeBuffer checks it.
std::size_t cellsOffsetOf(const char* header, std::size_t header_bytes) {
  if (header_bytes < kHeaderBytes) return 0;
  // Version 3 places its own sections (from 0, so the buffer's start is what is aligned).
  if (get<std::uint32_t>(header, kOffVersion) == 3) return 0;
  return kHeaderBytes + static_cast<std::size_t>(get<std::uint64_t>(header, kOffTextBytes) % 64);
}

}  // namespace

std::string MapMetadata::parameter(const std::string& key) const {
  for (const auto& [k, v] : parameters) {
    if (k == key) return v;
  }
  return "";
}

std::string encodePmMap(const MapData& map, bool with_cells) {
  const bool is3d = map.is3D();
  if (!is3d && map.field.layout() == pm::field::FieldLayout::kBlocks4) return encodeV3(map);
  const pm::field::GridGeometry2D g =
      is3d ? map.field3d.geometry().planar() : map.field.geometry();
  const std::size_t n_cells = is3d ? map.field3d.cells().size() : map.field.denseCells().size();
  const std::size_t n_expected = is3d ? map.field3d.geometry().cells() : g.cells();
  if (!(map.occupancy.geometry == g) || map.occupancy.state.size() != g.cells() ||
      n_cells != n_expected) {
    throw std::invalid_argument("encodePmMap: occupancy and field geometry differ");
  }
  const std::uint32_t record = is3d ? kCellRecordBytes3D : kCellRecordBytes;
  const std::uint32_t depth = is3d ? static_cast<std::uint32_t>(map.field3d.geometry().depth) : 1;
  const double origin_z = is3d ? map.field3d.geometry().origin_z : map.meta.origin_z_m;
  const std::string text = encodeText(map.meta);
  const std::size_t n_occ = g.cells();
  const std::size_t cells_off = kHeaderBytes + text.size();
  const std::size_t occ_off = cells_off + (with_cells ? n_cells * record : 0);
  const std::size_t crc_off = occ_off + n_occ;
  std::string buf(crc_off + kChecksumBytes, '\0');

  std::memcpy(&buf[kOffMagic], kMagic, sizeof(kMagic));
  put<std::uint32_t>(buf, kOffVersion, kDenseFormatVersion);
  put<std::uint32_t>(buf, kOffDimensions, is3d ? 3 : 2);
  put<std::uint32_t>(buf, kOffWidth, static_cast<std::uint32_t>(g.width));
  put<std::uint32_t>(buf, kOffHeight, static_cast<std::uint32_t>(g.height));
  put<std::uint32_t>(buf, kOffDepth, depth);
  put<std::uint32_t>(buf, kOffCellBytes, record);
  put<double>(buf, kOffResolution, g.resolution);
  put<double>(buf, kOffOriginX, g.origin_x);
  put<double>(buf, kOffOriginY, g.origin_y);
  put<double>(buf, kOffOriginZ, origin_z);
  put<double>(buf, kOffZMin, map.meta.z_min_m);
  put<float>(buf, kOffDMax, map.dMax());
  put<std::uint32_t>(buf, kOffFlags, 0);
  put<std::uint64_t>(buf, kOffTextBytes, text.size());
  put<std::uint64_t>(buf, kOffCellCount, n_cells);
  std::memcpy(&buf[kHeaderBytes], text.data(), text.size());

  if (!with_cells) {
    // header, text and occupancy only
  } else if (hostIsLittleEndian()) {
    const void* src = is3d ? static_cast<const void*>(map.field3d.cells().data())
                           : static_cast<const void*>(map.field.denseCells().data());
    std::memcpy(&buf[cells_off], src, n_cells * record);
  } else if (is3d) {
    for (std::size_t i = 0; i < n_cells; ++i) {
      const pm::field::FieldCell3D& c = map.field3d.cells()[i];
      const std::size_t o = cells_off + i * record;
      put<std::uint16_t>(buf, o, c.d);
      buf[o + 2] = static_cast<char>(c.gx);
      buf[o + 3] = static_cast<char>(c.gy);
    }
  } else {
    for (std::size_t i = 0; i < n_cells; ++i) {
      const pm::field::FieldCell& c = map.field.denseCells()[i];
      const std::size_t o = cells_off + i * record;
      put<float>(buf, o, c.d);
      put<float>(buf, o + 4, c.gx);
      put<float>(buf, o + 8, c.gy);
      put<float>(buf, o + 12, 0.0f);
    }
  }
  std::memcpy(&buf[occ_off], map.occupancy.state.data(), n_occ);
  put<std::uint32_t>(buf, crc_off, crc32Of(buf.data(), crc_off));
  return buf;
}

namespace {

using pm::io::InputError;

// The header's fields, and what they imply for the file's layout.
struct Header {
  std::uint32_t version = 0, dims = 0, width = 0, height = 0, depth = 0, cell_bytes = 0;
  std::uint64_t text_bytes = 0, count = 0;
  double res = 0.0;
  float d_max = 0.0f;
  std::uint32_t record = 0;    // the cell record size the dimensions need
  std::uint64_t n_occ = 0;     // 2D: one occupancy byte per cell; 3D: one per column
  std::uint64_t expected = 0;  // bytes in all
};

// Magic first: a short file that is not a .pmmap at all should say so.
Header readHeader(const char* bytes, std::size_t size, const std::string& name) {
  if (size == 0 || std::memcmp(bytes, kMagic, std::min(size, sizeof(kMagic))) != 0) {
    throw InputError(name, at(0), R"msg(wrong magic: not a .pmmap file (expected "PMMAP\r\n\x1a"))msg");
  }
  if (size < kHeaderBytes) {
    throw InputError(name, at(size),
                     "truncated: a .pmmap header needs " + std::to_string(kHeaderBytes) +
                         " bytes, the file has " + std::to_string(size));
  }
  Header h;
  h.version = get<std::uint32_t>(bytes, kOffVersion);
  if (h.version < kOldestReadableVersion || h.version > kFormatVersion) {
    throw InputError(name, at(kOffVersion),
                     "unknown format version " + std::to_string(h.version) +
                         " (this build reads versions " + std::to_string(kOldestReadableVersion) +
                         " to " + std::to_string(kFormatVersion) + ")");
  }
  h.dims = get<std::uint32_t>(bytes, kOffDimensions);
  if (h.dims != 2 && h.dims != 3) {
    throw InputError(name, at(kOffDimensions),
                     "dimensions is " + std::to_string(h.dims) + ", expected 2 or 3");
  }
  h.width = get<std::uint32_t>(bytes, kOffWidth);
  h.height = get<std::uint32_t>(bytes, kOffHeight);
  h.depth = get<std::uint32_t>(bytes, kOffDepth);
  h.cell_bytes = get<std::uint32_t>(bytes, kOffCellBytes);
  h.text_bytes = get<std::uint64_t>(bytes, kOffTextBytes);
  h.count = get<std::uint64_t>(bytes, kOffCellCount);
  h.res = get<double>(bytes, kOffResolution);
  h.d_max = get<float>(bytes, kOffDMax);
  h.record = h.dims == 2 ? kCellRecordBytes : kCellRecordBytes3D;
  h.n_occ = std::uint64_t(h.width) * h.height;
  return h;
}

// Sizes before anything is indexed (a bad header must not make us read past the buffer).
void checkSizes(Header& h, std::size_t size, const std::string& name) {
  constexpr std::uint64_t kMaxSide = 1u << 20;  // keeps every product below 2^64
  if (h.width == 0 || h.height == 0 || h.depth == 0 || h.width > kMaxSide || h.height > kMaxSide ||
      h.depth > kMaxSide) {
    throw InputError(name, at(kOffWidth),
                     "bad grid size " + std::to_string(h.width) + " x " + std::to_string(h.height) +
                         " x " + std::to_string(h.depth) + " (each side must be 1.." +
                         std::to_string(kMaxSide) + ")");
  }
  if (h.dims == 2 && h.depth != 1) {
    throw InputError(name, at(kOffDepth),
                     "a 2D map must have depth 1, the header says " + std::to_string(h.depth));
  }
  const std::uint64_t cells = std::uint64_t(h.width) * h.height * h.depth;
  if (cells != h.count) {
    throw InputError(name, at(kOffCellCount),
                     "cell count " + std::to_string(h.count) + " does not match width x height x " +
                         "depth = " + std::to_string(cells));
  }
  if (h.cell_bytes != h.record) {
    throw InputError(name, at(kOffCellBytes),
                     "cell record size " + std::to_string(h.cell_bytes) + ", expected " +
                         std::to_string(h.record) + " for a " + std::to_string(h.dims) + "D map");
  }
  if (h.count > size || h.text_bytes > size) {
    throw InputError(name, at(kOffTextBytes),
                     "truncated: " + std::to_string(h.count) + " cells and a text block of " +
                         std::to_string(h.text_bytes) + " bytes announced, the file has " +
                         std::to_string(size) + " bytes");
  }
  h.expected = kHeaderBytes + h.text_bytes + h.count * h.record + h.n_occ + kChecksumBytes;
  if (size < h.expected) {
    throw InputError(name, at(size),
                     "truncated: the header announces " + std::to_string(h.expected) +
                         " bytes, the file has " + std::to_string(size));
  }
  if (size > h.expected) {
    throw InputError(name, at(h.expected),
                     std::to_string(size - h.expected) +
                         " unexpected bytes after the checksum (expected " +
                         std::to_string(h.expected) + " bytes in all)");
  }
}

// The checksum, then the values the header holds.
void checkContents(const Header& h, const char* bytes, const std::string& name) {
  const std::size_t crc_off = h.expected - kChecksumBytes;
  const auto stored_crc = get<std::uint32_t>(bytes, crc_off);
  const std::uint32_t actual_crc = crc32Of(bytes, crc_off);
  if (stored_crc != actual_crc) {
    std::ostringstream msg;
    msg << std::hex << "checksum mismatch: stored CRC-32 0x" << stored_crc << ", computed 0x"
        << actual_crc << " (the file is corrupt)";
    throw InputError(name, at(crc_off), msg.str());
  }
  if (h.dims == 3 && h.version < 2) {
    throw InputError(name, at(kOffDimensions),
                     "a version-1 file cannot hold a 3D field (3D maps are version 2)");
  }
  if (!(h.res > 0.0) || !std::isfinite(h.res)) {
    throw InputError(name, at(kOffResolution),
                     "resolution must be > 0, got " + std::to_string(h.res));
  }
  if (!(h.d_max > 0.0f) || !std::isfinite(h.d_max)) {
    throw InputError(name, at(kOffDMax), "d_max must be > 0, got " + std::to_string(h.d_max));
  }
}

void decodeOccupancy(const Header& h, const char* bytes, const pm::field::GridGeometry2D& g,
                     MapData& map, const std::string& name) {
  const std::size_t occ_off = kHeaderBytes + h.text_bytes + h.count * h.record;
  map.occupancy.geometry = g;
  map.occupancy.state.assign(bytes + occ_off, bytes + occ_off + h.n_occ);
  for (std::size_t i = 0; i < h.n_occ; ++i) {
    if (map.occupancy.state[i] > pm::field::kOccupied) {
      throw InputError(name, at(occ_off + i),
                       "cell state " + std::to_string(map.occupancy.state[i]) +
                           ", expected 0 (unknown), 1 (free) or 2 (occupied)");
    }
  }
}

// The cells stay in `file` (shared with the field) on a little-endian host.
void decodeField2D(const Header& h, const std::shared_ptr<const FileBuffer>& file,
                   const char* cells, const pm::field::GridGeometry2D& g, MapData& map) {
  using pm::field::FieldCell;
  const std::size_t n = h.count;
  pm::field::CellBuffer<FieldCell> buf;
  if (hostIsLittleEndian()) {
    buf = {file, reinterpret_cast<const FieldCell*>(cells), n};
  } else {
    std::vector<FieldCell> v(n);
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t o = i * h.record;
      v[i] = {get<float>(cells, o), get<float>(cells, o + 4), get<float>(cells, o + 8), 0.0f};
    }
    buf = pm::field::CellBuffer<FieldCell>(std::move(v));
  }
  map.field = pm::field::GridField2D::fromBuffer(g, h.d_max, std::move(buf));
}

void decodeField3D(const Header& h, const std::shared_ptr<const FileBuffer>& file,
                   const char* cells, const pm::field::GridGeometry2D& g, MapData& map,
                   const std::string& name) {
  using pm::field::FieldCell3D;
  const std::size_t n = h.count;
  const pm::field::GridGeometry3D g3{g.width,    g.height,   static_cast<int>(h.depth), h.res,
                                     g.origin_x, g.origin_y, map.meta.origin_z_m};
  if (!std::isfinite(g3.origin_z) || !std::isfinite(map.meta.z_min_m)) {
    throw InputError(name, at(kOffOriginZ), "origin_z and z_min must be finite");
  }
  pm::field::CellBuffer<FieldCell3D> buf;
  if (hostIsLittleEndian()) {
    buf = {file, reinterpret_cast<const FieldCell3D*>(cells), n};
  } else {
    std::vector<FieldCell3D> v(n);
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t o = i * h.record;
      v[i] = {get<std::uint16_t>(cells, o), static_cast<std::int8_t>(cells[o + 2]),
              static_cast<std::int8_t>(cells[o + 3])};
    }
    buf = pm::field::CellBuffer<FieldCell3D>(std::move(v));
  }
  map.field3d = pm::field::GridField3D(g3, h.d_max, std::move(buf));
}

// Checks the bytes and builds the map.
MapData decodeBuffer(const std::shared_ptr<const FileBuffer>& file, const std::string& name,
                     const ReadOptions& options = {}) {
  const char* bytes = file->data;
  Header h = readHeader(bytes, file->size, name);
  if (h.version == 3) return decodeV3(bytes, file->size, file, name, options);
  checkSizes(h, file->size, name);
  checkContents(h, bytes, name);
  MapData map;
  pm::field::GridGeometry2D g;
  g.width = static_cast<int>(h.width);
  g.height = static_cast<int>(h.height);
  g.resolution = h.res;
  g.origin_x = get<double>(bytes, kOffOriginX);
  g.origin_y = get<double>(bytes, kOffOriginY);
  map.meta.origin_z_m = get<double>(bytes, kOffOriginZ);
  map.meta.z_min_m = get<double>(bytes, kOffZMin);
  decodeText(std::string(bytes + kHeaderBytes, h.text_bytes), map.meta, name);
  decodeOccupancy(h, bytes, g, map, name);
  const char* cells = bytes + kHeaderBytes + h.text_bytes;
  if (h.dims == 2) {
    decodeField2D(h, file, cells, g, map);
  } else {
    decodeField3D(h, file, cells, g, map, name);
  }
  return map;
}

}  // namespace

MapData decodePmMap(const std::string& bytes, const std::string& name) {
  auto file = std::make_shared<FileBuffer>(bytes.size(), cellsOffsetOf(bytes.data(), bytes.size()));
  std::memcpy(file->data, bytes.data(), bytes.size());
  return decodeBuffer(file, name);
}

void writePmMap(const std::string& path, const MapData& map) {
  if (!map.is3D() && map.field.layout() == pm::field::FieldLayout::kBlocks4) {
    writeV3(path, map);
    return;
  }
  if (!hostIsLittleEndian()) {
    pm::io::writeFileAtomically(path, encodePmMap(map));
    return;
  }
  // Streamed, so a big 3D map is not held twice (field + encoded copy) while it is
  // written; the bytes are the same as encodePmMap's (the header and text come from it,
  // on a map with the cells left out).
  const std::string all_but_cells = encodePmMap(map, /*with_cells=*/false);
  const std::uint64_t text_bytes = get<std::uint64_t>(all_but_cells.data(), kOffTextBytes);
  const std::size_t prefix = kHeaderBytes + text_bytes;
  const char* cells = map.is3D() ? reinterpret_cast<const char*>(map.field3d.cells().data())
                                 : reinterpret_cast<const char*>(map.field.denseCells().data());
  const std::size_t cell_bytes = map.is3D() ? map.field3d.memoryBytes()
                                            : map.field.denseCells().size() * kCellRecordBytes;
  const char* occ = reinterpret_cast<const char*>(map.occupancy.state.data());
  const std::size_t occ_bytes = map.occupancy.state.size();
  uLong crc = crc32(0L, Z_NULL, 0);
  pm::io::AtomicFile file(path);
  auto emit = [&](const char* p, std::size_t n) {
    while (n > 0) {
      const std::size_t chunk = std::min<std::size_t>(n, 1u << 26);
      crc = crc32(crc, reinterpret_cast<const Bytef*>(p), static_cast<uInt>(chunk));
      file.stream().write(p, static_cast<std::streamsize>(chunk));
      p += chunk;
      n -= chunk;
    }
  };
  emit(all_but_cells.data(), prefix);
  emit(cells, cell_bytes);
  emit(occ, occ_bytes);
  std::string tail(kChecksumBytes, '\0');
  put<std::uint32_t>(tail, 0, static_cast<std::uint32_t>(crc));
  file.stream().write(tail.data(), kChecksumBytes);
  file.commit();
}

MapData readPmMap(const std::string& path, const ReadOptions& options) {
  pm::io::requireFile(path);
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw pm::io::InputError(path, "", "cannot open the file for reading");
  const std::streamoff size = in.tellg();
  if (size < 0) throw pm::io::InputError(path, "", "cannot determine the file size");
  // Peek the header for where the cells start, then read the whole file once, straight
  // into the buffer the field will use.
  char header[kHeaderBytes] = {};
  in.seekg(0);
  in.read(header, std::min<std::streamoff>(size, kHeaderBytes));
  in.clear();
  if (in.gcount() >= static_cast<std::streamsize>(kHeaderBytes) &&
      std::memcmp(header, kMagic, sizeof(kMagic)) == 0 && get<std::uint32_t>(header, kOffVersion) == 3) {
    return mapV3(path, options);
  }
  auto file = std::make_shared<FileBuffer>(static_cast<std::size_t>(size),
                                           cellsOffsetOf(header, static_cast<std::size_t>(
                                                                     in.gcount())));
  in.seekg(0);
  if (!in.read(file->data, size)) {
    throw pm::io::InputError(path, "", "read failed after " + std::to_string(in.gcount()) +
                                           " of " + std::to_string(size) + " bytes");
  }
  return decodeBuffer(file, path);
}

MapData planarView(const MapData& map, double z) {
  if (!map.is3D()) return map;
  MapData v;
  v.field = map.field3d.sliceAt(z);
  v.meta = map.meta;
  v.occupancy = map.occupancy;
  const float half_cell = static_cast<float>(0.5 * map.field3d.resolution());
  for (std::size_t i = 0; i < v.occupancy.state.size(); ++i) {
    if (v.field.cellAt(i).d < half_cell) {
      v.occupancy.state[i] = pm::field::kOccupied;
    } else if (v.occupancy.state[i] == pm::field::kOccupied) {
      v.occupancy.state[i] = pm::field::kFree;  // an obstacle below the band, not at z
    }
  }
  return v;
}

std::string describeMap(const MapData& map) {
  const pm::field::GridGeometry2D& g = map.occupancy.geometry;
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(3);
  const bool blocks = !map.is3D() && map.field.layout() == pm::field::FieldLayout::kBlocks4;
  out << "format: pmmap version " << (blocks ? kFormatVersion : kDenseFormatVersion) << "\n";
  if (map.is3D()) {
    const pm::field::GridGeometry3D& g3 = map.field3d.geometry();
    out << "dimensions: 3\n"
        << "size: " << g3.width << " x " << g3.height << " x " << g3.depth << " cells\n";
  } else {
    out << "dimensions: 2\n"
        << "size: " << g.width << " x " << g.height << " cells\n";
  }
  out << "resolution: " << g.resolution << " m\n"
      << "origin: " << g.origin_x << ", " << g.origin_y << " m\n"
      << "extent: x " << g.origin_x << " .. " << g.origin_x + g.width * g.resolution << ", y "
      << g.origin_y << " .. " << g.origin_y + g.height * g.resolution << " m\n";
  if (map.is3D()) {
    const pm::field::GridGeometry3D& g3 = map.field3d.geometry();
    const std::string z_max = map.meta.parameter("z_max_m");
    double z_top = g3.zTop();
    if (!z_max.empty() && !pm::io::parseFinite(z_max, z_top)) z_top = g3.zTop();
    out << "band: z " << map.meta.z_min_m << " .. " << z_top << " m (grid z "
        << g3.origin_z << " .. " << g3.zTop() << " m)\n";
  }
  out << "d_max: " << map.dMax() << " m\n"
      << "cells: occupied " << map.occupancy.count(pm::field::kOccupied) << ", free "
      << map.occupancy.count(pm::field::kFree) << ", unknown "
      << map.occupancy.count(pm::field::kUnknown) << (map.is3D() ? " (planar grid)" : "")
      << "\n";
  const double bytes = map.is3D() ? double(map.field3d.memoryBytes()) + g.cells()
                                  : double(map.field.memoryBytes()) + g.cells();
  out.precision(1);
  out << "memory: " << bytes / (1 << 20) << " MB\n";
  out << "source: " << map.meta.source << "\n";
  for (const auto& [k, v] : map.meta.parameters) out << "parameter " << k << ": " << v << "\n";
  return out.str();
}

}  // namespace pm::mapfile
