// CARMEN reader: parse, then everything a consumer does with the result (describe, time
// order, pairing a log with itself).
#include "fuzz_util.hpp"
#include "pm/io/carmen.hpp"
#include "pm/io/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = pm::fuzz::asString(data, size);
  for (const bool stop : {true, false}) {
    pm::io::CarmenReadOptions opts;
    opts.stop_at_first_error = stop;
    const pm::io::CarmenLog log = pm::io::parseCarmenLog(text, "fuzz.clf", opts);
    (void)pm::io::describe(log);
    (void)pm::io::recordsInTimeOrder(log);
    (void)pm::io::matchLasersByLoggerTime(log, log);
  }
  return 0;
}
