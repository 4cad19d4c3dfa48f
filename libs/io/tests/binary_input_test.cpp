// A binary file handed to a text reader (an image given as --config, a PNG renamed .clf
// or .tum): the error names the file and line and shows the bytes it quotes as \xNN,
// never raw, for every text reader of pm::io (INI, TUM; CARMEN: libs/carmen/tests).
#include <gtest/gtest.h>

#include <cctype>

#include "pm/io/error.hpp"
#include "pm/io/ini.hpp"
#include "pm/io/tum.hpp"
#include "pm_test_util.hpp"

namespace pm::io {
namespace {

// The first bytes of a PNG file.
const std::string kPng("\x89PNG\r\n\x1a\n\0\0\0\rIHDR\0\0\x02\x80\0\0\x01\xe0\x08\x02", 26);

void expectPrintable(const std::string& what) {
  for (const char c : what) {
    EXPECT_TRUE(std::isprint(static_cast<unsigned char>(c))) << what;
  }
}

TEST(BinaryInput, EveryTextReaderQuotesBytesAsEscapes) {
  const std::string dir = test::makeTempDir("io_binary");
  test::writeFile(dir + "/intel.png", kPng);
  const std::string ini =
      test::thrownMessage<ConfigError>([&] { IniDocument::load(dir + "/intel.png"); });
  EXPECT_EQ(ini, dir + "/intel.png:1: expected 'key = value' or '[section]', got '\\x89PNG'");
  test::writeFile(dir + "/image.tum", "1.0 " + kPng.substr(0, 4) + " 0 0 0 0 0 1\n");
  const std::string tum = test::thrownMessage<InputError>([&] { readTum(dir + "/image.tum"); });
  EXPECT_NE(tum.find("'\\x89PNG'"), std::string::npos) << tum;
  expectPrintable(tum);
}

}  // namespace
}  // namespace pm::io
