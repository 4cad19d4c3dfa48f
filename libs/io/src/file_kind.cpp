#include "pm/io/file_kind.hpp"

#include <algorithm>
#include <cctype>

#include "pm/io/path.hpp"

namespace pm::io {

FileKind fileKind(const std::string& path) {
  std::string n = path.substr(path.find_last_of("/\\") == std::string::npos
                                  ? 0
                                  : path.find_last_of("/\\") + 1);
  std::transform(n.begin(), n.end(), n.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  n = withoutCompressionSuffix(n);
  const auto is = [&n](std::initializer_list<const char*> exts) {
    for (const char* e : exts) {
      if (endsWith(n, e)) return true;
    }
    return false;
  };
  if (is({".clf", ".log"})) return FileKind::kCarmenLog;
  if (is({".rawlog"})) return FileKind::kMrptRawlog;
  if (is({".simplemap"})) return FileKind::kMrptSimpleMap;
  if (is({".gridmap"})) return FileKind::kMrptGridMap;
  if (is({".yaml", ".yml"})) return FileKind::kRosYaml;
  if (is({".png", ".pgm"})) return FileKind::kImage;
  if (is({".ini"})) return FileKind::kIni;
  if (is({".bt", ".ot"})) return FileKind::kOctoMap;
  if (is({".pmmap"})) return FileKind::kPmMap;
  return FileKind::kUnknown;
}

const char* fileKindName(FileKind kind) {
  switch (kind) {
    case FileKind::kUnknown: return "unknown";
    case FileKind::kCarmenLog: return "CARMEN log";
    case FileKind::kMrptRawlog: return "MRPT rawlog";
    case FileKind::kMrptSimpleMap: return "MRPT simplemap";
    case FileKind::kMrptGridMap: return "MRPT gridmap";
    case FileKind::kRosYaml: return "ROS map_server yaml";
    case FileKind::kImage: return "image";
    case FileKind::kIni: return "INI file";
    case FileKind::kOctoMap: return "OctoMap";
    case FileKind::kPmMap: return "pm map";
  }
  return "unknown";
}

}  // namespace pm::io
