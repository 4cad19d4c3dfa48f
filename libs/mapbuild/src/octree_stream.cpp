#include "pm/mapbuild/octree_stream.hpp"

#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <utility>

#include "pm/io/error.hpp"

namespace pm::mapbuild {
namespace {

// OctoMap's key space: 16 levels, the root's key 2^15 on each axis.
constexpr unsigned kTreeDepth = 16;
constexpr int kTreeMaxVal = 32768;

using Key = std::array<std::uint16_t, 3>;

// computeChildKey: child i's key is its centre key at its depth.
Key childKey(const Key& key, unsigned i, unsigned child_depth) {
  const int off = kTreeMaxVal >> child_depth;
  Key child{};
  for (unsigned a = 0; a < 3; ++a) {
    const int k = (i & (1u << a)) ? key[a] + off : key[a] - off - (off ? 0 : 1);
    child[a] = static_cast<std::uint16_t>(k);
  }
  return child;
}

std::string readBytes(const std::string& path) {
  pm::io::requireFile(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw pm::io::InputError(path, "", "cannot open the file for reading");
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace

OctreeStream::OctreeStream(const std::string& path)
    : OctreeStream(readBytes(path), path) {}

OctreeStream::OctreeStream(std::string bytes, std::string path)
    : bytes_(std::move(bytes)), path_(std::move(path)) {
  info_ = pm::io::checkOctoMapFile(bytes_, path_);
}

double OctreeStream::keyToCoord(std::uint16_t key, unsigned depth) const {
  // OcTreeBaseImpl::keyToCoord and getNodeSize, term for term.
  const double res = info_.resolution;
  if (depth == 0) return 0.0;  // the root is centred on 0
  if (depth == kTreeDepth) return (double(int(key) - kTreeMaxVal) + 0.5) * res;
  const double cells = double(1 << (kTreeDepth - depth));
  return (std::floor((double(key) - double(kTreeMaxVal)) / cells) + 0.5) * (res * cells);
}

bool OctreeStream::coordToKey(double coordinate, std::uint16_t* key) const {
  const double factor = 1. / info_.resolution;
  const int scaled = static_cast<int>(std::floor(factor * coordinate)) + kTreeMaxVal;
  if (scaled < 0 || scaled >= 2 * kTreeMaxVal) return false;
  *key = static_cast<std::uint16_t>(scaled);
  return true;
}

void OctreeStream::forEachLeaf(const Visit& visit) const {
  std::size_t offset = info_.data_offset;
  const std::uint16_t root = kTreeMaxVal;
  const Key key{root, root, root};
  info_.binary ? walkBinary(&offset, key, 0, visit) : walkFull(&offset, key, 0, visit);
}

OctreeLeaf OctreeStream::leafAt(const Key& key, unsigned depth, bool occupied) const {
  OctreeLeaf leaf;
  leaf.key = key;
  leaf.depth = depth;
  leaf.occupied = occupied;
  leaf.size = info_.resolution * double(1 << (kTreeDepth - depth));
  leaf.x = keyToCoord(key[0], depth);
  leaf.y = keyToCoord(key[1], depth);
  leaf.z = keyToCoord(key[2], depth);
  return leaf;
}

// The structure was checked in the constructor (every node's bytes are there, no inner
// node below depth 15), so the walks read without bounds checks of their own.
void OctreeStream::walkBinary(std::size_t* offset, const Key& key, unsigned depth,
                              const Visit& visit) const {
  const auto lo = static_cast<unsigned char>(bytes_[*offset]);
  const auto hi = static_cast<unsigned char>(bytes_[*offset + 1]);
  *offset += 2;
  unsigned codes[8];
  for (unsigned i = 0; i < 8; ++i) {
    codes[i] = ((i < 4 ? lo : hi) >> (2 * (i % 4))) & 3u;
    if (codes[i] == 1 || codes[i] == 2) {
      visit(leafAt(childKey(key, i, depth + 1), depth + 1, codes[i] == 2));
    }
  }
  for (unsigned i = 0; i < 8; ++i) {
    if (codes[i] == 3) walkBinary(offset, childKey(key, i, depth + 1), depth + 1, visit);
  }
}

void OctreeStream::walkFull(std::size_t* offset, const Key& key, unsigned depth,
                            const Visit& visit) const {
  float log_odds;
  std::memcpy(&log_odds, &bytes_[*offset], sizeof log_odds);
  const auto children = static_cast<unsigned char>(bytes_[*offset + 4]);
  *offset += 5;
  if (children == 0) {
    visit(leafAt(key, depth, log_odds >= 0.0f));
    return;
  }
  for (unsigned i = 0; i < 8; ++i) {
    if (children & (1u << i)) walkFull(offset, childKey(key, i, depth + 1), depth + 1, visit);
  }
}

}  // namespace pm::mapbuild
