#include "pm/ros1_node/scan_tf.hpp"

#include <tf2/exceptions.h>

#include <algorithm>
#include <cmath>

#include "pm/ros1_node/convert.hpp"

namespace pm::ros1_node {

TfLookup lookupAtStamp(const tf2::BufferCore& buffer, const ScanTfParams& p,
                       const std::string& laser_frame, const ros::Time& stamp) {
  TfLookup out;
  try {
    const auto odom = buffer.lookupTransform(p.odom_frame, p.base_frame, stamp);
    const auto mount = buffer.lookupTransform(p.base_frame, laser_frame, stamp);
    out.transforms.odometry = planar(toIsometry(odom.transform));
    out.transforms.mount = toIsometry(mount.transform);
    out.status = TfLookup::Status::kReady;
  } catch (const tf2::ExtrapolationException& e) {
    // Into the past: it never will arrive. Anything else may still come: into the future,
    // and "only time T is in the buffer" (one sample so far: the first scans of a run, whose
    // stamps are past the first odometry message until the second one arrives).
    const std::string what = e.what();
    out.status = what.find("into the past") != std::string::npos ? TfLookup::Status::kFailed
                                                                 : TfLookup::Status::kWait;
    out.why = what;
  } catch (const tf2::LookupException& e) {
    // A frame tf has not heard of yet (no message so far): wait for it as well.
    out.status = TfLookup::Status::kWait;
    out.why = e.what();
  } catch (const tf2::TransformException& e) {
    out.status = TfLookup::Status::kFailed;
    out.why = e.what();
  }
  return out;
}

std::vector<sensors::OdometrySample> odometryAcross(const tf2::BufferCore& buffer,
                                                    const ScanTfParams& p, const ros::Time& stamp,
                                                    double span_s, double step_s) {
  std::vector<sensors::OdometrySample> out;
  const double span = std::clamp(span_s, 0.0, 0.5);
  // Enough steps to reach the sweep's oldest point (one more when it falls between two).
  const int n = static_cast<int>(std::ceil(span / step_s - 1e-9));
  for (int k = n; k >= 0; --k) {
    const ros::Time at = stamp - ros::Duration(k * step_s);
    try {
      const auto odom = buffer.lookupTransform(p.odom_frame, p.base_frame, at);
      out.push_back({toSeconds(at), planar(toIsometry(odom.transform))});
    } catch (const tf2::TransformException&) {
      // Older than tf holds (the first sweeps of a run): the deskew extends the rest.
    }
  }
  return out;
}

}  // namespace pm::ros1_node
