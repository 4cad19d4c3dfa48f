// Transitions on synthetic class images whose lines sit at known floor positions:
// each image pixel is classified by where the mirror model puts it on the floor.
#include <gtest/gtest.h>

#include <functional>

#include <opencv2/imgproc.hpp>

#include "pm/vision/scan_lines.hpp"
#include "pm_test_util.hpp"
#include "vision_test_util.hpp"

using namespace pm::vision;
using pm::vision::test::testMirror;

namespace {

const cv::Size kSize(656, 494);

// Class image from a floor painter: class of the floor point (robot frame) each pixel sees.
cv::Mat paint(const MirrorModel& m, const std::function<ColourClass(double, double)>& floor) {
  cv::Mat img(kSize, CV_8UC1, cv::Scalar(int(ColourClass::kBlack)));
  for (int y = 0; y < kSize.height; ++y) {
    for (int x = 0; x < kSize.width; ++x) {
      const auto p = m.pixelToRobot(x, y);
      if (p) img.at<std::uint8_t>(y, x) = std::uint8_t(floor(p->x(), p->y()));
    }
  }
  return img;
}

// Floor distance per image pixel at distance d: the radial resolution of the mirror.
double metresPerPixel(const MirrorModel& m, double d) {
  const double r = m.radius(d);
  return m.distance(r + 0.5) - m.distance(r - 0.5);
}

}  // namespace

TEST(ScanLines, PointsLieOnAStraightLineAndACircleAtKnownPositions) {
  const MirrorModel mirror(testMirror());
  ScanParams sp;
  sp.scan_lines = 180;
  const ScanLines scan(sp, mirror, kSize);
  const double half_w = 0.0625;  // 0.125 m lines
  const cv::Mat img = paint(mirror, [&](double u, double v) {
    const bool line = std::abs(u - 2.0) < half_w;                        // x = 2 m
    const bool circle = std::abs(std::hypot(u, v) - 3.5) < half_w;       // 3.5 m around the robot
    return (line || circle) ? ColourClass::kWhite : ColourClass::kGreen;
  });
  const ScanResult res = scan.detect(img);
  EXPECT_EQ(res.lines_used, 180u);
  ASSERT_EQ(res.points.cols(), Eigen::Index(res.transitions.size()));
  int on_line = 0, on_circle = 0;
  for (const Transition& t : res.transitions) {
    const double tol = 0.6 * metresPerPixel(mirror, t.distance_m) + 0.01;
    const double du = std::abs(t.robot.x() - 2.0), dc = std::abs(t.robot.norm() - 3.5);
    EXPECT_TRUE(du < tol || dc < tol) << t.robot.transpose() << " tol " << tol;
    on_line += du < tol;
    on_circle += dc < tol;
    EXPECT_NEAR(res.points(2, &t - res.transitions.data()), 0.0f, 0.0f);
  }
  // The circle crosses every line (near where the straight line meets it, at
  // |phi| = acos(2 / 3.5), the two white runs merge on a few lines); the straight line is
  // seen up to 6 m: |phi| < acos(2 / 6).
  const double line_sector = 2 * std::acos(2.0 / 6.0);
  EXPECT_GE(on_line, int(0.9 * 180 * line_sector / (2 * pm::kPi)));
  EXPECT_GE(on_circle, 170);
  EXPECT_LE(res.transitions.size(), 180u + 180u);
}

