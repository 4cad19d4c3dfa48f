#include "pm/config/config_path.hpp"

#include <filesystem>
#include <system_error>

#include "pm/io/error.hpp"

namespace pm::config {
namespace fs = std::filesystem;

std::vector<std::string> configSearchDirs() {
  std::vector<std::string> dirs;
  std::error_code ec;
  // Installed: <prefix>/bin/<tool> -> <prefix>/share/pm-localize/configs.
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path share = exe.parent_path().parent_path() / "share" / "pm-localize" / "configs";
    if (fs::is_directory(share, ec)) dirs.push_back(share.string());
  }
  const fs::path source = fs::path(PM_SOURCE_CONFIG_DIR);
  if (fs::is_directory(source, ec)) dirs.push_back(source.string());
  return dirs;
}

std::string resolveConfigPath(const std::string& name) {
  std::error_code ec;
  if (fs::is_regular_file(name, ec)) return name;
  const fs::path given(name);
  std::string searched;
  if (!given.has_parent_path()) {  // a bare name; a path that does not exist is not searched
    for (const std::string& dir : configSearchDirs()) {
      for (const std::string& candidate : {name, name + ".ini"}) {
        const fs::path p = fs::path(dir) / candidate;
        if (fs::is_regular_file(p, ec)) return p.string();
      }
      searched += (searched.empty() ? "" : ", ") + dir;
    }
  }
  throw io::InputError(name, "", searched.empty()
                                     ? "no such config file"
                                     : "no such config file here, nor in " + searched);
}

}  // namespace pm::config
