#include "pm/mapbuild/tool.hpp"

#include <iostream>
#include <memory>
#include <new>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "pm/cli/command_line.hpp"
#include "pm/io/file_kind.hpp"
#include "pm/io/progress.hpp"
#include "pm/mapbuild/build.hpp"
#include "pm/mapbuild/preview.hpp"
#include "pm/mapbuild/ros_export.hpp"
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
  std::string ros_yaml;
  std::vector<double> preview_z;
  bool octomap_option = false;  // an OctoMap-only option was given
  bool build_option = false;    // an option that shapes a build was given
  BuildParams params;
};

std::string usage() {
  return "usage: pm-map-build INPUT --out MAP.pmmap [--resolution R] [--origin X,Y]\n"
         "                    [--d-max M] [--field-layout L] [--max-memory-mb N] [--preview OUT.png]\n"
         "                    [--ros-yaml MAP.yaml] [--quiet]\n"
         "       pm-map-build MAP.bt|MAP.ot --out MAP.pmmap [--z-min 1.8] [--z-max Z]\n"
         "                    [--resolution R] [--max-memory-mb N] [--preview OUT.png\n"
         "                    [--preview-z Z1,Z2,...]] [--robot-z-min Z] [--robot-z-max Z]\n"
         "                    [--robot-radius R] [--ros-yaml MAP.yaml]\n"
         "       pm-map-build MAP.pmmap --ros-yaml MAP.yaml\n"
         "       pm-map-build --info MAP.pmmap\n"
         "       pm-map-build --help | --version\n";
}

std::string help() {
  return "pm-map-build: turns a SLAM map into the distance and gradient fields pm-localize\n"
         "matches against (one .pmmap file, written atomically).\n\n" +
         usage() + "\nInput types (by file extension):\n" + inputTypesHelp() +
         "\nOptions:\n"
         "  --out PATH           the .pmmap to write (required when building)\n"
         "  --resolution R       cell size in metres (> 0); grid sources are resampled\n"
         "  --origin X,Y         plain images: world position of the lower-left corner (m)\n"
         "  --d-max M            cap of the distance field in metres (default 2)\n"
         "  --field-layout L     2D field cells: blocks4 (4-byte cells in sparse 32 x 32\n"
         "                       blocks, .pmmap version 3), dense16 (16 bytes a cell,\n"
         "                       version 2) or auto (the default: dense16 while its cells\n"
         "                       take at most 128 MB, blocks4 above; docs/performance.md)\n"
         "  --max-memory-mb N    refuse maps whose build would need more (default 2048)\n"
         "  --preview OUT.png    also write a picture of the field with a metre scale\n"
         "  --ros-yaml MAP.yaml  also write the occupancy grid as a ROS map_server map\n"
         "                       (MAP.yaml + MAP.pgm beside it, map_saver's trinary layout;\n"
         "                       a 3D map gives its free-space grid at the robot's height);\n"
         "                       the input may be a .pmmap, then nothing else is built\n"
         "\nOctoMap inputs (the tilting laser's 3D field, docs/robvigil.md):\n"
         "  --z-min Z            lower end of the band of voxels kept (default 1.8 m)\n"
         "  --z-max Z            upper end (default: the top of the map)\n"
         "  --preview-z Z,...    heights of the preview's field slices (default z-min);\n"
         "                       the second and later go to OUT_z<Z>.png\n"
         "  --robot-z-min Z      the robot's body slice for the planar free-space grid\n"
         "  --robot-z-max Z      (defaults 0.1 .. 1.2 m, map frame)\n"
         "  --robot-radius R     free cells closer to an obstacle are not free (default 0.3)\n"
         "  --quiet              no progress bar, no summary\n"
         "  --info MAP.pmmap     print what a .pmmap holds\n"
         "  --version            what pm-map-build was built from\n"
         "\nExit codes: 0 ok, 1 bad input or failed build, 2 bad command line.\n";
}

