#include <map>

#include "containers.hpp"
#include "pm/io/error.hpp"

namespace pm::rosbag::detail {
namespace {

// ---- MCAP ------------------------------------------------------------------------------
// Magic, then records (u8 opcode, u64 length, body) up to DataEnd (0x0f); the summary
// after it repeats what the data section holds. 0x03 schema, 0x04 channel, 0x05 message,
// 0x06 chunk (records inside, plain, zstd or lz4).

std::string mcapString(ByteCursor& c, const char* what) {
  const std::uint32_t n = c.u32(what);
  return std::string(c.take(n, what));
}

struct McapReader {
  Sink& sink;
  std::string path;
  std::map<std::uint16_t, std::string> schema_name;
  std::map<std::uint16_t, std::size_t> channel_topic;
  bool data_end = false;

  void records(ByteCursor& c, bool in_chunk) {
    while (!c.atEnd() && !data_end) {
      const std::size_t at = c.offset();
      const std::uint8_t op = c.u8("record opcode");
      const std::uint64_t len = c.u64("record length");
      if (len > c.left()) {
        throw ByteError{at, "record (opcode " + std::to_string(op) + ") of " +
                                std::to_string(len) + " bytes, only " +
                                std::to_string(c.left()) + " left (truncated?)"};
      }
      ByteCursor body(c.take(static_cast<std::size_t>(len), "record"), c.offset() -
                                                                           static_cast<std::size_t>(len));
      if (op == 0x03) {
        const std::uint16_t id = body.u16("schema id");
        schema_name[id] = mcapString(body, "schema name");
      } else if (op == 0x04) {
        const std::uint16_t id = body.u16("channel id");
        const std::uint16_t schema = body.u16("channel schema id");
        const std::string topic = mcapString(body, "channel topic");
        const std::string encoding = mcapString(body, "channel message encoding");
        Encoding enc = Encoding::kCdr;
        if (encoding == "ros1") {
          enc = Encoding::kRos1;
        } else if (encoding != "cdr") {
          throw ByteError{at, "channel " + topic + " has message encoding '" + encoding +
                                  "' (expected cdr or ros1)"};
        }
        const auto s = schema_name.find(schema);
        channel_topic[id] = sink.topic(topic, s == schema_name.end() ? "" : s->second, enc);
      } else if (op == 0x05) {
        const std::uint16_t channel = body.u16("message channel id");
        body.skip(4, "message sequence");
        const std::uint64_t log_time = body.u64("message log time");
        body.skip(8, "message publish time");
        const auto it = channel_topic.find(channel);
        if (it == channel_topic.end()) {
          throw ByteError{at, "message on channel " + std::to_string(channel) +
                                  " before its channel record"};
        }
        sink.message(it->second, static_cast<std::int64_t>(log_time),
                     body.take(body.left(), "message data"));
      } else if (op == 0x06 && !in_chunk) {
        chunk(body, at);
      } else if (op == 0x0f) {
        data_end = true;
      } else if (op == 0x00 || op > 0x0f) {
        throw ByteError{at, "unknown record opcode " + std::to_string(op)};
      }
      // header, footer, indexes, attachments, metadata, statistics: nothing to take
    }
  }

  void chunk(ByteCursor& body, std::size_t at) {
    body.skip(16, "chunk start/end time");
    const std::uint64_t size = body.u64("chunk uncompressed size");
    body.skip(4, "chunk crc");
    const std::string compression = mcapString(body, "chunk compression");
    const std::uint64_t n = body.u64("chunk records length");
    const std::size_t data_at = body.offset();
    const std::string_view data = body.take(static_cast<std::size_t>(n), "chunk records");
    checkChunkSize(size, data.size(), at);
    std::string plain;
    try {
      if (compression.empty()) {
        plain = std::string(data);
      } else if (compression == "zstd") {
        plain = zstdDecompress(data, static_cast<std::size_t>(size));
      } else if (compression == "lz4") {
        plain = lz4FrameDecompress(data, static_cast<std::size_t>(size));
      } else {
        throw io::InputError(path, placeAt(at), "chunk compression '" + compression +
                                                    "' is not one of none, zstd, lz4");
      }
    } catch (const ByteError& e) {
      throw ByteError{data_at + e.offset, e.what};
    }
    readChunk(plain, data_at, [this](ByteCursor& inner) { records(inner, true); });
  }
};

}  // namespace

void readMcap(const std::string& path, BagContents& out, Sink& sink) {
  const std::string bytes = readAll(path);
  if (!startsWith(bytes, kMcapMagic)) {
    throw io::InputError(path, "byte 0", "not an MCAP file (expected its magic '\\x89MCAP0')");
  }
  ByteCursor c(bytes);
  c.skip(kMcapMagic.size(), "magic");
  McapReader r{sink, path, {}, {}, false};
  try {
    r.records(c, false);
    if (!r.data_end) throw ByteError{c.offset(), "file ends before the data-end record (truncated?)"};
  } catch (const ByteError& e) {
    out.error = path + ":" + placeAt(e.offset) + ": " + e.what;
  }
}

}  // namespace pm::rosbag::detail
