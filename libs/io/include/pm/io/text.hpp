#pragma once
// Small text helpers that several readers and writers share: tokens, trimming and lines of
// the text readers (locale-independent, strict), a piece of a file quoted for a message,
// one printf-formatted number for messages, and the split of a single-space-separated
// datagram line.

#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

namespace pm::io {

inline bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

inline void splitWhitespace(std::string_view line, std::vector<std::string_view>& out) {
  out.clear();
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && isSpace(line[i])) ++i;
    const std::size_t start = i;
    while (i < line.size() && !isSpace(line[i])) ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
}

inline std::string_view trim(std::string_view s) {
  while (!s.empty() && isSpace(s.front())) s.remove_prefix(1);
  while (!s.empty() && isSpace(s.back())) s.remove_suffix(1);
  return s;
}

// Next line of text without its '\n' (and without a trailing '\r'); false at the end.
inline bool nextLine(const std::string& text, std::size_t& pos, std::string_view& line) {
  if (pos >= text.size()) return false;
  std::size_t end = text.find('\n', pos);
  if (end == std::string::npos) end = text.size();
  line = std::string_view(text).substr(pos, end - pos);
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  pos = end + 1;
  return true;
}

// A piece of a file for a message, in quotes and at most 40 bytes of it; a byte that is
// not printable ASCII is written as \xNN, so a binary file (an image given as a config)
// never sends raw bytes to the terminal.
inline std::string quoted(std::string_view s) {
  constexpr std::size_t kMax = 40;
  std::string q = "'";
  for (const char c : s.substr(0, kMax)) {
    const auto u = static_cast<unsigned char>(c);
    if (u >= 0x20 && u < 0x7f) {
      q += c;
    } else {
      constexpr char kHex[] = "0123456789abcdef";
      q += std::string("\\x") + kHex[u >> 4] + kHex[u & 15];
    }
  }
  if (s.size() > kMax) q += "...";
  return q + "'";
}


// One number in a printf format ("%g", "%.3f", ...), for error messages and summaries.
inline std::string formatNumber(const char* printf_format, double value) {
  char buf[64];
  std::snprintf(buf, sizeof buf, printf_format, value);
  return buf;
}

// The fields of a line whose fields are separated by exactly one space: "a  b" gives
// "a", "", "b", so a strict format (pm-robot's input lines, the command datagram) sees a
// doubled space as an empty field instead of skipping it.
inline std::vector<std::string> splitOnSpaces(std::string_view s) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t sp = s.find(' ', start);
    parts.emplace_back(s.substr(start, sp == std::string_view::npos ? std::string_view::npos : sp - start));
    if (sp == std::string_view::npos) break;
    start = sp + 1;
  }
  return parts;
}

}  // namespace pm::io
