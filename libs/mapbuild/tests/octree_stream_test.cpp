// The streamed OctoMap reader (octree_stream.hpp) against the OctoMap library's reading
// of the same bytes: the leaves (keys, depths, occupancy, centres, sizes) and the 3D field
// built from them, on geb079.bt and on a building generated with the library, each also
// as a .ot the library writes; and cut or flipped files, which must either be refused
// naming the byte or read as the library reads them.
#include <gtest/gtest.h>
#include <octomap/AbstractOcTree.h>
#include <octomap/OcTree.h>

#include <algorithm>
#include <memory>
#include <random>
#include <sstream>
#include <tuple>
#include <vector>

#include "pm/io/error.hpp"
#include "pm/mapbuild/build.hpp"
#include "pm/mapbuild/octomap_build.hpp"
#include "pm/mapbuild/octree_stream.hpp"
#include "pm/mapfile/pmmap.hpp"
#include "pm_test_util.hpp"

namespace pm::mapbuild {
namespace {

const std::string kGeb079 = std::string(PM_SHARED_DATASETS) + "/octomap/geb079.bt";

using Leaf = std::tuple<int, int, int, unsigned, bool, double, double, double, double>;

std::vector<Leaf> streamedLeaves(const OctreeStream& s) {
  std::vector<Leaf> out;
  s.forEachLeaf([&](const OctreeLeaf& l) {
    out.emplace_back(l.key[0], l.key[1], l.key[2], l.depth, l.occupied, l.x, l.y, l.z, l.size);
  });
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<Leaf> libraryLeaves(octomap::OcTree& tree) {
  std::vector<Leaf> out;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    const octomap::OcTreeKey k = it.getKey();
    out.emplace_back(k[0], k[1], k[2], it.getDepth(), tree.isNodeOccupied(*it), it.getX(),
                     it.getY(), it.getZ(), it.getSize());
  }
  std::sort(out.begin(), out.end());
  return out;
}

// A building written by the OctoMap library itself: x in [-w/2, w/2), y in [0, l), z in
// [0, 3) m, outer walls, one inner wall with a door, floor and ceiling slabs occupied, the
// air inside free; pruned on writing, so the file holds leaves of several depths.
enum class Format { kBt, kOt };

std::string libraryBuilding(double w, double l, double res, Format format = Format::kBt) {
  octomap::OcTree tree(res);
  const int nx = int(w / res + 0.5), ny = int(l / res + 0.5), nz = int(3.0 / res + 0.5);
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < nz; ++k) {
        const double x = -w / 2 + (i + 0.5) * res, y = (j + 0.5) * res, z = (k + 0.5) * res;
        const bool outer = i < 2 || i >= nx - 2 || j < 2 || j >= ny - 2;
        const bool inner = std::abs(x) < res && !(y > 1.0 && y < 2.0 && z < 2.0);
        const bool slab = k == 0 || k >= nz - 2;
        tree.updateNode(octomap::point3d(float(x), float(y), float(z)), outer || inner || slab,
                        true);
      }
  tree.updateInnerOccupancy();
  std::ostringstream s;
  // .ot keeps the log-odds of one update (+0.85 occupied, -0.4 free), unpruned; .bt is
  // thresholded and pruned on writing.
  EXPECT_TRUE(format == Format::kBt ? tree.writeBinary(s) : tree.write(s));
  return s.str();
}

// geb079 as the library writes it in the full format.
std::string geb079AsOt() {
  octomap::OcTree tree(0.1);
  EXPECT_TRUE(tree.readBinary(kGeb079));
  std::ostringstream s;
  EXPECT_TRUE(tree.write(s));
  return s.str();
}

// The library's reading of a .ot: AbstractOcTree::read, as pm-map-build's library path.
std::vector<Leaf> libraryOtLeaves(const std::string& bytes) {
  std::istringstream s(bytes);
  std::unique_ptr<octomap::AbstractOcTree> any(octomap::AbstractOcTree::read(s));
  auto* tree = dynamic_cast<octomap::OcTree*>(any.get());
  EXPECT_NE(tree, nullptr);
  return tree ? libraryLeaves(*tree) : std::vector<Leaf>{};
}

octomap::OcTree libraryRead(const std::string& bytes) {
  octomap::OcTree tree(0.1);
  std::istringstream s(bytes);
  EXPECT_TRUE(tree.readBinary(s));
  return tree;
}

TEST(OctreeStream, Geb079LeavesAreTheLibrarysLeaves) {
  ASSERT_TRUE(pm::test::fileExists(kGeb079)) << kGeb079 << " is missing (../shared/datasets)";
  const OctreeStream s(kGeb079);
  octomap::OcTree tree(0.1);
  ASSERT_TRUE(tree.readBinary(kGeb079));
  EXPECT_EQ(s.resolution(), tree.getResolution());
  EXPECT_EQ(s.nodes(), tree.size());
  const std::vector<Leaf> ours = streamedLeaves(s);
  ASSERT_GT(ours.size(), 50000u);
  EXPECT_TRUE(ours == libraryLeaves(tree));
}

TEST(OctreeStream, GeneratedBuildingLeavesAreTheLibrarysLeaves) {
  const std::string bytes = libraryBuilding(6.0, 5.0, 0.1);
  const OctreeStream s(bytes, "building.bt");
  octomap::OcTree tree = libraryRead(bytes);
  EXPECT_EQ(s.nodes(), tree.size());
  const std::vector<Leaf> ours = streamedLeaves(s);
  // Pruned: the air and the slabs are in leaves larger than a voxel.
  EXPECT_TRUE(std::any_of(ours.begin(), ours.end(),
                          [](const Leaf& l) { return std::get<3>(l) < 14; }));
  EXPECT_TRUE(ours == libraryLeaves(tree));
}

// The whole 3D build (field, planar grid, metadata) from both readers, as encoded .pmmap
// bytes.
void expectSameMapBothWays(const std::string& path, const BuildParams& p) {
  using pm::mapfile::encodePmMap;
  const std::string streamed = encodePmMap(buildOctoMap(path, p, OctoMapReader::Stream));
  const std::string library = encodePmMap(buildOctoMap(path, p, OctoMapReader::Library));
  EXPECT_GT(streamed.size(), 10000u);
  EXPECT_TRUE(streamed == library) << path;
}

TEST(OctreeStream, Geb079FieldIsByteForByteTheLibraryPathsField) {
  ASSERT_TRUE(pm::test::fileExists(kGeb079)) << kGeb079 << " is missing (../shared/datasets)";
  expectSameMapBothWays(kGeb079, BuildParams{});
  BuildParams narrow;  // a band with a top, resampled finer than the map
  narrow.octomap.z_max_m = 2.5;
  narrow.resolution_m = 0.05;
  expectSameMapBothWays(kGeb079, narrow);
}

TEST(OctreeStream, GeneratedBuildingFieldIsByteForByteTheLibraryPathsField) {
  const std::string dir = pm::test::makeTempDir("octree_stream");
  const std::string path = dir + "/building.bt";
  pm::test::writeFile(path, libraryBuilding(6.0, 5.0, 0.1));
  expectSameMapBothWays(path, BuildParams{});
  BuildParams coarse;
  coarse.resolution_m = 0.15;
  coarse.octomap.robot_z_max_m = 1.0;
  expectSameMapBothWays(path, coarse);
}

TEST(OctreeStream, OtLeavesAreTheLibrarysLeaves) {
  ASSERT_TRUE(pm::test::fileExists(kGeb079)) << kGeb079 << " is missing (../shared/datasets)";
  for (const std::string& bytes : {geb079AsOt(), libraryBuilding(6.0, 5.0, 0.1, Format::kOt)}) {
    const OctreeStream s(bytes, "map.ot");
    EXPECT_FALSE(s.binary());
    const std::vector<Leaf> ours = streamedLeaves(s);
    ASSERT_GT(ours.size(), 10000u);
    // Both kinds of leaf are there (the occupancy comes from the stored log-odds).
    const auto occupied = [](const Leaf& l) { return std::get<4>(l); };
    EXPECT_TRUE(std::any_of(ours.begin(), ours.end(), occupied));
    EXPECT_FALSE(std::all_of(ours.begin(), ours.end(), occupied));
    EXPECT_TRUE(ours == libraryOtLeaves(bytes));
  }
}

TEST(OctreeStream, OtFieldIsByteForByteTheLibraryPathsField) {
  ASSERT_TRUE(pm::test::fileExists(kGeb079)) << kGeb079 << " is missing (../shared/datasets)";
  const std::string dir = pm::test::makeTempDir("octree_stream_ot");
  pm::test::writeFile(dir + "/geb079.ot", geb079AsOt());
  expectSameMapBothWays(dir + "/geb079.ot", BuildParams{});
  pm::test::writeFile(dir + "/building.ot", libraryBuilding(6.0, 5.0, 0.1, Format::kOt));
  expectSameMapBothWays(dir + "/building.ot", BuildParams{});
}

TEST(OctreeStream, CutOtFilesAreRefusedNamingTheByte) {
  const std::string bytes = libraryBuilding(2.0, 2.0, 0.2, Format::kOt);
  for (std::size_t n = 0; n < bytes.size(); n += 7) {  // every 7th length: 5-byte nodes
    try {
      const OctreeStream s(bytes.substr(0, n), "cut.ot");
      ADD_FAILURE() << "a file cut to " << n << " of " << bytes.size() << " bytes was read";
    } catch (const pm::io::InputError& e) {
      const std::string m = e.what();
      EXPECT_EQ(m.rfind("cut.ot:byte ", 0), 0u) << n << ": " << m;
    }
  }
}

// Files the library reads in its own way, which the stream must read alike.
TEST(OctreeStream, AnInnerNodeWithoutChildrenIsAFreeLeafAsInTheLibrary) {
  // Root: child 0 inner (code 3), child 7 an occupied leaf (code 2); child 0's own two
  // bytes hold no child. 3 nodes.
  const std::string bytes = std::string("# Octomap OcTree binary file\nid OcTree\nsize 3\n") +
                            "res 0.1\ndata\n" + std::string("\x03\x80\x00\x00", 4);
  const OctreeStream s(bytes, "odd.bt");
  const std::vector<Leaf> ours = streamedLeaves(s);
  ASSERT_EQ(ours.size(), 2u);
  EXPECT_EQ(std::get<3>(ours[0]), 1u);  // child 0, depth 1, free
  EXPECT_FALSE(std::get<4>(ours[0]));
  octomap::OcTree tree = libraryRead(bytes);
  EXPECT_TRUE(ours == libraryLeaves(tree));
}

TEST(OctreeStream, AHeaderIsReadAsTheLibraryReadsItsTokensOrRefused) {
  const std::string bt = libraryBuilding(2.0, 2.0, 0.2);
  const std::size_t id = bt.find("id OcTree\n");
  ASSERT_NE(id, std::string::npos);
  // "id OcTree size N" on one line: the library reads the size among the tokens; the
  // line-by-line check takes only the id, then counts the same N nodes: read alike.
  std::string one_line = bt;
  one_line[id + 9] = ' ';
  const OctreeStream s(one_line, "odd.bt");
  octomap::OcTree tree = libraryRead(one_line);
  EXPECT_TRUE(streamedLeaves(s) == libraryLeaves(tree));
  // No size line: the library reads 0 nodes, the data holds more: refused.
  std::string no_size = bt;
  no_size.replace(no_size.find("size "), 5, "#ize ");
  try {
    const OctreeStream refused(no_size, "odd.bt");
    ADD_FAILURE() << "a header without a size line was read";
  } catch (const pm::io::InputError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind("odd.bt:byte ", 0), 0u) << m;
    EXPECT_NE(m.find("ambiguous"), std::string::npos) << m;
  }
}

