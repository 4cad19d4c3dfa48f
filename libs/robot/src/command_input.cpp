#include "command_input.hpp"

#include <ostream>

#include "pm/io/compressed.hpp"
#include "pm/io/error.hpp"

namespace pm::robot {
namespace {

command::CommandVerifier makeVerifier(const command::CommandInputParams& p) {
  if (p.key_file.empty()) return command::CommandVerifier();
  io::requireFile(p.key_file);
  std::string why;
  auto key = command::parseKeyHex(io::readWholeFile(p.key_file), &why);
  if (!key) throw io::InputError(p.key_file, "", "expected a command key: " + why);
  return command::CommandVerifier(std::move(*key));
}

}  // namespace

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
         ", invalid_pose " + std::to_string(c.invalid_pose) + ")";
}

}  // namespace pm::robot
