// .pmmap version 3: a 2D field in sparse blocks, mapped rather than read. Round trip
// through the file (the blocks live in the mapping, page-aligned), the documented layout,
// per-block CRCs checked at load or deferred, each kind of damage named, the pages handed
// back after the checks and after a walk, the version-1 files of the fuzz corpus and a
// written version 2 still loaded.
#include <gtest/gtest.h>
#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "pm/io/error.hpp"
#include "pm/mapfile/pmmap.hpp"
#include "pm/sim/world.hpp"
#include "pm_test_util.hpp"

namespace pm::mapfile {
namespace {

using pm::field::FieldLayout;
using pm::test::makeTempDir;
using pm::test::readFile;
using pm::test::writeFile;

// The rooms world with 8 m of empty margin: far blocks are the constant block.
MapData blocksMap() {
  const pm::field::OccupancyGrid2D occ = pm::sim::rasterize(pm::sim::roomsWorld(), 0.05, 8.0);
  MapData m;
  m.field = pm::field::GridField2D::build(occ, {2.0, FieldLayout::kBlocks4});
  m.occupancy = occ;
  m.meta.source = "rooms world, blocks";
  m.meta.parameters = {{"resolution_m", "0.05"}};
  return m;
}

std::uint32_t u32(const std::string& b, std::size_t off) {
  std::uint32_t v;
  std::memcpy(&v, &b[off], 4);
  return v;
}
std::uint64_t u64(const std::string& b, std::size_t off) {
  std::uint64_t v;
  std::memcpy(&v, &b[off], 8);
  return v;
}
// Where the table starts: after the header and the text, on 8 bytes.
std::size_t tableOf(const std::string& b) { return (96 + u64(b, 80) + 7) / 8 * 8; }

std::string errorOf(const std::string& bytes) {
  try {
    decodePmMap(bytes, "map.pmmap");
  } catch (const pm::io::InputError& e) {
    return e.what();
  }
  return "";
}

void expectSameField(const MapData& a, const MapData& b) {
  ASSERT_TRUE(b.field.geometry() == a.field.geometry());
  ASSERT_EQ(b.field.layout(), FieldLayout::kBlocks4);
  ASSERT_EQ(b.field.blocks().blockCount(), a.field.blocks().blockCount());
  for (std::size_t i = 0; i < a.field.geometry().cells(); ++i) {
    const auto ca = a.field.cellAt(i), cb = b.field.cellAt(i);
    ASSERT_EQ(cb.d, ca.d) << i;
    ASSERT_EQ(cb.gx, ca.gx) << i;
    ASSERT_EQ(cb.gy, ca.gy) << i;
  }
  EXPECT_EQ(b.occupancy.state, a.occupancy.state);
  EXPECT_EQ(b.meta.source, a.meta.source);
  EXPECT_EQ(b.meta.parameters, a.meta.parameters);
}

TEST(PmMapV3, RoundTripThroughTheMappedFile) {
  const MapData a = blocksMap();
  ASSERT_LT(a.field.blocks().blockCount(),
            std::size_t(a.field.blocks().blocks_x) * a.field.blocks().blocks_y);
  const std::string path = makeTempDir("v3") + "/a.pmmap";
  writePmMap(path, a);
  const MapData b = readPmMap(path);
  expectSameField(a, b);
  // The blocks are the mapping itself, on a page; the bytes are encodePmMap's.
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(b.field.blocks().cells.data()) % 4096, 0u);
  EXPECT_EQ(readFile(path), encodePmMap(a));
  EXPECT_FALSE(b.deferred_block_check);
  expectSameField(a, decodePmMap(encodePmMap(a), "a.pmmap"));
  EXPECT_NE(describeMap(b).find("format: pmmap version 3"), std::string::npos);
}

TEST(PmMapV3, LayoutIsTheDocumentedOne) {
  const MapData a = blocksMap();
  const std::string b = encodePmMap(a);
  const auto& bl = a.field.blocks();
  const std::size_t t = tableOf(b);
  EXPECT_EQ(u32(b, 8), 3u);    // version
  EXPECT_EQ(u32(b, 28), 4u);   // bytes per cell record
  EXPECT_EQ(u64(b, 88), bl.blockCount());
  EXPECT_EQ(u32(b, t + 0), 32u);
  EXPECT_EQ(u32(b, t + 4), std::uint32_t(bl.blocks_x));
  EXPECT_EQ(u32(b, t + 8), std::uint32_t(bl.blocks_y));
  const std::uint64_t index = t + 64, block_crc = index + 4 * bl.index.size();
  const std::uint64_t blocks = (block_crc + 4 * bl.blockCount() + 4095) / 4096 * 4096;
  const std::uint64_t occ = blocks + 4096 * bl.blockCount();
  EXPECT_EQ(u64(b, t + 16), index);
  EXPECT_EQ(u64(b, t + 24), block_crc);
  EXPECT_EQ(u64(b, t + 32), blocks);
  EXPECT_EQ(u64(b, t + 40), occ);
  EXPECT_EQ(u64(b, t + 48), b.size());
  EXPECT_EQ(b.size(), occ + a.occupancy.state.size());
  // Block k's CRC-32 (zlib) is over its 4096 bytes.
  const std::size_t k = bl.blockCount() - 1;
  const uLong crc = crc32(crc32(0L, Z_NULL, 0), reinterpret_cast<const Bytef*>(&b[blocks + 4096 * k]), 4096);
  EXPECT_EQ(u32(b, block_crc + 4 * k), std::uint32_t(crc));
}

TEST(PmMapV3, ADamagedBlockIsNamedAtLoadOrWhenTheDeferredCheckRuns) {
  const MapData a = blocksMap();
  std::string b = encodePmMap(a);
  const std::size_t t = tableOf(b);
  const std::size_t k = 2, off = u64(b, t + 32) + 4096 * k + 100;
  b[off] = static_cast<char>(b[off] ^ 0x10);
  const std::string e = errorOf(b);
  EXPECT_NE(e.find("checksum mismatch in field block 2"), std::string::npos) << e;
  EXPECT_NE(e.find("byte " + std::to_string(u64(b, t + 32) + 4096 * k)), std::string::npos) << e;
  const std::string path = makeTempDir("v3bad") + "/b.pmmap";
  writeFile(path, b);
  ReadOptions deferred;
  deferred.check_blocks = false;
  const MapData m = readPmMap(path, deferred);  // matching could start now
  ASSERT_TRUE(m.deferred_block_check);
  EXPECT_THROW(m.deferred_block_check(), pm::io::InputError);
  const MapData good = readPmMap([&] {
    const std::string p = makeTempDir("v3good") + "/g.pmmap";
    writePmMap(p, a);
    return p;
  }(), deferred);
  EXPECT_NO_THROW(good.deferred_block_check());
}

TEST(PmMapV3, DamageOutsideTheBlocksIsNamed) {
  const std::string good = encodePmMap(blocksMap());
  const std::size_t t = tableOf(good);
  auto with = [&](std::size_t off, char x) {
    std::string b = good;
    b[off] = static_cast<char>(b[off] ^ x);
    return errorOf(b);
  };
  EXPECT_NE(with(t + 64 + 8, 1).find("checksum mismatch of the header"), std::string::npos);
  EXPECT_NE(with(100, 1).find("checksum mismatch of the header"), std::string::npos);  // text
  EXPECT_NE(with(t + 32, 1).find("table offset"), std::string::npos);
  EXPECT_NE(with(good.size() - 3, 1).find("checksum mismatch in the occupancy"), std::string::npos);
  EXPECT_NE(errorOf(good.substr(0, good.size() - 1)).find("truncated"), std::string::npos);
  EXPECT_NE(errorOf(good.substr(0, t + 10)).find("truncated"), std::string::npos);
  EXPECT_NE(errorOf(good + "x").find("unexpected bytes"), std::string::npos);
  std::string b3 = good;
  b3[12] = 3;  // dimensions
  EXPECT_NE(errorOf(b3).find("expected 2 (version 3 holds 2D maps)"), std::string::npos);
}

// The mapping's resident kB, from /proc/self/smaps (the entry whose path is `file`'s);
// -1 when the file is not mapped.
long mappedRssKb(const std::string& file) {
  const std::string path = std::filesystem::canonical(file).string();  // as the kernel names it
  std::ifstream f("/proc/self/smaps");
  std::string line;
  bool in = false;
  long kb = -1;
  while (std::getline(f, line)) {
    if (!line.empty() && std::isxdigit(static_cast<unsigned char>(line[0])) &&
        line.find('-') != std::string::npos && line.find(' ') > line.find('-')) {
      in = line.size() >= path.size() && line.compare(line.size() - path.size(), path.size(), path) == 0;
    } else if (in && line.rfind("Rss:", 0) == 0) {
      kb = std::max(kb, 0L) + std::stol(line.substr(4));
    }
  }
  return kb;
}

TEST(PmMapV3, AMappedFieldHandsItsPagesBackAndLooksUpTheSame) {
  const MapData a = blocksMap();
  const std::string path = makeTempDir("v3rss") + "/r.pmmap";
  writePmMap(path, a);
  const MapData b = readPmMap(path);
  // The load's checks read every page and handed each back: none stays with the process.
  EXPECT_EQ(mappedRssKb(path), 0);
  const auto& g = b.field.geometry();
  Eigen::Matrix3Xf pts(3, static_cast<Eigen::Index>(g.cells()));
  for (std::size_t i = 0; i < g.cells(); ++i) {
    pts.col(static_cast<Eigen::Index>(i)) << float(g.cellCenterX(int(i % g.width))),
        float(g.cellCenterY(int(i / g.width))), 0.0f;
  }
  std::vector<pm::field::Sample> before(g.cells()), after(g.cells());
  b.field.sample(pts, before.data());
  const long touched = mappedRssKb(path);
  EXPECT_GE(touched, long(4 * b.field.blocks().blockCount()));  // every stored block read
  b.field.releaseResident();
  // What stays is outside the field's cells: the kernel maps a fault's neighbours with it
  // (fault-around, an aligned 64 kB window by default), so the block CRCs before the first
  // block and the occupancy after the last can stay: at most one window at each end.
  EXPECT_LE(mappedRssKb(path), 128);
  b.field.sample(pts, after.data());
  for (std::size_t i = 0; i < g.cells(); ++i) {
    ASSERT_EQ(after[i].d, before[i].d) << i;
    ASSERT_EQ(after[i].gx, before[i].gx) << i;
    ASSERT_EQ(after[i].gy, before[i].gy) << i;
  }
  // A field built in memory owns its cells: the hint leaves them be.
  a.field.releaseResident();
  EXPECT_EQ(a.field.cellAt(0).d, b.field.cellAt(0).d);
}

TEST(PmMapV3, TheCorpusVersion1FilesAndAWrittenVersion2StillLoad) {
  for (const char* name : {"intel-1m.pmmap", "msl-lab-0.5m.pmmap"}) {
    const std::string path = std::string(PM_SOURCE_DIR) + "/fuzz/corpus/pmmap/" + name;
    ASSERT_EQ(u32(readFile(path), 8), 1u) << name;
    const MapData m = readPmMap(path);
    EXPECT_EQ(m.field.layout(), FieldLayout::kDense16) << name;
    EXPECT_GT(m.occupancy.count(pm::field::kOccupied), 0u) << name;
    // Into blocks and back through a version-3 file: the quantised cells.
    MapData q = m;
    q.field = m.field.withLayout(FieldLayout::kBlocks4);
    const std::string p3 = makeTempDir("v1to3") + "/q.pmmap";
    writePmMap(p3, q);
    expectSameField(q, readPmMap(p3));
  }
  MapData dense = blocksMap();
  dense.field = dense.field.withLayout(FieldLayout::kDense16);
  const std::string p2 = makeTempDir("v2") + "/d.pmmap";
  writePmMap(p2, dense);
  EXPECT_EQ(u32(readFile(p2), 8), 2u);
  const MapData back = readPmMap(p2);
  ASSERT_EQ(back.field.layout(), FieldLayout::kDense16);
  for (std::size_t i = 0; i < dense.field.geometry().cells(); ++i) {
    ASSERT_EQ(back.field.cellAt(i).d, dense.field.cellAt(i).d);
  }
}

}  // namespace
}  // namespace pm::mapfile
