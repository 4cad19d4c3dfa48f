#include "pm/mapbuild/octree_stream.hpp"

#include <cmath>
#include <fstream>
#include <iterator>
#include <utility>

#include "pm/io/error.hpp"

namespace pm::mapbuild {
namespace {

// OctoMap's key space: 16 levels, the root's key 2^15 on each axis.
constexpr unsigned kTreeDepth = 16;
constexpr int kTreeMaxVal = 32768;

std::string readBytes(const std::string& path) {
  pm::io::requireFile(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw pm::io::InputError(path, "", "cannot open the file for reading");
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace

BinaryOctreeStream::BinaryOctreeStream(const std::string& path)
    : BinaryOctreeStream(readBytes(path), path) {}

BinaryOctreeStream::BinaryOctreeStream(std::string bytes, std::string path)
    : bytes_(std::move(bytes)), path_(std::move(path)) {
  info_ = pm::io::checkOctoMapFile(bytes_, path_);
  if (!info_.binary) {
    throw pm::io::InputError(path_, "byte 0",
                             "a full-value OctoMap (.ot), not the binary .bt format");
  }
}

double BinaryOctreeStream::keyToCoord(std::uint16_t key, unsigned depth) const {
  // OcTreeBaseImpl::keyToCoord and getNodeSize, term for term.
  const double res = info_.resolution;
  if (depth == kTreeDepth) return (double(int(key) - kTreeMaxVal) + 0.5) * res;
  const double cells = double(1 << (kTreeDepth - depth));
  return (std::floor((double(key) - double(kTreeMaxVal)) / cells) + 0.5) * (res * cells);
}

bool BinaryOctreeStream::coordToKey(double coordinate, std::uint16_t* key) const {
  const double factor = 1. / info_.resolution;
  const int scaled = static_cast<int>(std::floor(factor * coordinate)) + kTreeMaxVal;
  if (scaled < 0 || scaled >= 2 * kTreeMaxVal) return false;
  *key = static_cast<std::uint16_t>(scaled);
  return true;
}

void BinaryOctreeStream::forEachLeaf(const std::function<void(const OctreeLeaf&)>& visit) const {
  std::size_t offset = info_.data_offset;
  const std::uint16_t root = kTreeMaxVal;
  walk(&offset, {root, root, root}, 0, visit);
}

// The structure was checked in the constructor (every node's bytes are there, no inner
// node below depth 15), so the walk reads without bounds checks of its own.
void BinaryOctreeStream::walk(std::size_t* offset, const std::array<std::uint16_t, 3>& key,
                              unsigned depth,
                              const std::function<void(const OctreeLeaf&)>& visit) const {
  const auto lo = static_cast<unsigned char>(bytes_[*offset]);
  const auto hi = static_cast<unsigned char>(bytes_[*offset + 1]);
  *offset += 2;
  const unsigned child_depth = depth + 1;
  // computeChildKey: the child's key is its centre key at its depth.
  const int off = kTreeMaxVal >> child_depth;
  const double res = info_.resolution;
  std::array<std::array<std::uint16_t, 3>, 8> child_keys{};
  unsigned codes[8];
  for (unsigned i = 0; i < 8; ++i) {
    codes[i] = ((i < 4 ? lo : hi) >> (2 * (i % 4))) & 3u;
    for (unsigned a = 0; a < 3; ++a) {
      const int k = (i & (1u << a)) ? key[a] + off : key[a] - off - (off ? 0 : 1);
      child_keys[i][a] = static_cast<std::uint16_t>(k);
    }
  }
  OctreeLeaf leaf;
  leaf.depth = child_depth;
  leaf.size = res * double(1 << (kTreeDepth - child_depth));
  for (unsigned i = 0; i < 8; ++i) {
    if (codes[i] != 1 && codes[i] != 2) continue;
    leaf.key = child_keys[i];
    leaf.occupied = codes[i] == 2;
    leaf.x = keyToCoord(leaf.key[0], child_depth);
    leaf.y = keyToCoord(leaf.key[1], child_depth);
    leaf.z = keyToCoord(leaf.key[2], child_depth);
    visit(leaf);
  }
  for (unsigned i = 0; i < 8; ++i) {
    if (codes[i] == 3) walk(offset, child_keys[i], child_depth, visit);
  }
}

}  // namespace pm::mapbuild
