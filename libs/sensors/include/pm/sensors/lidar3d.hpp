#pragma once
// Sensor-to-points stage for a multi-beam 3D lidar (issue 25; Velodyne VLP-16, Ouster,
// Hesai): one sweep's points -> the vehicle-frame points the 3D field is matched with,
// in three parts (docs/lidar3d.md):
//  1. band: points whose range lies in [range_min, range_max], then only those at
//     z >= z_min in the vehicle frame (METHOD §1/§5, the tilting laser's rule: the
//     building above people's heads), and below z_max when it is set (the map's band top);
//  2. deskew: each point moved from the vehicle's pose when it was measured (its own time
//     in the sweep) to the vehicle's pose at the reference time (the newest odometry
//     reading the sweep came with: the pose the tracker estimates at this step), the
//     odometry interpolated across the sweep (and extended at its last velocity past its
//     newest reading);
//  3. selection: one point per voxel of voxel_m (the first in the sweep), then thinned
//     evenly in voxel order to max_points (the tilting laser's 765 per step by default).

#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "pm/common/pose.hpp"

namespace pm::sensors {

// A cumulative odometry reading (the log's, in its own frame).
struct OdometrySample {
  double t = 0.0;
  Pose2D pose;
};

// One sweep as the readers deliver it.
struct PointSweep {
  double t = 0.0;       // the sweep's stamp (outputs use it)
  std::string label;    // the sensor's label or topic
  PointCloud points = PointCloud(3, 0);  // in the sensor's frame
  // Per point, seconds after t (negative before it); empty: no times known (a point cloud
  // without them and without azimuth-derived times: no deskew).
  std::vector<float> dt_s;
  Eigen::Isometry3d sensor_pose = Eigen::Isometry3d::Identity();  // sensor in the vehicle frame
  // The odometry readings before the sweep's event (oldest first, the reader's last
  // ~0.5 s): what deskew interpolates. Empty: no deskew.
  std::vector<OdometrySample> odometry;
};

// Config section [lidar3d].
struct Lidar3DParams {
  double z_min_m = 1.8;    // METHOD §1/§5: only the building above people's heads
  double z_max_m = 0.0;    // 0: no upper cut; else drop points above (the map's band top)
  double range_min_m = 1.0;   // VLP-16: returns closer than ~1 m are the robot itself
  double range_max_m = 100.0;
  double voxel_m = 0.05;   // one point per voxel of this size (0: no voxel grid)
  int max_points = 765;    // per sweep (the tilting laser's per 100 ms, the paper's count)
  bool deskew = true;
  // For sweeps without per-point times (a rawlog CObservationPointCloud): a spinning
  // sensor's times from each point's azimuth in the sensor frame, one turn in
  // sweep_period_s, the stamp at the turn's end, turning clockwise seen from above (the
  // Velodyne's way: azimuth measured clockwise from the x axis, increasing with time).
  // 0: such sweeps are not deskewed.
  double sweep_period_s = 0.1;
  // Where in the turn the stamp lies: 0 = the turn's start (azimuth 0 deg first, as
  // Velodyne drivers stamp), 1 = its end.
  double stamp_at_fraction = 1.0;

  // ParamError naming the INI key: z_min finite, z_max 0 or above z_min, 0 <= range_min
  // < range_max <= 1000, voxel in [0, 10] m, max_points in [1, 1000000], sweep_period in
  // [0, 1] s, stamp_at_fraction in [0, 1].
  void validate() const;
};

// What each part did, for the bench and the tests.
struct LidarSweepStats {
  std::size_t input = 0, in_band = 0, voxels = 0, kept = 0;
  bool deskewed = false;
};

// The odometry pose at t from the samples (sorted by time): linear between the two around
// t (heading along the shorter way), extended at the last (or first) pair's velocity
// outside them; a single sample is held. Needs at least one sample.
Pose2D odometryAt(const std::vector<OdometrySample>& samples, double t);

// Per-point times from the azimuth (see Lidar3DParams::sweep_period_s), seconds after
// the stamp; empty when sweep_period_s is 0.
std::vector<float> azimuthTimes(const PointCloud& sensor_points, const Lidar3DParams& p);

// The whole stage: band, deskew, selection (above).
PointCloud lidarSweepToPoints(const PointSweep& sweep, const Lidar3DParams& p,
                              LidarSweepStats* stats = nullptr);

}  // namespace pm::sensors
