#pragma once
// What a command input lets through (docs/robot-commands.md). Commands change what the
// robot believes, so nothing that arrives is trusted: on a keyed input every datagram
// must carry a valid HMAC-SHA256 tag (OpenSSL's libcrypto computes it; the comparison
// takes the same time whatever the bytes), and its counter must be above the last
// accepted one, so a captured datagram sent again is refused. Each refusal is counted by
// its kind. No sockets here.

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "pm/command/datagram.hpp"

namespace pm::command {

using Tag = std::array<std::uint8_t, 32>;

// HMAC-SHA256 (RFC 2104, FIPS 180-4) of data under key, through OpenSSL.
Tag hmacSha256(const std::vector<std::uint8_t>& key, const std::string& data);
std::string toHex(const Tag& tag);  // 64 lowercase hex digits

// The body with its tag appended: what a sender puts in the datagram.
std::string signDatagram(const std::string& body, const std::vector<std::uint8_t>& key);

// A shared key as written in a key file: kMinKeyBytes..kMaxKeyBytes bytes as hex digits,
// surrounding white space ignored. std::nullopt (with why) for anything else.
constexpr std::size_t kMinKeyBytes = 16;
constexpr std::size_t kMaxKeyBytes = 64;  // SHA-256's block: a longer key would be hashed
std::optional<std::vector<std::uint8_t>> parseKeyHex(const std::string& text,
                                                     std::string* why = nullptr);

struct CommandCounters {
  std::size_t received = 0, accepted = 0;
  std::size_t oversized = 0, garbage = 0, malformed = 0;
  std::size_t missing_tag = 0, bad_tag = 0;  // keyed input: no tag / a tag that does not verify
  std::size_t replayed = 0;                  // counter at or below the last accepted one
  std::size_t invalid_pose = 0;              // checkPose refused the pose
  std::size_t unkept = 0;  // valid, but its counter could not be kept (refused: fail closed)
  std::size_t dropped() const {
    return oversized + garbage + malformed + missing_tag + bad_tag + replayed + invalid_pose +
           unkept;
  }
};

// Keeps an accepted command's counter where a restart finds it (pm-robot: an atomic write
// of [command_in] counter_file); false with why when it could not.
using KeepCounter = std::function<bool(std::uint64_t counter, std::string* why)>;

class CommandVerifier {
 public:
  // key empty: an input without a key (loopback only, CommandInputParams), where a tagged
  // datagram is refused as a bad tag (the sender and the robot disagree about the key).
  // last_counter: the last counter accepted before a restart, if it was kept.
  // keep: called with the counter of every command that passed every check, before it is
  // accepted; a command whose counter could not be kept is refused (counted as unkept), so
  // that no command takes effect that a restart would accept again.
  explicit CommandVerifier(std::vector<std::uint8_t> key = {},
                           std::optional<std::uint64_t> last_counter = std::nullopt,
                           KeepCounter keep = {});

  // The command, or std::nullopt with why saying what was wrong. The tag is checked before
  // the body is parsed, and the counter only moves on for an accepted command.
  std::optional<Datagram> accept(const std::string& bytes, std::string* why = nullptr);

  const CommandCounters& counters() const { return counters_; }
  std::optional<std::uint64_t> lastCounter() const { return last_counter_; }
  bool keyed() const { return !key_.empty(); }

 private:
  bool authentic(const Framed& f, std::string* why);

  std::vector<std::uint8_t> key_;
  std::optional<std::uint64_t> last_counter_;
  KeepCounter keep_;
  CommandCounters counters_;
};

// [command_in] section of pm-robot: where commands are listened for. A key is required
// when the address is not a loopback one, so that nobody on the network can move the
// robot's belief.
struct CommandInputParams {
  bool enabled = false;
  std::string address = "127.0.0.1";  // listen only here; 0.0.0.0 = every interface
  int port = 5602;        // 0: any free port
  std::string key_file;  // hex key (parseKeyHex); empty = no key (loopback only)
  // Where the last accepted counter is kept across restarts (required with a key, so that a
  // datagram captured before a restart is refused after it); empty = not kept (no key).
  std::string counter_file;

  void validate() const;  // ParamError (pm/common/params.hpp)
};

// 127.0.0.0/8, ::1 and "localhost".
bool isLoopbackAddress(const std::string& address);

}  // namespace pm::command
