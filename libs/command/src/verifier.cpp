#include "pm/command/verifier.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <openssl/crypto.h>
#include <openssl/evp.h>
#include <openssl/hmac.h>

#include <cctype>
#include <stdexcept>
#include <utility>

#include "pm/common/params.hpp"

namespace pm::command {
namespace {

int hexDigit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// Lowercase hex only, as toHex writes it: one spelling per tag.
bool tagFromHex(const std::string& hex, Tag* tag) {
  if (hex.size() != kTagHexDigits) return false;
  for (std::size_t i = 0; i < tag->size(); ++i) {
    const char a = hex[2 * i], b = hex[2 * i + 1];
    if (std::isupper(static_cast<unsigned char>(a)) ||
        std::isupper(static_cast<unsigned char>(b))) {
      return false;
    }
    const int hi = hexDigit(a), lo = hexDigit(b);
    if (hi < 0 || lo < 0) return false;
    (*tag)[i] = static_cast<std::uint8_t>(hi * 16 + lo);
  }
  return true;
}

}  // namespace

Tag hmacSha256(const std::vector<std::uint8_t>& key, const std::string& data) {
  Tag tag{};
  unsigned int len = 0;
  const unsigned char* out =
      HMAC(EVP_sha256(), key.data(), static_cast<int>(key.size()),
           reinterpret_cast<const unsigned char*>(data.data()), data.size(), tag.data(), &len);
  if (out == nullptr || len != tag.size()) throw std::runtime_error("OpenSSL HMAC failed");
  return tag;
}

std::string toHex(const Tag& tag) {
  static const char* const kHex = "0123456789abcdef";
  std::string s;
  for (const std::uint8_t b : tag) {
    s += kHex[b >> 4];
    s += kHex[b & 0xF];
  }
  return s;
}

std::string signDatagram(const std::string& body, const std::vector<std::uint8_t>& key) {
  return body + kTagField + toHex(hmacSha256(key, body));
}

std::optional<std::vector<std::uint8_t>> parseKeyHex(const std::string& text, std::string* why) {
  std::size_t a = 0, b = text.size();
  while (a < b && std::isspace(static_cast<unsigned char>(text[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(text[b - 1]))) --b;
  const std::string hex = text.substr(a, b - a);
  const auto fail = [&](const std::string& w) -> std::optional<std::vector<std::uint8_t>> {
    if (why) *why = w;
    return std::nullopt;
  };
  if (hex.size() % 2 != 0) return fail("an odd number of hex digits");
  const std::size_t n = hex.size() / 2;
  if (n < kMinKeyBytes || n > kMaxKeyBytes) {
    return fail("a key of " + std::to_string(n) + " bytes; expected 16 to 64 bytes (" +
                "32 to 128 hex digits)");
  }
  std::vector<std::uint8_t> key(n);
  for (std::size_t i = 0; i < n; ++i) {
    const int hi = hexDigit(hex[2 * i]), lo = hexDigit(hex[2 * i + 1]);
    if (hi < 0 || lo < 0) return fail("a character that is not a hex digit");
    key[i] = static_cast<std::uint8_t>(hi * 16 + lo);
  }
  return key;
}

CommandVerifier::CommandVerifier(std::vector<std::uint8_t> key,
                                 std::optional<std::uint64_t> last_counter, KeepCounter keep)
    : key_(std::move(key)), last_counter_(last_counter), keep_(std::move(keep)) {}

bool CommandVerifier::authentic(const Framed& f, std::string* why) {
  if (key_.empty()) {
    if (!f.has_tag) return true;
    ++counters_.bad_tag;
    *why = "a tagged command on an input without a key";
    return false;
  }
  if (!f.has_tag) {
    ++counters_.missing_tag;
    *why = "no HMAC-SHA256 tag on a keyed input";
    return false;
  }
  Tag got{};
  const Tag want = hmacSha256(key_, f.body);
  if (!tagFromHex(f.tag_hex, &got) || CRYPTO_memcmp(got.data(), want.data(), got.size()) != 0) {
    ++counters_.bad_tag;
    *why = "the HMAC-SHA256 tag does not verify (wrong key, or the datagram was changed)";
    return false;
  }
  return true;
}

namespace {

// Why the command's pose (if it carries one) is refused, or "" when it has none or it is good.
std::string badPose(const Command& c) {
  const PoseWithCovariance* pose = nullptr;
  if (const auto* s = std::get_if<SetPose>(&c)) pose = &s->pose;
  if (const auto* s = std::get_if<Relocalise>(&c); s && s->seed) pose = &*s->seed;
  if (const auto* s = std::get_if<SwitchMap>(&c); s && s->pose) pose = &*s->pose;
  if (!pose) return "";
  const std::string bad = checkPose(*pose);
  return bad.empty() ? "" : std::string(verbOf(c)) + ": " + bad;
}

}  // namespace

std::optional<Datagram> CommandVerifier::accept(const std::string& bytes, std::string* why) {
  ++counters_.received;
  std::string local_why;
  std::string& w = why ? *why : local_why;
  w.clear();
  if (bytes.size() > kMaxDatagramBytes) {
    ++counters_.oversized;
    w = std::to_string(bytes.size()) + " bytes, at most " + std::to_string(kMaxDatagramBytes);
    return std::nullopt;
  }
  const Framed f = splitTag(bytes);
  if (!authentic(f, &w)) return std::nullopt;
  ParseResult r = parseBody(f.body);
  switch (r.outcome) {
    case ParseOutcome::kOversized:
      ++counters_.oversized;
      w = r.why;
      return std::nullopt;
    case ParseOutcome::kGarbage:
      ++counters_.garbage;
      w = r.why;
      return std::nullopt;
    case ParseOutcome::kMalformed:
      ++counters_.malformed;
      w = r.why;
      return std::nullopt;
    case ParseOutcome::kOk:
      break;
  }
  if (last_counter_ && r.datagram.counter <= *last_counter_) {
    ++counters_.replayed;
    w = "counter " + std::to_string(r.datagram.counter) + " is not above the last accepted " +
        std::to_string(*last_counter_) + " (a replayed or stale command)";
    return std::nullopt;
  }
  if (const std::string bad = badPose(r.datagram.command); !bad.empty()) {
    ++counters_.invalid_pose;
    w = bad;
    return std::nullopt;
  }
  if (keep_) {
    std::string keep_why;
    if (!keep_(r.datagram.counter, &keep_why)) {
      ++counters_.unkept;
      w = std::string(verbOf(r.datagram.command)) + " refused: its counter could not be kept (" +
          keep_why + "), and a restart would accept it again";
      return std::nullopt;
    }
  }
  last_counter_ = r.datagram.counter;
  ++counters_.accepted;
  return std::move(r.datagram);
}

bool isLoopbackAddress(const std::string& a) {
  if (a == "localhost") return true;
  in_addr v4{};
  if (inet_pton(AF_INET, a.c_str(), &v4) == 1) return (ntohl(v4.s_addr) >> 24) == 127;
  in6_addr v6{};
  return inet_pton(AF_INET6, a.c_str(), &v6) == 1 && IN6_IS_ADDR_LOOPBACK(&v6);
}

void CommandInputParams::validate() const {
  checkRange("port", port, 0, 65535);  // 0: any free port (tests)
  checkThat(!address.empty(), "address", "an IPv4 or IPv6 address to listen on");
  checkThat(isLoopbackAddress(address) || !key_file.empty(), "key_file",
            "a key file: the command input listens beyond loopback (address = " + address +
                "), where every command must carry an HMAC-SHA256 tag");
  checkThat(key_file.empty() || !counter_file.empty(), "counter_file",
            "a counter file with the key: a keyed input keeps its last accepted counter there, "
            "so that a command captured before a restart of pm-robot is refused after it");
}

}  // namespace pm::command
