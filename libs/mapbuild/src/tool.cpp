#include "pm/mapbuild/tool.hpp"

#include <iostream>
#include <memory>
#include <new>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "pm/cli/command_line.hpp"
#include "pm/io/progress.hpp"
#include "pm/mapbuild/build.hpp"
#include "pm/mapbuild/preview.hpp"
#include "pm/mapfile/pmmap.hpp"

namespace pm::mapbuild {
namespace {

using cli::UsageError;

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

double parsePositive(const std::string& opt, const std::string& text) {
  const double v = cli::number(opt, text);
  if (!(v > 0)) throw UsageError(opt + " must be > 0, got " + text);
  return v;
}

Options parse(int argc, const char* const* argv) {
  Options o;
  cli::CommandLine cl;
  cl.flag("--help", &o.help, "-h")
      .flag("--quiet", &o.quiet, "-q")
      .option("--info", &o.info)
      .option("--out", &o.out, "-o")
      .option("--preview", &o.preview)
      .option("--resolution",
              [&o](const std::string& v) { o.params.resolution_m = parsePositive("--resolution", v); })
      .option("--d-max",
              [&o](const std::string& v) { o.params.d_max_m = parsePositive("--d-max", v); })
      .option("--max-memory-mb",
              [&o](const std::string& v) {
                o.params.max_memory_mb = parsePositive("--max-memory-mb", v);
              })
      .option("--origin",
              [&o](const std::string& v) {
                const std::vector<double> xy = cli::numbers("--origin", v, 2, "X,Y");
                o.params.origin_x_m = xy[0];
                o.params.origin_y_m = xy[1];
                o.params.origin_given = true;
              })
      .positional([&o](const std::string& v) {
        if (!o.input.empty()) {
          throw UsageError("more than one input given (\"" + o.input + "\" and \"" + v + "\")");
        }
        o.input = v;
      });
  cl.parse(argc, argv);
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
