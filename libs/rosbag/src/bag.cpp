#include "pm/rosbag/bag.hpp"

#include <bzlib.h>
#include <lz4frame.h>
#include <sqlite3.h>
#include <zstd.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>

#include "bytes.hpp"
#include "pm/io/error.hpp"

namespace pm::rosbag {
namespace {

namespace fs = std::filesystem;
using detail::ByteCursor;
using detail::ByteError;

const std::string kRos1Magic = "#ROSBAG V2.0\n";
const std::string kSqliteMagic = std::string("SQLite format 3\0", 16);
const std::string kMcapMagic = "\x89MCAP0\r\n";

std::string readHead(const std::string& path, std::size_t n) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw io::InputError(path, "", "cannot open the file");
  std::string head(n, '\0');
  in.read(head.data(), static_cast<std::streamsize>(n));
  head.resize(static_cast<std::size_t>(in.gcount()));
  return head;
}

std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw io::InputError(path, "", "cannot open the file");
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

bool startsWith(const std::string& s, const std::string& p) {
  return s.size() >= p.size() && s.compare(0, p.size(), p) == 0;
}

// Collects topics and messages for every container reader alike.
class Sink {
 public:
  Sink(BagContents& out, const std::vector<std::string>& wanted) : out_(out), wanted_(wanted) {}

  // Index of the topic, adding it on first sight. A topic seen again with another type
  // (two publishers disagreeing) keeps its first type; the decoder then rejects bad data.
  std::size_t topic(const std::string& name, const std::string& type, Encoding enc) {
    for (std::size_t i = 0; i < out_.topics.size(); ++i) {
      if (out_.topics[i].name == name) return i;
    }
    out_.topics.push_back(BagTopic{name, ros2TypeName(type), enc, 0});
    keep_.push_back(std::find(wanted_.begin(), wanted_.end(), name) != wanted_.end());
    return out_.topics.size() - 1;
  }
  void message(std::size_t topic, std::int64_t t_ns, std::string_view data) {
    ++out_.topics[topic].count;
    if (keep_[topic]) {
      out_.messages.push_back(BagMessage{topic, t_ns, std::string(data), index_});
    }
    ++index_;
  }

 private:
  BagContents& out_;
  const std::vector<std::string>& wanted_;
  std::vector<bool> keep_;
  std::size_t index_ = 0;
};

std::string placeAt(std::size_t offset) { return "byte " + std::to_string(offset); }

// ---- decompression (Debian's libbz2, liblz4, libzstd) ------------------------------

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
        ByteCursor inner(plain, 0);
        try {
          records(inner, true);
        } catch (const ByteError& e) {
          throw ByteError{data_at, "inside the chunk at uncompressed byte " +
                                       std::to_string(e.offset) + ": " + e.what};
        }
      } else if (op == 0x03 || op == 0x04 || op == 0x06) {
        // bag header, index data, chunk info: the file is read in order, no index needed
      } else {
        throw ByteError{at, "unknown record op " + std::to_string(op)};
      }
    }
  }
  std::string sink_path;
};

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
    ByteCursor inner(plain, 0);
    try {
      records(inner, true);
    } catch (const ByteError& e) {
      throw ByteError{data_at, "inside the chunk at uncompressed byte " +
                                   std::to_string(e.offset) + ": " + e.what};
    }
  }
};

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

// ---- ROS 2 sqlite3 (.db3) ---------------------------------------------------------------

// The page size and page count the sqlite header (big-endian, bytes 16 and 28) gives.
std::pair<std::uint64_t, std::uint64_t> sqlitePages(const std::string& head) {
  if (head.size() < 32) return {0, 0};
  const auto be = [&](std::size_t at, std::size_t n) {
    std::uint64_t v = 0;
    for (std::size_t i = 0; i < n; ++i) v = (v << 8) | static_cast<unsigned char>(head[at + i]);
    return v;
  };
  const std::uint64_t page = be(16, 2) == 1 ? 65536 : be(16, 2);
  return {page, be(28, 4)};
}

