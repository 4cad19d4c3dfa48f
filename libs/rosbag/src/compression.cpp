#include <bzlib.h>
#include <lz4frame.h>
#include <zstd.h>

#include <memory>

#include "containers.hpp"

namespace pm::rosbag::detail {

std::string bz2Decompress(std::string_view in, std::size_t size) {
  std::string out(size, '\0');
  unsigned int len = static_cast<unsigned int>(size);
  const int rc = BZ2_bzBuffToBuffDecompress(out.data(), &len, const_cast<char*>(in.data()),
                                            static_cast<unsigned int>(in.size()), 0, 0);
  if (rc != BZ_OK || len != size) {
    throw ByteError{0, "bz2 chunk does not decompress to its " + std::to_string(size) +
                           " bytes (bzip2 error " + std::to_string(rc) + ")"};
  }
  return out;
}

std::string lz4FrameDecompress(std::string_view in, std::size_t size) {
  LZ4F_dctx* ctx = nullptr;
  if (LZ4F_isError(LZ4F_createDecompressionContext(&ctx, LZ4F_VERSION))) {
    throw ByteError{0, "cannot create an lz4 decompression context"};
  }
  std::unique_ptr<LZ4F_dctx, decltype(&LZ4F_freeDecompressionContext)> guard(
      ctx, LZ4F_freeDecompressionContext);
  std::string out(size, '\0');
  std::size_t in_pos = 0, out_pos = 0;
  while (in_pos < in.size()) {
    std::size_t out_n = out.size() - out_pos, in_n = in.size() - in_pos;
    const std::size_t rc =
        LZ4F_decompress(ctx, out.data() + out_pos, &out_n, in.data() + in_pos, &in_n, nullptr);
    if (LZ4F_isError(rc)) {
      throw ByteError{in_pos, std::string("lz4 chunk: ") + LZ4F_getErrorName(rc)};
    }
    in_pos += in_n;
    out_pos += out_n;
    if (rc == 0) break;  // end of frame
    if (in_n == 0 && out_n == 0) throw ByteError{in_pos, "lz4 chunk: no progress"};
  }
  if (out_pos != size) {
    throw ByteError{0, "lz4 chunk decompresses to " + std::to_string(out_pos) +
                           " bytes, its header says " + std::to_string(size)};
  }
  return out;
}

std::string zstdDecompress(std::string_view in, std::size_t size) {
  std::string out(size, '\0');
  const std::size_t rc = ZSTD_decompress(out.data(), size, in.data(), in.size());
  if (ZSTD_isError(rc) || rc != size) {
    throw ByteError{0, std::string("zstd chunk: ") +
                           (ZSTD_isError(rc) ? ZSTD_getErrorName(rc) : "wrong size")};
  }
  return out;
}

// Chunks claim their uncompressed size; a damaged size field must not allocate
// gigabytes. Recorders write chunks of a few MB and sensor data compresses far less than
// 4096:1, so a larger claim is damage.
void checkChunkSize(std::uint64_t size, std::size_t compressed, std::size_t at) {
  if (size > (1ull << 30) || size > 4096ull * compressed + (1u << 20)) {
    throw ByteError{at, "chunk claims " + std::to_string(size) + " uncompressed bytes from " +
                            std::to_string(compressed) + " (damaged size field?)"};
  }
}

}  // namespace pm::rosbag::detail