TEST(ScanLines, BallObstaclesNoiseAndMaskedSectorsGiveNoPoints) {
  const MirrorModel mirror(testMirror());
  ScanParams sp;
  sp.scan_lines = 360;
  sp.min_white_run = 2;  // single white specks are noise
  sp.mask_sectors_deg = {{260, 280}};  // a mounting strut below the centre in the image
  const ScanLines scan(sp, mirror, kSize);
  cv::RNG rng(5);
  cv::Mat img = paint(mirror, [&](double u, double v) {
    if (std::hypot(u - 1.5, v) < 0.11) return ColourClass::kOrange;  // ball ahead
    if (std::hypot(u + 2.0, v) < 0.26) return ColourClass::kBlack;    // robot behind
    return ColourClass::kGreen;
  });
  for (int i = 0; i < 300; ++i) {  // isolated white specks
    img.at<std::uint8_t>(rng.uniform(0, kSize.height), rng.uniform(0, kSize.width)) =
        std::uint8_t(ColourClass::kWhite);
  }
  EXPECT_EQ(scan.detect(img).transitions.size(), 0u);

  // A line hidden by a robot: points on both sides of it, none next to the robot.
  const cv::Mat hidden = paint(mirror, [&](double u, double v) {
    if (std::hypot(u - 2.0, v) < 0.4) return ColourClass::kBlack;
    return std::abs(u - 2.0) < 0.0625 ? ColourClass::kWhite : ColourClass::kGreen;
  });
  const ScanResult r = scan.detect(hidden);
  EXPECT_GT(r.transitions.size(), 50u);
  for (const auto& t : r.transitions) EXPECT_GT(std::abs(t.robot.y()), 0.3) << t.robot.transpose();

  // The masked sector (image angles 260..280 = robot angles 170..190: behind) gives nothing.
  const cv::Mat behind = paint(mirror, [&](double u, double) {
    return std::abs(u + 1.0) < 0.0625 ? ColourClass::kWhite : ColourClass::kGreen;
  });
  const ScanResult b = scan.detect(behind);
  EXPECT_EQ(b.lines_used, 360u - 21u);
  for (const auto& t : b.transitions) {
    EXPECT_GT(std::abs(std::atan2(t.robot.y(), -t.robot.x())), pm::deg2rad(9.5)) << t.robot.transpose();
  }
  EXPECT_GT(b.transitions.size(), 120u);  // seen within 6 m: 160 lines, 21 masked
}

TEST(ScanLines, WideWhiteRegionsAreNotLines) {
  const MirrorModel mirror(testMirror());
  const ScanLines scan(ScanParams{}, mirror, kSize);
  const cv::Mat img = paint(mirror, [&](double u, double) {
    return std::abs(u - 2.0) < 0.5 ? ColourClass::kWhite : ColourClass::kGreen;  // 1 m wide
  });
  const ScanResult r = scan.detect(img);
  EXPECT_EQ(r.transitions.size(), 0u);
  EXPECT_GT(r.rejected_wide, 30u);
}

TEST(ScanLines, FromTheCameraImageThroughTheTableEqualsTheClassImagePath) {
  const MirrorModel mirror(testMirror());
  const ScanLines scan(ScanParams{}, mirror, kSize);
  ColourLut lut(6);
  lut.set(lut.index(40, 160, 40), ColourClass::kGreen);
  lut.set(lut.index(250, 250, 250), ColourClass::kWhite);
  cv::Mat bgr(kSize, CV_8UC3, cv::Scalar(40, 160, 40));
  cv::circle(bgr, {328, 247}, 150, cv::Scalar(250, 250, 250), 3);
  cv::Mat classes;
  lut.segment(bgr, classes);
  const ScanResult a = scan.detect(classes), b = scan.detect(bgr, lut);
  ASSERT_EQ(a.transitions.size(), b.transitions.size());
  EXPECT_EQ(a.transitions.size(), 180u);
  EXPECT_TRUE(a.points.isApprox(b.points));
}

TEST(ScanLines, BadInput) {
  const MirrorModel mirror(testMirror());
  const ScanLines scan(ScanParams{}, mirror, kSize);
  const cv::Mat small(100, 100, CV_8UC1, cv::Scalar(1));
  EXPECT_NE(pm::test::thrownMessage<std::invalid_argument>([&] { scan.detect(small); })
                .find("of 656x494, got CV_8UC1 100x100"),
            std::string::npos);
  const cv::Mat colour(kSize, CV_8UC3, cv::Scalar(0, 0, 0));
  EXPECT_THROW(scan.detect(colour), std::invalid_argument);  // a BGR image without a table
  const cv::Mat c16(kSize, CV_16UC3, cv::Scalar(0, 0, 0));
  EXPECT_THROW(scan.detect(c16, ColourLut(6)), std::invalid_argument);

  MirrorParams off = testMirror();
  off.centre_x_px = 700;
  const MirrorModel m2(off);
  EXPECT_NE(pm::test::thrownMessage<std::invalid_argument>([&] { ScanLines s(ScanParams{}, m2, kSize); })
                .find("mirror centre (700.0, 247.0) px is outside the 656x494 image"),
            std::string::npos);

  // A frame with no line at all: no transitions, no points (the tracker predicts only).
  const cv::Mat green(kSize, CV_8UC1, cv::Scalar(int(ColourClass::kGreen)));
  const ScanResult r = scan.detect(green);
  EXPECT_EQ(r.points.cols(), 0);
}