void readSqlite(const std::string& path, BagContents& out, Sink& sink) {
  sqlite3* db = nullptr;
  int rc = SQLITE_OK;
  // A file shorter than its header says (a recording cut off) makes sqlite refuse even
  // the schema. Such a file is read into memory with the page count set to the pages
  // there are, so the rows on those pages can be read and the loop stops where they end.
  const auto [page, pages] = sqlitePages(readHead(path, 32));
  const std::uint64_t size = fs::file_size(path);
  std::string note;
  if (page >= 512 && pages > 0 && size < page * pages) {
    std::string image = readAll(path);
    const std::uint64_t have = image.size() / page;
    note = "the file holds " + std::to_string(have) + " of its " + std::to_string(pages) +
           " pages (truncated?)";
    for (int i = 0; i < 4; ++i) image[28 + i] = static_cast<char>((have >> (8 * (3 - i))) & 0xff);
    rc = sqlite3_open_v2(":memory:", &db, SQLITE_OPEN_READWRITE, nullptr);
    if (rc == SQLITE_OK) {
      const std::size_t n = static_cast<std::size_t>(have * page);
      auto* buf = static_cast<unsigned char*>(sqlite3_malloc64(n));
      if (!buf) throw io::InputError(path, "", "out of memory for the damaged database");
      std::memcpy(buf, image.data(), n);
      rc = sqlite3_deserialize(db, "main", buf, static_cast<sqlite3_int64>(n),
                               static_cast<sqlite3_int64>(n),
                               SQLITE_DESERIALIZE_FREEONCLOSE | SQLITE_DESERIALIZE_RESIZEABLE);
    }
  } else {
    // immutable: no lock, no journal files beside the bag (it may be on a read-only disk)
    const std::string uri = "file:" + path + "?immutable=1";
    rc = sqlite3_open_v2(uri.c_str(), &db, SQLITE_OPEN_READONLY | SQLITE_OPEN_URI, nullptr);
  }
  std::unique_ptr<sqlite3, decltype(&sqlite3_close)> guard(db, sqlite3_close);
  if (rc != SQLITE_OK) {
    throw io::InputError(path, "", std::string("sqlite cannot open it: ") + sqlite3_errstr(rc));
  }
  const auto prepare = [&](const char* sql) {
    sqlite3_stmt* st = nullptr;
    if (sqlite3_prepare_v2(db, sql, -1, &st, nullptr) != SQLITE_OK) {
      throw io::InputError(path, "", std::string("not a ROS 2 bag database (") +
                                         sqlite3_errmsg(db) + ")");
    }
    return std::unique_ptr<sqlite3_stmt, decltype(&sqlite3_finalize)>(st, sqlite3_finalize);
  };
  std::map<std::int64_t, std::size_t> topic_of;
  {
    auto st = prepare("SELECT id, name, type, serialization_format FROM topics ORDER BY id");
    int s;
    while ((s = sqlite3_step(st.get())) == SQLITE_ROW) {
      const auto text = [&](int col) {
        const unsigned char* t = sqlite3_column_text(st.get(), col);
        return t ? std::string(reinterpret_cast<const char*>(t)) : std::string();
      };
      const std::string fmt = text(3);
      if (fmt != "cdr" && fmt != "ros1") {
        throw io::InputError(path, "topic " + text(1),
                             "serialization format '" + fmt + "' (expected cdr or ros1)");
      }
      topic_of[sqlite3_column_int64(st.get(), 0)] =
          sink.topic(text(1), text(2), fmt == "ros1" ? Encoding::kRos1 : Encoding::kCdr);
    }
    if (s != SQLITE_DONE) {
      throw io::InputError(path, "topics table", std::string("sqlite: ") + sqlite3_errmsg(db));
    }
  }
  // id order = recording order, and it streams: a damaged page stops the loop with what
  // came before kept
  auto st = prepare("SELECT id, topic_id, timestamp, data FROM messages ORDER BY id");
  int s;
  while ((s = sqlite3_step(st.get())) == SQLITE_ROW) {
    const auto it = topic_of.find(sqlite3_column_int64(st.get(), 1));
    if (it == topic_of.end()) {
      out.error = path + ":message id " + std::to_string(sqlite3_column_int64(st.get(), 0)) +
                  ": topic id " + std::to_string(sqlite3_column_int64(st.get(), 1)) +
                  " is not in the topics table";
      return;
    }
    const void* blob = sqlite3_column_blob(st.get(), 3);
    const int n = sqlite3_column_bytes(st.get(), 3);
    sink.message(it->second, sqlite3_column_int64(st.get(), 2),
                 std::string_view(static_cast<const char*>(blob), blob ? static_cast<std::size_t>(n) : 0));
  }
  if (s != SQLITE_DONE) {
    out.error = path + ":messages table: sqlite: " + sqlite3_errmsg(db) +
                (note.empty() ? " (truncated?)" : "; " + note);
  } else if (!note.empty()) {
    out.error = path + ": " + note;
  }
}

// ---- ROS 2 bag folder ------------------------------------------------------------------

