#include "command_input.hpp"

#include <exception>
#include <filesystem>
#include <ostream>

#include "pm/io/atomic_file.hpp"
#include "pm/io/compressed.hpp"
#include "pm/io/error.hpp"
#include "pm/io/number.hpp"
#include "pm/io/text.hpp"

namespace pm::robot {
namespace {

constexpr const char* kCounterHeader = "pm-robot command counter v1";

// The verifier starts from the counter kept before a restart and keeps every accepted one.
command::CommandVerifier makeVerifier(const command::CommandInputParams& p) {
  std::vector<std::uint8_t> key;
  if (!p.key_file.empty()) {
    io::requireFile(p.key_file);
    std::string why;
    auto parsed = command::parseKeyHex(io::readWholeFile(p.key_file), &why);
    if (!parsed) throw io::InputError(p.key_file, "", "expected a command key: " + why);
    key = std::move(*parsed);
  }
  if (p.counter_file.empty()) return command::CommandVerifier(std::move(key));
  const std::string path = p.counter_file;
  auto keep = [path](std::uint64_t counter, std::string* why) {
    try {
      saveCommandCounter(path, counter);
      return true;
    } catch (const std::exception& e) {
      *why = e.what();
      return false;
    }
  };
  return command::CommandVerifier(std::move(key), loadCommandCounter(path), keep);
}

}  // namespace

std::optional<std::uint64_t> loadCommandCounter(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return std::nullopt;  // the input's first start
  io::requireFile(path);
  const std::string text = io::readWholeFile(path);
  std::size_t pos = 0;
  std::string_view line;
  if (!io::nextLine(text, pos, line) || io::trim(line) != kCounterHeader) {
    throw io::InputError(path, "line 1", std::string("expected '") + kCounterHeader + "'");
  }
  std::uint64_t counter = 0;
  if (!io::nextLine(text, pos, line) || !io::parseInteger(io::trim(line), counter)) {
    throw io::InputError(path, "line 2", "expected the last accepted counter (0 to 2^64-1)");
  }
  for (int n = 3; io::nextLine(text, pos, line); ++n) {
    if (!io::trim(line).empty()) {
      throw io::InputError(path, "line " + std::to_string(n), "unexpected text after the counter");
    }
  }
  return counter;
}

void saveCommandCounter(const std::string& path, std::uint64_t counter) {
  io::writeFileAtomically(path, std::string(kCounterHeader) + "\n" + std::to_string(counter) + "\n");
}

CommandInput::CommandInput(const command::CommandInputParams& p) : verifier_(makeVerifier(p)) {
  rx_ = std::make_unique<devices::UdpReceiver>(p.address, static_cast<std::uint16_t>(p.port));
}

std::size_t CommandInput::poll(std::size_t max, const Apply& apply, std::ostream& err) {
  std::size_t n = 0;
  for (; n < max; ++n) {
    const std::optional<std::string> bytes = rx_->receive(command::kMaxDatagramBytes);
    if (!bytes) break;
    std::string why;
    if (const std::optional<command::Datagram> d = verifier_.accept(*bytes, &why)) {
      apply(*d);
      continue;
    }
    const std::size_t dropped = verifier_.counters().dropped();
    if (dropped <= 20 || dropped % 100 == 0) {
      err << "pm-robot: command dropped (" << dropped << " so far): " << why << "\n";
    }
  }
  return n;
}

std::string commandCountersText(const command::CommandCounters& c) {
  return "received " + std::to_string(c.received) + ", accepted " + std::to_string(c.accepted) +
         ", dropped " + std::to_string(c.dropped()) + " (oversized " + std::to_string(c.oversized) +
         ", garbage " + std::to_string(c.garbage) + ", malformed " + std::to_string(c.malformed) +
         ", missing_tag " + std::to_string(c.missing_tag) + ", bad_tag " +
         std::to_string(c.bad_tag) + ", replayed " + std::to_string(c.replayed) +
         ", invalid_pose " + std::to_string(c.invalid_pose) +
         ", unkept " + std::to_string(c.unkept) + ")";
}

}  // namespace pm::robot
