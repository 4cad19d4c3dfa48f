// The reference compass, a test aid made from a reference trajectory: noise, bias,
// bursts, the carry by odometry between sparse reference poses, and the events it adds.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "pm/evaluation/reference_compass.hpp"

namespace pm::evaluation {
namespace {

using replay::ReplayEvent;
using replay::ReplayLog;

// A log of n scans at 10 Hz, each after its odometry; the true heading turns at 0.2 rad/s
// and the odometry heading is the true one plus a constant (its own frame).
constexpr double kOdoFrame = 0.7;
double trueHeading(double t) { return wrapAngle(0.3 + 0.2 * t); }

ReplayLog makeLog(std::size_t n, double mount_theta = 0.0) {
  ReplayLog log;
  log.has_odometry = true;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = 100.0 + 0.1 * static_cast<double>(i);
    ReplayEvent odo;
    odo.type = ReplayEvent::Type::kOdometry;
    odo.t = odo.t_logger = t;
    odo.odometry = {0.01 * static_cast<double>(i), 0.0,
                    wrapAngle(trueHeading(t - 100.0) + kOdoFrame)};
    ReplayEvent scan;
    scan.type = ReplayEvent::Type::kScan;
    scan.t = scan.t_logger = t;
    scan.scan.sensor_pose =
        Eigen::Isometry3d(Eigen::AngleAxisd(mount_theta, Eigen::Vector3d::UnitZ()));
    log.events.push_back(odo);
    log.events.push_back(scan);
  }
  return log;
}

// A reference with a pose every `every` scans (TUM-like: vehicle poses on the log's clock).
Reference makeReference(std::size_t n, std::size_t every, bool laser_poses = false,
                        double mount_theta = 0.0) {
  Reference ref;
  ref.laser_poses = laser_poses;
  for (std::size_t i = 0; i < n; i += every) {
    const double t = 100.0 + 0.1 * static_cast<double>(i);
    ref.poses.push_back({t, {1.0, 2.0, wrapAngle(trueHeading(t - 100.0) + mount_theta)}});
  }
  return ref;
}

std::vector<double> errorsDeg(const std::vector<CompassReading>& r) {
  std::vector<double> e;
  for (const CompassReading& c : r)
    e.push_back(rad2deg(wrapAngle(c.heading_rad - trueHeading(c.t - 100.0))));
  return e;
}

double mean(const std::vector<double>& v) {
  return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}
double stddev(const std::vector<double>& v) {
  const double m = mean(v);
  double s = 0.0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / static_cast<double>(v.size() - 1));
}

TEST(ReferenceCompass, HeadingPlusBiasPlusNoiseOfTheGivenSigma) {
  const ReplayLog log = makeLog(4000);
  ReferenceCompassParams p;
  p.bias_rad = deg2rad(3.0);
  const std::vector<CompassReading> r = referenceCompass(log, makeReference(4000, 1), p);
  ASSERT_EQ(r.size(), 4000u);
  for (std::size_t i = 0; i < r.size(); ++i) {
    EXPECT_EQ(r[i].scan_index, i);
    EXPECT_EQ(r[i].t, log.events[2 * i + 1].t);
  }
  const std::vector<double> e = errorsDeg(r);
  // Mean within 4 standard errors of the bias, sigma within 5 %.
  EXPECT_NEAR(mean(e), 3.0, 4.0 * 5.0 / std::sqrt(4000.0));
  EXPECT_NEAR(stddev(e), 5.0, 0.25);
  // Seeded: the same readings again; another seed, others.
  const std::vector<CompassReading> again = referenceCompass(log, makeReference(4000, 1), p);
  EXPECT_EQ(again[17].heading_rad, r[17].heading_rad);
  p.seed = 2;
  EXPECT_NE(referenceCompass(log, makeReference(4000, 1), p)[17].heading_rad, r[17].heading_rad);
}

TEST(ReferenceCompass, BurstsAddTheirOffsetOnlyWhileTheyLast) {
  const ReplayLog log = makeLog(600);
  ReferenceCompassParams p;
  p.sigma_rad = 0.0;
  p.bursts = {{10.0, 5.0, deg2rad(60.0)}, {40.0, 2.0, deg2rad(-30.0)}};
  const std::vector<CompassReading> r = referenceCompass(log, makeReference(600, 1), p);
  ASSERT_EQ(r.size(), 600u);
  for (const CompassReading& c : r) {
    const double s = c.t - 100.0;
    const double expected = (s >= 10.0 - 1e-9 && s < 15.0 - 1e-9)   ? 60.0
                            : (s >= 40.0 - 1e-9 && s < 42.0 - 1e-9) ? -30.0
                                                                    : 0.0;
    EXPECT_NEAR(rad2deg(wrapAngle(c.heading_rad - trueHeading(s))), expected, 1e-6) << s;
  }
}

