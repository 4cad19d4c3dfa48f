#include "pm/sim_robvigil/simulate.hpp"

#include <mrpt/io/CFileOutputStream.h>
#include <mrpt/maps/CSimplePointsMap.h>
#include <mrpt/obs/CObservationPointCloud.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/obs/CObservationIMU.h>
#include <mrpt/obs/CObservationOdometry.h>
#include <mrpt/poses/CPose3D.h>
#include <mrpt/serialization/CArchive.h>
#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <random>
#include <sstream>
#include <stdexcept>

#include "pm/common/params.hpp"
#include "pm/io/atomic_file.hpp"
#include "pm/io/error.hpp"
#include "pm/io/octomap_file.hpp"
#include "pm/io/tum.hpp"
#include "pm/rosbag/ros1_writer.hpp"

namespace pm::sim_robvigil {
namespace {

using mrpt::poses::CPose3D;

constexpr double kT0 = 1.7e9;  // rawlog timestamps: seconds since the epoch
constexpr double kDt = 0.01;   // simulation step

// The robot's free space at its body heights, on a 0.1 m grid: a cell is free when no
// OctoMap voxel of its column between robot_z_min and robot_z_max is occupied and at
// least one is known free (a mapping laser leaves most of a column unknown). Then dilated
// by a clearance from every cell that is not free; the route and the people use the
// largest connected part.
class FreeGrid {
 public:
  FreeGrid(const octomap::OcTree& tree, double z_lo, double z_hi) {
    double mnx, mny, mnz, mxx, mxy, mxz;
    tree.getMetricMin(mnx, mny, mnz);
    tree.getMetricMax(mxx, mxy, mxz);
    ox_ = mnx;
    oy_ = mny;
    w_ = static_cast<int>(std::ceil((mxx - mnx) / kRes));
    h_ = static_cast<int>(std::ceil((mxy - mny) / kRes));
    free_.assign(std::size_t(w_) * h_, 0);
    const double step = tree.getResolution();
    for (int y = 0; y < h_; ++y) {
      for (int x = 0; x < w_; ++x) {
        bool occupied = false, known_free = false;
        for (double z = z_lo; z <= z_hi && !occupied; z += step) {
          const octomap::OcTreeNode* n = tree.search(cx(x), cy(y), z);
          if (!n) continue;
          occupied = tree.isNodeOccupied(n);
          known_free = known_free || !occupied;
        }
        free_[idx(x, y)] = known_free && !occupied;
      }
    }
  }

  // Free cells within `clearance` of a non-free one stop being free.
  FreeGrid dilated(double clearance) const {
    FreeGrid g = *this;
    const int r = static_cast<int>(std::ceil(clearance / kRes));
    for (int y = 0; y < h_; ++y) {
      for (int x = 0; x < w_; ++x) {
        if (free_[idx(x, y)]) continue;
        for (int dy = -r; dy <= r; ++dy) {
          for (int dx = -r; dx <= r; ++dx) {
            if ((dx * dx + dy * dy) * kRes * kRes > clearance * clearance) continue;
            if (inside(x + dx, y + dy)) g.free_[idx(x + dx, y + dy)] = 0;
          }
        }
      }
    }
    return g;
  }

  // Keeps only the largest 4-connected free region.
  void keepLargestRegion() {
    std::vector<int> label(free_.size(), -1);
    int best = -1;
    std::size_t best_size = 0;
    int next = 0;
    for (std::size_t s = 0; s < free_.size(); ++s) {
      if (!free_[s] || label[s] >= 0) continue;
      std::deque<std::size_t> q{s};
      label[s] = next;
      std::size_t size = 0;
      while (!q.empty()) {
        const std::size_t c = q.front();
        q.pop_front();
        ++size;
        const int x = int(c % w_), y = int(c / w_);
        for (auto [dx, dy] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
          if (!inside(x + dx, y + dy)) continue;
          const std::size_t n = idx(x + dx, y + dy);
          if (free_[n] && label[n] < 0) {
            label[n] = next;
            q.push_back(n);
          }
        }
      }
      if (size > best_size) best_size = size, best = next;
      ++next;
    }
    for (std::size_t s = 0; s < free_.size(); ++s) free_[s] = label[s] == best && best >= 0;
    cells_.clear();
    for (std::size_t s = 0; s < free_.size(); ++s)
      if (free_[s]) cells_.push_back(s);
  }

