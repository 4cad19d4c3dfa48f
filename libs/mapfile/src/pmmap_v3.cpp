// .pmmap version 3 (docs/pmmap-format.md, "Version 3"): the 96-byte header of every
// version, the text block, a 64-byte table of the sections' offsets, the block index and
// one CRC-32 per block, then the 4 KB blocks from a page boundary, then the occupancy.
// Loading maps the file: nothing is read until it is used, and processes that load the
// same map share its pages.
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <optional>
#include <stdexcept>
#include <vector>

#include "pm/io/atomic_file.hpp"
#include "pmmap_bytes.hpp"
#include "pmmap_v3.hpp"

namespace pm::mapfile::detail {
namespace {

using pm::field::FieldBlocks;
using pm::field::QuantCell;
using pm::io::InputError;

constexpr std::uint64_t kPage = 4096;
constexpr std::uint64_t kTableBytes = 64;
constexpr std::uint64_t kBlockBytes = FieldBlocks::kCells * sizeof(QuantCell);
static_assert(kBlockBytes == kPage);

// Table field offsets, relative to the table.
enum TableOffset : std::size_t {
  kTabBlockSide = 0,
  kTabBlocksX = 4,
  kTabBlocksY = 8,
  kTabOccCrc = 12,
  kTabIndexOff = 16,
  kTabBlockCrcOff = 24,
  kTabBlocksOff = 32,
  kTabOccOff = 40,
  kTabFileBytes = 48,
  kTabMetaCrc = 56,
  kTabReserved = 60,
};

std::uint64_t alignUp(std::uint64_t v, std::uint64_t a) { return (v + a - 1) / a * a; }

// Where everything is, from the header's sizes alone.
struct Layout {
  std::uint64_t text_bytes = 0, blocks_x = 0, blocks_y = 0, block_count = 0, cells = 0;
  std::uint64_t table = 0, index = 0, block_crc = 0, blocks = 0, occ = 0, file_bytes = 0;
};

Layout layoutOf(std::uint64_t text_bytes, std::uint32_t w, std::uint32_t h,
                std::uint64_t block_count) {
  Layout l;
  l.text_bytes = text_bytes;
  l.blocks_x = pm::field::blocksAlong(static_cast<int>(w));
  l.blocks_y = pm::field::blocksAlong(static_cast<int>(h));
  l.block_count = block_count;
  l.cells = std::uint64_t(w) * h;
  l.table = alignUp(kHeaderBytes + text_bytes, 8);
  l.index = l.table + kTableBytes;
  l.block_crc = l.index + 4 * l.blocks_x * l.blocks_y;
  l.blocks = alignUp(l.block_crc + 4 * block_count, kPage);
  l.occ = l.blocks + kBlockBytes * block_count;
  l.file_bytes = l.occ + l.cells;
  return l;
}

// The meta CRC: header, text and table up to the CRC itself, then index and block CRCs.
std::uint32_t metaCrc(const char* bytes, const Layout& l) {
  uLong crc = crc32(0L, Z_NULL, 0);
  auto add = [&crc](const char* p, std::uint64_t n) {
    while (n > 0) {  // zlib takes uInt lengths
      const auto chunk = static_cast<uInt>(std::min<std::uint64_t>(n, 1u << 30));
      crc = crc32(crc, reinterpret_cast<const Bytef*>(p), chunk);
      p += chunk;
      n -= chunk;
    }
  };
  add(bytes, l.table + kTabMetaCrc);
  add(bytes + l.index, l.blocks - l.index);  // index, block CRCs, padding
  return static_cast<std::uint32_t>(crc);
}

// One block's CRC-32 over its bytes as the file holds them (little-endian records).
std::uint32_t blockCrc(const FieldBlocks& b, std::size_t k) {
  const QuantCell* cells = b.cells.data() + k * FieldBlocks::kCells;
  if (hostIsLittleEndian()) return crc32Of(reinterpret_cast<const char*>(cells), kBlockBytes);
  std::string block(kBlockBytes, '\0');
  for (std::size_t i = 0; i < FieldBlocks::kCells; ++i) {
    put<std::uint16_t>(block, 4 * i, cells[i].d);
    block[4 * i + 2] = static_cast<char>(cells[i].gx);
    block[4 * i + 3] = static_cast<char>(cells[i].gy);
  }
  return crc32Of(block.data(), kBlockBytes);
}

// Everything before the blocks, with the CRCs filled in (the occupancy's too).
std::string encodePrefix(const MapData& map) {
  const pm::field::GridField2D& f = map.field;
  const pm::field::GridGeometry2D& g = f.geometry();
  const FieldBlocks& b = f.blocks();
  if (f.layout() != pm::field::FieldLayout::kBlocks4 || !(map.occupancy.geometry == g) ||
      map.occupancy.state.size() != g.cells()) {
    throw std::invalid_argument("encodePmMap: occupancy and field geometry differ");
  }
  const std::string text = encodeText(map.meta);
  const Layout l = layoutOf(text.size(), static_cast<std::uint32_t>(g.width),
                            static_cast<std::uint32_t>(g.height), b.blockCount());
  std::string buf(l.blocks, '\0');
  std::memcpy(&buf[kOffMagic], kMagic, sizeof(kMagic));
  put<std::uint32_t>(buf, kOffVersion, 3);
  put<std::uint32_t>(buf, kOffDimensions, 2);
  put<std::uint32_t>(buf, kOffWidth, static_cast<std::uint32_t>(g.width));
  put<std::uint32_t>(buf, kOffHeight, static_cast<std::uint32_t>(g.height));
  put<std::uint32_t>(buf, kOffDepth, 1);
  put<std::uint32_t>(buf, kOffCellBytes, sizeof(QuantCell));
  put<double>(buf, kOffResolution, g.resolution);
  put<double>(buf, kOffOriginX, g.origin_x);
  put<double>(buf, kOffOriginY, g.origin_y);
  put<double>(buf, kOffOriginZ, map.meta.origin_z_m);
  put<double>(buf, kOffZMin, map.meta.z_min_m);
  put<float>(buf, kOffDMax, f.dMax());
  put<std::uint32_t>(buf, kOffFlags, 0);
  put<std::uint64_t>(buf, kOffTextBytes, text.size());
  put<std::uint64_t>(buf, kOffCellCount, l.block_count);
  std::memcpy(&buf[kHeaderBytes], text.data(), text.size());
  const std::size_t t = l.table;
  put<std::uint32_t>(buf, t + kTabBlockSide, FieldBlocks::kSide);
  put<std::uint32_t>(buf, t + kTabBlocksX, static_cast<std::uint32_t>(l.blocks_x));
  put<std::uint32_t>(buf, t + kTabBlocksY, static_cast<std::uint32_t>(l.blocks_y));
  put<std::uint32_t>(buf, t + kTabOccCrc,
                     crc32Of(reinterpret_cast<const char*>(map.occupancy.state.data()), l.cells));
  put<std::uint64_t>(buf, t + kTabIndexOff, l.index);
  put<std::uint64_t>(buf, t + kTabBlockCrcOff, l.block_crc);
  put<std::uint64_t>(buf, t + kTabBlocksOff, l.blocks);
  put<std::uint64_t>(buf, t + kTabOccOff, l.occ);
  put<std::uint64_t>(buf, t + kTabFileBytes, l.file_bytes);
  for (std::size_t i = 0; i < b.index.size(); ++i) put<std::uint32_t>(buf, l.index + 4 * i, b.index[i]);
  for (std::size_t k = 0; k < l.block_count; ++k) {
    put<std::uint32_t>(buf, l.block_crc + 4 * k, blockCrc(b, k));
  }
  put<std::uint32_t>(buf, t + kTabMetaCrc, metaCrc(buf.data(), l));
  return buf;
}

// The blocks' bytes as the file holds them (little-endian records).
std::string blockBytes(const FieldBlocks& b) {
  std::string out(b.cells.size() * sizeof(QuantCell), '\0');
  if (hostIsLittleEndian()) {
    std::memcpy(out.data(), b.cells.data(), out.size());
    return out;
  }
  for (std::size_t i = 0; i < b.cells.size(); ++i) {
    put<std::uint16_t>(out, 4 * i, b.cells[i].d);
    out[4 * i + 2] = static_cast<char>(b.cells[i].gx);
    out[4 * i + 3] = static_cast<char>(b.cells[i].gy);
  }
  return out;
}

}  // namespace

std::string encodeV3(const MapData& map) {
  std::string out = encodePrefix(map);
  out += blockBytes(map.field.blocks());
  out.append(reinterpret_cast<const char*>(map.occupancy.state.data()), map.occupancy.state.size());
  return out;
}

void writeV3(const std::string& path, const MapData& map) {
  const std::string prefix = encodePrefix(map);
  pm::io::AtomicFile file(path);
  auto emit = [&](const char* p, std::size_t n) {
    while (n > 0) {
      const std::size_t chunk = std::min<std::size_t>(n, 1u << 26);
      file.stream().write(p, static_cast<std::streamsize>(chunk));
      p += chunk;
      n -= chunk;
    }
  };
  emit(prefix.data(), prefix.size());
  const FieldBlocks& b = map.field.blocks();
  if (hostIsLittleEndian()) {
    emit(reinterpret_cast<const char*>(b.cells.data()), b.cells.size() * sizeof(QuantCell));
  } else {
    const std::string cells = blockBytes(b);
    emit(cells.data(), cells.size());
  }
  emit(reinterpret_cast<const char*>(map.occupancy.state.data()), map.occupancy.state.size());
  file.commit();
}

namespace {

std::string num(std::uint64_t v) { return std::to_string(v); }

// The header's v3-specific sizes, before anything else is indexed.
Layout checkHeaderV3(const char* bytes, std::size_t size, const std::string& name) {
  const auto dims = get<std::uint32_t>(bytes, kOffDimensions);
  const auto w = get<std::uint32_t>(bytes, kOffWidth), h = get<std::uint32_t>(bytes, kOffHeight);
  constexpr std::uint32_t kMaxSide = 1u << 20;
  if (dims != 2) {
    throw InputError(name, at(kOffDimensions),
                     "dimensions is " + num(dims) + ", expected 2 (version 3 holds 2D maps)");
  }
  if (w == 0 || h == 0 || w > kMaxSide || h > kMaxSide) {
    throw InputError(name, at(kOffWidth), "bad grid size " + num(w) + " x " + num(h) +
                                              " (each side must be 1.." + num(kMaxSide) + ")");
  }
  if (get<std::uint32_t>(bytes, kOffDepth) != 1) {
    throw InputError(name, at(kOffDepth), "a 2D map must have depth 1");
  }
  if (get<std::uint32_t>(bytes, kOffCellBytes) != sizeof(QuantCell)) {
    throw InputError(name, at(kOffCellBytes),
                     "cell record size " + num(get<std::uint32_t>(bytes, kOffCellBytes)) +
                         ", expected 4 in version 3");
  }
  const auto text = get<std::uint64_t>(bytes, kOffTextBytes);
  const auto count = get<std::uint64_t>(bytes, kOffCellCount);
  const std::uint64_t positions = std::uint64_t(pm::field::blocksAlong(int(w))) *
                                  std::uint64_t(pm::field::blocksAlong(int(h)));
  if (count == 0 || count > positions + 1) {
    throw InputError(name, at(kOffCellCount),
                     "block count " + num(count) + ", expected 1.." + num(positions + 1));
  }
  if (text > size) {
    throw InputError(name, at(kOffTextBytes), "truncated: a text block of " + num(text) +
                                                  " bytes announced, the file has " + num(size));
  }
  const Layout l = layoutOf(text, w, h, count);
  if (size < l.blocks) {
    throw InputError(name, at(size), "truncated: the blocks start at byte " + num(l.blocks) +
                                         ", the file has " + num(size) + " bytes");
  }
  return l;
}

// The table says what the header implies, the size is right, the meta CRC matches.
void checkTable(const char* bytes, std::size_t size, const Layout& l, const std::string& name) {
  const std::size_t t = l.table;
  const std::pair<std::size_t, std::uint64_t> expect64[] = {
      {kTabIndexOff, l.index}, {kTabBlockCrcOff, l.block_crc}, {kTabBlocksOff, l.blocks},
      {kTabOccOff, l.occ},     {kTabFileBytes, l.file_bytes}};
  const std::pair<std::size_t, std::uint64_t> expect32[] = {{kTabBlockSide, FieldBlocks::kSide},
                                                            {kTabBlocksX, l.blocks_x},
                                                            {kTabBlocksY, l.blocks_y},
                                                            {kTabReserved, 0}};
  for (const auto& [off, v] : expect32) {
    if (get<std::uint32_t>(bytes, t + off) != v) {
      throw InputError(name, at(t + off), "table value " + num(get<std::uint32_t>(bytes, t + off)) +
                                              ", expected " + num(v));
    }
  }
  for (const auto& [off, v] : expect64) {
    if (get<std::uint64_t>(bytes, t + off) != v) {
      throw InputError(name, at(t + off), "table offset " + num(get<std::uint64_t>(bytes, t + off)) +
                                              ", expected " + num(v));
    }
  }
  if (size != l.file_bytes) {
    throw InputError(name, at(std::min<std::uint64_t>(size, l.file_bytes)),
                     size < l.file_bytes ? "truncated: the header announces " + num(l.file_bytes) +
                                               " bytes, the file has " + num(size)
                                         : num(size - l.file_bytes) +
                                               " unexpected bytes after the occupancy");
  }
  const auto stored = get<std::uint32_t>(bytes, t + kTabMetaCrc);
  if (stored != metaCrc(bytes, l)) {
    std::ostringstream msg;
    msg << std::hex << "checksum mismatch of the header, text, table and block index: stored "
        << "CRC-32 0x" << stored << ", computed 0x" << metaCrc(bytes, l) << " (the file is corrupt)";
    throw InputError(name, at(t + kTabMetaCrc), msg.str());
  }
}

// The checks read every page of the file once; a mapped file's pages are handed back
// every kReleaseBytes as they go (ReleasePages), so the load's peak is one chunk, not the
// file (a 1 km² site's 905 MB).
constexpr std::uint64_t kReleaseBytes = std::uint64_t(16) << 20;

void checkBlocks(const char* bytes, const Layout& l, const std::string& name,
                 const ReleasePages& release) {
  constexpr std::uint64_t kChunk = kReleaseBytes / kBlockBytes;
  for (std::uint64_t k0 = 0; k0 < l.block_count; k0 += kChunk) {
    const std::uint64_t k1 = std::min(l.block_count, k0 + kChunk);
    for (std::uint64_t k = k0; k < k1; ++k) {
      const std::size_t off = l.blocks + k * kBlockBytes;
      const auto stored = get<std::uint32_t>(bytes, l.block_crc + 4 * k);
      if (stored != crc32Of(bytes + off, kBlockBytes)) {
        throw InputError(name, at(off), "checksum mismatch in field block " + num(k) +
                                            " (the file is corrupt)");
      }
    }
    release(bytes + l.blocks + k0 * kBlockBytes, (k1 - k0) * kBlockBytes);
  }
}

// Index entries below the block count, block 0 the constant block.
void checkIndex(const char* bytes, const Layout& l, const std::string& name) {
  for (std::uint64_t i = 0; i < l.blocks_x * l.blocks_y; ++i) {
    const auto v = get<std::uint32_t>(bytes, l.index + 4 * i);
    if (v >= l.block_count) {
      throw InputError(name, at(l.index + 4 * i),
                       "block index entry " + num(v) + ", expected below " + num(l.block_count));
    }
  }
  for (std::size_t i = 0; i < FieldBlocks::kCells; ++i) {
    const std::size_t off = l.blocks + 4 * i;
    if (get<std::uint16_t>(bytes, off) != 65535 || bytes[off + 2] != 0 || bytes[off + 3] != 0) {
      throw InputError(name, at(off), "block 0 must be the constant block (D = d_max, gradient 0)");
    }
  }
}

pm::field::FieldBlocks blocksOf(const char* bytes, const Layout& l,
                                const std::shared_ptr<const void>& owner,
                                const ReleasePages& release) {
  FieldBlocks b;
  b.blocks_x = static_cast<int>(l.blocks_x);
  b.blocks_y = static_cast<int>(l.blocks_y);
  const std::size_t n_index = l.blocks_x * l.blocks_y, n_cells = l.block_count * FieldBlocks::kCells;
  if (hostIsLittleEndian()) {
    b.index = {owner, reinterpret_cast<const std::uint32_t*>(bytes + l.index), n_index, release};
    b.cells = {owner, reinterpret_cast<const QuantCell*>(bytes + l.blocks), n_cells, release};
    return b;
  }
  std::vector<std::uint32_t> index(n_index);
  for (std::size_t i = 0; i < n_index; ++i) index[i] = get<std::uint32_t>(bytes, l.index + 4 * i);
  std::vector<QuantCell> cells(n_cells);
  for (std::size_t i = 0; i < n_cells; ++i) {
    const std::size_t o = l.blocks + 4 * i;
    cells[i] = {get<std::uint16_t>(bytes, o), static_cast<std::int8_t>(bytes[o + 2]),
                static_cast<std::int8_t>(bytes[o + 3])};
  }
  b.index = pm::field::CellBuffer<std::uint32_t>(std::move(index));
  b.cells = pm::field::CellBuffer<QuantCell>(std::move(cells));
  return b;
}

// The states stay in the file (a view kept alive by `owner`: a 1 km² site's 385 MB are
// not copied), checked a chunk at a time, each chunk's pages handed back once read. The
// checksum is judged before the states, as a reader that checks first would.
void decodeOccupancyV3(const char* bytes, const Layout& l, MapData& map, const std::string& name,
                       const std::shared_ptr<const void>& owner, const ReleasePages& release) {
  const auto* cells = reinterpret_cast<const std::uint8_t*>(bytes + l.occ);
  uLong crc = crc32(0L, Z_NULL, 0);
  std::optional<std::uint64_t> bad;  // the first cell with an invalid state
  for (std::uint64_t i0 = 0; i0 < l.cells; i0 += kReleaseBytes) {
    const std::uint64_t n = std::min(kReleaseBytes, l.cells - i0);
    crc = crc32(crc, reinterpret_cast<const Bytef*>(cells + i0), static_cast<uInt>(n));
    for (std::uint64_t i = i0; i < i0 + n && !bad; ++i) {
      if (cells[i] > pm::field::kOccupied) bad = i;
    }
    release(bytes + l.occ + i0, n);
  }
  if (get<std::uint32_t>(bytes, l.table + kTabOccCrc) != static_cast<std::uint32_t>(crc)) {
    throw InputError(name, at(l.occ), "checksum mismatch in the occupancy (the file is corrupt)");
  }
  if (bad) {
    throw InputError(name, at(l.occ + *bad),
                     "cell state " + num(cells[*bad]) +
                         ", expected 0 (unknown), 1 (free) or 2 (occupied)");
  }
  map.occupancy.state =
      pm::field::CellStates(pm::field::CellBuffer<std::uint8_t>(owner, cells, l.cells, release));
}

}  // namespace

MapData decodeV3(const char* bytes, std::size_t size, std::shared_ptr<const void> owner,
                 const std::string& name, const ReadOptions& options,
                 const ReleasePages& release) {
  const Layout l = checkHeaderV3(bytes, size, name);
  checkTable(bytes, size, l, name);
  pm::field::GridGeometry2D g;
  g.width = static_cast<int>(get<std::uint32_t>(bytes, kOffWidth));
  g.height = static_cast<int>(get<std::uint32_t>(bytes, kOffHeight));
  g.resolution = get<double>(bytes, kOffResolution);
  g.origin_x = get<double>(bytes, kOffOriginX);
  g.origin_y = get<double>(bytes, kOffOriginY);
  const float d_max = get<float>(bytes, kOffDMax);
  if (!(g.resolution > 0.0) || !std::isfinite(g.resolution)) {
    throw InputError(name, at(kOffResolution), "resolution must be > 0, got " + std::to_string(g.resolution));
  }
  if (!(d_max > 0.0f) || !std::isfinite(d_max)) {
    throw InputError(name, at(kOffDMax), "d_max must be > 0, got " + std::to_string(d_max));
  }
  MapData map;
  map.meta.origin_z_m = get<double>(bytes, kOffOriginZ);
  map.meta.z_min_m = get<double>(bytes, kOffZMin);
  decodeText(std::string(bytes + kHeaderBytes, l.text_bytes), map.meta, name);
  checkIndex(bytes, l, name);
  map.occupancy.geometry = g;
  decodeOccupancyV3(bytes, l, map, name, owner, release);
  if (options.check_blocks) {
    checkBlocks(bytes, l, name, release);
  } else {
    map.deferred_block_check = [owner, bytes, l, name, release] {
      checkBlocks(bytes, l, name, release);
    };
  }
  map.field = pm::field::GridField2D::fromBlocks(g, d_max, blocksOf(bytes, l, owner, release));
  return map;
}

namespace {
// A read-only shared mapping of a whole file, unmapped when the last field lets go.
struct Mapping {
  void* data = MAP_FAILED;
  std::size_t size = 0;
  Mapping() = default;
  Mapping(const Mapping&) = delete;
  Mapping& operator=(const Mapping&) = delete;
  ~Mapping() {
    if (data != MAP_FAILED) munmap(data, size);
  }
};
}  // namespace

MapData mapV3(const std::string& path, const ReadOptions& options) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw InputError(path, "", std::string("cannot open the file: ") + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const int err = errno;
    ::close(fd);
    throw InputError(path, "", std::string("cannot determine the file size: ") + std::strerror(err));
  }
  auto m = std::make_shared<Mapping>();
  m->size = static_cast<std::size_t>(st.st_size);
  if (m->size < kHeaderBytes) {
    ::close(fd);
    throw InputError(path, at(m->size), "truncated: a .pmmap header needs " + num(kHeaderBytes) + " bytes");
  }
  m->data = ::mmap(nullptr, m->size, PROT_READ, MAP_SHARED, fd, 0);
  const int err = errno;
  ::close(fd);  // the mapping keeps the file
  if (m->data == MAP_FAILED) {
    throw InputError(path, "", std::string("cannot map the file: ") + std::strerror(err));
  }
  const char* bytes = static_cast<const char*>(m->data);
  // The checks read every page (CRCs, the occupancy's states): each chunk leaves this
  // process's resident set once checked. The pages stay in the page cache, and a lookup
  // that needs one maps it back (a minor fault), so memory follows what the robot uses.
  const ReleasePages release = [base = static_cast<const char*>(m->data)](const void* p,
                                                                          std::size_t n) {
    const auto off = static_cast<std::size_t>(static_cast<const char*>(p) - base);
    const std::size_t first = off / kPage * kPage;  // madvise wants a page-aligned start
    ::madvise(const_cast<char*>(base) + first, off + n - first, MADV_DONTNEED);
  };
  MapData map = decodeV3(bytes, m->size, m, path, options, release);
  // The header, table and index (a few MB, read by the checks) go too.
  ::madvise(m->data, m->size, MADV_DONTNEED);
  return map;
}

}  // namespace pm::mapfile::detail
