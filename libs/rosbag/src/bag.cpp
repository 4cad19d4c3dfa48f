#include "pm/rosbag/bag.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "containers.hpp"
#include "pm/io/error.hpp"

namespace pm::rosbag {
namespace detail {

std::string readHead(const std::string& path, std::size_t n) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw io::InputError(path, "", "cannot open the file");
  std::string head(n, '\0');
  in.read(head.data(), static_cast<std::streamsize>(n));
  head.resize(static_cast<std::size_t>(in.gcount()));
  return head;
}

std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw io::InputError(path, "", "cannot open the file");
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

}  // namespace detail

namespace {

namespace fs = std::filesystem;
using namespace detail;

// ---- ROS 2 bag folder ------------------------------------------------------------------

// The storage files of a bag folder: metadata.yaml's relative_file_paths (a block list),
// else every .db3/.mcap file in the folder, sorted by name.
std::vector<std::string> folderFiles(const std::string& dir) {
  const std::string meta_path = (fs::path(dir) / "metadata.yaml").string();
  std::ifstream meta(meta_path);
  std::vector<std::string> files;
  std::string line;
  bool in_list = false;
  std::size_t list_indent = 0;
  while (std::getline(meta, line)) {
    const std::size_t ind = line.find_first_not_of(' ');
    if (ind == std::string::npos) continue;
    const std::string body = line.substr(ind);
    if (startsWith(body, "relative_file_paths:")) {
      in_list = true;
      list_indent = ind;
      continue;
    }
    if (in_list) {
      if (startsWith(body, "- ") && ind >= list_indent) {
        std::string name = body.substr(2);
        if (name.size() >= 2 && (name.front() == '\'' || name.front() == '"')) {
          name = name.substr(1, name.size() - 2);
        }
        files.push_back((fs::path(dir) / name).string());
      } else {
        in_list = false;
      }
    }
    // STORAGE compression lives in the MCAP chunks; FILE and MESSAGE compress around
    // the storage and are not read
    if (startsWith(body, "compression_mode:") &&
        (body.find("FILE") != std::string::npos || body.find("MESSAGE") != std::string::npos)) {
      throw io::InputError(meta_path, "compression_mode",
                           "file- or message-compressed ROS 2 bags are not read: decompress "
                           "it first (ros2 bag decompress)");
    }
  }
  if (files.empty()) {
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir, ec)) {
      const std::string ext = e.path().extension().string();
      if (ext == ".db3" || ext == ".mcap") files.push_back(e.path().string());
    }
    std::sort(files.begin(), files.end());
  }
  if (files.empty()) {
    throw io::InputError(meta_path, "", "the bag folder names no .db3 or .mcap file");
  }
  return files;
}

BagFormat detectFile(const std::string& path) {
  const std::string head = readHead(path, 16);
  if (startsWith(head, kRos1Magic)) return BagFormat::kRos1;
  if (startsWith(head, kSqliteMagic)) return BagFormat::kSqlite3;
  if (startsWith(head, kMcapMagic)) return BagFormat::kMcap;
  if (startsWith(head, "#ROSBAG V")) {
    throw io::InputError(path, "byte 0", "ROS 1 bag version '" + head.substr(0, 12) +
                                             "' is not read (only V2.0)");
  }
  throw io::InputError(path, "byte 0",
                       "not a ROS bag (no ROS 1 '#ROSBAG V2.0', sqlite3 or MCAP magic)");
}

void readFile(const std::string& path, BagFormat f, BagContents& out, Sink& sink) {
  if (f == BagFormat::kRos1) readRos1(path, out, sink);
  if (f == BagFormat::kSqlite3) readSqlite(path, out, sink);
  if (f == BagFormat::kMcap) readMcap(path, out, sink);
}

}  // namespace

std::string toString(BagFormat f) {
  switch (f) {
    case BagFormat::kRos1: return "ROS 1 bag";
    case BagFormat::kSqlite3: return "ROS 2 bag (sqlite3)";
    case BagFormat::kMcap: return "ROS 2 bag (MCAP)";
    case BagFormat::kRos2Folder: return "ROS 2 bag folder";
  }
  return "?";
}

std::string ros2TypeName(const std::string& type) {
  const std::size_t slash = type.find('/');
  if (slash == std::string::npos || type.find("/msg/") != std::string::npos) return type;
  return type.substr(0, slash) + "/msg/" + type.substr(slash + 1);
}

BagFormat detectBagFormat(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    if (!fs::exists(fs::path(path) / "metadata.yaml", ec)) {
      throw io::InputError(path, "", "a folder without metadata.yaml is not a ROS 2 bag");
    }
    return BagFormat::kRos2Folder;
  }
  return detectFile(path);
}

bool looksLikeBag(const std::string& path) {
  try {
    detectBagFormat(path);
    return true;
  } catch (const io::InputError&) {
    return false;
  }
}

BagContents readBag(const std::string& path, const std::vector<std::string>& wanted) {
  BagContents out;
  out.path = path;
  out.format = detectBagFormat(path);
  Sink sink(out, wanted);
  if (out.format != BagFormat::kRos2Folder) {
    readFile(path, out.format, out, sink);
    return out;
  }
  for (const std::string& f : folderFiles(path)) {
    readFile(f, detectFile(f), out, sink);
    if (!out.error.empty()) break;  // a damaged split file ends the bag there
  }
  return out;
}

std::vector<BagTopic> listTopics(const std::string& path) { return readBag(path, {}).topics; }

}  // namespace pm::rosbag