  bool freeAt(double x, double y) const {
    const int ix = static_cast<int>(std::floor((x - ox_) / kRes));
    const int iy = static_cast<int>(std::floor((y - oy_) / kRes));
    return inside(ix, iy) && free_[idx(ix, iy)];
  }
  template <class Rng>
  Eigen::Vector2d randomFree(Rng& rng) const {
    if (cells_.empty()) throw std::runtime_error("no free space for the robot in the map");
    const std::size_t c = cells_[std::uniform_int_distribution<std::size_t>(0, cells_.size() - 1)(rng)];
    return {cx(int(c % w_)), cy(int(c / w_))};
  }
  std::size_t freeCells() const { return cells_.size(); }
  double minX() const { return ox_; }
  double minY() const { return oy_; }
  double maxX() const { return ox_ + w_ * kRes; }
  double maxY() const { return oy_ + h_ * kRes; }

  // Shortest 8-connected path of free cells, shortened by line of sight.
  std::vector<Eigen::Vector2d> path(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const {
    const int ax = int(std::floor((a.x() - ox_) / kRes)), ay = int(std::floor((a.y() - oy_) / kRes));
    const int bx = int(std::floor((b.x() - ox_) / kRes)), by = int(std::floor((b.y() - oy_) / kRes));
    if (!inside(ax, ay) || !inside(bx, by)) return {};
    std::vector<int> prev(free_.size(), -2);
    std::deque<std::size_t> q{idx(ax, ay)};
    prev[idx(ax, ay)] = -1;
    while (!q.empty() && prev[idx(bx, by)] == -2) {
      const std::size_t c = q.front();
      q.pop_front();
      const int x = int(c % w_), y = int(c / w_);
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          if ((dx || dy) && inside(x + dx, y + dy)) {
            const std::size_t n = idx(x + dx, y + dy);
            if (free_[n] && prev[n] == -2) {
              prev[n] = int(c);
              q.push_back(n);
            }
          }
        }
      }
    }
    if (prev[idx(bx, by)] == -2) return {};
    std::vector<Eigen::Vector2d> cells;
    for (int c = int(idx(bx, by)); c >= 0; c = prev[c]) cells.push_back({cx(c % w_), cy(c / w_)});
    std::reverse(cells.begin(), cells.end());
    std::vector<Eigen::Vector2d> out{cells.front()};
    std::size_t i = 0;
    while (i + 1 < cells.size()) {
      std::size_t j = cells.size() - 1;
      while (j > i + 1 && !lineFree(cells[i], cells[j])) --j;
      out.push_back(cells[j]);
      i = j;
    }
    return out;
  }

