#pragma once
// Helpers every test folder shares: temp folders, whole-file reads and writes, running a
// tool in-process, the message of an expected exception, and CSV files read by column
// name.

#include <gtest/gtest.h>
#include <stdlib.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <ostream>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

namespace pm::test {

// The folders makeTempDir made, removed when the test process ends, so that a run of the
// suite leaves nothing behind in the temporary folder (before, every run left a few
// thousand). PM_KEEP_TEST_DIRS=1 keeps them for a look after a failure. Only the process
// that made them removes them (a forked child that exits normally must not).
class TempDirs {
 public:
  static TempDirs& instance() {
    static TempDirs dirs;
    return dirs;
  }
  void add(const std::string& dir) {
    std::lock_guard<std::mutex> lock(mutex_);
    dirs_.push_back(dir);
  }
  ~TempDirs() {
    const char* keep = std::getenv("PM_KEEP_TEST_DIRS");
    if (::getpid() != owner_ || (keep && std::string(keep) != "0")) return;
    std::error_code ec;  // a folder a test removed itself is no error
    for (const std::string& d : dirs_) std::filesystem::remove_all(d, ec);
  }

 private:
  TempDirs() : owner_(::getpid()) {}
  pid_t owner_;
  std::mutex mutex_;
  std::vector<std::string> dirs_;
};

// A fresh folder under gtest's temp dir, named after `tag`, removed at the process's end.
inline std::string makeTempDir(const std::string& tag = "tmp") {
  std::string tmpl = ::testing::TempDir() + "/pm_" + tag + "_XXXXXX";
  std::vector<char> buf(tmpl.begin(), tmpl.end());
  buf.push_back('\0');
  const char* dir = ::mkdtemp(buf.data());
  EXPECT_NE(dir, nullptr) << "mkdtemp failed for " << tmpl;
  if (!dir) return std::string(::testing::TempDir());
  TempDirs::instance().add(dir);
  return std::string(dir);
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

// One CSV line split into cells; a cell in double quotes may hold commas and "" for a
// quote (RFC 4180).
inline std::vector<std::string> splitCsvLine(const std::string& line) {
  std::vector<std::string> cells(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cells.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cells.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      cells.emplace_back();
    } else if (c != '\r') {
      cells.back() += c;
    }
  }
  return cells;
}

// A CSV file with a header line, its cells read by column name, so a test does not
// depend on where a column is.
struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;

  std::size_t size() const { return rows.size(); }
  // The cell of row `row` in column `name`; a missing column or a short row fails the
  // test and gives "".
  std::string at(std::size_t row, const std::string& name) const {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) {
      ADD_FAILURE() << "no column '" << name << "'";
      return "";
    }
    const auto col = static_cast<std::size_t>(it - header.begin());
    if (row >= rows.size() || col >= rows[row].size()) {
      ADD_FAILURE() << "no cell (" << row << ", " << name << ")";
      return "";
    }
    return rows[row][col];
  }
};

inline CsvTable readCsv(const std::string& path) {
  CsvTable t;
  std::istringstream in(readFile(path));
  std::string line;
  if (std::getline(in, line)) t.header = splitCsvLine(line);
  while (std::getline(in, line)) t.rows.push_back(splitCsvLine(line));
  return t;
}

}  // namespace pm::test
