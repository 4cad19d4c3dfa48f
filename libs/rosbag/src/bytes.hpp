#pragma once
// A bounded little-endian cursor over bytes: every read checks the length first, so a
// truncated or corrupt file ends in a ByteError naming the offset, never a read past
// the end (fuzz-friendly by construction).

#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

namespace pm::rosbag::detail {

struct ByteError {
  std::size_t offset;  // where the read began, from the start of the buffer
  std::string what;
};

class ByteCursor {
 public:
  explicit ByteCursor(std::string_view bytes, std::size_t base_offset = 0)
      : bytes_(bytes), base_(base_offset) {}

  std::size_t pos() const { return pos_; }
  std::size_t offset() const { return base_ + pos_; }  // in the enclosing file
  std::size_t left() const { return bytes_.size() - pos_; }
  bool atEnd() const { return pos_ == bytes_.size(); }

  void need(std::size_t n, const char* what) const {
    if (n > left()) {
      throw ByteError{offset(), std::string(what) + ": needs " + std::to_string(n) +
                                    " bytes, " + std::to_string(left()) + " left (truncated?)"};
    }
  }
  std::string_view take(std::size_t n, const char* what) {
    need(n, what);
    const std::string_view v = bytes_.substr(pos_, n);
    pos_ += n;
    return v;
  }
  void skip(std::size_t n, const char* what) { take(n, what); }
  void seek(std::size_t pos, const char* what) {
    if (pos > bytes_.size()) {
      throw ByteError{base_ + pos, std::string(what) + ": offset past the end"};
    }
    pos_ = pos;
  }

  template <typename T>
  T get(const char* what) {
    T v;
    std::memcpy(&v, take(sizeof(T), what).data(), sizeof(T));
    return v;  // the host is little-endian (x86-64, arm64), as the formats are
  }
  std::uint8_t u8(const char* w) { return get<std::uint8_t>(w); }
  std::uint16_t u16(const char* w) { return get<std::uint16_t>(w); }
  std::uint32_t u32(const char* w) { return get<std::uint32_t>(w); }
  std::uint64_t u64(const char* w) { return get<std::uint64_t>(w); }

 private:
  std::string_view bytes_;
  std::size_t base_ = 0;
  std::size_t pos_ = 0;
};

static_assert(sizeof(float) == 4 && sizeof(double) == 8);
static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "the readers assume a little-endian host");

// Reads a decompressed chunk (MCAP, ROS 1) with `records`; an error inside it names the
// chunk's data offset in the file and the byte within the uncompressed data.
template <typename Records>
void readChunk(const std::string& plain, std::size_t data_at, Records&& records) {
  ByteCursor inner(plain, 0);
  try {
    records(inner);
  } catch (const ByteError& e) {
    throw ByteError{data_at, "inside the chunk at uncompressed byte " + std::to_string(e.offset) +
                                 ": " + e.what};
  }
}

}  // namespace pm::rosbag::detail