 private:
  static constexpr double kRes = 0.1;
  bool inside(int x, int y) const { return x >= 0 && y >= 0 && x < w_ && y < h_; }
  std::size_t idx(int x, int y) const { return std::size_t(y) * w_ + x; }
  double cx(int x) const { return ox_ + (x + 0.5) * kRes; }
  double cy(int y) const { return oy_ + (y + 0.5) * kRes; }
  bool lineFree(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const {
    const int n = static_cast<int>(std::ceil((b - a).norm() / (0.5 * kRes))) + 1;
    for (int k = 0; k <= n; ++k) {
      const Eigen::Vector2d p = a + (b - a) * (double(k) / n);
      if (!freeAt(p.x(), p.y())) return false;
    }
    return true;
  }
  double ox_ = 0, oy_ = 0;
  int w_ = 0, h_ = 0;
  std::vector<std::uint8_t> free_;
  std::vector<std::size_t> cells_;
};

// Something that follows waypoints through the free grid: the robot (differential
// drive, turn-rate limited) or a person (walks straight between waypoints).
struct Walker {
  Eigen::Vector2d pos;
  double heading = 0.0;
  std::vector<Eigen::Vector2d> route;
  std::size_t next = 0;
};

template <class Rng>
void newRoute(Walker& w, const FreeGrid& grid, Rng& rng) {
  for (int attempt = 0; attempt < 20; ++attempt) {
    const Eigen::Vector2d goal = grid.randomFree(rng);
    if ((goal - w.pos).norm() < 3.0) continue;
    w.route = grid.path(w.pos, goal);
    if (w.route.size() >= 2) {
      w.next = 1;
      return;
    }
  }
  w.route = {w.pos};
  w.next = 1;
}

struct Person {
  Walker walk;
  double speed = 1.0;
  double height = 1.7;
};

// The servo's tilt at time t: a triangle wave between the sweep's ends starting at the
// lower end going up (its own code, not pm::sensors', so the log is ground truth).
double servoTilt(const sensors::TiltingLaserParams& m, double t) {
  const double span = m.tilt_max_rad - m.tilt_min_rad;
  const double period = 2.0 * span / m.sweep_rate_rad_s;
  double ph = std::fmod(t, period) / period;  // 0..1
  if (ph < 0) ph += 1.0;
  return ph < 0.5 ? m.tilt_min_rad + 2.0 * ph * span : m.tilt_max_rad - (2.0 * ph - 1.0) * span;
}

CPose3D laserOnVehicle(const sensors::TiltingLaserParams& m, double tilt) {
  return CPose3D(m.servo_x_m, m.servo_y_m, m.servo_z_m, m.servo_yaw_rad, 0, 0) +
         CPose3D(0, 0, 0, 0, tilt, 0) + CPose3D(m.laser_x_m, m.laser_y_m, m.laser_z_m, 0, 0, 0);
}

// First hit of a ray with the people (vertical cylinders standing on z = 0).
double hitPeople(const std::vector<Person>& people, double radius, const Eigen::Vector3d& o,
                 const Eigen::Vector3d& d, double r_max) {
  double best = r_max;
  for (const Person& p : people) {
    const Eigen::Vector2d oc(o.x() - p.walk.pos.x(), o.y() - p.walk.pos.y());
    const double a = d.x() * d.x() + d.y() * d.y();
    const double b = 2.0 * (oc.x() * d.x() + oc.y() * d.y());
    const double c = oc.squaredNorm() - radius * radius;
    if (a > 1e-12) {
      const double disc = b * b - 4 * a * c;
      if (disc >= 0) {
        const double t = (-b - std::sqrt(disc)) / (2 * a);
        if (t > 0 && t < best) {
          const double z = o.z() + t * d.z();
          if (z >= 0 && z <= p.height) best = t;
        }
      }
    }
    if (std::abs(d.z()) > 1e-9) {  // the top of the head
      const double t = (p.height - o.z()) / d.z();
      if (t > 0 && t < best) {
        const Eigen::Vector2d q(o.x() + t * d.x() - p.walk.pos.x(), o.y() + t * d.y() - p.walk.pos.y());
        if (q.norm() <= radius) best = t;
      }
    }
  }
  return best;
}

// Where a ray meets the surface an occupied voxel stands for. The OctoMap says only that
// something is in the voxel; the surface is taken through the voxel's centre, parallel to
// the face the ray entered by (a wall is where its voxels' centres are, as the map's
// field has it), not on the voxel's face, which would make every wall half a voxel
// thicker than the map says.
double surfaceRange(const octomap::OcTree& tree, const octomap::point3d& o,
                    const octomap::point3d& d, const octomap::point3d& centre) {
  octomap::point3d entry;
  const octomap::point3d u = d.normalized();
  if (!tree.getRayIntersection(o, u, centre, entry)) return (centre - o).norm();
  int axis = 0;
  double far = -1;
  for (int k = 0; k < 3; ++k) {
    const double off = std::abs(entry(k) - centre(k));
    if (off > far) far = off, axis = k;
  }
  if (std::abs(u(axis)) < 1e-6) return (entry - o).norm();
  const double t = (centre(axis) - o(axis)) / u(axis);
  return std::max(t, double((entry - o).norm()));
}

double wrap(double a) { return std::atan2(std::sin(a), std::cos(a)); }

struct Disturbance {
  Eigen::Vector2d c;
  double offset;
};

void checkParams(const SimParams& p) {
  if (!(p.seconds > 0 && p.seconds <= 3600)) throw std::invalid_argument("--seconds must be in (0, 3600]");
  if (p.people < 0 || p.people > 500) throw std::invalid_argument("--people must be in 0 .. 500");
  try {
    p.mount.validate();
  } catch (const ParamError& e) {
    throw std::invalid_argument(std::string("tilting laser mount: ") + e.what());
  }
}

// The building, checked byte by byte first (pm/io/octomap_file.hpp), so a cut or corrupt
// file is named by this tool and the OctoMap library never prints its own errors.
std::unique_ptr<octomap::OcTree> readBuilding(const std::string& map_path) {
  pm::io::requireFile(map_path);
  std::ifstream in(map_path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.rfind("# Octomap OcTree binary file", 0) != 0) {
    throw pm::io::InputError(map_path, "byte 0", "not an OctoMap binary (.bt) file");
  }
  pm::io::checkOctoMapFile(bytes, map_path);
  auto tree = std::make_unique<octomap::OcTree>(0.1);
  struct Quiet {  // the OctoMap library reports progress on std::cout / std::cerr
    std::streambuf* out = std::cout.rdbuf(nullptr);
    std::streambuf* err = std::cerr.rdbuf(nullptr);
    ~Quiet() {
      std::cout.rdbuf(out);
      std::cerr.rdbuf(err);
    }
  };
  bool read_ok = false;
  {
    Quiet quiet;
    std::istringstream s(bytes);
    read_ok = tree->readBinary(s);
  }
  if (!read_ok) throw pm::io::InputError(map_path, "", "the OctoMap library could not read it");
  return tree;
}

// One simulated run: the world (building, people, compass disturbances), the robot and
// its sensors, stepped at kDt. The random draws happen in a fixed order, so a seed gives
// the same log byte for byte.
class Simulation {
 public:
  Simulation(const std::string& map_path, const SimParams& p)
      : p_(p),
        map_path_(map_path),
        tree_(readBuilding(map_path)),
        rng_(p.seed),
        body_(*tree_, p.robot_z_min_m, p.robot_z_max_m),
        route_grid_(body_.dilated(p.route_clearance_m)),
        people_grid_(body_.dilated(p.person_radius_m + 0.05)) {
    route_grid_.keepLargestRegion();
    people_grid_.keepLargestRegion();
    sum_.route_area_m2 = route_grid_.freeCells() * 0.01;
    if (route_grid_.freeCells() == 0) {
      throw pm::io::InputError(map_path, "",
                               "no free space at the robot's height wide enough for its route");
    }
    placeRobot();
    placePeople();
    placeDisturbances();
  }

