#pragma once
// A camera through OpenCV's VideoCapture: a V4L2 device ("0", "/dev/video0") or a
// file/stream. A grabber thread keeps the newest frame, so the loop never waits for the
// camera; a file is played at its own frame rate. The MSL vision stage consumes frames.

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include <opencv2/core.hpp>

namespace pm::devices {

struct CameraFrame {
  cv::Mat image;
  double t_s = 0.0;           // steady-clock seconds when it was grabbed
  std::uint64_t index = 0;    // frames grabbed since open
};

class Camera {
 public:
  // Throws std::runtime_error naming the source when OpenCV cannot open it.
  explicit Camera(const std::string& source);
  ~Camera();
  Camera(const Camera&) = delete;
  Camera& operator=(const Camera&) = delete;
  // The newest frame not yet taken, if any.
  std::optional<CameraFrame> take();
  bool ended() const { return ended_; }   // the file ended or the device failed
  std::uint64_t grabbed() const { return grabbed_; }

 private:
  void run();
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::mutex mutex_;
  std::optional<CameraFrame> latest_;
  std::atomic<bool> stop_{false}, ended_{false};
  std::atomic<std::uint64_t> grabbed_{0};
  std::thread thread_;
};

}  // namespace pm::devices
