// Not a test: the seed table of docs/lidar3d.md ("The cost and the floor"), run by hand
// (disabled in ctest: 20 simulated runs). Each run as the accuracy tests make it
// (lidar3d_run.hpp: 10 s, 25 people, from the true first pose), over seeds, buildings,
// speeds and configs given in the environment:
//   LIDAR3D_CONFIGS=a.ini,b.ini  (configs/lidar3d.ini)   LIDAR3D_MAPS=geb079,large
//   LIDAR3D_SEEDS=1,2,3,4,5   LIDAR3D_SPEEDS=1,3   LIDAR3D_PEOPLE=25,0
//   LIDAR3D_TALL=0.2 (the fraction of people above 1.8 m)
//   build/libs/sim_robvigil/tests/sim_lidar3d_dataset_test --gtest_also_run_disabled_tests
//       --gtest_filter='Lidar3DSeeds.*'   (one command line)
#include <gtest/gtest.h>

#include <algorithm>

#include <cstdlib>
#include <sstream>

#include "lidar3d_run.hpp"

namespace pm::lidar3d_test {
namespace {

std::vector<std::string> listFromEnv(const char* name, const std::string& fallback) {
  const char* v = std::getenv(name);
  std::stringstream ss(v ? v : fallback);
  std::vector<std::string> out;
  for (std::string x; std::getline(ss, x, ',');) out.push_back(x);
  return out;
}

// The fraction of a run's stage points that lie more than 0.1 m from the map's surfaces
// at the true pose: what the map does not explain (people, and the band top's d_max).
double unexplainedAtTruth(const LidarRun& spec, const config::LocalizeConfig& cfg) {
  const std::vector<float> d = distancesAtTruth(spec, cfg);
  const auto off = std::count_if(d.begin(), d.end(), [](float x) { return x > 0.1f; });
  return d.empty() ? 0.0 : double(off) / double(d.size());
}

TEST(Lidar3DSeeds, DISABLED_PrintsTheSeedTable) {
  const auto configs = listFromEnv("LIDAR3D_CONFIGS", kConfig);
  const char* tall = std::getenv("LIDAR3D_TALL");
  for (const auto& m : listFromEnv("LIDAR3D_MAPS", "geb079,large"))
    for (const auto& speed : listFromEnv("LIDAR3D_SPEEDS", "1"))
      for (const auto& people : listFromEnv("LIDAR3D_PEOPLE", "25"))
        for (const auto& seed : listFromEnv("LIDAR3D_SEEDS", "1,2,3,4,5")) {
          LidarRun spec;
          spec.map = m == "large" ? largeBuilding() : kGeb079;
          spec.seed = static_cast<std::uint32_t>(std::stoul(seed));
          spec.people = std::stoi(people);
          spec.speed_m_s = std::stod(speed);
          spec.bag = false;
          if (tall) spec.tall_fraction = std::atof(tall);
          for (const auto& path : configs) {
            const config::LocalizeConfig cfg = config::loadLocalizeConfig(path);
            const LidarResult r = localise(spec, false, !cfg.lidar || cfg.lidar->deskew, &cfg);
            std::printf("%s %s m/s, %s people, seed %s, %s: %zu sweeps, %zu poses, %.0f points, mean %.4f m / "
                        "%.3f deg, max %.3f m, NEES %.2f / %.2f, unexplained %.3f\n",
                        m.c_str(), speed.c_str(), people.c_str(), seed.c_str(), path.c_str(), r.sweeps,
                        r.trajectory.size(), r.mean_points, r.mean_pos_m, r.mean_head_deg, r.max_pos_m,
                        r.nees_position, r.nees_heading, unexplainedAtTruth(spec, cfg));
            std::fflush(stdout);
          }
        }
}

}  // namespace
}  // namespace pm::lidar3d_test