  SimSummary run(const std::string& dir) {
    double t = 0.0, next_scan = 0.0, next_compass = 0.0, next_odometry = 0.0;
    const bool lidar = p_.sensor == SimSensor::kLidar3D;
    const double scan_period = lidar ? p_.lidar.sweep_s : p_.scan_period_s;
    while (t <= p_.seconds + 1e-9) {
      if (t >= next_scan - 1e-9) {
        next_scan += scan_period;
        emitScans(t);
      } else if (lidar && t >= next_odometry - 1e-9) {
        emitOdometry(t);
      }
      if (lidar && t >= next_odometry - 1e-9) next_odometry += 1.0 / p_.odometry_rate_hz;
      if (t >= next_compass - 1e-9) {
        next_compass += 1.0 / p_.compass_rate_hz;
        emitCompass(t);
      }
      if (!p_.bag_path.empty()) step_times_.push_back(t);
      const Eigen::Vector2d pos0 = robot_.pos;
      const double heading0 = robot_.heading;
      const auto [d, dth] = driveRobot();
      if (lidar) fireLidar(t, pos0, heading0);
      countOdometry(d, dth);
      walkPeople();
      t += kDt;
    }
    writeOutputs(dir);
    return sum_;
  }

 private:
  // The start: given (it must be free space at the robot's height: inside the building,
  // not in a wall) or drawn from the route's free space.
  void placeRobot() {
    if (p_.start_given && !body_.freeAt(p_.start_x_m, p_.start_y_m)) {
      std::ostringstream m;
      m << "--start " << p_.start_x_m << "," << p_.start_y_m << " is not in the building's free "
        << "space at the robot's height (" << map_path_ << ", x " << body_.minX() << " .. "
        << body_.maxX() << ", y " << body_.minY() << " .. " << body_.maxY()
        << " m): choose a point inside the building, off its walls";
      throw std::invalid_argument(m.str());
    }
    robot_.pos =
        p_.start_given ? Eigen::Vector2d(p_.start_x_m, p_.start_y_m) : route_grid_.randomFree(rng_);
    newRoute(robot_, route_grid_, rng_);
    if (robot_.route.size() >= 2) {
      const Eigen::Vector2d d = robot_.route[1] - robot_.pos;
      robot_.heading = std::atan2(d.y(), d.x());
    }
  }

  void placePeople() {
    people_.resize(p_.people);
    for (Person& person : people_) {
      do {
        person.walk.pos = people_grid_.randomFree(rng_);
      } while ((person.walk.pos - robot_.pos).norm() < 1.5);
      newRoute(person.walk, people_grid_, rng_);
      person.speed = 0.5 + 0.8 * uni_(rng_);
      person.height =
          uni_(rng_) < p_.tall_fraction ? 1.8 + 0.15 * uni_(rng_) : 1.6 + 0.2 * uni_(rng_);
    }
  }

  void placeDisturbances() {
    for (int k = 0; k < p_.compass_disturbances; ++k) {
      const double sign = uni_(rng_) < 0.5 ? -1.0 : 1.0;
      disturbances_.push_back(
          {route_grid_.randomFree(rng_), sign * (20.0 + 40.0 * uni_(rng_)) * kPi / 180});
    }
  }

  double noisy(double r) {
    const double sigma = r < 1.0 ? p_.laser.sigma_near_m : p_.laser.sigma_rel * r;
    return r + sigma * gauss_(rng_);
  }

