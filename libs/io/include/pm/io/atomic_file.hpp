#pragma once
// Output files appear whole or not at all: write to a temporary beside the target, then
// rename (atomic within one folder on POSIX).

#include <fstream>
#include <ostream>
#include <string>

namespace pm::io {

class AtomicFile {
 public:
  // Opens path + ".tmp-XXXXXX" in the same folder. A missing or unwritable folder is an
  // InputError naming the path; creating folders is the caller's job.
  explicit AtomicFile(const std::string& path);
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  // Removes the temporary file unless commit() succeeded.
  ~AtomicFile();

  std::ostream& stream() { return out_; }
  // Flushes, syncs to disk and renames the temporary onto path(); throws InputError on
  // any failure (the temporary is then removed). Calling it twice is an error.
  void commit();

  const std::string& path() const { return path_; }
  const std::string& tempPath() const { return temp_path_; }

 private:
  std::string path_;
  std::string temp_path_;
  std::ofstream out_;
  bool committed_ = false;
};

// Writes bytes to path through an AtomicFile.
void writeFileAtomically(const std::string& path, const std::string& bytes);

}  // namespace pm::io