TEST(ReferenceCompass, ASparseReferenceIsCarriedByTheOdometryHeading) {
  // A reference pose every 3 s (30 scans) while turning at 0.2 rad/s: between them the
  // odometry heading carries it exactly (the odometry's frame offset cancels).
  const ReplayLog log = makeLog(600);
  ReferenceCompassParams p;
  p.sigma_rad = 0.0;
  const std::vector<CompassReading> r = referenceCompass(log, makeReference(600, 30), p);
  ASSERT_EQ(r.size(), 600u);
  for (double e : errorsDeg(r)) EXPECT_NEAR(e, 0.0, 1e-6);
  // Without odometry the nearest reference pose is used as it is: up to 1.5 s x 0.2 rad/s.
  ReplayLog no_odo = log;
  std::vector<ReplayEvent> scans;
  for (const ReplayEvent& e : log.events) {
    if (e.type == ReplayEvent::Type::kScan) scans.push_back(e);
  }
  no_odo.events = scans;
  no_odo.has_odometry = false;
  const std::vector<CompassReading> nearest = referenceCompass(no_odo, makeReference(600, 30), p);
  ASSERT_EQ(nearest.size(), 600u);
  for (const CompassReading& c : nearest) {
    const double s = c.t - 100.0;
    double gap = INFINITY;  // to the nearest reference pose (every 3 s, the last at 57 s)
    for (double s_ref = 0.0; s_ref <= 57.0 + 1e-9; s_ref += 3.0) {
      gap = std::min(gap, std::abs(s - s_ref));
    }
    EXPECT_NEAR(std::abs(wrapAngle(c.heading_rad - trueHeading(s))), 0.2 * gap, 1e-6) << s;
  }
}

TEST(ReferenceCompass, LaserPoseReferencesGiveTheVehicleHeadingThroughTheMounting) {
  const double mount = 0.25;
  const ReplayLog log = makeLog(100, mount);
  ReferenceCompassParams p;
  p.sigma_rad = 0.0;
  const std::vector<CompassReading> r =
      referenceCompass(log, makeReference(100, 1, true, mount), p);
  ASSERT_EQ(r.size(), 100u);
  for (double e : errorsDeg(r)) EXPECT_NEAR(e, 0.0, 1e-6);
}

TEST(ReferenceCompass, NoReadingFarFromEveryReferencePose) {
  const ReplayLog log = makeLog(300);    // 30 s
  Reference ref = makeReference(50, 1);  // covers the first 5 s only
  ReferenceCompassParams p;
  p.max_gap_s = 4.95;
  const std::vector<CompassReading> r = referenceCompass(log, ref, p);
  // Scans up to 4.9 + 4.9 s get one.
  ASSERT_EQ(r.size(), 99u);
  EXPECT_EQ(r.back().scan_index, 98u);
  p.sigma_rad = -1.0;
  EXPECT_THROW(referenceCompass(log, ref, p), std::invalid_argument);
}

TEST(ReferenceCompass, InsertedEventsPrecedeTheirScans) {
  ReplayLog log = makeLog(20);
  ReferenceCompassParams p;
  p.sigma_rad = 0.0;
  const std::vector<CompassReading> r = referenceCompass(log, makeReference(20, 1), p);
  EXPECT_FALSE(log.has_compass);
  insertCompassEvents(log, r);
  EXPECT_TRUE(log.has_compass);
  ASSERT_EQ(log.events.size(), 60u);
  for (std::size_t i = 0; i < 20; ++i) {
    EXPECT_EQ(log.events[3 * i].type, ReplayEvent::Type::kOdometry);
    EXPECT_EQ(log.events[3 * i + 1].type, ReplayEvent::Type::kCompass);
    EXPECT_EQ(log.events[3 * i + 2].type, ReplayEvent::Type::kScan);
    EXPECT_EQ(log.events[3 * i + 1].t, log.events[3 * i + 2].t);
  }
  const std::vector<CompassReading> back = logCompass(log);
  ASSERT_EQ(back.size(), 20u);
  EXPECT_EQ(back[5].heading_rad, r[5].heading_rad);
}

}  // namespace
}  // namespace pm::evaluation
