#pragma once
// The mapbuild tests' own helper (PGM images) beside the shared ones.

#include <gtest/gtest.h>

#include "pm_test_util.hpp"

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace pm::mapbuild::test {

using pm::test::listDir;
using pm::test::makeTempDir;
using pm::test::readFile;
using pm::test::writeFile;

// Binary PGM (P5), row 0 at the top: grey[row * width + col].
inline void writePgm(const std::string& path, int width, int height,
                     const std::vector<std::uint8_t>& grey) {
  std::string bytes = "P5\n" + std::to_string(width) + " " + std::to_string(height) + "\n255\n";
  bytes.append(grey.begin(), grey.end());
  writeFile(path, bytes);
}

}  // namespace pm::mapbuild::test
