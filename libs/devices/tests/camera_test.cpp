// A video file as the camera: frames arrive through the grabber thread at the file's
// rate, the end of the file is seen, a missing source is an error naming it.
#include <gtest/gtest.h>

#include <chrono>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <stdexcept>
#include <thread>

#include "pm/devices/camera.hpp"
#include "pm_test_util.hpp"

namespace pm::devices {
namespace {

TEST(Camera, VideoFileIsASource) {
  const std::string file = test::makeTempDir("camera") + "/clip.avi";
  {
    cv::VideoWriter w(file, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 100.0, cv::Size(64, 48));
    ASSERT_TRUE(w.isOpened());
    for (int i = 0; i < 10; ++i) {
      cv::Mat img(48, 64, CV_8UC3, cv::Scalar(0, 0, 0));
      cv::circle(img, {10 + 4 * i, 24}, 5, cv::Scalar(255, 255, 255), -1);
      w.write(img);
    }
  }
  Camera cam(file);
  int frames = 0;
  for (int i = 0; i < 200 && !cam.ended(); ++i) {
    if (auto f = cam.take()) {
      EXPECT_EQ(f->image.cols, 64);
      EXPECT_EQ(f->image.rows, 48);
      ++frames;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  EXPECT_TRUE(cam.ended());
  EXPECT_EQ(cam.grabbed(), 10u);
  EXPECT_GE(frames, 1);
}

TEST(Camera, MissingSourceIsNamed) {
  try {
    Camera cam("/nonexistent/clip.avi");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/clip.avi"), std::string::npos);
  }
}

}  // namespace
}  // namespace pm::devices
