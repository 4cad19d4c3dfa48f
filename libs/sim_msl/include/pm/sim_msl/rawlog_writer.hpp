#pragma once
// A simulated run on disk: DIR/log.rawlog (MRPT rawlog, observations-only layout) with a
// CObservationImage per frame whose image is stored externally as MRPT does
// (DIR/log_Images/img_NNNNNN.png, the folder MRPT's CRawlog::detectImagesDirectory finds),
// a CObservationOdometry and a CObservationIMU with IMU_YAW (the compass, label
// "compass") per frame; DIR/truth.tum with the true pose per frame; one labelled sample
// (DIR/sample_image.png + DIR/sample_labels.png, class values) for pm-lut build.
// The rawlog and truth.tum appear whole or not at all.

#include <functional>
#include <string>

#include "pm/sim_msl/simulator.hpp"

namespace pm::sim_msl {

struct RunSummary {
  std::size_t frames = 0;
  double max_speed_mps = 0.0;
  double max_yaw_rate_radps = 0.0;
  double distance_m = 0.0;
};

// Log timestamps are t0 + frame time (seconds since the Unix epoch).
constexpr double kLogStartTime = 1700000000.0;

RunSummary writeSimulatedRun(MslSimulator& sim, const std::string& dir,
                             const std::function<void(std::size_t, std::size_t)>& progress = {});

}  // namespace pm::sim_msl
