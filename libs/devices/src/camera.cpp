#include "pm/devices/camera.hpp"

#include <opencv2/videoio.hpp>

#include <atomic>
#include <condition_variable>
#include <cstdlib>
#include <mutex>
#include <stdexcept>

#include "pm/io/number.hpp"

namespace pm::devices {

struct Camera::Shared {
  std::mutex mutex;
  std::condition_variable finished_cv;
  bool finished = false;  // the grabber has left its loop (guarded by mutex)
  std::optional<CameraFrame> latest;
  std::atomic<bool> stop{false}, ended{false};
  std::atomic<std::uint64_t> grabbed{0};
};

Camera::Camera(const std::string& source) {
  auto cap = std::make_shared<cv::VideoCapture>();
  int index = 0;  // a device number ("0") or a path / URL
  const bool is_index = io::parseInteger(source, index);
  const bool ok = is_index ? cap->open(index) : cap->open(source);
  if (!ok || !cap->isOpened()) {
    throw std::runtime_error("camera '" + source + "': OpenCV cannot open it (no such device or file)");
  }
  double period_s = 0.0;  // a file is played at its own rate
  if (!is_index && source.rfind("/dev/", 0) != 0) {
    const double fps = cap->get(cv::CAP_PROP_FPS);
    period_s = fps > 0 && fps < 1000 ? 1.0 / fps : 1.0 / 30.0;
  }
  // The capture lives as long as the reader does (in the thread, possibly detached).
  start([cap](cv::Mat& img) { return cap->read(img) && !img.empty(); }, period_s);
}

Camera::Camera(ReadFrame read, double frame_period_s) { start(std::move(read), frame_period_s); }

void Camera::start(ReadFrame read, double frame_period_s) {
  shared_ = std::make_shared<Shared>();
  thread_ = std::thread([shared = shared_, read = std::move(read), frame_period_s] {
    grab(shared, read, frame_period_s);
  });
}

Camera::~Camera() {
  shared_->stop = true;
  std::unique_lock<std::mutex> lock(shared_->mutex);
  const bool finished =
      shared_->finished_cv.wait_for(lock, kCloseWait, [this] { return shared_->finished; });
  lock.unlock();
  if (finished) {
    thread_.join();
  } else {
    thread_.detach();  // blocked in a read: it ends when the read returns
  }
}

// The grabber's loop; `s` keeps the state alive if the camera is gone first.
void Camera::grab(const std::shared_ptr<Shared>& s, const ReadFrame& read, double period_s) {
  using clock = std::chrono::steady_clock;
  auto next = clock::now();
  while (!s->stop) {
    cv::Mat img;
    if (!read(img) || img.empty()) {
      s->ended = true;
      break;
    }
    if (s->stop) break;
    CameraFrame f;
    f.image = img;
    f.t_s = std::chrono::duration<double>(clock::now().time_since_epoch()).count();
    f.index = s->grabbed++;
    {
      std::lock_guard<std::mutex> lock(s->mutex);
      s->latest = std::move(f);
    }
    if (period_s > 0) {
      next += std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(period_s));
      std::this_thread::sleep_until(next);
    }
  }
  std::lock_guard<std::mutex> lock(s->mutex);
  s->finished = true;
  s->finished_cv.notify_all();
}

std::optional<CameraFrame> Camera::take() {
  std::lock_guard<std::mutex> lock(shared_->mutex);
  std::optional<CameraFrame> f;
  f.swap(shared_->latest);
  return f;
}

bool Camera::ended() const { return shared_->ended; }
std::uint64_t Camera::grabbed() const { return shared_->grabbed; }

}  // namespace pm::devices