  // One beam from `world` (the laser's pose) at angle a: its range and whether it echoed.
  std::pair<float, bool> beam(const CPose3D& world, double a, bool tilting) {
    const mrpt::math::TPoint3D tip =
        world.composePoint(mrpt::math::TPoint3D(std::cos(a), std::sin(a), 0));
    const Eigen::Vector3d o(world.x(), world.y(), world.z());
    const Eigen::Vector3d d = Eigen::Vector3d(tip.x, tip.y, tip.z) - o;
    double r = p_.laser.range_max_m;
    octomap::point3d end;
    const octomap::point3d oo(float(o.x()), float(o.y()), float(o.z()));
    const octomap::point3d dd(float(d.x()), float(d.y()), float(d.z()));
    if (tree_->castRay(oo, dd, end, true, p_.laser.range_max_m))
      r = surfaceRange(*tree_, oo, dd, end);
    r = hitPeople(people_, p_.person_radius_m, o, d, r);
    bool valid = r < p_.laser.range_max_m && uni_(rng_) >= p_.laser.dropout;
    float out = static_cast<float>(valid ? noisy(r) : p_.laser.range_max_m);
    if (valid && out >= p_.laser.range_max_m) valid = false, out = float(p_.laser.range_max_m);
    if (tilting && valid && o.z() + (out / d.norm()) * d.z() >= p_.mount.z_min_m) {
      ++sum_.tilting_points_above_z_min;
    }
    return {out, valid};
  }

  mrpt::serialization::CSerializable::Ptr scanObs(const std::string& label, const CPose3D& sensor,
                                                  double t_scan, bool tilting) {
    auto s = std::make_shared<mrpt::obs::CObservation2DRangeScan>();
    s->sensorLabel = label;
    s->timestamp = mrpt::Clock::fromDouble(kT0 + t_scan);
    s->aperture = static_cast<float>(p_.laser.fov_deg * kPi / 180.0);
    s->rightToLeft = true;
    s->maxRange = static_cast<float>(p_.laser.range_max_m);
    s->sensorPose = sensor;
    s->resizeScan(p_.laser.beams);
    const double beam_step = p_.laser.fov_deg * kPi / 180.0 / (p_.laser.beams - 1);
    const CPose3D robot3(robot_.pos.x(), robot_.pos.y(), 0.0, robot_.heading, 0, 0);
    for (int i = 0; i < p_.laser.beams; ++i) {
      // Each beam at its own time in the sweep: the tilt moves, the robot is held at the
      // scan's pose (docs/robvigil.md: no motion skew is simulated).
      CPose3D laser = sensor;
      if (tilting)
        laser = laserOnVehicle(p_.mount, servoTilt(p_.mount, t_scan + i * p_.mount.beam_period_s));
      const double a = -0.5 * p_.laser.fov_deg * kPi / 180.0 + i * beam_step;
      const auto [out, valid] = beam(robot3 + laser, a, tilting);
      s->setScanRange(i, valid ? std::max(out, 0.02f) : float(p_.laser.range_max_m));
      s->setScanRangeValidity(i, valid);
    }
    return s;
  }

  void emitOdometry(double t) {
    auto o = std::make_shared<mrpt::obs::CObservationOdometry>();
    o->sensorLabel = "ODOMETRY";
    o->timestamp = mrpt::Clock::fromDouble(kT0 + t);
    o->odometry = odo_;
    objs_.push_back(o);
  }

  CPose3D lidarMount() const { return CPose3D(p_.lidar.x_m, p_.lidar.y_m, p_.lidar.z_m, 0, 0, 0); }

  // The lidar's firings in the drive step [t, t + kDt): each at its own time, from the
  // robot's pose then (between its poses before and after the step), into the sweep.
  void fireLidar(double t, const Eigen::Vector2d& pos0, double heading0) {
    const LidarSimParams& L = p_.lidar;
    const int per_turn = static_cast<int>(std::lround(360.0 / L.azimuth_step_deg));
    const double fire_dt = L.sweep_s / per_turn;
    const CPose3D mount = lidarMount();
    for (;;) {
      const double tf = sweep_t0_ + fired_ * fire_dt;  // the next firing's time
      if (tf >= t + kDt - 1e-12) break;
      const double f = std::clamp((tf - t) / kDt, 0.0, 1.0);
      const double th = heading0 + f * wrap(robot_.heading - heading0);
      const Eigen::Vector2d xy = pos0 + f * (robot_.pos - pos0);
      const CPose3D sensor = CPose3D(xy.x(), xy.y(), 0.0, th, 0, 0) + mount;
      const double az = (fired_ % per_turn) * L.azimuth_step_deg * kPi / 180.0;
      for (int b = 0; b < L.beams; ++b) {
        const double el = (L.elevation_min_deg + b * L.elevation_step_deg) * kPi / 180.0;
        // clockwise seen from above: azimuth a points along (cos a, -sin a)
        const Eigen::Vector3d dir(std::cos(el) * std::cos(az), -std::cos(el) * std::sin(az), std::sin(el));
        const double r = lidarRange(sensor, dir);
        if (r > 0) {
          sweep_.push_back((r * dir).cast<float>());
          sweep_dt_.push_back(static_cast<float>(tf - (sweep_t0_ + L.sweep_s)));
        }
      }
      ++fired_;
    }
  }

