// Compressed test inputs made with the libraries' own encoders (compressed_test.cpp,
// stream_test.cpp, the CARMEN stream test): one gzip member, one bzip2 stream, and CARMEN-like
// text to put in them.
#pragma once

#include <bzlib.h>
#include <gtest/gtest.h>
#include <zlib.h>

#include <random>
#include <string>

namespace pm::io::compress_test {

// One gzip member made with zlib's own deflate (gzip wrapper: windowBits 15 + 16).
inline std::string gzipMember(const std::string& data) {
  z_stream zs{};
  EXPECT_EQ(deflateInit2(&zs, 6, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY), Z_OK);
  std::string out(deflateBound(&zs, data.size()) + 64, '\0');
  zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
  zs.avail_in = static_cast<uInt>(data.size());
  zs.next_out = reinterpret_cast<Bytef*>(out.data());
  zs.avail_out = static_cast<uInt>(out.size());
  EXPECT_EQ(deflate(&zs, Z_FINISH), Z_STREAM_END);
  out.resize(zs.total_out);
  deflateEnd(&zs);
  return out;
}

inline std::string bzip2Stream(const std::string& data, int block_100k = 9) {
  std::string out(data.size() + data.size() / 100 + 1024, '\0');
  unsigned len = static_cast<unsigned>(out.size());
  EXPECT_EQ(BZ2_bzBuffToBuffCompress(out.data(), &len, const_cast<char*>(data.data()),
                                     static_cast<unsigned>(data.size()), block_100k, 0, 0),
            BZ_OK);
  out.resize(len);
  return out;
}

// CARMEN-like text, more than one 256 KB piece.
inline std::string sampleLog(std::size_t lines, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 40.0);
  std::string s = "# sample\nPARAM robot_front_laser_max 50 nohost 0\r\n";
  for (std::size_t i = 0; i < lines; ++i) {
    s += "FLASER 4";
    for (int b = 0; b < 4; ++b) s += " " + std::to_string(u(rng));
    s += " 1 2 0.1 1 2 0.1 " + std::to_string(100.0 + i) + " host " + std::to_string(100.0 + i);
    s += i % 7 ? "\n" : "\r\n";
    if (i % 50 == 0) s += "ODOM 1 2 0.5 0 0 0 " + std::to_string(100.5 + i) + " h " + std::to_string(100.5 + i) + "\n";
  }
  return s;
}

}  // namespace pm::io::compress_test
