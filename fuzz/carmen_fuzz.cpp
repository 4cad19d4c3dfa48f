// CARMEN reader: parse, then everything a consumer does with the result (describe, time
// order, pairing a log with itself); and the streamed reader (CarmenStream, what
// pm-localize reads a log with) on the same bytes must give the same records, params and
// error as the whole-text parse, or the same InputError as readCarmenLog.
#include <cstdlib>

#include "fuzz_util.hpp"
#include "pm/carmen/carmen.hpp"
#include "pm/io/error.hpp"

namespace {

void check(bool ok) {
  if (!ok) std::abort();  // the two readers disagree
}

void sameAsStream(const std::string& text, const pm::carmen::CarmenLog& whole,
                  const pm::carmen::CarmenReadOptions& opts) {
  // Bytes that begin like gzip / bzip2 are decompressed by the stream, not by the parse.
  if (pm::io::detectCompression("fuzz.clf", text) != pm::io::Compression::kNone) return;
  pm::carmen::CarmenStream stream(pm::io::TextStream(text, "fuzz.clf"), "fuzz.clf", opts);
  pm::carmen::CarmenItem item;
  std::size_t odom = 0, laser = 0, records = 0;
  try {
    while (stream.next(item)) {
      check(records < whole.records.size() && whole.records[records].type == item.type);
      if (item.type == pm::carmen::CarmenRecord::Type::kOdom) {
        const pm::carmen::CarmenOdom& o = whole.odometry.at(odom++);
        check(o.line == item.odom.line && o.logger_ts == item.odom.logger_ts);
      } else {
        const pm::carmen::CarmenLaser& l = whole.lasers.at(laser++);
        check(l.line == item.laser.line && l.ranges == item.laser.ranges &&
              l.logger_ts == item.laser.logger_ts && l.range_max_m == item.laser.range_max_m);
      }
      ++records;
    }
  } catch (const pm::io::InputError&) {
    check(whole.records.empty());  // readCarmenLog's "no record" error, and only then
    return;
  }
  check(records == whole.records.size() && stream.info().error == whole.error &&
        stream.info().params == whole.params && stream.info().lines_read == whole.lines_read);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = pm::fuzz::asString(data, size);
  for (const bool stop : {true, false}) {
    pm::carmen::CarmenReadOptions opts;
    opts.stop_at_first_error = stop;
    const pm::carmen::CarmenLog log = pm::carmen::parseCarmenLog(text, "fuzz.clf", opts);
    (void)pm::carmen::describe(log);
    (void)pm::carmen::recordsInTimeOrder(log);
    (void)pm::carmen::matchLasersByLoggerTime(log, log);
    sameAsStream(text, log, opts);
  }
  return 0;
}
