#include "pm/io/octomap_file.hpp"

#include <cmath>
#include <cstring>
#include <sstream>

#include "pm/io/error.hpp"
#include "pm/io/text.hpp"

namespace pm::io {
namespace {

constexpr unsigned kTreeDepth = 16;  // OctoMap's key depth

std::string at(std::size_t off) { return "byte " + std::to_string(off); }

using OctoHeader = OctoMapFileInfo;

// The text header: first line, then `key value` lines up to `data` (comments allowed).
OctoHeader parseHeader(const std::string& bytes, const std::string& path) {
  OctoHeader h;
  std::size_t pos = 0;
  auto nextLine = [&](std::string* line) {
    if (pos >= bytes.size()) return false;
    const std::size_t end = bytes.find('\n', pos);
    if (end == std::string::npos) {
      // A header line always ends in a newline: without one the file was cut here.
      throw InputError(
          path, at(bytes.size()),
          "truncated inside the header (line " + io::quoted(bytes.substr(pos)) + ")");
    } else {
      *line = bytes.substr(pos, end - pos);
      pos = end + 1;
    }
    if (!line->empty() && line->back() == '\r') line->pop_back();
    return true;
  };
  std::string line;
  if (!nextLine(&line)) throw InputError(path, at(0), "empty file: not an OctoMap");
  if (line.rfind("# Octomap OcTree binary file", 0) == 0) {
    h.binary = true;
  } else if (line.rfind("# Octomap OcTree file", 0) == 0) {
    h.binary = false;
  } else {
    throw InputError(path, at(0),
                     "not an OctoMap file: the first line should be \"# Octomap OcTree binary "
                     "file\" (.bt) or \"# Octomap OcTree file\" (.ot)");
  }
  while (true) {
    const std::size_t line_off = pos;
    if (!nextLine(&line)) {
      throw InputError(path, at(pos), "truncated: the header ends before its \"data\" line");
    }
    if (line.empty() || line[0] == '#') continue;
    std::istringstream in(line);
    std::string key;
    in >> key;
    if (key == "data") break;
    if (key == "id") {
      in >> h.id;
    } else if (key == "size") {
      long long v = -1;
      if (!(in >> v) || v < 0)
        throw InputError(path, at(line_off), "bad size line: " + io::quoted(line));
      h.size = static_cast<std::size_t>(v);
      h.size_given = true;
    } else if (key == "res") {
      if (!(in >> h.resolution) || !(h.resolution > 0) || !std::isfinite(h.resolution)) {
        throw InputError(path, at(line_off),
                         "bad resolution line (expected res R > 0): " + io::quoted(line));
      }
    } else {
      throw InputError(path, at(line_off), "unknown header line " + io::quoted(line));
    }
  }
  h.data_offset = pos;
  if (!h.binary && h.id != "OcTree") {
    throw InputError(
        path, at(0),
        "an OctoMap of type " + io::quoted(h.id) + "; only OcTree (occupancy) maps are read");
  }
  if (h.binary && !h.id.empty() && h.id != "OcTree") {
    throw InputError(path, at(0),
                     "a binary OctoMap of type " + io::quoted(h.id) + ", expected OcTree");
  }
  if (!(h.resolution > 0)) throw InputError(path, at(0), "the header has no \"res\" line");
  return h;
}

// Walks the serialised tree without building it, so a truncated or corrupt file is named
// with its byte (the OctoMap reader would read past the end, or recurse on garbage).
class TreeWalker {
 public:
  TreeWalker(const std::string& bytes, const OctoHeader& h, const std::string& path)
      : b_(bytes), h_(h), path_(path), off_(h.data_offset) {}

  void run() {
    if (off_ >= b_.size()) {
      throw InputError(path_, at(off_), "truncated: the header is followed by no tree data");
    }
    nodes_ = 1;
    h_.binary ? binaryNode(0) : fullNode(0);
    if (h_.size_given && h_.size != nodes_) {
      throw InputError(path_, at(off_),
                       "corrupt: the header announces " + std::to_string(h_.size) +
                           " nodes, the data holds " + std::to_string(nodes_));
    }
    if (off_ != b_.size()) {
      throw InputError(path_, at(off_),
                       std::to_string(b_.size() - off_) + " unexpected bytes after the tree (" +
                           std::to_string(nodes_) + " nodes)");
    }
  }

 private:
  void need(std::size_t n) {
    if (off_ + n > b_.size()) {
      throw InputError(path_, at(b_.size()),
                       "truncated inside node " + std::to_string(nodes_) + " of " +
                           (h_.size_given ? std::to_string(h_.size) : std::string("?")) +
                           " (the file ends " + std::to_string(off_ + n - b_.size()) +
                           " bytes early)");
    }
  }
  void tooDeep(std::size_t off) {
    throw InputError(path_, at(off), "corrupt: the tree goes deeper than OctoMap's 16 levels");
  }
  // .bt: two bytes of 2-bit child codes (01 occupied leaf, 10 free leaf, 11 inner).
  void binaryNode(unsigned depth) {
    need(2);
    const std::size_t here = off_;
    const auto lo = static_cast<unsigned char>(b_[off_]);
    const auto hi = static_cast<unsigned char>(b_[off_ + 1]);
    off_ += 2;
    unsigned n_inner = 0;
    for (unsigned i = 0; i < 8; ++i) {
      const unsigned code = ((i < 4 ? lo : hi) >> (2 * (i % 4))) & 3u;
      if (code != 0) ++nodes_;
      n_inner += code == 3;
    }
    if (n_inner > 0 && depth + 1 >= kTreeDepth) tooDeep(here);
    for (unsigned k = 0; k < n_inner; ++k) binaryNode(depth + 1);
  }
  // .ot: a float log-odds value, then one byte saying which children follow.
  void fullNode(unsigned depth) {
    need(5);
    float v;
    std::memcpy(&v, &b_[off_], 4);
    if (!std::isfinite(v)) {
      throw InputError(path_, at(off_), "corrupt: a node's occupancy value is not finite");
    }
    const auto children = static_cast<unsigned char>(b_[off_ + 4]);
    const std::size_t here = off_;
    off_ += 5;
    if (children != 0 && depth >= kTreeDepth) tooDeep(here);
    for (unsigned i = 0; i < 8; ++i) {
      if (children & (1u << i)) {
        ++nodes_;
        fullNode(depth + 1);
      }
    }
  }

  const std::string& b_;
  const OctoHeader& h_;
  const std::string& path_;
  std::size_t off_;
  std::size_t nodes_ = 0;

 public:
  std::size_t nodes() const { return nodes_; }
};

}  // namespace

OctoMapFileInfo checkOctoMapFile(const std::string& bytes, const std::string& path) {
  OctoMapFileInfo h = parseHeader(bytes, path);
  TreeWalker walker(bytes, h, path);
  walker.run();
  h.nodes = walker.nodes();
  return h;
}

}  // namespace pm::io
