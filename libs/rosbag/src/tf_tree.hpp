#pragma once
// tf as a bag has it so far: each child frame's parent, its latest transform and, for a
// link that moves (/tf, not /tf_static), the transforms of the last seconds keyed by
// their header stamps, so a scan's mounting is looked up at the scan's own stamp
// (issue 25: a tilt joint's transforms recorded after the scans that they belong to).
// The interpolation is tf2's (BufferCore::lookupTransform): translation linear,
// rotation slerp between the two transforms around the stamp, whatever order they
// arrived in; no extrapolation (a stamp beyond the newest transform is held there only
// when the caller gives up waiting).

#include <Eigen/Geometry>
#include <map>
#include <optional>
#include <string>

#include "pm/rosbag/messages.hpp"

namespace pm::rosbag {

std::string frameName(std::string f);  // without a leading '/' (ROS 1 bags often write one)

class TfTree {
 public:
  // How long a moving link's transforms are kept behind its newest one, seconds: more
  // than any wait for late transforms (RosbagSource holds a scan at most 1 s of bag time).
  static constexpr double kHistorySeconds = 5.0;

  void set(const TransformMsg& t, bool is_static);
  void declare(const TransformMsg& t);  // the link exists somewhere in the bag

  // Pose of `frame` in `target` from each link's latest transform, when both hang from
  // one root through known links. When target is an ancestor of frame (base_link above
  // laser), only the links between them are composed, so a mounting comes out as exactly
  // the transform the bag holds.
  std::optional<Eigen::Isometry3d> lookup(const std::string& target, const std::string& frame) const;
  // The same at stamp t: a moving link interpolated between its transforms around t
  // (exactly the one stamped t when there is one), held at its newest after it; nothing
  // when a link on the way has no value yet or t is before a moving link's first
  // transform (tf2's extrapolation into the past).
  std::optional<Eigen::Isometry3d> lookupAt(const std::string& target, const std::string& frame,
                                            double t) const;
  // Whether every moving link between the two frames has a transform stamped at or after
  // t (then lookupAt(t) interpolates and no later message can change it).
  bool covers(const std::string& target, const std::string& frame, double t) const;

  // With links that exist anywhere in the bag (known or not yet).
  bool connected(const std::string& target, const std::string& frame) const;
  // True when `child` is a link on the way from `frame` up to `ancestor`.
  bool onPath(const std::string& child, const std::string& frame, const std::string& ancestor) const;
  std::string describe() const;

 private:
  struct Link {
    std::string parent;
    Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();  // the latest to arrive
    std::map<double, Eigen::Isometry3d> history;                  // moving links: stamp -> value
    bool is_static = false;
    bool known = false;  // a value has arrived
  };
  // A link's value at t (nullopt: t before its first transform); no t: the latest.
  static std::optional<Eigen::Isometry3d> valueAt(const Link& l, std::optional<double> t);
  std::optional<Eigen::Isometry3d> lookupWith(const std::string& target, const std::string& frame,
                                              std::optional<double> t) const;
  std::optional<std::pair<std::string, Eigen::Isometry3d>> toRoot(std::string f,
                                                                  std::optional<double> t) const;
  std::map<std::string, Link> links_;
};

}  // namespace pm::rosbag
