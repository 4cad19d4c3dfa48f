#pragma once
// What every fuzz target shares: the input as a string, and the rule that only the
// reader's documented error types may escape (anything else reaches libFuzzer as a crash).

#include <cstdint>
#include <string>

namespace pm::fuzz {

inline std::string asString(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

}  // namespace pm::fuzz
