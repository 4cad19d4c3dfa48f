// MRPT rawlog reader: the bytes go to a file (readRawlog takes a path; MRPT opens it,
// plain or gzip), then both odometry/laser selections are read. MRPT's own deserialiser
// trusts the lengths it reads (docs/testing.md says what that leaves undefended); the
// reader must turn every MRPT exception into its `error` field or an InputError (a file
// with no readable entry at all is an InputError: empty, not a rawlog, cut in entry 0).
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "fuzz_util.hpp"
#include "pm/io/error.hpp"
#include "pm/mrpt_io/rawlog.hpp"

namespace {

const std::string& scratchPath() {
  static const std::string path =
      (std::filesystem::temp_directory_path() /
       ("pm-fuzz-rawlog-" + std::to_string(::getpid()) + ".rawlog"))
          .string();
  return path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  {
    std::ofstream out(scratchPath(), std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  for (const bool compass : {false, true}) {
    try {
      pm::mrpt_io::RawlogReadOptions opts;
      opts.read_compass = compass;
      const pm::mrpt_io::RawlogContents c = pm::mrpt_io::readRawlog(scratchPath(), opts);
      double t = 0.0;
      for (const auto& ev : c.events) t += ev.t;
      (void)t;
    } catch (const pm::io::InputError&) {
    }
  }
  // Removed after every input: a remover at exit ran after the path's own static was
  // destroyed and left one file per fuzzing process in the temporary folder.
  std::remove(scratchPath().c_str());
  return 0;
}