  // One lidar firing: the range along dir (sensor frame) from `world`, or 0 for no echo.
  double lidarRange(const CPose3D& world, const Eigen::Vector3d& dir) {
    const mrpt::math::TPoint3D tip = world.composePoint(mrpt::math::TPoint3D(dir.x(), dir.y(), dir.z()));
    const Eigen::Vector3d o(world.x(), world.y(), world.z());
    const Eigen::Vector3d d = Eigen::Vector3d(tip.x, tip.y, tip.z) - o;
    double r = p_.lidar.range_max_m;
    octomap::point3d end;
    const octomap::point3d oo(float(o.x()), float(o.y()), float(o.z()));
    const octomap::point3d dd(float(d.x()), float(d.y()), float(d.z()));
    if (tree_->castRay(oo, dd, end, true, p_.lidar.range_max_m)) r = surfaceRange(*tree_, oo, dd, end);
    r = hitPeople(people_, p_.person_radius_m, o, d, r);
    const bool echo = r < p_.lidar.range_max_m && uni_(rng_) >= p_.lidar.dropout;
    const double noise = p_.lidar.sigma_m * gauss_(rng_);
    return echo ? std::max(r + noise, 0.01) : 0.0;
  }

  // The sweep that ended at t as a CObservationPointCloud (points in the sensor frame, in
  // firing order), stamped at its end; the next sweep starts at t.
  void emitSweep(double t) {
    if (!sweep_.empty()) {
      auto pc = std::make_shared<mrpt::obs::CObservationPointCloud>();
      pc->sensorLabel = "LIDAR3D";
      pc->timestamp = mrpt::Clock::fromDouble(kT0 + t);
      pc->sensorPose = lidarMount();
      auto map = std::make_shared<mrpt::maps::CSimplePointsMap>();
      map->reserve(sweep_.size());
      for (const Eigen::Vector3f& q : sweep_) map->insertPointFast(q.x(), q.y(), q.z());
      pc->pointcloud = map;
      objs_.push_back(pc);
      sum_.lidar_points += sweep_.size();
      sweep_times_.push_back(sweep_dt_);
    }
    sweep_.clear();
    sweep_dt_.clear();
    sweep_t0_ = t;
    fired_ = 0;
  }

  // Odometry, the main sensor and the planar laser at the scan time, and the truth.
  void emitScans(double t) {
    emitOdometry(t);
    if (p_.sensor == SimSensor::kTilting) {
      const double tilt0 = servoTilt(p_.mount, t);
      objs_.push_back(scanObs("TILT_LASER", laserOnVehicle(p_.mount, tilt0), t, true));
    } else if (p_.sensor == SimSensor::kLidar3D) {
      emitSweep(t);
    }
    if (p_.planar_laser) {
      objs_.push_back(
          scanObs("LASER_2D", CPose3D(p_.planar_x_m, 0, p_.planar_height_m, 0, 0, 0), t, false));
    }
    sum_.truth.push_back({robot_.pos.x(), robot_.pos.y(), robot_.heading});
    sum_.t.push_back(kT0 + t);
    ++sum_.scans;
  }

  void emitCompass(double t) {
    double offset = 0.0;
    for (const Disturbance& d : disturbances_) {
      if ((d.c - robot_.pos).norm() < 1.5) offset = d.offset;
    }
    auto imu = std::make_shared<mrpt::obs::CObservationIMU>();
    imu->sensorLabel = "COMPASS";
    imu->timestamp = mrpt::Clock::fromDouble(kT0 + t + 0.001);
    imu->set(mrpt::obs::IMU_YAW,
             wrap(robot_.heading + offset + p_.compass_sigma_rad * gauss_(rng_)));
    objs_.push_back(imu);
  }

