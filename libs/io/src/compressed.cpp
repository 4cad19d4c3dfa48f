#include "pm/io/compressed.hpp"

#include <bzlib.h>
#include <zlib.h>

#include <cerrno>
#include <climits>
#include <cstring>
#include <fstream>
#include <sstream>

#include "pm/io/error.hpp"
#include "pm/io/path.hpp"

namespace pm::io {
namespace {

constexpr std::size_t kChunk = 1 << 18;

bool hasGzipMagic(const std::string& b, std::size_t at = 0) {
  return b.size() >= at + 3 && static_cast<unsigned char>(b[at]) == 0x1f &&
         static_cast<unsigned char>(b[at + 1]) == 0x8b && b[at + 2] == 8;  // 8 = deflate
}

bool hasBzip2Magic(const std::string& b, std::size_t at = 0) {
  return b.size() >= at + 4 && b.compare(at, 3, "BZh") == 0 && b[at + 3] >= '1' &&
         b[at + 3] <= '9';  // block size digit
}

bool allZero(const std::string& b, std::size_t from) {
  for (std::size_t i = from; i < b.size(); ++i) {
    if (b[i] != '\0') return false;
  }
  return true;
}

std::string byteAt(std::size_t offset) { return "byte " + std::to_string(offset); }

// gzip members are concatenated (as `cat a.gz b.gz` makes and gzip -d accepts); zero padding
// after the last member is tolerated like gzip does.
std::string gunzip(const std::string& in, const std::string& name) {
  std::string out;
  std::size_t pos = 0;
  std::string buf(kChunk, '\0');
  while (pos < in.size()) {
    if (!hasGzipMagic(in, pos)) {
      if (pos > 0 && allZero(in, pos)) break;
      throw InputError(name, byteAt(pos),
                       pos == 0 ? "not a gzip stream (expected magic bytes 1f 8b)"
                                : "trailing garbage after gzip member (expected another "
                                  "member starting with 1f 8b, or end of file)");
    }
    const std::size_t member_start = pos;
    z_stream zs{};
    if (inflateInit2(&zs, 15 + 16) != Z_OK) {
      throw InputError(name, "", "zlib initialisation failed");
    }
    int rc = Z_OK;
    while (rc != Z_STREAM_END) {
      if (pos >= in.size()) {
        inflateEnd(&zs);
        throw InputError(name, byteAt(pos),
                         "truncated gzip stream: the file ends inside the member that "
                         "starts at byte " + std::to_string(member_start) +
                             " (expected more compressed data and the 8-byte trailer)");
      }
      const std::size_t avail = std::min<std::size_t>(in.size() - pos, UINT_MAX);
      zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(in.data() + pos));
      zs.avail_in = static_cast<uInt>(avail);
      do {
        zs.next_out = reinterpret_cast<Bytef*>(buf.data());
        zs.avail_out = static_cast<uInt>(buf.size());
        rc = inflate(&zs, Z_NO_FLUSH);
        if (rc == Z_DATA_ERROR || rc == Z_NEED_DICT || rc == Z_MEM_ERROR ||
            rc == Z_STREAM_ERROR) {
          const std::size_t at = pos + (avail - zs.avail_in);
          const std::string why = zs.msg ? zs.msg : "invalid data";
          inflateEnd(&zs);
          throw InputError(name, byteAt(at), "corrupt gzip data: " + why);
        }
        out.append(buf.data(), buf.size() - zs.avail_out);
      } while (rc != Z_STREAM_END && zs.avail_out == 0);
      if (rc != Z_STREAM_END && zs.avail_in != 0 && zs.avail_out != 0) {
        // inflate made no progress with input left: cannot happen with valid data
        inflateEnd(&zs);
        throw InputError(name, byteAt(pos + (avail - zs.avail_in)), "corrupt gzip data");
      }
      pos += avail - zs.avail_in;
    }
    inflateEnd(&zs);
  }
  return out;
}

// bzip2 files may hold several streams back to back (pbzip2, `cat a.bz2 b.bz2`).
std::string bunzip2(const std::string& in, const std::string& name) {
  std::string out;
  std::size_t pos = 0;
  std::string buf(kChunk, '\0');
  while (pos < in.size()) {
    if (!hasBzip2Magic(in, pos)) {
      if (pos > 0 && allZero(in, pos)) break;
      throw InputError(name, byteAt(pos),
                       pos == 0 ? "not a bzip2 stream (expected magic bytes 'BZh')"
                                : "trailing garbage after bzip2 stream (expected another "
                                  "stream starting with 'BZh', or end of file)");
    }
    const std::size_t stream_start = pos;
    bz_stream bz{};
    if (BZ2_bzDecompressInit(&bz, 0, 0) != BZ_OK) {
      throw InputError(name, "", "libbz2 initialisation failed");
    }
    int rc = BZ_OK;
    while (rc != BZ_STREAM_END) {
      if (pos >= in.size()) {
        BZ2_bzDecompressEnd(&bz);
        throw InputError(name, byteAt(pos),
                         "truncated bzip2 stream: the file ends inside the stream that "
                         "starts at byte " + std::to_string(stream_start) +
                             " (expected more compressed data and the end-of-stream marker)");
      }
      const std::size_t avail = std::min<std::size_t>(in.size() - pos, UINT_MAX);
      bz.next_in = const_cast<char*>(in.data() + pos);
      bz.avail_in = static_cast<unsigned>(avail);
      do {
        bz.next_out = buf.data();
        bz.avail_out = static_cast<unsigned>(buf.size());
        rc = BZ2_bzDecompress(&bz);
        if (rc != BZ_OK && rc != BZ_STREAM_END) {
          const std::size_t at = pos + (avail - bz.avail_in);
          BZ2_bzDecompressEnd(&bz);
          const char* why = rc == BZ_DATA_ERROR_MAGIC ? "bad stream header"
                            : rc == BZ_DATA_ERROR     ? "data integrity error (CRC or block)"
                            : rc == BZ_MEM_ERROR      ? "out of memory"
                                                      : "decompression error";
          throw InputError(name, byteAt(at), std::string("corrupt bzip2 data: ") + why);
        }
        out.append(buf.data(), buf.size() - bz.avail_out);
      } while (rc != BZ_STREAM_END && bz.avail_out == 0);
      pos += avail - bz.avail_in;
    }
    BZ2_bzDecompressEnd(&bz);
  }
  return out;
}

std::string readRaw(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", std::string("cannot open file: ") + std::strerror(errno));
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw InputError(path, "", "read error");
  return ss.str();
}

}  // namespace

Compression detectCompression(const std::string& path, const std::string& head) {
  if (hasGzipMagic(head)) return Compression::kGzip;
  if (hasBzip2Magic(head)) return Compression::kBzip2;
  if (endsWith(path, ".gz")) {
    throw InputError(path, "byte 0", "file named .gz is not gzip (expected magic bytes 1f 8b)");
  }
  if (endsWith(path, ".bz2")) {
    throw InputError(path, "byte 0", "file named .bz2 is not bzip2 (expected magic 'BZh')");
  }
  return Compression::kNone;
}

std::string decompress(const std::string& bytes, const std::string& name) {
  switch (detectCompression(name, bytes)) {
    case Compression::kGzip:
      return gunzip(bytes, name);
    case Compression::kBzip2:
      return bunzip2(bytes, name);
    case Compression::kNone:
      break;
  }
  return bytes;
}

std::string readWholeFile(const std::string& path) { return decompress(readRaw(path), path); }

}  // namespace pm::io
