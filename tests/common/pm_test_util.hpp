#pragma once
// Helpers every test folder shares: temp folders, whole-file reads and writes, running a
// tool in-process, and the message of an expected exception.

#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>
#include <fstream>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

namespace pm::test {

// A fresh folder under gtest's temp dir, named after `tag`.
inline std::string makeTempDir(const std::string& tag = "tmp") {
  std::string tmpl = ::testing::TempDir() + "/pm_" + tag + "_XXXXXX";
  std::vector<char> buf(tmpl.begin(), tmpl.end());
  buf.push_back('\0');
  const char* dir = ::mkdtemp(buf.data());
  EXPECT_NE(dir, nullptr) << "mkdtemp failed for " << tmpl;
  return dir ? std::string(dir) : std::string(::testing::TempDir());
}

inline void writeFile(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  ASSERT_TRUE(out.good()) << path;
}

inline std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

inline bool fileExists(const std::string& path) { return std::ifstream(path).good(); }

inline std::vector<std::string> listDir(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    names.push_back(e.path().filename().string());
  }
  return names;
}

// A command-line tool run in-process through its library function (CONVENTIONS §2):
// `tool(argc, argv, out, err)` with argv[0] = name.
struct ToolRun {
  int code = 0;
  std::string out;
  std::string err;
};
using ToolFunction = int (*)(int, const char* const*, std::ostream&, std::ostream&);
inline ToolRun runTool(ToolFunction tool, const std::string& name,
                       std::vector<std::string> args) {
  args.insert(args.begin(), name);
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  std::ostringstream out, err;
  const int code = tool(static_cast<int>(argv.size()), argv.data(), out, err);
  return {code, out.str(), err.str()};
}

// Expects `fn` to throw E and returns its what() (empty if it did not throw).
template <typename E, typename Fn>
std::string thrownMessage(Fn&& fn) {
  try {
    fn();
  } catch (const E& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an exception";
  return "";
}

}  // namespace pm::test
