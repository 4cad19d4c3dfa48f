#include <dirent.h>
#include <gtest/gtest.h>

#include "pm/io/atomic_file.hpp"
#include "pm/io/error.hpp"
#include "pm_test_util.hpp"

namespace pm::io {
namespace {

using test::fileExists;
using test::makeTempDir;
using test::readFile;

std::vector<std::string> listDir(const std::string& dir) {
  std::vector<std::string> names;
  DIR* d = opendir(dir.c_str());
  if (d == nullptr) return names;
  while (dirent* e = readdir(d)) {
    const std::string n = e->d_name;
    if (n != "." && n != "..") names.push_back(n);
  }
  closedir(d);
  return names;
}

TEST(InputError, MessageNamesFileAndPlace) {
  const InputError e("a.log", "12", "expected 191 fields");
  EXPECT_STREQ(e.what(), "a.log:12: expected 191 fields");
  EXPECT_EQ(e.file(), "a.log");
  EXPECT_EQ(e.place(), "12");
  EXPECT_STREQ(InputError("a.log", "", "cannot open").what(), "a.log: cannot open");
  const ConfigError c("c.ini", "3", "unknown key");
  const InputError& base = c;
  EXPECT_STREQ(base.what(), "c.ini:3: unknown key");
}

TEST(AtomicFile, CommitReplacesTargetAndLeavesNoTemp) {
  const std::string dir = makeTempDir();
  const std::string path = dir + "/out.txt";
  test::writeFile(path, "old");
  {
    AtomicFile f(path);
    EXPECT_EQ(f.path(), path);
    EXPECT_EQ(f.tempPath().rfind(path + ".tmp-", 0), 0u) << f.tempPath();
    f.stream() << "new contents\n";
    EXPECT_EQ(readFile(path), "old");  // untouched until commit
    f.commit();
  }
  EXPECT_EQ(readFile(path), "new contents\n");
  EXPECT_EQ(listDir(dir), std::vector<std::string>{"out.txt"});
}

TEST(AtomicFile, WithoutCommitTargetUntouchedAndTempRemoved) {
  const std::string dir = makeTempDir();
  const std::string path = dir + "/out.txt";
  test::writeFile(path, "old");
  std::string temp;
  {
    AtomicFile f(path);
    temp = f.tempPath();
    f.stream() << "half written";
    EXPECT_TRUE(fileExists(temp));
  }
  EXPECT_FALSE(fileExists(temp));
  EXPECT_EQ(readFile(path), "old");
  EXPECT_EQ(listDir(dir), std::vector<std::string>{"out.txt"});
}

TEST(AtomicFile, MissingFolderIsInputErrorNamingPath) {
  const std::string path = makeTempDir() + "/no/such/folder/out.txt";
  try {
    AtomicFile f(path);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_NE(std::string(e.what()).find("folder"), std::string::npos) << e.what();
  }
}

TEST(AtomicFile, CommitTwiceIsAnError) {
  const std::string path = makeTempDir() + "/x.bin";
  AtomicFile f(path);
  f.commit();
  EXPECT_THROW(f.commit(), InputError);
  EXPECT_TRUE(fileExists(path));
}

TEST(AtomicFile, WriteFileAtomicallyKeepsBinaryBytes) {
  const std::string path = makeTempDir() + "/bytes.bin";
  const char raw[] = "a\0b\nc\r\n";
  std::string bytes(raw, sizeof raw - 1);
  bytes.push_back('\0');
  bytes.push_back(static_cast<char>(0xff));
  writeFileAtomically(path, bytes);
  EXPECT_EQ(readFile(path), bytes);
  EXPECT_THROW(writeFileAtomically(makeTempDir() + "/missing/x", "z"), InputError);
}

}  // namespace
}  // namespace pm::io
