#include "pm/robot/session_rawlog.hpp"

#include <mrpt/maps/CSimplePointsMap.h>
#include <mrpt/math/CMatrixFixed.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/obs/CObservationComment.h>
#include <mrpt/obs/CObservationIMU.h>
#include <mrpt/obs/CObservationOdometry.h>
#include <mrpt/obs/CObservationPointCloud.h>
#include <mrpt/poses/CPose3D.h>
#include <mrpt/serialization/CArchive.h>
#include <mrpt/serialization/archiveFrom_std_streams.h>

#include <cmath>
#include <fstream>

#include "pm/io/error.hpp"

namespace pm::robot {

struct SessionRawlog::Impl {
  std::ofstream file;  // a std stream, so every cycle can flush it
  mrpt::serialization::CArchiveStreamBase<std::ostream> arch{file};
};

SessionRawlog::SessionRawlog(const std::string& path) : impl_(std::make_unique<Impl>()), path_(path) {
  impl_->file.open(path, std::ios::binary | std::ios::trunc);
  if (!impl_->file) throw io::InputError(path, "", "cannot create the session rawlog");
}

SessionRawlog::~SessionRawlog() { close(); }

void SessionRawlog::addOdometry(double t, const Pose2D& odometry) {
  auto o = mrpt::obs::CObservationOdometry::Create();
  o->timestamp = mrpt::Clock::fromDouble(t);
  o->sensorLabel = "ODOMETRY";
  o->odometry = mrpt::poses::CPose2D(odometry.x, odometry.y, odometry.theta);
  impl_->arch << *o;
  ++written_;
}

void SessionRawlog::addCommand(double t, const std::string& datagram_body) {
  auto o = mrpt::obs::CObservationComment::Create();
  o->timestamp = mrpt::Clock::fromDouble(t);
  o->sensorLabel = "COMMAND";
  o->text = datagram_body;
  impl_->arch << *o;
  ++written_;
}

void SessionRawlog::addCompass(double t, double heading_rad) {
  auto o = mrpt::obs::CObservationIMU::Create();
  o->timestamp = mrpt::Clock::fromDouble(t);
  o->sensorLabel = "COMPASS";
  o->set(mrpt::obs::IMU_YAW, heading_rad);
  impl_->arch << *o;
  ++written_;
}

namespace {

mrpt::poses::CPose3D toCPose3D(const Eigen::Isometry3d& pose) {
  mrpt::math::CMatrixDouble44 m;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) m(r, c) = pose.matrix()(r, c);
  }
  return mrpt::poses::CPose3D(m);
}

}  // namespace

void SessionRawlog::addScan(const sensors::LaserScan& s) {
  auto o = mrpt::obs::CObservation2DRangeScan::Create();
  o->timestamp = mrpt::Clock::fromDouble(s.t);
  o->sensorLabel = s.label.empty() ? "LASER" : s.label;
  const std::size_t n = s.ranges.size();
  o->resizeScan(n);
  for (std::size_t i = 0; i < n; ++i) {
    o->setScanRange(i, s.ranges[i]);
    o->setScanRangeValidity(i, s.valid.empty() ? true : s.valid[i] != 0);
  }
  o->rightToLeft = s.angle_step_rad >= 0;
  o->aperture = static_cast<float>(std::abs(s.angle_step_rad) * (n > 1 ? double(n - 1) : 0.0));
  o->maxRange = static_cast<float>(s.range_max_m);
  // MRPT's beam i is at -aperture/2 + i * step (rightToLeft); ours at start + i * step.
  const double offset = s.angle_start_rad + (o->rightToLeft ? 0.5 : -0.5) * o->aperture;
  const Eigen::Isometry3d pose = s.sensor_pose * Eigen::AngleAxisd(offset, Eigen::Vector3d::UnitZ());
  o->sensorPose = toCPose3D(pose);
  impl_->arch << *o;
  ++written_;
}

void SessionRawlog::addSweep(const sensors::PointSweep& s) {
  auto o = mrpt::obs::CObservationPointCloud::Create();
  o->timestamp = mrpt::Clock::fromDouble(s.t);
  o->sensorLabel = s.label.empty() ? "LIDAR3D" : s.label;
  o->sensorPose = toCPose3D(s.sensor_pose);
  auto points = std::make_shared<mrpt::maps::CSimplePointsMap>();
  points->reserve(static_cast<std::size_t>(s.points.cols()));
  for (Eigen::Index i = 0; i < s.points.cols(); ++i) {
    points->insertPointFast(static_cast<float>(s.points(0, i)), static_cast<float>(s.points(1, i)),
                            static_cast<float>(s.points(2, i)));
  }
  o->pointcloud = points;
  impl_->arch << *o;
  ++written_;
}

void SessionRawlog::flush() {
  if (impl_->file.is_open()) impl_->file.flush();
}

void SessionRawlog::close() {
  if (impl_->file.is_open()) impl_->file.close();
}

}  // namespace pm::robot
