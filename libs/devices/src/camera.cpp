#include "pm/devices/camera.hpp"

#include <opencv2/videoio.hpp>

#include <chrono>
#include <cstdlib>
#include <stdexcept>

namespace pm::devices {

struct Camera::Impl {
  cv::VideoCapture cap;
  double file_period_s = 0.0;  // > 0 for a file: play at its own rate
};

Camera::Camera(const std::string& source) : impl_(std::make_unique<Impl>()) {
  char* end = nullptr;
  const long index = std::strtol(source.c_str(), &end, 10);
  const bool is_index = !source.empty() && *end == '\0';
  const bool ok = is_index ? impl_->cap.open(static_cast<int>(index)) : impl_->cap.open(source);
  if (!ok || !impl_->cap.isOpened()) {
    throw std::runtime_error("camera '" + source + "': OpenCV cannot open it (no such device or file)");
  }
  if (!is_index && source.rfind("/dev/", 0) != 0) {
    const double fps = impl_->cap.get(cv::CAP_PROP_FPS);
    impl_->file_period_s = fps > 0 && fps < 1000 ? 1.0 / fps : 1.0 / 30.0;
  }
  thread_ = std::thread([this] { run(); });
}

Camera::~Camera() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

void Camera::run() {
  using clock = std::chrono::steady_clock;
  auto next = clock::now();
  while (!stop_) {
    cv::Mat img;
    if (!impl_->cap.read(img) || img.empty()) {
      ended_ = true;
      return;
    }
    CameraFrame f;
    f.image = img;
    f.t_s = std::chrono::duration<double>(clock::now().time_since_epoch()).count();
    f.index = grabbed_++;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      latest_ = std::move(f);
    }
    if (impl_->file_period_s > 0) {
      next += std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(impl_->file_period_s));
      std::this_thread::sleep_until(next);
    }
  }
}

std::optional<CameraFrame> Camera::take() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::optional<CameraFrame> f;
  f.swap(latest_);
  return f;
}

}  // namespace pm::devices
