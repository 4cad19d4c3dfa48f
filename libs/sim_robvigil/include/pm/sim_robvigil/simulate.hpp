#pragma once
// RobVigil simulator (paper §2.2, §6.2): a differential-drive robot driving a collision-
// free route through an OctoMap building among walking people, seen by the tilting laser
// (ray-cast against the OctoMap), optionally a planar laser at 0.3 m from the same world,
// wheel odometry with drift and slip, and a compass with noise and disturbances. Writes
// an MRPT rawlog and the ground truth. It shares no code with the map builder or the
// matcher (its own free-space grid, its own ray casting through the OctoMap library), so
// it can serve as ground truth. OctoMap and MRPT stay private to this library.

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "pm/common/pose.hpp"
#include "pm/sensors/tilting_laser.hpp"

namespace pm::sim_robvigil {

struct HokuyoParams {  // URG-04LX-UG01
  int beams = 683;                 // 240 deg at 0.352 deg
  double fov_deg = 240.0;
  double range_max_m = 5.6;
  double sigma_near_m = 0.01;      // datasheet: +-10 mm up to 1 m...
  double sigma_rel = 0.01;         // ...and 1 % of the range beyond
  double dropout = 0.02;           // no echo (reported at range_max) per beam
  int decimation = 2;              // beams written to the log: every N-th
};

// A 16-beam spinning lidar (Velodyne VLP-16 geometry, issue 25): beams from -15 to +15
// deg, 2 deg apart, one turn per sweep (10 Hz) in 0.2 deg azimuth steps, each firing at
// its own time while the robot moves; turning clockwise seen from above, azimuth 0 on the
// sensor's x axis at the sweep's start; the sweep is stamped at its end.
struct LidarSimParams {
  int beams = 16;
  double elevation_min_deg = -15.0, elevation_step_deg = 2.0;
  double azimuth_step_deg = 0.2;
  double sweep_s = 0.1;
  double range_max_m = 100.0;
  double sigma_m = 0.015;   // VLP-16 datasheet: +-3 cm typical
  double dropout = 0.02;    // no echo, per firing
  double x_m = 0.0, y_m = 0.0, z_m = 1.0;  // mount in the vehicle frame, axes the vehicle's
};

enum class SimSensor { kTilting, kPlanar, kLidar3D };

struct SimParams {
  double seconds = 60.0;
  int people = 0;
  std::uint32_t seed = 1;
  double scan_period_s = 0.1;      // both lasers; the paper's 100 ms cycle
  double speed_m_s = 0.4;          // cruise speed of the route
  double max_turn_rate_rad_s = 0.8;
  // The robot's body for the route's free space (map frame heights) and its clearance.
  double robot_z_min_m = 0.1, robot_z_max_m = 1.2, robot_radius_m = 0.35;
  double route_clearance_m = 0.55;  // the route stays this far from obstacles
  HokuyoParams laser;
  SimSensor sensor = SimSensor::kTilting;  // the main sensor (the planar laser as below)
  LidarSimParams lidar;
  double odometry_rate_hz = 50.0;  // with the lidar: odometry between the sweeps (deskew)
  sensors::TiltingLaserParams mount;  // the tilting laser's mount and sweep
  bool planar_laser = true;            // also the planar laser at 0.3 m
  double planar_height_m = 0.3;
  double planar_x_m = 0.2;
  // Odometry: scale error per wheel pair (systematic), noise per metre and radian, slips.
  double odo_scale_error = 0.01;
  double odo_heading_bias_rad_per_m = 0.2 * kPi / 180.0;
  double odo_sigma_d_per_sqrt_m = 0.01;
  double odo_sigma_theta_per_sqrt_rad = 0.02;
  double slip_rate_hz = 0.05;       // a wheel slip every ~20 s
  double slip_max_rad = 3.0 * kPi / 180.0;
  // Compass (HMC5843-like): noise, and disturbed zones (iron beams) in the building.
  double compass_rate_hz = 10.0;
  double compass_sigma_rad = 2.0 * kPi / 180.0;
  int compass_disturbances = 3;     // discs of 1.5 m radius with a 20-60 deg offset
  // People: cylinders of radius 0.25 m, 1.6-1.8 m tall, a fifth of them 1.8-1.95 m.
  double person_radius_m = 0.25;
  double tall_fraction = 0.2;
  double start_x_m = 0.0, start_y_m = 0.0;  // used when start_given
  bool start_given = false;
  // Also the same run as a ROS 1 bag (empty: none): /odom and tf odom -> base_link, the
  // tilting laser as /scan in frame `laser` moving in /tf (base_link -> laser at 100 Hz),
  // the lidar as /points (PointCloud2 x, y, z, time) in frame `lidar` and the planar
  // laser as /scan_2d, their mounts in /tf_static; no compass (docs/lidar3d.md).
  std::string bag_path;
};

struct SimSummary {
  std::size_t scans = 0;
  double distance_m = 0.0;
  std::vector<pm::Pose2D> truth;  // at each scan time
  std::vector<double> t;
  std::size_t tilting_points_above_z_min = 0;
  std::size_t lidar_points = 0;  // lidar returns written
  double route_area_m2 = 0.0;  // the free space the route may use
};

// Simulates and writes dir/log.rawlog and dir/truth.tum (atomically; the folder must
// exist). Bad map -> pm::io::InputError; bad params -> std::invalid_argument.
SimSummary simulate(const std::string& map_path, const std::string& dir, const SimParams& p);

// `pm-simulate robvigil ...` as a library function; argv[0] is "robvigil".
int runRobvigilTool(int argc, const char* const* argv, std::ostream& out, std::ostream& err);

}  // namespace pm::sim_robvigil
