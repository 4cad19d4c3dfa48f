// The streamed text: TextStream hands out, piece by piece, exactly the text readWholeFile
// returns (plain, multi-member gzip, multi-stream bzip2, each larger than one piece), and a
// broken stream gives readWholeFile's error after the text before it. The CARMEN stream
// on top of it: libs/carmen/tests/carmen_stream_test.cpp.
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

using compress_test::bzip2Stream;
using compress_test::gzipMember;
using compress_test::sampleLog;

std::string streamAll(TextStream& s, std::size_t* pieces) {
  std::string out;
  *pieces = 0;
  while (s.next(out)) ++*pieces;
  EXPECT_EQ(s.bytesConsumed(), s.bytesTotal());
  return out;
}

TEST(TextStream, HandsOutWhatReadWholeFileReadsInPieces) {
  const std::string dir = test::makeTempDir("io_stream");
  const std::string a = sampleLog(9000, 1), b = sampleLog(3000, 2);  // a: 3 pieces
  test::writeFile(dir + "/plain.clf", a);
  test::writeFile(dir + "/two.clf.gz", gzipMember(a) + gzipMember(b));
  test::writeFile(dir + "/two.clf.bz2", bzip2Stream(a) + bzip2Stream(b));
  test::writeFile(dir + "/padded.clf.gz", gzipMember(a) + std::string(100, '\0'));
  for (const char* name : {"plain.clf", "two.clf.gz", "two.clf.bz2", "padded.clf.gz"}) {
    const std::string path = dir + "/" + name;
    TextStream s(path);
    std::size_t pieces = 0;
    EXPECT_EQ(streamAll(s, &pieces), readWholeFile(path)) << name;
    EXPECT_GT(pieces, 2u) << name << ": handed out in pieces, not whole";
  }
}

TEST(TextStream, ABrokenStreamIsReadWholeFilesErrorAfterTheTextBeforeIt) {
  const std::string dir = test::makeTempDir("io_stream");
  const std::string gz = gzipMember(sampleLog(6000, 3));
  test::writeFile(dir + "/cut.clf.gz", gz.substr(0, gz.size() / 2));
  // 100 KB blocks: bzip2 hands out a block once its CRC checked, so the damage must be
  // past the first block for text to come out before it.
  const std::string bz = bzip2Stream(sampleLog(6000, 4), 1);
  std::string bad = bz;
  bad[bad.size() / 2] = static_cast<char>(bad[bad.size() / 2] ^ 0x55);
  test::writeFile(dir + "/bad.clf.bz2", bad);
  for (const char* name : {"cut.clf.gz", "bad.clf.bz2"}) {
    const std::string path = dir + "/" + name;
    const std::string whole = test::thrownMessage<InputError>([&] { readWholeFile(path); });
    TextStream s(path);
    std::string text;
    const std::string streamed = test::thrownMessage<InputError>([&] {
      while (s.next(text)) {
      }
    });
    EXPECT_EQ(streamed, whole) << name;
    EXPECT_FALSE(text.empty()) << name << ": the text before the damage came out first";
  }
}

}  // namespace
}  // namespace pm::io
