// Version 2 of the .pmmap format: 3D maps round trip (quantised cells, the planar
// free-space grid beside them), version-1 2D files still load, and each way a 3D file
// can be bad is named.
#include <gtest/gtest.h>
#include <zlib.h>

#include <cstdint>
#include <cstring>

#include "pm/io/error.hpp"
#include "pm/mapfile/pmmap.hpp"
#include "pm_test_util.hpp"

namespace pm::mapfile {
namespace {

MapData sample3D() {
  pm::field::OccupiedVoxels3D o;
  o.geometry = {9, 7, 5, 0.1, -2.0, 3.0, 1.8};
  for (int y = 0; y < 7; ++y)
    for (int z = 0; z < 5; ++z) o.add(2, y, z);
  for (int x = 0; x < 9; ++x)
    for (int y = 0; y < 7; ++y) o.add(x, y, 4);
  MapData m;
  m.field3d = pm::field::GridField3D::build(o, {0.5});
  m.occupancy = pm::field::OccupancyGrid2D(o.geometry.planar(), pm::field::kFree);
  for (int y = 0; y < 7; ++y) m.occupancy.state[m.occupancy.geometry.index(2, y)] = pm::field::kOccupied;
  m.occupancy.state[0] = pm::field::kUnknown;
  m.meta.source = "OctoMap test";
  m.meta.z_min_m = 1.8;
  m.meta.parameters = {{"z_max_m", "2.3"}};
  return m;
}

MapData sample2D() {
  pm::field::GridGeometry2D g{6, 4, 0.2, 1.0, -1.0};
  pm::field::OccupancyGrid2D occ(g, pm::field::kFree);
  occ.state[5] = pm::field::kOccupied;
  MapData m;
  m.field = pm::field::GridField2D::build(occ, {1.0, pm::field::FieldLayout::kDense16});
  m.occupancy = occ;
  m.meta.source = "2D test";
  return m;
}

void putU32(std::string& bytes, std::size_t off, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) bytes[off + i] = char((v >> (8 * i)) & 0xff);
}

void fixChecksum(std::string& bytes) {
  const uLong crc = crc32(crc32(0L, Z_NULL, 0), reinterpret_cast<const Bytef*>(bytes.data()),
                          static_cast<uInt>(bytes.size() - 4));
  putU32(bytes, bytes.size() - 4, static_cast<std::uint32_t>(crc));
}

std::string errorOf(const std::string& bytes) {
  try {
    decodePmMap(bytes, "map.pmmap");
  } catch (const pm::io::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(PmMap3D, RoundTripKeepsCellsGridBandAndMetadata) {
  const MapData a = sample3D();
  const std::string path = pm::test::makeTempDir("pmmap3d") + "/a.pmmap";
  writePmMap(path, a);
  EXPECT_EQ(pm::test::readFile(path), encodePmMap(a));  // the streamed writer's bytes
  const MapData b = readPmMap(path);
  ASSERT_TRUE(b.is3D());
  EXPECT_TRUE(b.field.empty());
  EXPECT_TRUE(b.field3d.geometry() == a.field3d.geometry());
  EXPECT_EQ(b.dMax(), 0.5f);
  ASSERT_EQ(b.field3d.cells().size(), a.field3d.cells().size());
  for (std::size_t i = 0; i < a.field3d.cells().size(); ++i) {
    EXPECT_EQ(b.field3d.cells()[i].d, a.field3d.cells()[i].d) << i;
    EXPECT_EQ(b.field3d.cells()[i].gx, a.field3d.cells()[i].gx) << i;
    EXPECT_EQ(b.field3d.cells()[i].gy, a.field3d.cells()[i].gy) << i;
  }
  EXPECT_TRUE(b.occupancy.geometry == a.occupancy.geometry);
  EXPECT_EQ(b.occupancy.state, a.occupancy.state);
  EXPECT_EQ(b.meta.z_min_m, 1.8);
  EXPECT_EQ(b.meta.origin_z_m, 1.8);
  EXPECT_EQ(b.meta.parameter("z_max_m"), "2.3");
  EXPECT_EQ(b.matchField().dimensions(), 3);
  // Loaded in place: the cells live in the file buffer, on a cache line (for 2D too, whose
  // lookup needs 16-byte alignment, whatever the text block's length).
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(b.field3d.cells().data()) % 64, 0u);
  for (const char* source : {"x", "a longer source text"}) {
    MapData m2 = sample2D();
    m2.meta.source = source;
    writePmMap(path + "2", m2);
    const MapData c = readPmMap(path + "2");
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(c.field.denseCells().data()) % 64, 0u) << source;
  }
}

TEST(PmMap3D, FileSizeIsHeaderTextFourBytesPerVoxelOnePerColumnAndCrc) {
  const std::string bytes = encodePmMap(sample3D());
  std::uint64_t text = 0;
  std::memcpy(&text, &bytes[80], 8);
  EXPECT_EQ(bytes.size(), 96 + text + 9 * 7 * 5 * 4 + 9 * 7 + 4);
  std::uint32_t dims = 0, record = 0;
  std::memcpy(&dims, &bytes[12], 4);
  std::memcpy(&record, &bytes[28], 4);
  EXPECT_EQ(dims, 3u);
  EXPECT_EQ(record, 4u);
}

TEST(PmMap3D, Version1TwoDFilesStillLoad) {
  const MapData a = sample2D();
  std::string bytes = encodePmMap(a);
  putU32(bytes, 8, 1);  // version 1 had this very 2D layout
  fixChecksum(bytes);
  const MapData b = decodePmMap(bytes, "old.pmmap");
  EXPECT_FALSE(b.is3D());
  ASSERT_EQ(b.field.denseCells().size(), a.field.denseCells().size());
  for (std::size_t i = 0; i < a.field.denseCells().size(); ++i) {
    EXPECT_EQ(b.field.denseCells()[i].d, a.field.denseCells()[i].d);
  }
  EXPECT_EQ(b.matchField().dimensions(), 2);
}

TEST(PmMap3D, BadThreeDFilesAreNamed) {
  std::string bytes = encodePmMap(sample3D());
  putU32(bytes, 28, 16);  // 2D record size in a 3D file
  fixChecksum(bytes);
  EXPECT_NE(errorOf(bytes).find("cell record size 16, expected 4 for a 3D map"), std::string::npos)
      << errorOf(bytes);

  bytes = encodePmMap(sample3D());
  EXPECT_NE(errorOf(bytes.substr(0, bytes.size() - 70)).find("truncated"), std::string::npos);

  bytes = encodePmMap(sample3D());
  putU32(bytes, 24, 6);  // depth 6: more cells than the count says
  fixChecksum(bytes);
  EXPECT_NE(errorOf(bytes).find("does not match width x height"), std::string::npos);

  bytes = encodePmMap(sample3D());
  bytes[200] ^= 0x01;
  EXPECT_NE(errorOf(bytes).find("checksum mismatch"), std::string::npos);
}

TEST(PmMap3D, DescribeNamesBandAndMemory) {
  const std::string d = describeMap(sample3D());
  EXPECT_NE(d.find("dimensions: 3"), std::string::npos) << d;
  EXPECT_NE(d.find("size: 9 x 7 x 5 cells"), std::string::npos) << d;
  EXPECT_NE(d.find("band: z 1.800 .. 2.300 m"), std::string::npos) << d;
  EXPECT_NE(d.find("memory: "), std::string::npos) << d;
}

}  // namespace
}  // namespace pm::mapfile