// The storage files of a bag folder: metadata.yaml's relative_file_paths (a block list),
// else every .db3/.mcap file in the folder, sorted by name.
std::vector<std::string> folderFiles(const std::string& dir) {
  const std::string meta_path = (fs::path(dir) / "metadata.yaml").string();
  std::ifstream meta(meta_path);
  std::vector<std::string> files;
  std::string line;
  bool in_list = false;
  std::size_t list_indent = 0;
  while (std::getline(meta, line)) {
    const std::size_t ind = line.find_first_not_of(' ');
    if (ind == std::string::npos) continue;
    const std::string body = line.substr(ind);
    if (startsWith(body, "relative_file_paths:")) {
      in_list = true;
      list_indent = ind;
      continue;
    }
    if (in_list) {
      if (startsWith(body, "- ") && ind >= list_indent) {
        std::string name = body.substr(2);
        if (name.size() >= 2 && (name.front() == '\'' || name.front() == '"')) {
          name = name.substr(1, name.size() - 2);
        }
        files.push_back((fs::path(dir) / name).string());
      } else {
        in_list = false;
      }
    }
    // STORAGE compression lives in the MCAP chunks; FILE and MESSAGE compress around
    // the storage and are not read
    if (startsWith(body, "compression_mode:") &&
        (body.find("FILE") != std::string::npos || body.find("MESSAGE") != std::string::npos)) {
      throw io::InputError(meta_path, "compression_mode",
                           "file- or message-compressed ROS 2 bags are not read: decompress "
                           "it first (ros2 bag decompress)");
    }
  }
  if (files.empty()) {
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir, ec)) {
      const std::string ext = e.path().extension().string();
      if (ext == ".db3" || ext == ".mcap") files.push_back(e.path().string());
    }
    std::sort(files.begin(), files.end());
  }
  if (files.empty()) {
    throw io::InputError(meta_path, "", "the bag folder names no .db3 or .mcap file");
  }
  return files;
}

BagFormat detectFile(const std::string& path) {
  const std::string head = readHead(path, 16);
  if (startsWith(head, kRos1Magic)) return BagFormat::kRos1;
  if (startsWith(head, kSqliteMagic)) return BagFormat::kSqlite3;
  if (startsWith(head, kMcapMagic)) return BagFormat::kMcap;
  if (startsWith(head, "#ROSBAG V")) {
    throw io::InputError(path, "byte 0", "ROS 1 bag version '" + head.substr(0, 12) +
                                             "' is not read (only V2.0)");
  }
  throw io::InputError(path, "byte 0",
                       "not a ROS bag (no ROS 1 '#ROSBAG V2.0', sqlite3 or MCAP magic)");
}

void readFile(const std::string& path, BagFormat f, BagContents& out, Sink& sink) {
  if (f == BagFormat::kRos1) readRos1(path, out, sink);
  if (f == BagFormat::kSqlite3) readSqlite(path, out, sink);
  if (f == BagFormat::kMcap) readMcap(path, out, sink);
}

}  // namespace

std::string toString(BagFormat f) {
  switch (f) {
    case BagFormat::kRos1: return "ROS 1 bag";
    case BagFormat::kSqlite3: return "ROS 2 bag (sqlite3)";
    case BagFormat::kMcap: return "ROS 2 bag (MCAP)";
    case BagFormat::kRos2Folder: return "ROS 2 bag folder";
  }
  return "?";
}

std::string ros2TypeName(const std::string& type) {
  const std::size_t slash = type.find('/');
  if (slash == std::string::npos || type.find("/msg/") != std::string::npos) return type;
  return type.substr(0, slash) + "/msg/" + type.substr(slash + 1);
}

BagFormat detectBagFormat(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    if (!fs::exists(fs::path(path) / "metadata.yaml", ec)) {
      throw io::InputError(path, "", "a folder without metadata.yaml is not a ROS 2 bag");
    }
    return BagFormat::kRos2Folder;
  }
  return detectFile(path);
}

bool looksLikeBag(const std::string& path) {
  try {
    detectBagFormat(path);
    return true;
  } catch (const io::InputError&) {
    return false;
  }
}

BagContents readBag(const std::string& path, const std::vector<std::string>& wanted) {
  BagContents out;
  out.path = path;
  out.format = detectBagFormat(path);
  Sink sink(out, wanted);
  if (out.format != BagFormat::kRos2Folder) {
    readFile(path, out.format, out, sink);
    return out;
  }
  for (const std::string& f : folderFiles(path)) {
    readFile(f, detectFile(f), out, sink);
    if (!out.error.empty()) break;  // a damaged split file ends the bag there
  }
  return out;
}

std::vector<BagTopic> listTopics(const std::string& path) { return readBag(path, {}).topics; }

}  // namespace pm::rosbag
