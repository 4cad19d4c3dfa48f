#pragma once
// The one number parser of the project: locale-independent and strict, for every text a
// user writes (config values, command lines, logs, relations files, map yaml).

#include <charconv>
#include <cmath>
#include <string_view>
#include <system_error>

namespace pm::io {

// The whole text must be a finite decimal number: a leading '+' is accepted; spaces,
// trailing characters, NaN and inf are rejected.
inline bool parseFinite(std::string_view s, double& value) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  double v = 0.0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size() || !std::isfinite(v)) return false;
  value = v;
  return true;
}

// The whole text must be an integer in Int's range (a leading '+' is accepted).
template <typename Int>
bool parseInteger(std::string_view s, Int& value) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  Int v{};
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size()) return false;
  value = v;
  return true;
}

}  // namespace pm::io
