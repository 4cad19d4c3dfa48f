#pragma once
// The container readers behind readBag (private to pm::rosbag): each reads one storage
// file in order into a Sink; a damaged place ends the read with BagContents::error set.

#include <algorithm>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "bytes.hpp"
#include "pm/rosbag/bag.hpp"

namespace pm::rosbag::detail {

inline const std::string kRos1Magic = "#ROSBAG V2.0\n";
inline const std::string kSqliteMagic = std::string("SQLite format 3\0", 16);
inline const std::string kMcapMagic = "\x89MCAP0\r\n";

std::string readHead(const std::string& path, std::size_t n);  // InputError if unreadable
std::string readAll(const std::string& path);
inline bool startsWith(const std::string& s, const std::string& p) {
  return s.size() >= p.size() && s.compare(0, p.size(), p) == 0;
}

class Sink {
 public:
  Sink(BagContents& out, const std::vector<std::string>& wanted) : out_(out), wanted_(wanted) {}

  // Index of the topic, adding it on first sight. A topic seen again with another type
  // (two publishers disagreeing) keeps its first type; the decoder then rejects bad data.
  std::size_t topic(const std::string& name, const std::string& type, Encoding enc) {
    for (std::size_t i = 0; i < out_.topics.size(); ++i) {
      if (out_.topics[i].name == name) return i;
    }
    out_.topics.push_back(BagTopic{name, ros2TypeName(type), enc, 0});
    keep_.push_back(std::find(wanted_.begin(), wanted_.end(), name) != wanted_.end());
    return out_.topics.size() - 1;
  }
  void message(std::size_t topic, std::int64_t t_ns, std::string_view data) {
    ++out_.topics[topic].count;
    if (keep_[topic]) {
      out_.messages.push_back(BagMessage{topic, t_ns, std::string(data), index_});
    }
    ++index_;
  }

 private:
  BagContents& out_;
  const std::vector<std::string>& wanted_;
  std::vector<bool> keep_;
  std::size_t index_ = 0;
};

inline std::string placeAt(std::size_t offset) { return "byte " + std::to_string(offset); }

// Chunk decompression with Debian's libbz2, liblz4 (frame format), libzstd; size is the
// uncompressed size the chunk claims. A failure is a ByteError (offset in the input).
std::string bz2Decompress(std::string_view in, std::size_t size);
std::string lz4FrameDecompress(std::string_view in, std::size_t size);
std::string zstdDecompress(std::string_view in, std::size_t size);
// A claimed size that is damage, not data (see compression.cpp): ByteError at `at`.
void checkChunkSize(std::uint64_t size, std::size_t compressed, std::size_t at);

void readRos1(const std::string& path, BagContents& out, Sink& sink);
void readMcap(const std::string& path, BagContents& out, Sink& sink);
void readSqlite(const std::string& path, BagContents& out, Sink& sink);

}  // namespace pm::rosbag::detail