// A number in [lo, hi]; the message names the option and the range.
double parseInRange(const std::string& opt, const std::string& text, double lo, double hi) {
  const double v = cli::number(opt, text);
  if (!(v >= lo && v <= hi)) {
    std::ostringstream m;
    m << opt << " must be in [" << lo << ", " << hi << "], got " << text;
    throw UsageError(m.str());
  }
  return v;
}

// A .pmmap input is already built: it can only be exported (--ros-yaml).
bool exportsOnly(const Options& o) { return io::fileKind(o.input) == io::FileKind::kPmMap; }

void checkOutputs(const Options& o) {
  if (!o.out.empty() && io::fileKind(o.out) != io::FileKind::kPmMap) {
    throw UsageError("--out " + o.out +
                     ": the map is written as a .pmmap (--out MAP.pmmap; "
                     "--preview writes the picture, --ros-yaml a map_server map)");
  }
  if (!o.ros_yaml.empty() && io::fileKind(o.ros_yaml) != io::FileKind::kRosYaml) {
    throw UsageError("--ros-yaml " + o.ros_yaml +
                     ": expected a .yaml file (its .pgm goes beside it)");
  }
  if (exportsOnly(o)) {
    if (o.ros_yaml.empty() || !o.out.empty() || !o.preview.empty() || o.build_option) {
      throw UsageError(o.input +
                       " is a pm map already: pm-map-build MAP.pmmap --ros-yaml MAP.yaml "
                       "exports it, and takes no --out, --preview or build option");
    }
    return;
  }
  if (o.out.empty()) throw UsageError("--out MAP.pmmap is required");
}

// The options, each writing into `o`.
cli::CommandLine commandLine(Options& o) {
  // An OctoMap-only option: a number, and the note that one was given.
  const auto octo = [&o](double* target, const char* name) {
    return [&o, target, name](const std::string& v) {
      *target = cli::number(name, v);
      o.octomap_option = o.build_option = true;
    };
  };
  // A build option: its handler, and the note that one was given.
  const auto build = [&o](cli::CommandLine::Handler set) {
    return [&o, set](const std::string& v) {
      set(v);
      o.build_option = true;
    };
  };
  cli::CommandLine cl;
  cl.flag("--help", &o.help, "-h")
      .flag("--quiet", &o.quiet, "-q")
      .option("--info", &o.info)
      .option("--out", &o.out, "-o")
      .option("--preview", &o.preview)
      .option("--ros-yaml", &o.ros_yaml)
      .option("--resolution", build([&o](const std::string& v) {
                // 0.1 mm .. 100 m per cell: beyond either end no map is meant (1e-12 would
                // ask for 10^26 cells; the memory check would refuse it too, less clearly).
                o.params.resolution_m = parseInRange("--resolution", v, 1e-4, 100.0);
              }))
      .option("--d-max", build([&o](const std::string& v) {
                o.params.d_max_m = parseInRange("--d-max", v, 1e-3, 100.0);
              }))
      .option("--field-layout", build([&o](const std::string& v) {
                pm::field::FieldLayout layout{};
                if (v == "auto") {
                  o.params.field_layout.reset();
                } else if (pm::field::parseFieldLayout(v, &layout)) {
                  o.params.field_layout = layout;
                } else {
                  throw UsageError("--field-layout must be auto, blocks4 or dense16, got \"" + v +
                                   "\"");
                }
              }))
      .option("--max-memory-mb", build([&o](const std::string& v) {
                o.params.max_memory_mb = parseInRange("--max-memory-mb", v, 1.0, 1e7);
              }))
      .option("--z-min", octo(&o.params.octomap.z_min_m, "--z-min"))
      .option("--z-max", octo(&o.params.octomap.z_max_m, "--z-max"))
      .option("--robot-z-min", octo(&o.params.octomap.robot_z_min_m, "--robot-z-min"))
      .option("--robot-z-max", octo(&o.params.octomap.robot_z_max_m, "--robot-z-max"))
      .option("--robot-radius",
              [&o](const std::string& v) {
                o.params.octomap.robot_radius_m = cli::number("--robot-radius", v);
                if (o.params.octomap.robot_radius_m < 0) {
                  throw UsageError("--robot-radius must be >= 0");
                }
                o.octomap_option = o.build_option = true;
              })
      .option("--preview-z",
              [&o](const std::string& v) {
                o.preview_z = cli::numbers("--preview-z", v, 0, "Z1,Z2,...");
                if (o.preview_z.empty()) throw UsageError("--preview-z needs at least one height");
                o.octomap_option = true;
              })
      .option("--origin",
              [&o](const std::string& v) {
                const std::vector<double> xy = cli::numbers("--origin", v, 2, "X,Y");
                o.params.origin_x_m = xy[0];
                o.params.origin_y_m = xy[1];
                o.params.origin_given = o.build_option = true;
              })
      .positional([&o](const std::string& v) {
        if (!o.input.empty()) {
          throw UsageError("more than one input given (\"" + o.input + "\" and \"" + v + "\")");
        }
        o.input = v;
      });
  return cl;
}

