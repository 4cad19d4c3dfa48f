#include <bzlib.h>
#include <gtest/gtest.h>
#include <zlib.h>

#include <random>

#include "pm/io/compressed.hpp"
#include "pm/io/error.hpp"
#include "compress_test_util.hpp"
#include "pm_test_util.hpp"

namespace pm::io {
namespace {

using test::makeTempDir;
using test::thrownMessage;
using test::writeFile;

using compress_test::bzip2Stream;
using compress_test::gzipMember;

// Text that compresses but not to nothing, so truncation lands inside real data.
std::string sampleText(std::size_t lines, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 80.0);
  std::string s;
  for (std::size_t i = 0; i < lines; ++i) {
    s += "FLASER 3 " + std::to_string(u(rng)) + " " + std::to_string(u(rng)) + "\n";
  }
  return s;
}

TEST(Compressed, PlainFileReadAsIs) {
  const std::string path = makeTempDir() + "/plain.log";
  const char raw[] = "ODOM 1 2 3\n\0binary\xff";
  const std::string text(raw, sizeof raw - 1);
  writeFile(path, text);
  EXPECT_EQ(readWholeFile(path), text);
}

TEST(Compressed, MissingFileNamesIt) {
  const std::string path = makeTempDir() + "/nope.log.gz";
  const std::string msg = thrownMessage<InputError>([&] { readWholeFile(path); });
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
}

TEST(Compressed, GzipMultiMember) {
  const std::string a = sampleText(500, 1), b = sampleText(300, 2);
  const std::string path = makeTempDir() + "/two.log.gz";
  writeFile(path, gzipMember(a) + gzipMember(b));
  EXPECT_EQ(readWholeFile(path), a + b);
}

TEST(Compressed, GzipDetectedByMagicNotName) {
  const std::string a = sampleText(10, 3);
  const std::string path = makeTempDir() + "/no_extension";
  writeFile(path, gzipMember(a));
  EXPECT_EQ(readWholeFile(path), a);
}

// A stream cut at byte `keep` is reported as truncated there, naming the file.
void expectTruncatedAt(const std::string& path, std::size_t keep) {
  try {
    readWholeFile(path);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.place(), "byte " + std::to_string(keep));
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
  }
}

TEST(Compressed, GzipTruncatedNamesOffset) {
  const std::string member = gzipMember(sampleText(2000, 4));
  const std::string path = makeTempDir() + "/cut.log.gz";
  const std::size_t keep = member.size() / 2;
  writeFile(path, member.substr(0, keep));
  expectTruncatedAt(path, keep);
}

TEST(Compressed, GzipTrailerMissingIsTruncated) {
  const std::string member = gzipMember(sampleText(50, 5));
  const std::string path = makeTempDir() + "/notrailer.gz";
  writeFile(path, member.substr(0, member.size() - 4));
  const std::string msg = thrownMessage<InputError>([&] { readWholeFile(path); });
  EXPECT_NE(msg.find("truncated"), std::string::npos) << msg;
}

TEST(Compressed, GzipCorruptNamesOffset) {
  std::string member = gzipMember(sampleText(2000, 6));
  for (std::size_t i = member.size() / 3; i < member.size() / 3 + 16; ++i) member[i] ^= 0x5a;
  const std::string path = makeTempDir() + "/bad.gz";
  writeFile(path, member);
  try {
    readWholeFile(path);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.place().rfind("byte ", 0), 0u) << e.what();
    EXPECT_NE(std::string(e.what()).find("corrupt"), std::string::npos) << e.what();
  }
}

TEST(Compressed, GzipTrailingGarbageRejected) {
  const std::string path = makeTempDir() + "/garbage.gz";
  const std::string member = gzipMember("abc\n");
  writeFile(path, member + "junk");
  try {
    readWholeFile(path);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.place(), "byte " + std::to_string(member.size()));
  }
}

TEST(Compressed, NamedGzButPlainIsRejected) {
  const std::string path = makeTempDir() + "/fake.log.gz";
  writeFile(path, "ODOM 0 0 0\n");
  const std::string msg = thrownMessage<InputError>([&] { readWholeFile(path); });
  EXPECT_NE(msg.find("not gzip"), std::string::npos) << msg;
}

TEST(Compressed, Bzip2SingleAndMultiStream) {
  const std::string a = sampleText(700, 7), b = sampleText(20, 8);
  const std::string dir = makeTempDir();
  writeFile(dir + "/one.clf.bz2", bzip2Stream(a));
  EXPECT_EQ(readWholeFile(dir + "/one.clf.bz2"), a);
  writeFile(dir + "/two.clf.bz2", bzip2Stream(a) + bzip2Stream(b));
  EXPECT_EQ(readWholeFile(dir + "/two.clf.bz2"), a + b);
}

TEST(Compressed, Bzip2TruncatedNamesOffset) {
  const std::string stream = bzip2Stream(sampleText(3000, 9));
  const std::string path = makeTempDir() + "/cut.clf.bz2";
  const std::size_t keep = stream.size() * 2 / 3;
  writeFile(path, stream.substr(0, keep));
  expectTruncatedAt(path, keep);
}

TEST(Compressed, Bzip2CorruptIsInputError) {
  std::string stream = bzip2Stream(sampleText(3000, 10));
  for (std::size_t i = stream.size() / 2; i < stream.size() / 2 + 8; ++i) stream[i] ^= 0x33;
  const std::string path = makeTempDir() + "/bad.bz2";
  writeFile(path, stream);
  const std::string msg = thrownMessage<InputError>([&] { readWholeFile(path); });
  EXPECT_NE(msg.find(path + ":byte "), std::string::npos) << msg;
  EXPECT_NE(msg.find("corrupt"), std::string::npos) << msg;
}

TEST(Compressed, EmptyGzIsTruncated) {
  const std::string path = makeTempDir() + "/empty.gz";
  writeFile(path, "");
  EXPECT_THROW(readWholeFile(path), InputError);
}

}  // namespace
}  // namespace pm::io
