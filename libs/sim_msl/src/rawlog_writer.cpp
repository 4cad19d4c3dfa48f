#include "pm/sim_msl/rawlog_writer.hpp"

#include <cmath>
#include <filesystem>

#include <mrpt/img/CImage.h>
#include <mrpt/io/CMemoryStream.h>
#include <mrpt/obs/CObservationIMU.h>
#include <mrpt/obs/CObservationImage.h>
#include <mrpt/obs/CObservationOdometry.h>
#include <mrpt/serialization/CArchive.h>
#include <opencv2/imgcodecs.hpp>

#include "pm/io/atomic_file.hpp"
#include "pm/io/error.hpp"
#include "pm/io/tum.hpp"

namespace pm::sim_msl {

namespace {
void writePng(const std::string& path, const cv::Mat& img) {
  const std::string tmp = path + ".tmp.png";
  if (!cv::imwrite(tmp, img, {cv::IMWRITE_PNG_COMPRESSION, 1})) {
    throw pm::io::InputError(path, "", "cannot write the image");
  }
  std::filesystem::rename(tmp, path);
}
}  // namespace

RunSummary writeSimulatedRun(MslSimulator& sim, const std::string& dir,
                             const std::function<void(std::size_t, std::size_t)>& progress) {
  namespace fs = std::filesystem;
  const std::string images = dir + "/log_Images";
  std::error_code ec;
  fs::create_directories(images, ec);
  if (ec) throw pm::io::InputError(images, "", "cannot create the folder: " + ec.message());

  mrpt::io::CMemoryStream mem;
  auto arch = mrpt::serialization::archiveFrom(mem);
  std::vector<pm::io::TumPose> truth;
  RunSummary sum;
  const std::size_t n = sim.frameCount();
  Pose2D prev;
  for (std::size_t k = 0; k < n; ++k) {
    const SimFrame f = sim.frame(k, k == 0);
    const auto stamp = mrpt::Clock::fromDouble(kLogStartTime + f.t);
    char name[32];
    std::snprintf(name, sizeof name, "img_%06zu.png", k);
    writePng(images + "/" + name, f.image);
    if (k == 0) {
      writePng(dir + "/sample_image.png", f.image);
      writePng(dir + "/sample_labels.png", f.classes);
    }

    mrpt::obs::CObservationOdometry odo;
    odo.sensorLabel = "odometry";
    odo.timestamp = stamp;
    odo.odometry = mrpt::poses::CPose2D(f.odometry.x, f.odometry.y, f.odometry.theta);
    arch << odo;

    mrpt::obs::CObservationIMU imu;
    imu.sensorLabel = "compass";
    imu.timestamp = stamp;
    imu.set(mrpt::obs::IMU_YAW, f.compass_rad);
    arch << imu;

    mrpt::obs::CObservationImage obs;
    obs.sensorLabel = "omnicam";
    obs.timestamp = stamp;
    obs.image.setExternalStorage(name);
    arch << obs;

    truth.push_back({kLogStartTime + f.t, f.truth});
    sum.max_speed_mps = std::max(sum.max_speed_mps, f.velocity.norm());
    sum.max_yaw_rate_radps = std::max(sum.max_yaw_rate_radps, std::abs(f.yaw_rate));
    if (k > 0) sum.distance_m += std::hypot(f.truth.x - prev.x, f.truth.y - prev.y);
    prev = f.truth;
    if (progress) progress(k + 1, n);
  }
  sum.frames = n;
  const auto* bytes = static_cast<const char*>(mem.getRawBufferData());
  pm::io::writeFileAtomically(dir + "/truth.tum",
                              pm::io::formatTum(truth, "simulated MSL run: true robot pose per image"));
  pm::io::writeFileAtomically(dir + "/log.rawlog", std::string(bytes, bytes + mem.getTotalBytesCount()));
  return sum;
}

}  // namespace pm::sim_msl