Options parse(int argc, const char* const* argv) {
  Options o;
  commandLine(o).parse(argc, argv);
  if (o.help) return o;
  if (!o.info.empty()) {
    if (!o.input.empty() || !o.out.empty()) throw UsageError("--info takes no input and no --out");
    return o;
  }
  if (o.input.empty()) throw UsageError("no input map given");
  checkOutputs(o);
  if (exportsOnly(o)) return o;
  if (o.octomap_option && sourceKindOf(o.input) != SourceKind::kOctoMap) {
    throw UsageError("--z-min, --z-max, --preview-z and the --robot-* options apply to "
                     "OctoMap (.bt, .ot) inputs only");
  }
  if (!o.preview_z.empty() && o.preview.empty()) throw UsageError("--preview-z needs --preview");
  return o;
}

void exportRos(const Options& o, const pm::mapfile::MapData& map, std::ostream& out) {
  const std::string pgm = writeRosMap(o.ros_yaml, map.occupancy);
  if (o.quiet) return;
  const auto& g = map.occupancy.geometry;
  out << "wrote " << o.ros_yaml << " and " << pgm << ": a map_server map of " << g.width << " x "
      << g.height << " cells at " << g.resolution << " m"
      << (map.is3D() ? " (the free space at the robot's height)" : "") << "\n";
}

void build(const Options& o, std::ostream& out, std::ostream& err) {
  const bool bar_on = &err == &std::cerr && !o.quiet && pm::io::stderrIsTerminal();
  std::unique_ptr<pm::io::ProgressBar> bar;
  const ProgressFn progress = [&](std::size_t done, std::size_t total) {
    if (!bar) bar = std::make_unique<pm::io::ProgressBar>("pm-map-build: scans", total, bar_on);
    bar->update(done);
  };
  const pm::mapfile::MapData map = buildMap(o.input, o.params, progress);
  if (bar) bar->finish();
  // The preview is rendered first when it can fail on its own input (a height outside
  // the band), so a bad --preview-z leaves no map behind either.
  std::vector<std::string> previews;
  if (!o.preview.empty()) {
    for (double z : o.preview_z) renderPreviewPng(map, z);
  }
  pm::mapfile::writePmMap(o.out, map);
  if (!o.preview.empty()) previews = writePreview(o.preview, map, o.preview_z);
  if (!o.quiet) {
    const auto& g = map.occupancy.geometry;
    out << "wrote " << o.out << ": " << g.width << " x " << g.height;
    if (map.is3D()) out << " x " << map.field3d.geometry().depth;
    out << " cells at " << g.resolution << " m, " << map.occupancy.count(pm::field::kOccupied)
        << " occupied" << (map.is3D() ? " columns at the robot's height" : "") << "; "
        << map.meta.source << "\n";
    for (const std::string& p : previews) out << "wrote " << p << "\n";
  }
  if (!o.ros_yaml.empty()) exportRos(o, map, out);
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
    if (exportsOnly(o)) {
      exportRos(o, pm::mapfile::readPmMap(o.input), out);
      return 0;
    }
    build(o, out, err);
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
