#include "pm/io/ini.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <type_traits>

#include "pm/common/params.hpp"
#include "pm/common/pose.hpp"
#include "pm/io/compressed.hpp"
#include "pm/io/error.hpp"
#include "pm/io/number.hpp"
#include "pm/io/text.hpp"

namespace pm::io {
namespace {

// A comment starts at ';', '#' or "//" at the start of the text or after whitespace, so
// values such as "a#b" or "http://x" stay whole.
std::string_view stripComment(std::string_view s) {
  bool in_quotes = false;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (c == '"') in_quotes = !in_quotes;
    if (in_quotes) continue;
    const bool at_word_start = i == 0 || io::isSpace(s[i - 1]);
    if (!at_word_start) continue;
    if (c == ';' || c == '#' || (c == '/' && i + 1 < s.size() && s[i + 1] == '/')) {
      return s.substr(0, i);
    }
  }
  return s;
}

std::string lineStr(std::size_t line) { return std::to_string(line); }

std::string joinNames(const std::set<std::string>& names, const char* open = "",
                      const char* close = "") {
  std::string s;
  for (const auto& n : names) {
    if (!s.empty()) s += ", ";
    s += open + n + close;
  }
  return s.empty() ? "none" : s;
}

}  // namespace

IniDocument IniDocument::load(const std::string& path) { return parse(readWholeFile(path), path); }

IniDocument IniDocument::parse(const std::string& text, const std::string& name) {
  IniDocument doc;
  doc.name_ = name;
  std::size_t pos = 0;
  std::size_t line_no = 0;
  std::string_view raw;
  Section* current = nullptr;
  while (io::nextLine(text, pos, raw)) {
    ++line_no;
    const std::string_view line = io::trim(stripComment(io::trim(raw)));
    if (line.empty()) continue;
    if (line.front() == '[') {
      if (line.back() != ']') {
        throw ConfigError(name, lineStr(line_no), "expected '[section]', got " +
                                                      io::quoted(line));
      }
      const std::string section(io::trim(line.substr(1, line.size() - 2)));
      if (section.empty()) throw ConfigError(name, lineStr(line_no), "empty section name '[]'");
      if (const Section* prev = doc.section(section)) {
        throw ConfigError(name, lineStr(line_no),
                          "duplicate section [" + section + "] (first at line " +
                              lineStr(prev->line) + ")");
      }
      doc.sections_.push_back(Section{section, line_no, {}, {}});
      current = &doc.sections_.back();
      continue;
    }
    const std::size_t eq = line.find('=');
    if (eq == std::string_view::npos) {
      throw ConfigError(name, lineStr(line_no),
                        "expected 'key = value' or '[section]', got " + io::quoted(line));
    }
    const std::string key(io::trim(line.substr(0, eq)));
    std::string_view value = io::trim(line.substr(eq + 1));
    if (key.empty()) throw ConfigError(name, lineStr(line_no), "missing key before '='");
    if (current == nullptr) {
      throw ConfigError(name, lineStr(line_no),
                        "key '" + key + "' outside any [section]: expected a '[section]' first");
    }
    if (value.size() >= 2 && value.front() == '"' && value.back() == '"') {
      value = value.substr(1, value.size() - 2);
    }
    const auto found = current->entries.find(key);
    if (found != current->entries.end()) {
      throw ConfigError(name, lineStr(line_no),
                        "duplicate key '" + key + "' in section [" + current->name +
                            "] (first at line " + lineStr(found->second.line) + ")");
    }
    current->keys.push_back(key);
    current->entries.emplace(key, Entry{std::string(value), line_no});
  }
  return doc;
}

