#include "pm/mapbuild/tool.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <new>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "pm/io/progress.hpp"
#include "pm/mapbuild/build.hpp"
#include "pm/mapbuild/preview.hpp"
#include "pm/mapfile/pmmap.hpp"

namespace pm::mapbuild {
namespace {

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Options {
  bool help = false;
  bool quiet = false;
  std::string info;
  std::string input;
  std::string out;
  std::string preview;
  BuildParams params;
};

std::string usage() {
  return "usage: pm-map-build INPUT --out MAP.pmmap [--resolution R] [--origin X,Y]\n"
         "                    [--d-max M] [--max-memory-mb N] [--preview OUT.png] [--quiet]\n"
         "       pm-map-build --info MAP.pmmap\n"
         "       pm-map-build --help\n";
}

std::string help() {
  return "pm-map-build: turns a SLAM map into the distance and gradient fields pm-localize\n"
         "matches against (one .pmmap file, written atomically).\n\n" +
         usage() +
         "\nInput types (by file extension):\n" + inputTypesHelp() +
         "\nOptions:\n"
         "  --out PATH           the .pmmap to write (required when building)\n"
         "  --resolution R       cell size in metres (> 0); grid sources are resampled\n"
         "  --origin X,Y         plain images: world position of the lower-left corner (m)\n"
         "  --d-max M            cap of the distance field in metres (default 2)\n"
         "  --max-memory-mb N    refuse maps whose build would need more (default 2048)\n"
         "  --preview OUT.png    also write a picture of the field with a metre scale\n"
         "  --quiet              no progress bar, no summary\n"
         "  --info MAP.pmmap     print what a .pmmap holds\n"
         "\nExit codes: 0 ok, 1 bad input or failed build, 2 bad command line.\n";
}

double parseNumber(const std::string& opt, const std::string& text) {
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || errno != 0 || end != text.c_str() + text.size() || !std::isfinite(v)) {
    throw UsageError(opt + ": expected a number, got \"" + text + "\"");
  }
  return v;
}

// A number in [lo, hi]; the message names the option and the range.
double parseInRange(const std::string& opt, const std::string& text, double lo, double hi) {
  const double v = parseNumber(opt, text);
  if (!(v >= lo && v <= hi)) {
    std::ostringstream m;
    m << opt << " must be in [" << lo << ", " << hi << "], got " << text;
    throw UsageError(m.str());
  }
  return v;
}

Options parse(int argc, const char* const* argv) {
  Options o;
  std::vector<std::string> args(argv + 1, argv + argc);
  for (std::size_t i = 0; i < args.size(); ++i) {
    std::string a = args[i];
    std::optional<std::string> inline_value;
    if (a.rfind("--", 0) == 0 && a.find('=') != std::string::npos) {
      inline_value = a.substr(a.find('=') + 1);
      a = a.substr(0, a.find('='));
    }
    auto value = [&]() -> std::string {
      if (inline_value) return *inline_value;
      if (i + 1 >= args.size()) throw UsageError(a + " needs a value");
      return args[++i];
    };
    if (a == "--help" || a == "-h") {
      o.help = true;
    } else if (a == "--quiet" || a == "-q") {
      o.quiet = true;
    } else if (a == "--info") {
      o.info = value();
    } else if (a == "--out" || a == "-o") {
      o.out = value();
    } else if (a == "--preview") {
      o.preview = value();
    } else if (a == "--resolution") {
      // 0.1 mm .. 100 m per cell: beyond either end no map is meant (1e-12 would ask for
      // 10^26 cells; the memory check would refuse it too, less clearly).
      o.params.resolution_m = parseInRange(a, value(), 1e-4, 100.0);
    } else if (a == "--d-max") {
      o.params.d_max_m = parseInRange(a, value(), 1e-3, 100.0);
    } else if (a == "--max-memory-mb") {
      o.params.max_memory_mb = parseInRange(a, value(), 1.0, 1e7);
    } else if (a == "--origin") {
      const std::string v = value();
      const auto comma = v.find(',');
      if (comma == std::string::npos) throw UsageError("--origin: expected X,Y, got \"" + v + "\"");
      o.params.origin_x_m = parseNumber(a, v.substr(0, comma));
      o.params.origin_y_m = parseNumber(a, v.substr(comma + 1));
      o.params.origin_given = true;
    } else if (a.size() > 1 && a[0] == '-') {
      throw UsageError("unknown option " + a);
    } else if (o.input.empty()) {
      o.input = a;
    } else {
      throw UsageError("more than one input given (\"" + o.input + "\" and \"" + a + "\")");
    }
  }
  if (o.help) return o;
  if (!o.info.empty()) {
    if (!o.input.empty() || !o.out.empty()) throw UsageError("--info takes no input and no --out");
    return o;
  }
  if (o.input.empty()) throw UsageError("no input map given");
  if (o.out.empty()) throw UsageError("--out MAP.pmmap is required");
  return o;
}

}  // namespace

int runMapBuildTool(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  Options o;
  try {
    o = parse(argc, argv);
  } catch (const UsageError& e) {
    err << "pm-map-build: " << e.what() << "\n" << usage();
    return 2;
  }
  if (o.help) {
    out << help();
    return 0;
  }
  try {
    if (!o.info.empty()) {
      out << pm::mapfile::describeMap(pm::mapfile::readPmMap(o.info));
      return 0;
    }
    const bool bar_on = &err == &std::cerr && !o.quiet && pm::io::stderrIsTerminal();
    std::unique_ptr<pm::io::ProgressBar> bar;
    const ProgressFn progress = [&](std::size_t done, std::size_t total) {
      if (!bar) bar = std::make_unique<pm::io::ProgressBar>("pm-map-build: scans", total, bar_on);
      bar->update(done);
    };
    const pm::mapfile::MapData map = buildMap(o.input, o.params, progress);
    if (bar) bar->finish();
    pm::mapfile::writePmMap(o.out, map);
    if (!o.preview.empty()) writePreview(o.preview, map);
    if (!o.quiet) {
      const auto& g = map.field.geometry();
      out << "wrote " << o.out << ": " << g.width << " x " << g.height << " cells at "
          << g.resolution << " m, " << map.occupancy.count(pm::field::kOccupied)
          << " occupied; " << map.meta.source << "\n";
      if (!o.preview.empty()) out << "wrote " << o.preview << "\n";
    }
    return 0;
  } catch (const std::invalid_argument& e) {
    err << "pm-map-build: " << e.what() << "\n";
    return 2;
  } catch (const std::bad_alloc&) {
    err << "pm-map-build: error: out of memory (try a coarser --resolution)\n";
    return 1;
  } catch (const std::exception& e) {
    err << "pm-map-build: error: " << e.what() << "\n";
    return 1;
  }
}

int runMapBuildTool(int argc, const char* const* argv) {
  return runMapBuildTool(argc, argv, std::cout, std::cerr);
}

}  // namespace pm::mapbuild
