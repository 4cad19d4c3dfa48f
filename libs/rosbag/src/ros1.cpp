#include <map>

#include "containers.hpp"
#include "pm/io/error.hpp"

namespace pm::rosbag::detail {
namespace {

// ---- ROS 1 bag v2.0 ------------------------------------------------------------------
// Record = u32 header length, header (fields: u32 length, "name=value"), u32 data length,
// data. op 0x03 bag header, 0x05 chunk (records inside), 0x07 connection, 0x02 message,
// 0x04 index data and 0x06 chunk info (skipped: the file is read in order).

using Fields = std::map<std::string, std::string_view>;

Fields readFields(std::string_view header, std::size_t base) {
  Fields f;
  ByteCursor c(header, base);
  while (!c.atEnd()) {
    const std::size_t at = c.offset();
    const std::uint32_t len = c.u32("header field length");
    const std::string_view field = c.take(len, "header field");
    const std::size_t eq = field.find('=');
    if (eq == std::string_view::npos) throw ByteError{at, "header field without '='"};
    f[std::string(field.substr(0, eq))] = field.substr(eq + 1);
  }
  return f;
}

template <typename T>
T fieldValue(const Fields& f, const char* name, std::size_t at) {
  const auto it = f.find(name);
  if (it == f.end() || it->second.size() != sizeof(T)) {
    throw ByteError{at, std::string("record header lacks a ") + std::to_string(sizeof(T)) +
                            "-byte '" + name + "' field"};
  }
  T v;
  std::memcpy(&v, it->second.data(), sizeof(T));
  return v;
}

std::string fieldText(const Fields& f, const char* name, std::size_t at) {
  const auto it = f.find(name);
  if (it == f.end()) throw ByteError{at, std::string("record header lacks '") + name + "'"};
  return std::string(it->second);
}

struct Ros1Reader {
  Sink& sink;
  std::map<std::uint32_t, std::size_t> conn_topic;

  // Reads records until the cursor ends; in_chunk only changes what is allowed.
  void records(ByteCursor& c, bool in_chunk) {
    while (!c.atEnd()) {
      const std::size_t at = c.offset();
      const std::uint32_t hlen = c.u32("record header length");
      const std::size_t header_at = c.offset();
      const std::string_view header = c.take(hlen, "record header");
      const std::uint32_t dlen = c.u32("record data length");
      const std::size_t data_at = c.offset();
      const std::string_view data = c.take(dlen, "record data");
      const Fields f = readFields(header, header_at);
      const std::uint8_t op = fieldValue<std::uint8_t>(f, "op", at);
      if (op == 0x07) {
        const std::uint32_t conn = fieldValue<std::uint32_t>(f, "conn", at);
        const Fields d = readFields(data, data_at);
        const std::string topic = fieldText(f, "topic", at);
        conn_topic[conn] = sink.topic(topic, fieldText(d, "type", data_at), Encoding::kRos1);
      } else if (op == 0x02) {
        const std::uint32_t conn = fieldValue<std::uint32_t>(f, "conn", at);
        const std::uint64_t time = fieldValue<std::uint64_t>(f, "time", at);
        const auto it = conn_topic.find(conn);
        if (it == conn_topic.end()) {
          throw ByteError{at, "message on connection " + std::to_string(conn) +
                                  " before its connection record"};
        }
        const std::int64_t sec = static_cast<std::int64_t>(time & 0xffffffffu);
        const std::int64_t nsec = static_cast<std::int64_t>(time >> 32);
        sink.message(it->second, sec * 1000000000 + nsec, data);
      } else if (op == 0x05 && !in_chunk) {
        const std::string compression = fieldText(f, "compression", at);
        const std::uint32_t size = fieldValue<std::uint32_t>(f, "size", at);
        checkChunkSize(size, data.size(), at);
        std::string plain;
        try {
          if (compression == "none") {
            plain = std::string(data);
          } else if (compression == "bz2") {
            plain = bz2Decompress(data, size);
          } else if (compression == "lz4") {
            plain = lz4FrameDecompress(data, size);
          } else {
            throw io::InputError(sink_path, placeAt(at),
                                 "chunk compression '" + compression +
                                     "' is not one of none, bz2, lz4");
          }
        } catch (const ByteError& e) {
          throw ByteError{data_at + e.offset, e.what};
        }
        readChunk(plain, data_at, [this](ByteCursor& inner) { records(inner, true); });
      } else if (op == 0x03 || op == 0x04 || op == 0x06) {
        // bag header, index data, chunk info: the file is read in order, no index needed
      } else {
        throw ByteError{at, "unknown record op " + std::to_string(op)};
      }
    }
  }
  std::string sink_path;
};

}  // namespace

void readRos1(const std::string& path, BagContents& out, Sink& sink) {
  const std::string bytes = readAll(path);
  if (!startsWith(bytes, kRos1Magic)) {
    throw io::InputError(path, "byte 0", "not a ROS 1 bag v2.0 (expected '#ROSBAG V2.0')");
  }
  ByteCursor c(bytes);
  c.skip(kRos1Magic.size(), "magic");
  Ros1Reader r{sink, {}, path};
  try {
    r.records(c, false);
  } catch (const ByteError& e) {
    out.error = path + ":" + placeAt(e.offset) + ": " + e.what;
  }
}

}  // namespace pm::rosbag::detail
