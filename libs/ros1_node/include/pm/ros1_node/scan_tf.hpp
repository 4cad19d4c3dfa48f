#pragma once
// What the node needs from tf for one scan, looked up in tf2's buffer at the scan's stamp:
// the odometry (odom frame -> base frame) and the laser's mounting (base frame -> the
// scan's frame). tf and the scan arrive on different connections, so a scan may come
// before the transform at its stamp; as AMCL's message filter does, the scan then waits,
// here until `tolerance_s` has passed on both the ROS clock (sim time under `rosbag play
// --clock`, which may run many times faster than the wall clock) and the wall clock (so a
// fast replay does not shorten the wait for the other connection), and scans leave in the
// order they came, so the localiser sees time order. No roscpp: the caller passes both
// clocks' now, the tests fill a tf2::BufferCore by hand.

#include <tf2/buffer_core.h>

#include <Eigen/Geometry>
#include <deque>
#include <functional>
#include <optional>
#include <string>

#include "pm/common/pose.hpp"
#include "pm/sensors/lidar3d.hpp"

namespace pm::ros1_node {

struct ScanTfParams {
  std::string odom_frame = "odom";
  std::string base_frame = "base_link";
  double tolerance_s = 0.1;  // the longest a scan waits for its transforms
};

struct ScanTransforms {
  Pose2D odometry;          // odom -> base at the stamp
  Eigen::Isometry3d mount;  // base -> laser at the stamp
};

// One lookup at a stamp: the transforms, "wait" (tf has not reached the stamp yet) or a
// failure with tf2's text (no chain, or the stamp is older than the buffer holds).
struct TfLookup {
  enum class Status { kReady, kWait, kFailed };
  Status status = Status::kWait;
  ScanTransforms transforms;
  std::string why;
};
TfLookup lookupAtStamp(const tf2::BufferCore& buffer, const ScanTfParams& p,
                       const std::string& laser_frame, const ros::Time& stamp);

// A 3D lidar sweep's odometry for its deskew (pm/sensors/lidar3d.hpp): odom -> base
// looked up in tf every `step_s` from the stamp back over `span_s` (the sweep's oldest
// point, at most 0.5 s), oldest first, the last one at the stamp; a time tf cannot give
// (older than its buffer) is left out. tf2 interpolates between its own samples, so these
// lie on the odometry the robot published.
std::vector<sensors::OdometrySample> odometryAcross(const tf2::BufferCore& buffer,
                                                    const ScanTfParams& p, const ros::Time& stamp,
                                                    double span_s, double step_s);

// A FIFO of scans waiting for their transforms. T is whatever the node keeps per scan.
template <typename T>
class ScanTfQueue {
 public:
  using Ready = std::function<void(T&&, const ScanTransforms&)>;
  using Dropped = std::function<void(T&&, const std::string& why)>;

  ScanTfQueue(const tf2::BufferCore& buffer, ScanTfParams params)
      : buffer_(buffer), params_(std::move(params)) {}

  struct Clocks {
    double ros_s = 0.0;   // ros::Time::now()
    double wall_s = 0.0;  // ros::WallTime::now()
  };

  void push(T item, const std::string& laser_frame, const ros::Time& stamp, Clocks now) {
    queue_.push_back({std::move(item), laser_frame, stamp, now});
  }
  // Hands out, in arrival order, every scan whose transforms are there; a scan that failed,
  // or has waited longer than the tolerance on both clocks, is dropped with the reason.
  // Stops at the first scan still within its wait, so later ones never overtake it.
  void drain(Clocks now, const Ready& ready, const Dropped& dropped) {
    while (!queue_.empty()) {
      Pending& head = queue_.front();
      const TfLookup l = lookupAtStamp(buffer_, params_, head.frame, head.stamp);
      const bool waiting = now.ros_s - head.arrived.ros_s <= params_.tolerance_s ||
                           now.wall_s - head.arrived.wall_s <= params_.tolerance_s;
      if (l.status == TfLookup::Status::kWait && waiting) return;
      Pending p = std::move(head);
      queue_.pop_front();
      if (l.status == TfLookup::Status::kReady) {
        ready(std::move(p.item), l.transforms);
      } else {
        dropped(std::move(p.item), l.status == TfLookup::Status::kWait
                                       ? "no transform at the scan's stamp within " +
                                             std::to_string(params_.tolerance_s) + " s: " + l.why
                                       : l.why);
      }
    }
  }
  std::size_t size() const { return queue_.size(); }

 private:
  struct Pending {
    T item;
    std::string frame;
    ros::Time stamp;
    Clocks arrived;
  };
  const tf2::BufferCore& buffer_;
  ScanTfParams params_;
  std::deque<Pending> queue_;
};

}  // namespace pm::ros1_node
