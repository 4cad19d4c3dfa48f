#pragma once
// Internal to libs/mapfile: the byte-level pieces every .pmmap version shares (magic,
// header offsets, little-endian fields, CRC-32, the text block). docs/pmmap-format.md.

#include <zlib.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <sstream>
#include <string>
#include <type_traits>

#include "pm/io/error.hpp"
#include "pm/mapfile/pmmap.hpp"

namespace pm::mapfile::detail {


// "PMMAP" then CR LF SUB, like PNG: a text-mode transfer or a `type` on Windows shows up
// as a wrong magic, not as a checksum error deep in the file.
constexpr char kMagic[8] = {'P', 'M', 'M', 'A', 'P', '\r', '\n', '\x1a'};
constexpr std::uint32_t kCellRecordBytes = 16;   // FieldCell: d, gx, gy, pad (float32 LE)
constexpr std::uint32_t kCellRecordBytes3D = 4;  // FieldCell3D: u16 d, i8 gx, i8 gy (LE)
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
static_assert(sizeof(pm::field::FieldCell3D) == kCellRecordBytes3D);

inline bool hostIsLittleEndian() {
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
T get(const char* buf, std::size_t off) {
  unsigned char raw[sizeof(T)];
  for (std::size_t i = 0; i < sizeof(T); ++i) {
    raw[hostIsLittleEndian() ? i : sizeof(T) - 1 - i] = static_cast<unsigned char>(buf[off + i]);
  }
  T v;
  std::memcpy(&v, raw, sizeof(T));
  return v;
}

inline std::uint32_t crc32Of(const char* data, std::size_t n) {
  uLong crc = crc32(0L, Z_NULL, 0);
  while (n > 0) {  // zlib takes uInt lengths
    const uInt chunk = static_cast<uInt>(std::min<std::size_t>(n, 1u << 30));
    crc = crc32(crc, reinterpret_cast<const Bytef*>(data), chunk);
    data += chunk;
    n -= chunk;
  }
  return static_cast<std::uint32_t>(crc);
}

inline std::string oneLine(std::string s) {
  for (char& c : s) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return s;
}

inline std::string encodeText(const MapMetadata& meta) {
  std::string text = "source=" + oneLine(meta.source) + "\n";
  for (const auto& [key, value] : meta.parameters) {
    text += oneLine(key) + "=" + oneLine(value) + "\n";
  }
  return text;
}

inline void decodeText(const std::string& text, MapMetadata& meta, const std::string& name) {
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

inline std::string at(std::size_t off) { return "byte " + std::to_string(off); }


}  // namespace pm::mapfile::detail
