#include "pm/io/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <vector>

#include "pm/io/error.hpp"

namespace pm::io {
namespace {

std::string errnoText() { return std::strerror(errno); }

std::string folderOf(const std::string& path) {
  const auto slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

// Makes the rename itself durable; failure here is not worth failing the write for.
void syncFolder(const std::string& folder) {
  const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

}  // namespace

AtomicFile::AtomicFile(const std::string& path) : path_(path) {
  if (path.empty()) throw InputError("(empty path)", "", "cannot write a file with no name");
  std::vector<char> name(path.begin(), path.end());
  const std::string suffix = ".tmp-XXXXXX";
  name.insert(name.end(), suffix.begin(), suffix.end());
  name.push_back('\0');
  const int fd = ::mkstemp(name.data());
  if (fd < 0) {
    throw InputError(path, "",
                     "cannot create a temporary file in folder '" + folderOf(path) +
                         "': " + errnoText() + " (the folder must exist and be writable)");
  }
  ::fchmod(fd, 0644);  // mkstemp makes 0600; outputs are ordinary files
  ::close(fd);
  temp_path_ = name.data();
  out_.open(temp_path_, std::ios::binary | std::ios::trunc);
  if (!out_) {
    ::unlink(temp_path_.c_str());
    throw InputError(path, "", "cannot open temporary file '" + temp_path_ + "' for writing");
  }
}

AtomicFile::~AtomicFile() {
  if (committed_) return;
  if (out_.is_open()) out_.close();
  if (!temp_path_.empty()) ::unlink(temp_path_.c_str());
}

void AtomicFile::commit() {
  if (committed_) throw InputError(path_, "", "commit() called twice");
  auto fail = [this](const std::string& what) {
    if (out_.is_open()) out_.close();
    ::unlink(temp_path_.c_str());
    temp_path_.clear();
    throw InputError(path_, "", what);
  };
  out_.flush();
  if (!out_) fail("writing '" + temp_path_ + "' failed (disk full?)");
  out_.close();
  if (out_.fail()) fail("closing '" + temp_path_ + "' failed");

  const int fd = ::open(temp_path_.c_str(), O_RDONLY);
  if (fd < 0) fail("cannot reopen '" + temp_path_ + "': " + errnoText());
  const bool synced = ::fsync(fd) == 0;
  const std::string sync_error = synced ? "" : errnoText();
  ::close(fd);
  if (!synced) fail("fsync of '" + temp_path_ + "' failed: " + sync_error);

  if (std::rename(temp_path_.c_str(), path_.c_str()) != 0) {
    fail("cannot rename '" + temp_path_ + "' onto it: " + errnoText());
  }
  committed_ = true;
  syncFolder(folderOf(path_));
}

void writeFileAtomically(const std::string& path, const std::string& bytes) {
  AtomicFile file(path);
  file.stream().write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  file.commit();
}

}  // namespace pm::io
