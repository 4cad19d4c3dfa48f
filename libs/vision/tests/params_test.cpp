// The [lut], [mirror] and [scan] sections: values read, ranges enforced with the place named.
#include <gtest/gtest.h>

#include "pm/io/error.hpp"
#include "pm/vision/params.hpp"
#include "pm_test_util.hpp"

using namespace pm::vision;

namespace {
std::string errorOf(const std::string& text) {
  return pm::test::thrownMessage<pm::io::ConfigError>([&] {
    pm::io::ConfigReader r(pm::io::IniDocument::parse(text, "msl.ini"));
    VisionParams p;
    readVisionParams(r, p);
    r.rejectUnknown();
  });
}
const char* kMirror =
    "[mirror]\ncalibration_radius_px = 30, 60, 90, 120, 150\n"
    "calibration_distance_m = 0.2, 0.4, 0.7, 1.2, 2.0\n";
}  // namespace

TEST(VisionParams, ReadsEverySection) {
  pm::io::ConfigReader r(pm::io::IniDocument::parse(
      std::string("[lut]\nbits_per_channel = 7\ngreen_hsv = 40 80 90 255 30 250\n") + kMirror +
          "polynomial_degree = 2\n[scan]\nscan_lines = 90\nmask_sectors_deg = 80:100, 350:10\n",
      "msl.ini"));
  VisionParams p;
  readVisionParams(r, p);
  r.rejectUnknown();
  EXPECT_EQ(p.lut.bits_per_channel, 7);
  EXPECT_EQ(p.lut.green_hsv.h_min, 40);
  EXPECT_EQ(p.lut.green_hsv.v_max, 250);
  EXPECT_EQ(p.mirror.calibration_radius_px.size(), 5u);
  EXPECT_EQ(p.mirror.polynomial_degree, 2);
  EXPECT_EQ(p.scan.scan_lines, 90);
  ASSERT_EQ(p.scan.mask_sectors_deg.size(), 2u);
  EXPECT_EQ(p.scan.mask_sectors_deg[1].first, 350);
}

TEST(VisionParams, OutOfRangeValuesNameFileLineSectionKeyAndRange) {
  EXPECT_NE(errorOf("[lut]\nbits_per_channel = 9\n")
                .find("msl.ini:line 2: [lut] bits_per_channel = 9 is out of range, allowed [4, 8]"),
            std::string::npos);
  EXPECT_NE(errorOf("[lut]\nwhite_hsv = 0 200 0 60 170 255\n").find("[0, 179]"), std::string::npos);
  EXPECT_NE(errorOf("[lut]\nwhite_hsv = 0 10 0 60\n").find("expects 6 numbers"), std::string::npos);
  EXPECT_NE(errorOf(std::string(kMirror) + "max_distance_m = 0\n").find("max_distance_m = 0"),
            std::string::npos);
  EXPECT_NE(errorOf("[scan]\nscan_lines = 0\n").find("[scan] scan_lines = 0 is out of range"),
            std::string::npos);
  EXPECT_NE(errorOf("[scan]\nmask_sectors_deg = 10:20, 30\n").find("pairs"), std::string::npos);
  EXPECT_NE(errorOf("[scan]\nbogus = 1\n").find("unknown key 'bogus'"), std::string::npos);
}

TEST(VisionParams, NonMonotonicCalibrationIsAConfigError) {
  const std::string msg = errorOf(
      "[mirror]\ncalibration_radius_px = 30, 60, 55, 120, 150\n"
      "calibration_distance_m = 0.2, 0.4, 0.7, 1.2, 2.0\n");
  EXPECT_NE(msg.find("msl.ini:line 2: [mirror] calibration_radius_px"), std::string::npos) << msg;
  EXPECT_NE(msg.find("not monotonic: mark 3"), std::string::npos) << msg;
  EXPECT_NE(errorOf("[mirror]\ncalibration_radius_px = 30, x\n").find("expects numbers"),
            std::string::npos);
}