// What a damaged file must give: an InputError naming the file and a byte, or, where the
// damage still leaves a well-formed tree (a free leaf flipped to occupied), the leaves the
// library reads from the same bytes.
// Returns whether it was read.
bool expectRefusedOrAsTheLibrary(const std::string& bytes, const std::string& what) {
  try {
    const OctreeStream s(bytes, "damaged.bt");
    octomap::OcTree tree = libraryRead(bytes);
    EXPECT_TRUE(streamedLeaves(s) == libraryLeaves(tree)) << what;
    return true;
  } catch (const pm::io::InputError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind("damaged.bt:byte ", 0), 0u) << what << ": " << m;
    return false;
  }
}

TEST(OctreeStream, CutFilesAreRefusedNamingTheByte) {
  const std::string bytes = libraryBuilding(2.0, 2.0, 0.2);
  ASSERT_GT(bytes.size(), 200u);
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    try {
      const OctreeStream s(bytes.substr(0, n), "cut.bt");
      ADD_FAILURE() << "a file cut to " << n << " of " << bytes.size() << " bytes was read";
    } catch (const pm::io::InputError& e) {
      const std::string m = e.what();
      EXPECT_EQ(m.rfind("cut.bt:byte ", 0), 0u) << n << ": " << m;
    }
  }
}

