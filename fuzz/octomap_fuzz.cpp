// The OctoMap file check and build (pm-map-build MAP.bt / MAP.ot): buildOctoMap on the
// bytes, written to a file as the reader takes a path. The byte-by-byte structure check
// must stop every input the streamed reader (octree_stream.hpp) or the OctoMap library
// would misread; a tree that passes is built into the 3D field under a small memory
// limit, by the stream and by the library (the stream's oracle), which must give the
// same .pmmap bytes or both refuse it. Only io::InputError and MemoryLimitError may
// escape a build; a disagreement aborts.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "fuzz_util.hpp"
#include "pm/io/error.hpp"
#include "pm/mapbuild/build.hpp"
#include "pm/mapbuild/octomap_build.hpp"
#include "pm/mapfile/pmmap.hpp"

namespace {

// The encoded .pmmap, or "refused" for the errors a bad or too large file may give (which
// of them, and its message, may differ: the library path reads the bytes in another
// order).
std::string build(const std::string& path, const pm::mapbuild::BuildParams& p,
                  pm::mapbuild::OctoMapReader reader) {
  try {
    return pm::mapfile::encodePmMap(pm::mapbuild::buildOctoMap(path, p, reader));
  } catch (const pm::io::InputError&) {
  } catch (const pm::mapbuild::MemoryLimitError&) {
  }
  return "refused";
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes = pm::fuzz::asString(data, size);
  const bool binary = bytes.rfind("# Octomap OcTree binary file", 0) == 0;
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("pm-fuzz-" + std::to_string(::getpid()) + (binary ? ".bt" : ".ot")))
                               .string();
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  }
  pm::mapbuild::BuildParams p;
  // 2 MB: a grid of a few hundred thousand cells, so that each execution stays short and
  // the fuzzer's time goes to the file check, the part an attacker reaches (it runs
  // before the limit is looked at). At 64 MB one input built a legal 5.9 M-cell band.
  p.max_memory_mb = 2.0;
  p.octomap.z_min_m = -100.0;  // keep every voxel: the whole tree goes through the build
  using pm::mapbuild::OctoMapReader;
  const std::string streamed = build(path, p, OctoMapReader::Stream);
  const std::string library = build(path, p, OctoMapReader::Library);
  if (streamed != library) {
    std::fprintf(stderr,
                 "octomap_fuzz: the stream and the OctoMap library disagree (%zu / %zu bytes of "
                 ".pmmap, 7 = refused)\n",
                 streamed.size(), library.size());
    std::abort();  // the file stays, beside the input libFuzzer saves
  }
  std::remove(path.c_str());  // nothing left in the temporary folder
  return 0;
}
