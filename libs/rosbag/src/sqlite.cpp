#include <sqlite3.h>

#include <cstring>
#include <filesystem>
#include <map>
#include <memory>

#include "containers.hpp"
#include "pm/io/error.hpp"

namespace pm::rosbag::detail {
namespace {

namespace fs = std::filesystem;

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

}  // namespace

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

}  // namespace pm::rosbag::detail