  // The robot: pure pursuit along its route, slower in turns. Returns the step (d, dth).
  std::pair<double, double> driveRobot() {
    if (robot_.next >= robot_.route.size()) newRoute(robot_, route_grid_, rng_);
    const Eigen::Vector2d target = robot_.route[std::min(robot_.next, robot_.route.size() - 1)];
    const Eigen::Vector2d to = target - robot_.pos;
    const double err = wrap(std::atan2(to.y(), to.x()) - robot_.heading);
    const double w = std::clamp(2.0 * err, -p_.max_turn_rate_rad_s, p_.max_turn_rate_rad_s);
    const double v = p_.speed_m_s * std::pow(std::max(0.0, std::cos(err)), 4);
    const double d = v * kDt, dth = w * kDt;
    robot_.pos +=
        d * Eigen::Vector2d(std::cos(robot_.heading + dth / 2), std::sin(robot_.heading + dth / 2));
    robot_.heading = wrap(robot_.heading + dth);
    sum_.distance_m += d;
    if (to.norm() < 0.25) ++robot_.next;
    return {d, dth};
  }

  // Odometry: scale error, heading bias per metre, random walk, and now and then a slip
  // (one wheel spinning for 0.3 s: a heading error the encoders do not see).
  void countOdometry(double d, double dth) {
    if (slip_left_ <= 0 && uni_(rng_) < p_.slip_rate_hz * kDt) {
      slip_left_ = 0.3;
      slip_rate_ = (2 * uni_(rng_) - 1) * p_.slip_max_rad / 0.3;
    }
    double d_odo =
        d * (1 + p_.odo_scale_error) + p_.odo_sigma_d_per_sqrt_m * std::sqrt(d) * gauss_(rng_);
    double th_odo = dth + p_.odo_heading_bias_rad_per_m * d +
                    p_.odo_sigma_theta_per_sqrt_rad * std::sqrt(std::abs(dth)) * gauss_(rng_);
    if (slip_left_ > 0) {
      th_odo -= slip_rate_ * kDt;  // the true turn differed from what the wheels counted
      slip_left_ -= kDt;
    }
    odo_ = odo_ +
           mrpt::poses::CPose2D(d_odo * std::cos(th_odo / 2), d_odo * std::sin(th_odo / 2), th_odo);
  }

  // People walk their own routes.
  void walkPeople() {
    for (Person& person : people_) {
      Walker& pw = person.walk;
      if (pw.next >= pw.route.size()) newRoute(pw, people_grid_, rng_);
      const Eigen::Vector2d tg = pw.route[std::min(pw.next, pw.route.size() - 1)];
      const Eigen::Vector2d dv = tg - pw.pos;
      const double step = person.speed * kDt;
      if (dv.norm() <= step) {
        pw.pos = tg;
        ++pw.next;
      } else {
        pw.pos += dv.normalized() * step;
      }
    }
  }

  // Outputs, each whole or not at all.
  void writeOutputs(const std::string& dir) const {
    std::error_code ec;
    if (!std::filesystem::is_directory(dir, ec))
      throw pm::io::InputError(dir, "", "no such folder");
    const std::string log_path = dir + "/log.rawlog";
    const std::string tmp = log_path + ".tmp";
    {
      mrpt::io::CFileOutputStream f(tmp);
      auto ar = mrpt::serialization::archiveFrom(f);
      for (const auto& o : objs_) ar << *o;
    }
    std::filesystem::rename(tmp, log_path);
    if (!p_.bag_path.empty()) writeBag();
    std::vector<pm::io::TumPose> truth;
    for (std::size_t i = 0; i < sum_.truth.size(); ++i) truth.push_back({sum_.t[i], sum_.truth[i]});
    pm::io::writeFileAtomically(
        dir + "/truth.tum",
        pm::io::formatTum(truth,
                          "pm-simulate robvigil ground truth: the vehicle pose at each scan"));
  }

  // The run as a ROS 1 bag, message by message in time order (see SimParams::bag_path).
  void writeBag() const {
    using rosbag::RosTime;
    rosbag::Ros1BagWriter bag(p_.bag_path);
    const RosTime t0 = RosTime::fromSeconds(kT0);
    std::vector<rosbag::Ros1Transform> mounts = {
        {t0, "base_link", "lidar", isometry(lidarMount())},
        {t0, "base_link", "laser_2d", isometry(CPose3D(p_.planar_x_m, 0, p_.planar_height_m, 0, 0, 0))}};
    bag.tf("/tf_static", mounts, t0);
    std::size_t joint = 0, sweep = 0;
    const bool tilting = p_.sensor == SimSensor::kTilting;
    for (const auto& obj : objs_) {
      const double t = mrpt::Clock::toDouble(dynamic_cast<const mrpt::obs::CObservation&>(*obj).timestamp);
      // the tilt joint up to this message's time (the samples at the scan times included)
      for (; tilting && joint < step_times_.size() && kT0 + step_times_[joint] <= t; ++joint) {
        const RosTime st = RosTime::fromSeconds(kT0 + step_times_[joint]);
        const CPose3D laser = laserOnVehicle(p_.mount, servoTilt(p_.mount, step_times_[joint]));
        bag.tf("/tf", {{st, "base_link", "laser", isometry(laser)}}, st);
      }
      writeBagMessage(bag, *obj, sweep);
    }
    bag.close();
  }

