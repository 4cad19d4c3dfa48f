#pragma once
// OctoMap files (.bt and .ot) read as a stream of leaves, without building an OcTree: the
// library's tree of a 100 x 100 m building at 0.05 m is 21.5 M heap nodes (900 MB), the
// .bt file that describes it 5.8 MB (docs/performance.md, "RobVigil: the 3D field").
//
// The format (OctoMap's OccupancyOcTreeBase::writeBinaryNode): after the text header, the
// tree depth first from the root; each inner node is two bytes holding a 2-bit code per
// child (children 0-3 in the first byte, 4-7 in the second, child i at bits 2i, 2i+1):
// 0 no child (unknown), 1 free leaf, 2 occupied leaf, 3 inner node, whose own two bytes
// follow, after those of its earlier inner siblings' subtrees. Child i lies in the upper
// half of its parent along x if bit 0 of i is set, y for bit 1, z for bit 2. A .ot
// (OcTreeBaseImpl::readNodesRecurs) holds every node in the same depth-first order as its
// float log-odds then one byte whose bit i says child i follows; a node without children
// is a leaf, occupied at log-odds >= 0 (the library's default threshold, probability 0.5:
// the file does not store one).
//
// The leaves come with the keys, centres and sizes the library's leaf iterator gives
// them (the same formulas, so the same doubles), so a consumer gets the same numbers from
// either reader; the test compares the two on geb079 and a generated building, as .bt
// and .ot, and fuzz/octomap_fuzz.cpp on damaged files. That includes the library's reading
// of odd files: a .bt node coded inner whose own two bytes are zero is a leaf (free; the
// root, occupied, a cube 65536 voxels wide around the origin). A header the library would
// read otherwise than the line-by-line check (it reads tokens: "id OcTree size 5" on one
// line, no size line, which it takes as 0 nodes) is refused by both readers.

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>

#include "pm/io/octomap_file.hpp"

namespace pm::mapbuild {

struct OctreeLeaf {
  std::array<std::uint16_t, 3> key{};  // the library's key of the node at its depth
  unsigned depth = 0;                  // 1 .. 16; a leaf of depth d is 2^(16-d) voxels wide
  bool occupied = false;               // occupied or known free (unknown space has no leaf)
  double x = 0.0, y = 0.0, z = 0.0;    // its centre (m)
  double size = 0.0;                   // its edge (m)
};

class OctreeStream {
 public:
  // Reads the whole file (the 2-bit stream is small; a .ot is 5 bytes a node) and checks
  // its structure byte by byte (pm::io::checkOctoMapFile): a file that is not an OcTree
  // OctoMap, is cut short or corrupt is an InputError naming the file and the byte. No
  // tree is built.
  explicit OctreeStream(const std::string& path);
  // The same on bytes already read; `path` names them in errors.
  OctreeStream(std::string bytes, std::string path);

  bool binary() const { return info_.binary; }
  double resolution() const { return info_.resolution; }
  std::size_t nodes() const { return info_.nodes; }
  const std::string& path() const { return path_; }

  // Every leaf (free and occupied) in file order; one pass over the bytes, a stack of at
  // most 16 nodes.
  void forEachLeaf(const std::function<void(const OctreeLeaf&)>& visit) const;

  // The library's keyToCoord(key, depth): the centre of a node along one axis.
  double keyToCoord(std::uint16_t key, unsigned depth) const;
  // The library's coordToKeyChecked(coordinate): false outside the tree's key range.
  bool coordToKey(double coordinate, std::uint16_t* key) const;

 private:
  using Key = std::array<std::uint16_t, 3>;
  using Visit = std::function<void(const OctreeLeaf&)>;
  void walkBinary(std::size_t* offset, const Key& key, unsigned depth, const Visit& visit) const;
  void walkFull(std::size_t* offset, const Key& key, unsigned depth, const Visit& visit) const;
  OctreeLeaf leafAt(const Key& key, unsigned depth, bool occupied) const;

  std::string bytes_;
  std::string path_;
  pm::io::OctoMapFileInfo info_;
};

// Throws InputError (path, the byte where the data starts) unless the OctoMap library's
// token-by-token reading of the header (AbstractOcTree::readHeader) finds the same id
// (OcTree), resolution, node count and start of the data as the line-by-line check
// (`info`); the stream and the library then read the same tree from the same bytes.
void checkHeaderReadsAlike(const std::string& bytes, const pm::io::OctoMapFileInfo& info,
                           const std::string& path);

}  // namespace pm::mapbuild
