#pragma once
// The command line of the decide benches (decision_times, kidnap_times,
// sim_decision_times): one usage text per bench, numbers range-checked, and the "A, B or
// both" choices they share. A bad option prints why and the usage, and exits 2.

#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "pm/io/number.hpp"

namespace pm::bench {

class BenchArgs {
 public:
  // `usage`: the lines after "usage: ", e.g. "decision_times [--log intel|fr079|both] ...".
  BenchArgs(std::string tool, std::string usage) : tool_(std::move(tool)), usage_(std::move(usage)) {}

  [[noreturn]] void fail(const std::string& why) const {
    std::fprintf(stderr, "%s: %s\nusage: %s\n", tool_.c_str(), why.c_str(), usage_.c_str());
    std::exit(2);
  }

  double number(const std::string& opt, const std::string& v, double lo, double hi) const {
    double x = 0.0;
    if (!io::parseFinite(v, x) || !(x >= lo && x <= hi)) {
      std::ostringstream why;
      why << opt << " takes a number in [" << lo << ", " << hi << "], got '" << v << "'";
      fail(why.str());
    }
    return x;
  }

  // `v` is one of `a`, `b` or "both": the names chosen, in that order.
  std::vector<std::string> oneOrBoth(const std::string& opt, const std::string& v,
                                     const std::string& a, const std::string& b) const {
    if (v == "both") return {a, b};
    if (v == a || v == b) return {v};
    fail(opt + " takes " + a + ", " + b + " or both, got '" + v + "'");
  }

  // --compass with|none|both: the modes, with the compass first.
  std::vector<bool> compassModes(const std::string& opt, const std::string& v) const {
    std::vector<bool> modes;
    for (const std::string& m : oneOrBoth(opt, v, "with", "none")) modes.push_back(m == "with");
    return modes;
  }

 private:
  std::string tool_, usage_;
};

}  // namespace pm::bench
