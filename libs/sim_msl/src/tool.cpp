#include "pm/sim_msl/tool.hpp"

#include <filesystem>
#include <iostream>
#include <string>

#include "pm/io/error.hpp"
#include "pm/io/ini.hpp"
#include "pm/io/progress.hpp"
#include "pm/mapbuild/msl_field.hpp"
#include "pm/sim_msl/rawlog_writer.hpp"
#include "pm/vision/params.hpp"

namespace pm::sim_msl {

namespace {
const char* kUsage =
    "usage: pm-simulate msl --field FIELD.ini --out DIR [--seconds S] [--seed K]\n"
    "                       [--camera CONFIG.ini] [--max-speed M/S] [--rate HZ] [--quiet]\n"
    "Renders a RoboCup MSL robot's omnidirectional camera driving on the field of\n"
    "FIELD.ini (configs/msl-field-*.ini) and writes DIR/log.rawlog (images in\n"
    "DIR/log_Images/, odometry, compass), DIR/truth.tum and a labelled sample\n"
    "(DIR/sample_image.png, DIR/sample_labels.png). --camera takes the [mirror] section of\n"
    "a pm-localize config (default: the simulated camera, as in configs/msl.ini).\n"
    "Defaults: 10 s, seed 1, 3 m/s, 25 Hz.\n";

bool parseNumber(const std::string& s, double& v) {
  try {
    std::size_t used = 0;
    v = std::stod(s, &used);
    return used == s.size() && std::isfinite(v);
  } catch (const std::exception&) {
    return false;
  }
}
}  // namespace

int runSimulateMslTool(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  std::string field, dir, camera;
  MslSimParams p;
  bool quiet = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](std::string& v) {
      if (i + 1 >= argc) return false;
      v = argv[++i];
      return true;
    };
    std::string v;
    double num = 0;
    if (a == "--help" || a == "-h") {
      out << kUsage;
      return 0;
    } else if (a == "--field" && value(field)) {
    } else if (a == "--out" && value(dir)) {
    } else if (a == "--camera" && value(camera)) {
    } else if (a == "--quiet") {
      quiet = true;
    } else if ((a == "--seconds" || a == "--seed" || a == "--max-speed" || a == "--rate") && value(v)) {
      if (!parseNumber(v, num)) {
        err << "pm-simulate msl: " << a << " expects a number, got '" << v << "'\n";
        return 2;
      }
      if (a == "--seconds") {
        if (!(num > 0 && num <= 3600)) {
          err << "pm-simulate msl: --seconds must be in (0, 3600], got " << v << "\n";
          return 2;
        }
        p.seconds = num;
      } else if (a == "--seed") {
        if (!(num >= 0 && num <= 4294967295.0) || num != std::floor(num)) {
          err << "pm-simulate msl: --seed must be an integer in [0, 4294967295], got " << v << "\n";
          return 2;
        }
        p.seed = unsigned(num);
      } else if (a == "--max-speed") {
        if (!(num > 0 && num <= 6)) {
          err << "pm-simulate msl: --max-speed must be in (0, 6] m/s, got " << v << "\n";
          return 2;
        }
        p.max_speed_mps = num;
      } else {
        if (!(num >= 1 && num <= 100)) {
          err << "pm-simulate msl: --rate must be in [1, 100] Hz, got " << v << "\n";
          return 2;
        }
        p.frame_rate_hz = num;
      }
    } else {
      err << "pm-simulate msl: unknown or incomplete argument '" << a << "'\n" << kUsage;
      return 2;
    }
  }
  if (field.empty() || dir.empty()) {
    err << "pm-simulate msl: --field and --out are required\n" << kUsage;
    return 2;
  }
  try {
    const auto spec = pm::mapbuild::loadMslFieldIni(field);
    vision::MirrorParams mirror = defaultMirror();
    if (!camera.empty()) {
      pm::io::ConfigReader r(pm::io::IniDocument::load(camera));
      vision::VisionParams vp;
      vp.mirror = mirror;
      vision::readVisionParams(r, vp);  // the other sections belong to pm-localize
      mirror = vp.mirror;
    }
    MslSimulator sim(spec.field, mirror, p);
    pm::io::ProgressBar bar("simulating", sim.frameCount(),
                            !quiet && &err == &std::cerr && pm::io::stderrIsTerminal());
    const RunSummary s = writeSimulatedRun(sim, dir, [&](std::size_t d, std::size_t) { bar.update(d); });
    bar.finish();
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "%zu frames, %.1f m driven, max speed %.2f m/s, max turn rate %.0f deg/s\n", s.frames,
                  s.distance_m, s.max_speed_mps, rad2deg(s.max_yaw_rate_radps));
    out << buf << "wrote " << dir << "/log.rawlog (images in " << dir << "/log_Images), " << dir
        << "/truth.tum\n";
    return 0;
  } catch (const pm::io::InputError& e) {
    err << "pm-simulate msl: " << e.what() << "\n";
  } catch (const std::exception& e) {
    err << "pm-simulate msl: " << e.what() << "\n";
  }
  return 1;
}

}  // namespace pm::sim_msl
