#pragma once
// File-name helpers shared by every reader that chooses a format by extension.

#include <string>

namespace pm::io {

inline bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// "log.clf.bz2" -> "log.clf": the name whose extension says the format inside.
inline std::string withoutCompressionSuffix(const std::string& path) {
  for (const char* ext : {".gz", ".bz2"}) {
    const std::string e(ext);
    if (endsWith(path, e)) return path.substr(0, path.size() - e.size());
  }
  return path;
}

}  // namespace pm::io
