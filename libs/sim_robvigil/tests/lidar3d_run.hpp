#pragma once
// Simulated 3D lidar runs (pm-simulate robvigil --sensor lidar3d), localised in-process
// through the sensor stage configs/lidar3d.ini chooses and the Localizer pm-localize
// drives; read from the rawlog or from the ROS 1 bag of the same run. docs/lidar3d.md.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <string>
#include <tuple>

#include <octomap/OcTree.h>

#include "pm/config/config.hpp"
#include "pm/io/tum.hpp"
#include "pm/localize/localizer.hpp"
#include "pm/mapbuild/tool.hpp"
#include "pm/mapfile/pmmap.hpp"
#include "pm/mrpt_io/rawlog.hpp"
#include "pm/rosbag/rosbag.hpp"
#include "pm/sensor_stage/sensor_stage.hpp"
#include "pm/sim_robvigil/simulate.hpp"
#include "pm_test_util.hpp"

namespace pm::lidar3d_test {

inline const std::string kGeb079 = std::string(PM_SHARED_DATASETS) + "/octomap/geb079.bt";
inline const std::string kConfig = std::string(PM_SOURCE_DIR) + "/configs/lidar3d.ini";

inline std::string tempDir() {
  static const std::string dir = pm::test::makeTempDir("lidar3d");
  return dir;
}

// A second, larger building than geb079 (30 x 20 m against its ~19 x 8 m): outer walls,
// a corridor with rooms on both sides through 1 m doors, pillars, walls 3 m high under a
// flat ceiling; the floor known free up to 1.2 m. Written with the OctoMap library.
inline std::string largeBuilding() {
  static const std::string path = [] {
    const double res = 0.1;
    octomap::OcTree tree(res);
    const auto wallAt = [](double x, double y) {
      if (x < 0.15 || x > 29.85 || y < 0.15 || y > 19.85) return true;            // outer walls
      const bool corridor = y > 8.5 && y < 11.5;
      if (!corridor && (std::abs(y - 8.4) < 0.1 || std::abs(y - 11.6) < 0.1)) {  // corridor walls
        return std::fmod(x, 6.0) < 4.5 || std::fmod(x, 6.0) > 5.5;                // 1 m doors
      }
      if (!corridor && std::abs(std::fmod(x, 6.0)) < 0.1 && x > 1) return true;   // room walls
      const double px = std::fmod(x, 6.0) - 3.0, py = y - 10.0;                   // pillars
      return std::abs(px) < 0.2 && std::abs(py) < 0.2;
    };
    for (double x = 0.05; x < 30.0; x += res) {
      for (double y = 0.05; y < 20.0; y += res) {
        const bool wall = wallAt(x, y);
        for (double z = 0.05; z < 3.0; z += res) {
          if (wall) {
            tree.updateNode(octomap::point3d(float(x), float(y), float(z)), true);
          } else if (z < 1.25) {
            tree.updateNode(octomap::point3d(float(x), float(y), float(z)), false);
          }
        }
        tree.updateNode(octomap::point3d(float(x), float(y), 3.05f), true);  // the ceiling
      }
    }
    const std::string p = tempDir() + "/large.bt";
    EXPECT_TRUE(tree.writeBinary(p));
    return p;
  }();
  return path;
}

// The band above 1.8 m of a building, built once with pm-map-build.
inline const mapfile::MapData& bandMap(const std::string& octomap) {
  static std::map<std::string, mapfile::MapData> maps;
  auto it = maps.find(octomap);
  if (it != maps.end()) return it->second;
  const std::string out = tempDir() + "/band" + std::to_string(maps.size()) + ".pmmap";
  const pm::test::ToolRun r =
      pm::test::runTool(mapbuild::runMapBuildTool, "pm-map-build", {octomap, "--out", out, "--quiet"});
  EXPECT_EQ(r.code, 0) << r.err;
  return maps[octomap] = mapfile::readPmMap(out);
}

struct LidarRun {
  std::string map = kGeb079;
  int people = 25;
  double seconds = 10.0;
  double speed_m_s = 1.0;
  std::uint32_t seed = 1;
  sim_robvigil::SimSensor sensor = sim_robvigil::SimSensor::kLidar3D;
  bool bag = true;  // also write the run as a ROS 1 bag
  double tall_fraction = sim_robvigil::SimParams{}.tall_fraction;  // people above 1.8 m
};

// Simulated once per spec (rawlog and bag), kept for the test binary's lifetime.
inline std::string simulated(const LidarRun& spec) {
  static std::map<std::tuple<std::string, int, double, double, std::uint32_t, int, bool, double>,
                  std::string>
      done;
  const auto key = std::make_tuple(spec.map, spec.people, spec.seconds, spec.speed_m_s, spec.seed,
                                   static_cast<int>(spec.sensor), spec.bag, spec.tall_fraction);
  auto it = done.find(key);
  if (it != done.end()) return it->second;
  const std::string dir = tempDir() + "/run" + std::to_string(done.size());
  std::filesystem::create_directories(dir);
  sim_robvigil::SimParams p;
  p.sensor = spec.sensor;
  p.planar_laser = false;
  p.seconds = spec.seconds;
  p.people = spec.people;
  p.tall_fraction = spec.tall_fraction;
  p.seed = spec.seed;
  p.speed_m_s = spec.speed_m_s;
  if (spec.bag) p.bag_path = dir + "/run.bag";
  sim_robvigil::simulate(spec.map, dir, p);
  return done[key] = dir;
}

// configs/robvigil.ini, for the tilting laser's runs.
inline const config::LocalizeConfig& tiltingConfig() {
  static const config::LocalizeConfig cfg =
      config::loadLocalizeConfig(std::string(PM_SOURCE_DIR) + "/configs/robvigil.ini");
  return cfg;
}

inline const config::LocalizeConfig& lidarConfig() {
  static const config::LocalizeConfig cfg = [] {
    config::LocalizeConfig c = config::loadLocalizeConfig(kConfig);
    EXPECT_TRUE(c.lidar.has_value()) << kConfig << " has no [lidar3d] section";
    return c;
  }();
  return cfg;
}

struct LidarResult {
  std::size_t sweeps = 0;
  double mean_pos_m = 0, mean_head_deg = 0, max_pos_m = 0, mean_points = 0;
  double nees_position = 0, nees_heading = 0;  // means over the poses (2 and 1 when consistent)
  std::vector<io::TumPose> trajectory;
};

// A run's rawlog or bag through the lidar stage and the Localizer, from the true first
// pose; errors against the truth at each sweep's stamp.
inline LidarResult localise(const LidarRun& spec, bool from_bag, bool deskew = true,
                            const config::LocalizeConfig* config = nullptr) {
  const std::string dir = simulated(spec);
  const bool lidar = spec.sensor == sim_robvigil::SimSensor::kLidar3D;
  config::LocalizeConfig cfg = config ? *config : lidar ? lidarConfig() : tiltingConfig();
  if (lidar) cfg.lidar->deskew = deskew;
  const std::vector<replay::ReplayEvent> events =
      from_bag ? rosbag::readRosbag(dir + "/run.bag").events : mrpt_io::readRawlog(dir + "/log.rawlog").events;
  const std::vector<io::TumPose> truth = io::readTum(dir + "/truth.tum");
  const mapfile::MapData& map = bandMap(spec.map);
  const std::unique_ptr<sensor_stage::SensorStage> stage = sensor_stage::makeSensorStage(cfg, {});
  localize::Localizer loc(map.matchField(), map.occupancy, cfg.localizer);
  LidarResult res;
  std::size_t k = 0;
  double sum_pos = 0, sum_head = 0, points = 0, sum_nees_pos = 0, sum_nees_head = 0;
  for (const replay::ReplayEvent& e : events) {
    if (e.type == replay::ReplayEvent::Type::kOdometry) loc.addOdometry(e.t, e.odometry);
    if (!stage->isStep(e)) continue;
    while (k + 1 < truth.size() && truth[k].t < e.t - 1e-3) ++k;
    EXPECT_NEAR(truth[k].t, e.t, 1e-3);
    const Pose2D& gt = truth[k].pose;
    const PointCloud pts = sensor_stage::stepPoints(*stage, e, dir);
    if (pts.cols() == 0 && res.sweeps == 0) continue;  // the tilting laser's first scan
    if (res.sweeps == 0) loc.startTracking(gt, false);
    const localize::LocalizerStep st = loc.addScan(e.t, pts);
    ++res.sweeps;
    points += static_cast<double>(pts.cols());
    if (!st.pose_valid) continue;
    const Pose2D& p = st.estimate.pose;
    const double dpos = std::hypot(p.x - gt.x, p.y - gt.y);
    sum_pos += dpos;
    const double dhead = std::remainder(p.theta - gt.theta, 2 * kPi);
    sum_head += std::abs(dhead) * 180 / kPi;
    const Eigen::Matrix3d& P = st.estimate.covariance;
    const Eigen::Vector2d exy(p.x - gt.x, p.y - gt.y);
    sum_nees_pos += exy.dot(P.topLeftCorner<2, 2>().inverse() * exy);
    sum_nees_head += dhead * dhead / P(2, 2);
    res.max_pos_m = std::max(res.max_pos_m, dpos);
    res.trajectory.push_back({e.t, p});
  }
  const double n = static_cast<double>(std::max<std::size_t>(res.trajectory.size(), 1));
  res.mean_pos_m = sum_pos / n;
  res.mean_head_deg = sum_head / n;
  res.nees_position = sum_nees_pos / n;
  res.nees_heading = sum_nees_head / n;
  res.mean_points = points / static_cast<double>(std::max<std::size_t>(res.sweeps, 1));
  return res;
}

// |D| (the field's distance) of every stage point of the run's sweeps, each sweep placed at
// the true pose of its stamp: how far the points lie from the map's surfaces.
inline std::vector<float> distancesAtTruth(const LidarRun& spec, const config::LocalizeConfig& cfg) {
  const std::string dir = simulated(spec);
  const auto stage = sensor_stage::makeSensorStage(cfg, {});
  const std::vector<io::TumPose> truth = io::readTum(dir + "/truth.tum");
  const mapfile::MapData& map = bandMap(spec.map);
  std::vector<float> d;
  std::size_t k = 0;
  for (const replay::ReplayEvent& e : mrpt_io::readRawlog(dir + "/log.rawlog").events) {
    if (!stage->isStep(e)) continue;
    while (k + 1 < truth.size() && truth[k].t < e.t - 1e-3) ++k;
    const Pose2D& gt = truth[k].pose;
    const PointCloud pts = sensor_stage::stepPoints(*stage, e, dir);
    PointCloud world(3, pts.cols());
    const float c = float(std::cos(gt.theta)), s = float(std::sin(gt.theta));
    for (Eigen::Index i = 0; i < pts.cols(); ++i) {
      world.col(i) << float(gt.x) + c * pts(0, i) - s * pts(1, i), float(gt.y) + s * pts(0, i) + c * pts(1, i),
          pts(2, i);
    }
    std::vector<field::Sample> out(static_cast<std::size_t>(pts.cols()));
    map.matchField().sample(world, out.data());
    for (const field::Sample& x : out) d.push_back(std::abs(x.d));
  }
  return d;
}

// The median of distancesAtTruth, deskew or not: people and far-off clutter do not weigh.
inline double medianDistanceAtTruth(const LidarRun& spec, bool deskew) {
  config::LocalizeConfig cfg = lidarConfig();
  cfg.lidar->deskew = deskew;
  std::vector<float> d = distancesAtTruth(spec, cfg);
  std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
  return d.empty() ? 0.0 : d[d.size() / 2];
}

}  // namespace pm::lidar3d_test
