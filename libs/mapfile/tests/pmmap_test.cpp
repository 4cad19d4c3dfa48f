// The .pmmap format: round trip of every field, and each way a file can be bad.
#include <gtest/gtest.h>
#include <zlib.h>

#include <cstring>
#include <filesystem>
#include <random>

#include "pm/io/error.hpp"
#include "pm/mapfile/pmmap.hpp"
#include "pm_test_util.hpp"

namespace pm::mapfile {
namespace {

using pm::field::FieldCell;
using pm::field::GridGeometry2D;
using pm::test::listDir;
using pm::test::makeTempDir;
using pm::test::readFile;
using pm::test::writeFile;

// Arbitrary, non-symmetric content so a swapped axis or field shows up.
MapData sampleMap() {
  GridGeometry2D g;
  g.width = 7;
  g.height = 5;
  g.resolution = 0.125;
  g.origin_x = -3.25;
  g.origin_y = 1.5;
  std::mt19937 rng(42);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::vector<FieldCell> cells(g.cells());
  MapData m;
  m.occupancy = pm::field::OccupancyGrid2D(g, pm::field::kUnknown);
  for (std::size_t i = 0; i < cells.size(); ++i) {
    cells[i] = {std::abs(u(rng)) * 2.0f, u(rng), u(rng), 0.0f};
    m.occupancy.state[i] = static_cast<std::uint8_t>(i % 3);
  }
  m.field = pm::field::GridField2D(g, 2.5f, cells);
  m.meta.source = "synthetic test map";
  m.meta.parameters = {{"resolution_m", "0.125"}, {"note", "a=b"}, {"empty", ""}};
  return m;
}

// Rewrites the trailing CRC-32 so a deliberately edited file passes the checksum and
// the later checks are reached.
void fixChecksum(std::string& bytes) {
  const uLong crc = crc32(crc32(0L, Z_NULL, 0), reinterpret_cast<const Bytef*>(bytes.data()),
                          static_cast<uInt>(bytes.size() - 4));
  for (int i = 0; i < 4; ++i) bytes[bytes.size() - 4 + i] = char((crc >> (8 * i)) & 0xff);
}

void putU32(std::string& bytes, std::size_t off, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) bytes[off + i] = char((v >> (8 * i)) & 0xff);
}

std::string errorOf(const std::string& bytes) {
  try {
    decodePmMap(bytes, "map.pmmap");
  } catch (const pm::io::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(PmMap, RoundTripKeepsEveryField) {
  const MapData a = sampleMap();
  const std::string dir = makeTempDir("roundtrip");
  const std::string path = dir + "/a.pmmap";
  writePmMap(path, a);
  const MapData b = readPmMap(path);
  EXPECT_TRUE(b.field.geometry() == a.field.geometry());
  EXPECT_TRUE(b.occupancy.geometry == a.occupancy.geometry);
  EXPECT_EQ(b.field.dMax(), a.field.dMax());
  ASSERT_EQ(b.field.denseCells().size(), a.field.denseCells().size());
  for (std::size_t i = 0; i < a.field.denseCells().size(); ++i) {
    EXPECT_EQ(b.field.denseCells()[i].d, a.field.denseCells()[i].d) << i;
    EXPECT_EQ(b.field.denseCells()[i].gx, a.field.denseCells()[i].gx) << i;
    EXPECT_EQ(b.field.denseCells()[i].gy, a.field.denseCells()[i].gy) << i;
  }
  EXPECT_EQ(b.occupancy.state, a.occupancy.state);
  EXPECT_EQ(b.meta.source, a.meta.source);
  EXPECT_EQ(b.meta.parameters, a.meta.parameters);
  EXPECT_EQ(b.meta.parameter("note"), "a=b");
  EXPECT_EQ(b.meta.origin_z_m, 0.0);
  EXPECT_EQ(b.meta.z_min_m, 0.0);
  EXPECT_EQ(listDir(dir), std::vector<std::string>{"a.pmmap"});  // no temporary left
}

TEST(PmMap, HeaderLayoutIsTheDocumentedOne) {
  const std::string bytes = encodePmMap(sampleMap());
  EXPECT_EQ(bytes.substr(0, 5), "PMMAP");
  std::uint32_t version, dims, width, height, depth;
  std::memcpy(&version, &bytes[8], 4);
  std::memcpy(&dims, &bytes[12], 4);
  std::memcpy(&width, &bytes[16], 4);
  std::memcpy(&height, &bytes[20], 4);
  std::memcpy(&depth, &bytes[24], 4);
  EXPECT_EQ(version, 2u);
  EXPECT_EQ(dims, 2u);
  EXPECT_EQ(width, 7u);
  EXPECT_EQ(height, 5u);
  EXPECT_EQ(depth, 1u);
  std::uint64_t text_bytes;
  std::memcpy(&text_bytes, &bytes[80], 8);
  EXPECT_EQ(bytes.size(), 96 + text_bytes + 35 * 16 + 35 + 4);
}

TEST(PmMap, RejectsWrongMagic) {
  std::string bytes = encodePmMap(sampleMap());
  bytes[0] = 'X';
  const std::string e = errorOf(bytes);
  EXPECT_NE(e.find("map.pmmap:byte 0"), std::string::npos) << e;
  EXPECT_NE(e.find("wrong magic"), std::string::npos) << e;
  EXPECT_NE(errorOf("").find("wrong magic"), std::string::npos);
  EXPECT_NE(errorOf("GIF89a").find("wrong magic"), std::string::npos);
}

TEST(PmMap, RejectsUnknownVersion) {
  std::string bytes = encodePmMap(sampleMap());
  putU32(bytes, 8, 99);
  const std::string e = errorOf(bytes);
  EXPECT_NE(e.find("unknown format version 99"), std::string::npos) << e;
  EXPECT_NE(e.find("reads versions 1 to 3"), std::string::npos) << e;
}

TEST(PmMap, RejectsTruncatedFileAtEveryLength) {
  const std::string bytes = encodePmMap(sampleMap());
  for (std::size_t n : {std::size_t(3), std::size_t(10), std::size_t(95), std::size_t(96),
                        std::size_t(200), bytes.size() - 5, bytes.size() - 1}) {
    const std::string e = errorOf(bytes.substr(0, n));
    EXPECT_NE(e.find("truncated"), std::string::npos) << n << ": " << e;
  }
}

TEST(PmMap, RejectsTrailingBytes) {
  const std::string e = errorOf(encodePmMap(sampleMap()) + "xx");
  EXPECT_NE(e.find("unexpected bytes after the checksum"), std::string::npos) << e;
}

TEST(PmMap, RejectsChecksumMismatch) {
  std::string bytes = encodePmMap(sampleMap());
  bytes[bytes.size() - 40] ^= 0x10;  // inside the cells
  const std::string e = errorOf(bytes);
  EXPECT_NE(e.find("checksum mismatch"), std::string::npos) << e;
}

TEST(PmMap, RejectsInconsistentSizes) {
  std::string bytes = encodePmMap(sampleMap());
  putU32(bytes, 16, 8);  // width 8 but 35 cells
  fixChecksum(bytes);
  std::string e = errorOf(bytes);
  EXPECT_NE(e.find("does not match width x height"), std::string::npos) << e;

  bytes = encodePmMap(sampleMap());
  putU32(bytes, 24, 2);  // a 2D map with depth 2
  fixChecksum(bytes);
  e = errorOf(bytes);
  EXPECT_NE(e.find("depth 1"), std::string::npos) << e;

  bytes = encodePmMap(sampleMap());
  putU32(bytes, 28, 12);  // cell record size
  fixChecksum(bytes);
  e = errorOf(bytes);
  EXPECT_NE(e.find("cell record size 12, expected 16"), std::string::npos) << e;
}

TEST(PmMap, RejectsBadCellStateAndBadResolution) {
  std::string bytes = encodePmMap(sampleMap());
  bytes[bytes.size() - 5] = 7;  // last occupancy byte
  fixChecksum(bytes);
  std::string e = errorOf(bytes);
  EXPECT_NE(e.find("cell state 7"), std::string::npos) << e;

  bytes = encodePmMap(sampleMap());
  const double zero = 0.0;
  std::memcpy(&bytes[32], &zero, 8);
  fixChecksum(bytes);
  e = errorOf(bytes);
  EXPECT_NE(e.find("resolution must be > 0"), std::string::npos) << e;
}

TEST(PmMap, RefusesA3DFieldInAVersion1File) {
  std::string bytes = encodePmMap(sampleMap());
  putU32(bytes, 8, 1);
  putU32(bytes, 12, 3);
  putU32(bytes, 28, 4);
  bytes.erase(96 + 200, 35 * 12);  // 35 records of 4 bytes instead of 16
  fixChecksum(bytes);
  const std::string e = errorOf(bytes);
  EXPECT_NE(e.find("3D field"), std::string::npos) << e;
}

TEST(PmMap, MissingFileAndUnwritableFolder) {
  const std::string dir = makeTempDir("missing");
  try {
    readPmMap(dir + "/none.pmmap");
    FAIL() << "expected InputError";
  } catch (const pm::io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("none.pmmap"), std::string::npos);
  }
  EXPECT_THROW(writePmMap(dir + "/no/such/folder/a.pmmap", sampleMap()), pm::io::InputError);
}

// A directory given as a map is named as one (it was std::bad_alloc: the size of a
// directory read as a file's).
TEST(PmMap, ADirectoryIsNamedAsADirectory) {
  const std::string dir = makeTempDir("mapdir");
  try {
    readPmMap(dir);
    FAIL() << "expected InputError";
  } catch (const pm::io::InputError& e) {
    EXPECT_EQ(std::string(e.what()), dir + ": is a directory (expected a file)");
  }
}

TEST(PmMap, EncodeRefusesMismatchedGeometry) {
  MapData m = sampleMap();
  m.occupancy.geometry.width = 6;
  EXPECT_THROW(encodePmMap(m), std::invalid_argument);
}

TEST(PmMap, DescribeNamesTheContents) {
  const std::string d = describeMap(sampleMap());
  EXPECT_NE(d.find("size: 7 x 5 cells"), std::string::npos) << d;
  EXPECT_NE(d.find("resolution: 0.125 m"), std::string::npos) << d;
  EXPECT_NE(d.find("origin: -3.250, 1.500 m"), std::string::npos) << d;
  EXPECT_NE(d.find("d_max: 2.500 m"), std::string::npos) << d;
  EXPECT_NE(d.find("source: synthetic test map"), std::string::npos) << d;
  EXPECT_NE(d.find("occupied 11"), std::string::npos) << d;  // i % 3 == 2 for 11 of 35
}

}  // namespace
}  // namespace pm::mapfile
