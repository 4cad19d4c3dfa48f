// Drives the Localizer from a loop of its own: a .pmmap, a log and a start pose in, one
// TUM line per localised scan out (the same lines pm-localize writes without a config).
#include <cstdio>
#include <cstdlib>

#include "pm/io/tum.hpp"
#include "pm/localize/localizer.hpp"
#include "pm/mapfile/pmmap.hpp"
#include "pm/replay/replay.hpp"

int main(int argc, char** argv) {
  if (argc != 6) {
    std::fprintf(stderr, "usage: pm-consumer MAP.pmmap LOG x y yaw_deg\n");
    return 2;
  }
  const pm::mapfile::MapData map = pm::mapfile::readPmMap(argv[1]);
  pm::replay::ReplayLog log = pm::replay::loadReplayLog(argv[2], {});
  pm::localize::Localizer localizer(map.field, map.occupancy, {});
  localizer.startTracking({std::atof(argv[3]), std::atof(argv[4]),
                           pm::deg2rad(std::atof(argv[5]))});

  pm::replay::ReplayLogSource source(log);
  while (auto event = source.next()) {
    if (event->type == pm::replay::ReplayEvent::Type::kOdometry) {
      localizer.addOdometry(event->t, event->odometry);
    } else if (event->type == pm::replay::ReplayEvent::Type::kScan) {
      const auto step = localizer.addScan(event->t, pm::sensors::laserScanToPoints(event->scan, {}));
      if (step.pose_valid) {
        std::printf("%s\n", pm::io::formatTumLine({step.t, step.estimate.pose}).c_str());
      }
    }
  }
  return 0;
}
