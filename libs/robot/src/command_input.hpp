#pragma once
// pm-robot's command input (docs/robot.md, "Runtime commands"): the command datagram of
// pm/command over UDP, on loopback by default; with a key file every datagram must carry
// a valid HMAC-SHA256 tag and a counter above the last accepted one. Each refusal is
// counted by its kind (command::CommandCounters) and logged.

#include <cstdint>
#include <functional>
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>

#include "pm/command/verifier.hpp"
#include "pm/devices/udp.hpp"

namespace pm::robot {

class CommandInput {
 public:
  using Apply = std::function<void(const command::Datagram&)>;

  // Reads the key file (io::InputError naming it for a bad one) and binds the socket
  // (std::runtime_error).
  explicit CommandInput(const command::CommandInputParams& p);

  // At most `max` waiting datagrams: each accepted one to `apply`, each refused one counted
  // and logged on `err` (the first 20, then every 100th, so a flood cannot fill the log).
  std::size_t poll(std::size_t max, const Apply& apply, std::ostream& err);

  const command::CommandCounters& counters() const { return verifier_.counters(); }
  std::uint16_t port() const { return rx_->port(); }
  bool keyed() const { return verifier_.keyed(); }

 private:
  std::unique_ptr<devices::UdpReceiver> rx_;
  command::CommandVerifier verifier_;
};

// [command_in] counter_file: the last accepted counter, kept across restarts. A two-line
// text file, written atomically (the old or the new counter, whole):
//   pm-robot command counter v1
//   <counter>
// std::nullopt when the file does not exist yet; io::InputError naming the file and the
// line when it exists but is not such a file (a robot does not guess its replay state).
std::optional<std::uint64_t> loadCommandCounter(const std::string& path);
void saveCommandCounter(const std::string& path, std::uint64_t counter);

// "received N, accepted N, dropped N (bad_tag N, ...)" for the statistics.
std::string commandCountersText(const command::CommandCounters& c);

}  // namespace pm::robot
