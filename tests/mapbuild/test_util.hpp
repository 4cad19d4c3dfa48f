#pragma once
// Small helpers shared by the mapbuild tests: temp folders and tiny files.

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace pm::mapbuild::test {

inline std::string makeTempDir(const std::string& tag) {
  std::string tmpl = ::testing::TempDir() + "/pm_mapbuild_" + tag + "_XXXXXX";
  std::vector<char> buf(tmpl.begin(), tmpl.end());
  buf.push_back('\0');
  const char* dir = mkdtemp(buf.data());
  EXPECT_NE(dir, nullptr) << tmpl;
  return dir ? std::string(dir) : ::testing::TempDir();
}

inline void writeFile(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out << bytes;
}

inline std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Binary PGM (P5), row 0 at the top: grey[row * width + col].
inline void writePgm(const std::string& path, int width, int height,
                     const std::vector<std::uint8_t>& grey) {
  std::string bytes = "P5\n" + std::to_string(width) + " " + std::to_string(height) + "\n255\n";
  bytes.append(grey.begin(), grey.end());
  writeFile(path, bytes);
}

inline std::vector<std::string> listDir(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    names.push_back(e.path().filename().string());
  }
  return names;
}

}  // namespace pm::mapbuild::test