  void writeBagMessage(rosbag::Ros1BagWriter& bag, const mrpt::serialization::CSerializable& obj,
                       std::size_t& sweep) const {
    using rosbag::RosTime;
    if (const auto* o = dynamic_cast<const mrpt::obs::CObservationOdometry*>(&obj)) {
      const RosTime st = RosTime::fromSeconds(mrpt::Clock::toDouble(o->timestamp));
      const Pose2D pose{o->odometry.x(), o->odometry.y(), o->odometry.phi()};
      bag.tf("/tf", {{st, "odom", "base_link", isometry(CPose3D(pose.x, pose.y, 0, pose.theta, 0, 0))}}, st);
      bag.odometry("/odom", st, "odom", "base_link", pose, st);
    } else if (const auto* pc = dynamic_cast<const mrpt::obs::CObservationPointCloud*>(&obj)) {
      rosbag::Ros1PointCloud c;
      c.stamp = RosTime::fromSeconds(mrpt::Clock::toDouble(pc->timestamp));
      c.frame = "lidar";
      const auto& xs = pc->pointcloud->getPointsBufferRef_x();
      const auto& ys = pc->pointcloud->getPointsBufferRef_y();
      const auto& zs = pc->pointcloud->getPointsBufferRef_z();
      for (std::size_t i = 0; i < xs.size(); ++i) c.points.emplace_back(xs[i], ys[i], zs[i]);
      c.time_s = sweep_times_[sweep++];
      bag.pointCloud("/points", c, c.stamp);
    } else if (const auto* sc = dynamic_cast<const mrpt::obs::CObservation2DRangeScan*>(&obj)) {
      rosbag::Ros1LaserScan l;
      l.stamp = RosTime::fromSeconds(mrpt::Clock::toDouble(sc->timestamp));
      const bool tilt = sc->sensorLabel == "TILT_LASER";
      l.frame = tilt ? "laser" : "laser_2d";
      const std::size_t n = sc->getScanSize();
      l.angle_min = -0.5f * sc->aperture;
      l.angle_increment = n > 1 ? sc->aperture / static_cast<float>(n - 1) : 0.0f;
      l.time_increment = static_cast<float>(p_.mount.beam_period_s);
      l.range_max = sc->maxRange;
      for (std::size_t i = 0; i < n; ++i)  // no echo: reported at range_max, as ROS drivers do
        l.ranges.push_back(sc->getScanRangeValidity(i) ? sc->getScanRange(i) : sc->maxRange);
      bag.laserScan(tilt ? "/scan" : "/scan_2d", l, l.stamp);
    }
  }

  static Eigen::Isometry3d isometry(const CPose3D& p) {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = p.getRotationMatrix().asEigen();
    t.translation() = Eigen::Vector3d(p.x(), p.y(), p.z());
    return t;
  }

  const SimParams& p_;
  std::string map_path_;
  std::unique_ptr<octomap::OcTree> tree_;
  std::mt19937 rng_;
  std::normal_distribution<double> gauss_{0.0, 1.0};
  std::uniform_real_distribution<double> uni_{0.0, 1.0};
  FreeGrid body_, route_grid_, people_grid_;
  SimSummary sum_;
  Walker robot_;
  std::vector<Person> people_;
  std::vector<Disturbance> disturbances_;
  std::vector<mrpt::serialization::CSerializable::Ptr> objs_;
  mrpt::poses::CPose2D odo_{0, 0, 0};
  double slip_left_ = 0.0, slip_rate_ = 0.0;
  std::vector<Eigen::Vector3f> sweep_;  // the lidar's returns since sweep_t0_
  std::vector<float> sweep_dt_;         // their firing times after the sweep's end (<= 0)
  std::vector<std::vector<float>> sweep_times_;  // each written sweep's, for the bag
  std::vector<double> step_times_;      // the simulation's steps, for the bag's tilt joint
  double sweep_t0_ = 0.0;
  long fired_ = 0;  // firings of this sweep so far
};

}  // namespace

SimSummary simulate(const std::string& map_path, const std::string& dir, const SimParams& p) {
  checkParams(p);
  return Simulation(map_path, p).run(dir);
}

}  // namespace pm::sim_robvigil