TEST(OctreeStream, FlippedBitsAreRefusedOrReadAsTheLibraryReadsThem) {
  const std::string bytes = libraryBuilding(2.0, 2.0, 0.2);
  const std::size_t data = bytes.find("\ndata\n") + 6;
  ASSERT_LT(data, bytes.size());
  std::mt19937 rng(26);
  std::uniform_int_distribution<int> bit(0, 7);
  int read = 0, refused = 0, swapped = 0;
  for (std::size_t i = data; i < bytes.size(); ++i) {
    // One random bit of every byte of the tree: it adds, removes or turns a child into an
    // inner node, so the node count no longer matches the header's (or the data runs
    // short): refused.
    std::string damaged = bytes;
    damaged[i] = static_cast<char>(damaged[i] ^ (1 << bit(rng)));
    const std::string at = " in byte " + std::to_string(i);
    const bool ok = expectRefusedOrAsTheLibrary(damaged, "bit flipped" + at);
    (ok ? read : refused) += 1;
    // A leaf's code turned from free to occupied or back (both bits flipped): still a
    // well-formed tree, read as the library reads it.
    for (int slot = 0; slot < 4; ++slot) {
      const unsigned code = (static_cast<unsigned char>(bytes[i]) >> (2 * slot)) & 3u;
      if (code != 1 && code != 2) continue;
      damaged = bytes;
      damaged[i] = static_cast<char>(damaged[i] ^ (3 << (2 * slot)));
      EXPECT_TRUE(expectRefusedOrAsTheLibrary(damaged, "leaf swapped" + at));
      ++swapped;
    }
  }
  EXPECT_EQ(read, 0);
  EXPECT_GT(refused, 100);
  EXPECT_GT(swapped, 100);
  // A bad first line, a header key and the resolution, in the header.
  std::string s = bytes;
  s[2] = 'X';
  expectRefusedOrAsTheLibrary(s, "first line");
  EXPECT_THROW(OctreeStream(s, "damaged.bt"), pm::io::InputError);
  s = bytes;
  s.replace(bytes.find("res "), 4, "rez ");
  EXPECT_THROW(OctreeStream(s, "damaged.bt"), pm::io::InputError);
}

}  // namespace
}  // namespace pm::mapbuild
