#include "pm/mapbuild/octree_stream.hpp"

#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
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
  checkHeaderReadsAlike(bytes_, info_, path_);
}

namespace {

// The header as OctoMap's AbstractOcTree::readHeader reads it: whitespace-separated
// tokens, not lines; a token starting with '#' or an unknown keyword skips to the end of
// its line; "data" ends the header at the end of its line.
struct TokenHeader {
  bool read = false;  // a "data" token was reached
  std::string id;
  unsigned size = 0;
  double res = 0.0;
  std::size_t data_offset = 0;
};

TokenHeader tokenHeader(const std::string& bytes) {
  std::istringstream s(bytes);
  std::string first;
  std::getline(s, first);  // the "# Octomap OcTree ..." line, checked already
  TokenHeader h;
  auto skipLine = [&s] {
    char c;
    do {
      c = static_cast<char>(s.get());
    } while (s.good() && c != '\n');
  };
  std::string token;
  while (s.good() && !h.read) {
    s >> token;
    if (token == "id") {
      s >> h.id;
    } else if (token == "res") {
      s >> h.res;
    } else if (token == "size") {
      s >> h.size;
    } else {  // "data", a comment or an unknown keyword: the rest of the line is skipped
      h.read = token == "data";
      skipLine();
    }
  }
  h.data_offset = s.good() ? static_cast<std::size_t>(s.tellg()) : bytes.size();
  return h;
}

}  // namespace

void checkHeaderReadsAlike(const std::string& bytes, const pm::io::OctoMapFileInfo& info,
                           const std::string& path) {
  // The header alone (a .ot's nodes can be 100 MB): a reading that finds no "data" token
  // before the check's data line disagrees with it anyway.
  const TokenHeader t = tokenHeader(bytes.substr(0, info.data_offset));
  std::string what;
  if (!t.read || t.data_offset != info.data_offset) {
    what = "its \"data\" line";
  } else if (t.id != "OcTree") {
    what = "its id (\"" + t.id + "\")";
  } else if (t.res != info.resolution) {
    what = "its resolution";
  } else if (t.size != info.nodes) {
    what = "its node count (" + std::to_string(t.size) + " against the " +
           std::to_string(info.nodes) + " nodes the data holds; a size line is needed)";
  }
  if (!what.empty()) {
    throw pm::io::InputError(path, "byte " + std::to_string(info.data_offset),
                             "the header is ambiguous: the OctoMap library would read " + what +
                                 " differently (one \"key value\" a line: id OcTree, size N, "
                                 "res R, data)");
  }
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
  if (lo == 0 && hi == 0) {
    // A node written as inner but without a child is a leaf to the library: the root keeps
    // the occupied value readBinaryNode gives every inner node first, any other node the
    // maximum of its (no) children's log-odds, -FLT_MAX: free.
    visit(leafAt(key, depth, depth == 0));
    return;
  }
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
