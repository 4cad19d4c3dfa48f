#pragma once
// The session record: everything pm-robot received (odometry, compass, laser scans, the
// live 3D lidar's sweeps, the accepted commands), as an MRPT rawlog (a stream of
// observations: CObservationOdometry, CObservationIMU with the yaw,
// CObservation2DRangeScan, CObservationPointCloud, CObservationComment), so a field
// problem is replayed with pm-localize or
// MRPT's own tools. Written as it comes and flushed every cycle: after a crash the file
// holds every whole observation before it; closed cleanly on exit.

#include <memory>
#include <string>

#include "pm/common/pose.hpp"
#include "pm/sensors/laser_scan.hpp"
#include "pm/sensors/lidar3d.hpp"

namespace pm::robot {

class SessionRawlog {
 public:
  // Throws io::InputError naming the path when it cannot be created.
  explicit SessionRawlog(const std::string& path);
  ~SessionRawlog();
  SessionRawlog(const SessionRawlog&) = delete;
  SessionRawlog& operator=(const SessionRawlog&) = delete;

  void addOdometry(double t, const Pose2D& odometry);
  void addCompass(double t, double heading_rad);
  // The beams keep their angles: MRPT's scans are symmetric about the sensor's x axis, so
  // an asymmetric scan (CARMEN's -90..+89 degrees) is written with the sensor pose turned
  // by the offset.
  void addScan(const sensors::LaserScan& scan);
  // A 3D lidar's sweep as a CObservationPointCloud (sensor frame, its sensor pose, stamped
  // at the sweep's t): MRPT 2.5's point maps hold no per-point times, so a replay takes
  // them from the azimuth ([lidar3d] sweep_period_s, stamp_at_fraction = 1: the end).
  void addSweep(const sensors::PointSweep& sweep);
  // An accepted runtime command (the datagram's body, without its tag) as an MRPT
  // CObservationComment labelled COMMAND at the source time it took effect; readers that do
  // not know commands skip it.
  void addCommand(double t, const std::string& datagram_body);
  void flush();
  void close();
  std::size_t written() const { return written_; }
  const std::string& path() const { return path_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string path_;
  std::size_t written_ = 0;
};

}  // namespace pm::robot
