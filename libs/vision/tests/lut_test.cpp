// The colour table against a brute-force oracle (per-pixel HSV conversion + the boxes),
// samples, the file layout and its bad inputs.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <random>

#include "pm/io/error.hpp"
#include "pm/vision/colour_lut.hpp"
#include "pm/vision/params.hpp"
#include "pm_test_util.hpp"

using namespace pm::vision;

namespace {

cv::Mat randomImage(int w, int h, unsigned seed) {
  cv::Mat img(h, w, CV_8UC3);
  cv::RNG rng(seed);
  rng.fill(img, cv::RNG::UNIFORM, 0, 256);
  return img;
}

// The oracle: convert every pixel to HSV and classify it with the boxes.
cv::Mat oracleClasses(const cv::Mat& bgr, const std::vector<ClassBox>& boxes) {
  cv::Mat hsv, out(bgr.size(), CV_8UC1);
  cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV);
  for (int y = 0; y < bgr.rows; ++y) {
    for (int x = 0; x < bgr.cols; ++x) {
      const cv::Vec3b p = hsv.at<cv::Vec3b>(y, x);
      out.at<std::uint8_t>(y, x) = std::uint8_t(classifyHsv(boxes, p[0], p[1], p[2]));
    }
  }
  return out;
}

}  // namespace

TEST(ColourLut, FullResolutionTableEqualsPerPixelHsvOracle) {
  const auto boxes = LutParams{}.boxes();
  const ColourLut lut = ColourLut::fromHsvBoxes(boxes, 8);  // one cell per colour: exact
  const cv::Mat img = randomImage(320, 240, 1);
  cv::Mat classes;
  lut.segment(img, classes);
  const cv::Mat oracle = oracleClasses(img, boxes);
  EXPECT_EQ(cv::countNonZero(classes != oracle), 0);
}

TEST(ColourLut, QuantisedTableEqualsOracleAtCellCentresAndNearlyEverywhere) {
  const auto boxes = LutParams{}.boxes();
  for (const int bits : {6, 7}) {
    const ColourLut lut = ColourLut::fromHsvBoxes(boxes, bits);
    // Pixels at cell centres: the table holds exactly the oracle's class.
    cv::Mat centres(1, 20000, CV_8UC3);
    std::mt19937 rng(2);
    for (int i = 0; i < centres.cols; ++i) {
      centres.at<cv::Vec3b>(0, i) = lut.cellCentre(rng() % lut.size());
    }
    cv::Mat c1;
    lut.segment(centres, c1);
    EXPECT_EQ(cv::countNonZero(c1 != oracleClasses(centres, boxes)), 0) << bits;
    // Arbitrary pixels: only colours near a box edge can differ (quantisation).
    const cv::Mat img = randomImage(400, 300, 3);
    cv::Mat c2;
    lut.segment(img, c2);
    const double differ = cv::countNonZero(c2 != oracleClasses(img, boxes)) / double(img.total());
    EXPECT_LT(differ, bits == 6 ? 0.05 : 0.025) << bits;
  }
}

TEST(ColourLut, BuiltFromLabelledSamplesTakesTheMajorityClass) {
  cv::Mat img(2, 3, CV_8UC3), labels(2, 3, CV_8UC1);
  img.at<cv::Vec3b>(0, 0) = {10, 200, 10};  labels.at<uchar>(0, 0) = 1;  // green
  img.at<cv::Vec3b>(0, 1) = {11, 201, 11};  labels.at<uchar>(0, 1) = 1;  // same cell, green
  img.at<cv::Vec3b>(0, 2) = {9, 199, 9};    labels.at<uchar>(0, 2) = 2;  // same cell, white
  img.at<cv::Vec3b>(1, 0) = {250, 250, 250}; labels.at<uchar>(1, 0) = 2;
  img.at<cv::Vec3b>(1, 1) = {0, 0, 0};      labels.at<uchar>(1, 1) = kNotLabelled;
  img.at<cv::Vec3b>(1, 2) = {0, 120, 250};  labels.at<uchar>(1, 2) = 3;
  const ColourLut lut = ColourLut::fromSamples({{img, labels}}, 6);
  EXPECT_EQ(lut.classify(10, 200, 10), ColourClass::kGreen);
  EXPECT_EQ(lut.classify(250, 250, 250), ColourClass::kWhite);
  EXPECT_EQ(lut.classify(0, 120, 250), ColourClass::kOrange);
  EXPECT_EQ(lut.classify(0, 0, 0), ColourClass::kUnknown);  // not labelled
  cv::Mat bad = labels.clone();
  bad.at<uchar>(1, 1) = 7;
  EXPECT_NE(pm::test::thrownMessage<std::invalid_argument>(
                [&] { ColourLut::fromSamples({{img, bad}}, 6); })
                .find("label 7 at (1, 1)"),
            std::string::npos);
}

TEST(ColourLut, RejectsImagesOfTheWrongType) {
  const ColourLut lut(6);
  cv::Mat classes;
  cv::Mat gray(10, 10, CV_8UC1, cv::Scalar(0));
  EXPECT_NE(pm::test::thrownMessage<std::invalid_argument>([&] { lut.segment(gray, classes); })
                .find("CV_8UC3"),
            std::string::npos);
  EXPECT_NE(pm::test::thrownMessage<std::invalid_argument>([&] { lut.segment(cv::Mat(), classes); })
                .find("empty"),
            std::string::npos);
  cv::Mat f(10, 10, CV_32FC3);
  EXPECT_THROW(lut.segment(f, classes), std::invalid_argument);
}

TEST(ColourLut, FileRoundTripAndBadFiles) {
  const ColourLut lut = ColourLut::fromHsvBoxes(LutParams{}.boxes(), 6);
  const std::vector<std::uint8_t> bytes = lut.serialize();
  ASSERT_EQ(bytes.size(), 40u + 262144u);
  const ColourLut back = ColourLut::deserialize(bytes, "a.lut");
  EXPECT_EQ(back.bits(), 6);
  EXPECT_EQ(back.table(), lut.table());

  auto message = [](const std::vector<std::uint8_t>& b) {
    return pm::test::thrownMessage<pm::io::InputError>([&] { ColourLut::deserialize(b, "a.lut"); });
  };
  std::vector<std::uint8_t> truncated(bytes.begin(), bytes.end() - 100);
  EXPECT_NE(message(truncated).find("a.lut:byte 262084: truncated colour LUT"), std::string::npos)
      << message(truncated);
  std::vector<std::uint8_t> header_only(bytes.begin(), bytes.begin() + 20);
  EXPECT_NE(message(header_only).find("truncated"), std::string::npos);
  std::vector<std::uint8_t> flipped = bytes;
  flipped[5000] ^= 1;
  EXPECT_NE(message(flipped).find("a.lut:byte 32: checksum mismatch"), std::string::npos)
      << message(flipped);
  std::vector<std::uint8_t> magic = bytes;
  magic[0] = 'X';
  EXPECT_NE(message(magic).find("not a colour LUT"), std::string::npos);
  std::vector<std::uint8_t> version = bytes;
  version[8] = 9;
  EXPECT_NE(message(version).find("unsupported LUT version 9"), std::string::npos);
}
