#pragma once
// ROS bag containers opened as they are on disk: ROS 1 bags (v2.0, chunks plain, bz2 or
// lz4), ROS 2 sqlite3 (.db3) and MCAP (.mcap, chunks plain, zstd or lz4) files, and ROS 2
// bag folders (metadata.yaml + their storage files). Messages come out still serialized,
// in file order; pm/rosbag/messages.hpp decodes the few types the localiser needs.

#include <cstdint>
#include <string>
#include <vector>

namespace pm::rosbag {

enum class BagFormat { kRos1, kSqlite3, kMcap, kRos2Folder };
std::string toString(BagFormat f);  // "ROS 1 bag", "ROS 2 sqlite3", "ROS 2 MCAP", ...

// How a message is serialized: ROS 1 (packed, little-endian) or CDR (ROS 2).
enum class Encoding { kRos1, kCdr };

struct BagTopic {
  std::string name;  // "/scan"
  std::string type;  // always in the ROS 2 spelling: "sensor_msgs/msg/LaserScan"
  Encoding encoding = Encoding::kCdr;
  std::size_t count = 0;  // messages read (all of them unless the bag is partial)
};

struct BagMessage {
  std::size_t topic = 0;       // index into BagContents::topics
  std::int64_t log_time_ns = 0;  // when the recorder received it (bag time)
  std::string data;            // serialized message
  std::size_t index = 0;       // 0-based message number in the bag, for error messages
};

struct BagContents {
  std::string path;
  BagFormat format = BagFormat::kRos1;
  std::vector<BagTopic> topics;      // first-seen order
  std::vector<BagMessage> messages;  // file order; only the topics asked for
  // Empty when the whole bag was read. Otherwise "FILE:byte N: ..." (or the sqlite error)
  // for a truncated or corrupt bag: messages then hold everything before that place.
  std::string error;
};

// Decides by content: "#ROSBAG V2.0\n", "SQLite format 3\0", "\x89MCAP0\r\n", or a folder
// with a metadata.yaml. Throws io::InputError for anything else (naming what it found).
BagFormat detectBagFormat(const std::string& path);

// True when detectBagFormat would succeed (a log reader can try it before the others).
bool looksLikeBag(const std::string& path);

// Reads the topics and the messages of the topics in `wanted` (empty: only the topics,
// no message data). Throws io::InputError for an unreadable file, a bad magic, an
// unsupported chunk compression, a ROS 2 folder whose metadata names no readable file,
// or a bag so broken that not even its first record can be read.
BagContents readBag(const std::string& path, const std::vector<std::string>& wanted);

// Every topic with its type and message count (reads the whole bag).
std::vector<BagTopic> listTopics(const std::string& path);

// ROS 1 type names ("sensor_msgs/LaserScan") in the ROS 2 spelling used everywhere here.
std::string ros2TypeName(const std::string& type);

}  // namespace pm::rosbag