const IniDocument::Section* IniDocument::section(const std::string& name) const {
  for (const Section& s : sections_) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

bool IniDocument::hasSection(const std::string& section_name) const {
  return section(section_name) != nullptr;
}

const IniDocument::Entry* IniDocument::find(const std::string& section_name,
                                            const std::string& key) const {
  const Section* s = section(section_name);
  if (s == nullptr) return nullptr;
  const auto it = s->entries.find(key);
  return it == s->entries.end() ? nullptr : &it->second;
}

bool IniDocument::hasKey(const std::string& section_name, const std::string& key) const {
  return find(section_name, key) != nullptr;
}

std::vector<std::string> IniDocument::sectionNames() const {
  std::vector<std::string> names;
  for (const Section& s : sections_) names.push_back(s.name);
  return names;
}

ConfigReader::ConfigReader(const IniDocument& doc) : doc_(doc) {}

const IniDocument::Entry* ConfigReader::lookup(const std::string& section, const std::string& key) {
  asked_[section].insert(key);
  return doc_.find(section, key);
}

void ConfigReader::fail(const std::string& section, const std::string& key,
                        const IniDocument::Entry& entry, const std::string& expected) const {
  throw ConfigError(doc_.name(), lineStr(entry.line),
                    "[" + section + "] " + key + " = " + io::quoted(entry.value) +
                        ": expected " + expected);
}

void ConfigReader::get(const std::string& section, const std::string& key, double& value) {
  const auto* e = lookup(section, key);
  if (e == nullptr) return;
  double v = 0.0;
  if (!io::parseFinite(e->value, v)) fail(section, key, *e, "a finite real number");
  value = v;
}

void ConfigReader::get(const std::string& section, const std::string& key, int& value) {
  const auto* e = lookup(section, key);
  if (e == nullptr) return;
  int v = 0;
  if (!io::parseInteger(e->value, v)) fail(section, key, *e, "an integer");
  value = v;
}

void ConfigReader::get(const std::string& section, const std::string& key, std::size_t& value) {
  const auto* e = lookup(section, key);
  if (e == nullptr) return;
  std::size_t v = 0;
  if (!io::parseInteger(e->value, v)) fail(section, key, *e, "a non-negative integer");
  value = v;
}

void ConfigReader::get(const std::string& section, const std::string& key, bool& value) {
  const auto* e = lookup(section, key);
  if (e == nullptr) return;
  std::string v = e->value;
  std::transform(v.begin(), v.end(), v.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (v == "true" || v == "1" || v == "yes" || v == "on") {
    value = true;
  } else if (v == "false" || v == "0" || v == "no" || v == "off") {
    value = false;
  } else {
    fail(section, key, *e, "a boolean (true/false, 1/0, yes/no, on/off)");
  }
}

void ConfigReader::get(const std::string& section, const std::string& key, std::string& value) {
  const auto* e = lookup(section, key);
  if (e != nullptr) value = e->value;
}

void ConfigReader::getDegrees(const std::string& section, const std::string& key,
                              double& radians) {
  const std::string suffix = "_deg";
  if (key.size() < suffix.size() || key.compare(key.size() - suffix.size(), suffix.size(),
                                                suffix) != 0) {
    throw std::invalid_argument("ConfigReader::getDegrees: key '" + key +
                                "' must end in _deg (CONVENTIONS §3: units in the names)");
  }
  const auto* e = lookup(section, key);
  if (e == nullptr) return;
  double deg = 0.0;
  if (!io::parseFinite(e->value, deg)) fail(section, key, *e, "a finite angle in degrees");
  radians = pm::deg2rad(deg);
}

namespace {

std::string bound(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::ostringstream o;
  o.precision(10);
  o << v;
  return o.str();
}

template <typename T>
std::string rangeText(T lo, T hi) {
  if constexpr (std::is_floating_point_v<T>) {
    return "a value in [" + bound(lo) + ", " + bound(hi) + "]";
  } else {
    if (hi == std::numeric_limits<T>::max()) return "an integer >= " + std::to_string(lo);
    return "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  }
}

}  // namespace

void ConfigReader::getInRange(const std::string& section, const std::string& key,
                              double& value, double lo, double hi) {
  double v = value;
  get(section, key, v);
  const auto* e = doc_.find(section, key);
  if (e != nullptr && !(v >= lo && v <= hi)) fail(section, key, *e, rangeText(lo, hi));
  value = v;
}

void ConfigReader::getInRange(const std::string& section, const std::string& key, int& value,
                              int lo, int hi) {
  int v = value;
  get(section, key, v);
  const auto* e = doc_.find(section, key);
  if (e != nullptr && !(v >= lo && v <= hi)) fail(section, key, *e, rangeText(lo, hi));
  value = v;
}

void ConfigReader::getInRange(const std::string& section, const std::string& key,
                              std::size_t& value, std::size_t lo, std::size_t hi) {
  std::size_t v = value;
  get(section, key, v);
  const auto* e = doc_.find(section, key);
  if (e != nullptr && !(v >= lo && v <= hi)) fail(section, key, *e, rangeText(lo, hi));
  value = v;
}

void ConfigReader::getDegreesInRange(const std::string& section, const std::string& key,
                                     double& radians, double lo_deg, double hi_deg) {
  double r = radians;
  getDegrees(section, key, r);
  const auto* e = doc_.find(section, key);
  const double deg = pm::rad2deg(r);
  // Compare in the file's unit, with the conversion's rounding allowed for.
  const double tol = 1e-9 * std::max(1.0, std::abs(deg));
  if (e != nullptr && !(deg >= lo_deg - tol && deg <= hi_deg + tol)) {
    fail(section, key, *e, rangeText(lo_deg, hi_deg) + " degrees");
  }
  radians = r;
}

void ConfigReader::validate(const std::string& section,
                            const std::function<void()>& validate_params) const {
  try {
    validate_params();
  } catch (const ParamError& e) {
    const std::string& s = e.section().empty() ? section : e.section();
    if (const IniDocument::Entry* entry = doc_.find(s, e.key())) fail(s, e.key(), *entry, e.expected());
    const IniDocument::Section* header = doc_.section(s);
    throw ConfigError(doc_.name(), header ? lineStr(header->line) : "",
                      "[" + s + "] " + e.key() + (e.got().empty() ? "" : " = " + e.got()) +
                          ": expected " + e.expected());
  }
}

void ConfigReader::allowSection(const std::string& section) {
  allowed_sections_.insert(section);
}

void ConfigReader::rejectUnknown() const {
  std::set<std::string> known_sections = allowed_sections_;
  for (const auto& [name, keys] : asked_) known_sections.insert(name);
  for (const std::string& name : doc_.sectionNames()) {
    if (allowed_sections_.count(name) != 0) continue;
    const IniDocument::Section* s = doc_.section(name);
    const auto asked = asked_.find(name);
    if (asked == asked_.end()) {
      throw ConfigError(doc_.name(), lineStr(s->line),
                        "unknown section [" + name + "] (known sections: " +
                            joinNames(known_sections, "[", "]") + ")");
    }
    for (const std::string& key : s->keys) {
      if (asked->second.count(key) == 0) {
        throw ConfigError(doc_.name(), lineStr(s->entries.at(key).line),
                          "unknown key '" + key + "' in section [" + name +
                              "] (known keys: " + joinNames(asked->second) + ")");
      }
    }
  }
}

}  // namespace pm::io
