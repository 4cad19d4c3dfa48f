// The mirror model: the fit against the true curve the marks came from, its inversion,
// the robot-frame directions, and calibrations that cannot be a mirror's.
#include <gtest/gtest.h>

#include "pm/common/pose.hpp"
#include "pm/vision/mirror.hpp"
#include "pm_test_util.hpp"
#include "vision_test_util.hpp"

using namespace pm::vision;
using pm::vision::test::testMirror;
using pm::vision::test::trueDistance;

TEST(MirrorModel, FitFollowsTheTrueCurveBetweenTheMarks) {
  // Marks from a curve that is not a polynomial of the fitted degree (tan), with the
  // rounding of a tape measure (1 cm) and of the radius (0.5 px).
  MirrorParams m;
  for (double r = 40; r <= 210; r += 10) {
    const double d = 0.6 * std::tan(r / 160.0);
    m.calibration_radius_px.push_back(std::round(r * 2) / 2);
    m.calibration_distance_m.push_back(std::round(d * 100) / 100);
  }
  m.polynomial_degree = 5;
  m.max_distance_m = 10;
  const MirrorModel model(m);
  EXPECT_LT(model.fitRmsM(), 0.01);
  for (double r = 40; r <= 210; r += 1.7) {
    const double truth = 0.6 * std::tan(r / 160.0);
    EXPECT_NEAR(model.distance(r), truth, 0.01 + 0.004 * truth) << r;  // 1 cm + 0.4 %
  }
  EXPECT_TRUE(std::isnan(model.distance(20)));   // below the calibrated range
  EXPECT_TRUE(std::isnan(model.distance(220)));  // beyond it
}

TEST(MirrorModel, InversionRoundTrips) {
  const MirrorModel model(testMirror());
  for (double r = 31; r < 239; r += 3.3) {
    EXPECT_NEAR(model.radius(model.distance(r)), r, 1e-6);
    EXPECT_NEAR(model.distance(r), trueDistance(r), 1e-9);  // exact: the truth is a cubic
  }
  EXPECT_NEAR(model.distance(model.maxUsedRadiusPx()), 6.0, 1e-6);
}

TEST(MirrorModel, PixelsAndRobotPointsAreInverse) {
  MirrorParams p = testMirror();
  for (const bool mirrored : {false, true}) {
    p.mirrored = mirrored;
    p.forward_angle_deg = 30;
    const MirrorModel model(p);
    for (double a = -3; a < 3; a += 0.7) {
      const Eigen::Vector2d q(2.5 * std::cos(a), 2.5 * std::sin(a));
      const auto px = model.robotToPixel(q.x(), q.y());
      ASSERT_TRUE(px);
      const auto back = model.pixelToRobot(px->x(), px->y());
      ASSERT_TRUE(back);
      EXPECT_NEAR((*back - q).norm(), 0.0, 1e-9);
    }
    // Forward (robot +x) lies along the image direction forward_angle_deg.
    const auto fwd = model.robotToPixel(1.0, 0.0);
    const double ang = std::atan2(p.centre_y_px - fwd->y(), fwd->x() - p.centre_x_px);
    EXPECT_NEAR(ang, pm::deg2rad(30), 1e-9);
    // Robot left (+y) is counter-clockwise of it, unless the image is mirrored.
    const auto left = model.robotToPixel(0.0, 1.0);
    const double al = std::atan2(p.centre_y_px - left->y(), left->x() - p.centre_x_px);
    EXPECT_NEAR(al, pm::deg2rad(mirrored ? -60 : 120), 1e-9);
  }
}

TEST(MirrorModel, RejectsCalibrationsThatAreNotAMirrors) {
  MirrorParams p = testMirror();
  p.calibration_radius_px[4] = p.calibration_radius_px[2];  // mark 5 not beyond mark 4
  const std::string msg =
      pm::test::thrownMessage<CalibrationError>([&] { MirrorModel m(p); });
  EXPECT_NE(msg.find("not monotonic: mark 5"), std::string::npos) << msg;

  p = testMirror();
  std::swap(p.calibration_distance_m[1], p.calibration_distance_m[2]);
  EXPECT_NE(pm::test::thrownMessage<CalibrationError>([&] { MirrorModel m(p); })
                .find("mark 3 distance"),
            std::string::npos);

  // Marks that rise, but a fit of high degree that wiggles (falls) between them.
  p = MirrorParams{};
  p.calibration_radius_px = {40, 41, 42, 200, 201, 202, 203};
  p.calibration_distance_m = {0.3, 0.31, 0.33, 3.0, 3.2, 3.21, 3.6};
  p.polynomial_degree = 6;
  EXPECT_NE(pm::test::thrownMessage<CalibrationError>([&] { MirrorModel m(p); })
                .find("falls near radius"),
            std::string::npos);

  p = testMirror();
  p.calibration_distance_m.pop_back();
  EXPECT_THROW(MirrorModel m(p), CalibrationError);
  p = testMirror();
  p.polynomial_degree = 3;
  p.calibration_radius_px.resize(3);
  p.calibration_distance_m.resize(3);
  EXPECT_NE(pm::test::thrownMessage<CalibrationError>([&] { MirrorModel m(p); }).find("at least 4 marks"),
            std::string::npos);
}
