#pragma once
// The one file-kind dispatcher: which format a file holds, by its extension (after a
// .gz/.bz2 suffix, case-insensitive). Every reader that chooses a format asks it.

#include <string>

namespace pm::io {

enum class FileKind {
  kUnknown,
  kCarmenLog,      // .clf .log
  kMrptRawlog,     // .rawlog
  kMrptSimpleMap,  // .simplemap
  kMrptGridMap,    // .gridmap
  kRosYaml,        // .yaml .yml (ROS map_server)
  kImage,          // .png .pgm
  kIni,            // .ini
  kOctoMap,        // .bt .ot
  kPmMap,          // .pmmap
};

FileKind fileKind(const std::string& path);
const char* fileKindName(FileKind kind);  // "CARMEN log", "MRPT rawlog", ...

}  // namespace pm::io
