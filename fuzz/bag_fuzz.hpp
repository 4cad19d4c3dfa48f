#pragma once
// The bag containers through pm-localize's whole bag path (readRosbag: the container, the
// chunk decompression, the message decoders, tf), on a file: the readers take paths. The
// input gets the container's magic if it lacks it, so the fuzzer spends its time past
// the format check. Only io::InputError may escape the reader.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "fuzz_util.hpp"
#include "pm/io/error.hpp"
#include "pm/rosbag/rosbag.hpp"

namespace pm::fuzz {

inline void runBag(const std::uint8_t* data, std::size_t size, const std::string& magic,
                   const char* extension) {
  std::string bytes = asString(data, size);
  if (bytes.compare(0, magic.size(), magic) != 0) bytes.insert(0, magic);
  // One file per process (libFuzzer's -fork children each get their own).
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("pm-fuzz-" + std::to_string(::getpid()) + extension))
                               .string();
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  }
  try {
    pm::rosbag::RosbagReadOptions o;
    o.read_compass = true;
    const pm::rosbag::RosbagContents c = pm::rosbag::readRosbag(path, o);
    (void)pm::rosbag::describeTopics(c.topics);
  } catch (const pm::io::InputError&) {
  }
  std::remove(path.c_str());  // nothing left in the temporary folder
}

}  // namespace pm::fuzz
