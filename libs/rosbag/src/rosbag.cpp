#include "pm/rosbag/rosbag.hpp"

#include <algorithm>
#include <cstdio>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "pm/io/error.hpp"
#include "pm/rosbag/messages.hpp"

namespace pm::rosbag {
namespace {

const std::string kLaserScan = "sensor_msgs/msg/LaserScan";
const std::string kOdometry = "nav_msgs/msg/Odometry";
const std::string kImu = "sensor_msgs/msg/Imu";
const std::string kTf = "tf2_msgs/msg/TFMessage";

std::string topicList(const std::vector<BagTopic>& topics) {
  if (topics.empty()) return "none";
  std::string s;
  for (const BagTopic& t : topics) {
    s += (s.empty() ? "" : ", ") + t.name + " (" + t.type + ", " + std::to_string(t.count) + ")";
  }
  return s;
}

const BagTopic* findTopic(const std::vector<BagTopic>& topics, const std::string& name) {
  for (const BagTopic& t : topics) {
    if (t.name == name) return &t;
  }
  return nullptr;
}

// The chosen topic, or the default name, or the only topic of that type.
const BagTopic* chooseTopic(const std::string& path, const std::vector<BagTopic>& topics,
                            const std::string& chosen, const std::string& default_name,
                            const std::string& type, const std::string& what, bool required) {
  if (!chosen.empty()) {
    const BagTopic* t = findTopic(topics, chosen);
    if (!t) {
      throw io::InputError(path, "", what + " topic " + chosen +
                                         " is not in the bag; it has: " + topicList(topics));
    }
    if (t->type != type) {
      throw io::InputError(path, "", what + " topic " + chosen + " is " + t->type +
                                         ", expected " + type);
    }
    return t;
  }
  const BagTopic* d = default_name.empty() ? nullptr : findTopic(topics, default_name);
  if (d && d->type == type) return d;
  std::vector<const BagTopic*> of_type;
  for (const BagTopic& t : topics) {
    if (t.type == type) of_type.push_back(&t);
  }
  if (of_type.size() == 1) return of_type[0];
  if (!required) return nullptr;
  if (of_type.empty()) {
    throw io::InputError(path, "", "no " + type + " topic for the " + what +
                                       "; the bag has: " + topicList(topics));
  }
  std::string names;
  for (const BagTopic* t : of_type) names += (names.empty() ? "" : ", ") + t->name;
  throw io::InputError(path, "", "several " + type + " topics (" + names + "); choose the " +
                                     what + " with its topic option");
}

std::string frameName(std::string f) {
  if (!f.empty() && f.front() == '/') f.erase(0, 1);  // ROS 1 bags often write "/base_link"
  return f;
}

// tf as the bag has it so far: each child frame's parent and latest transform. Static
// links (/tf_static) are known from the start; dynamic ones from when they arrive.
class TfTree {
 public:
  void set(const TransformMsg& t, bool is_static) {
    Link& l = links_[frameName(t.child_frame_id)];
    l.parent = frameName(t.header.frame_id);
    l.transform = t.transform;
    l.is_static = l.is_static || is_static;
    l.known = true;
  }
  void declare(const TransformMsg& t) {
    Link& l = links_[frameName(t.child_frame_id)];
    if (!l.known) l.parent = frameName(t.header.frame_id);
  }

  // Pose of `frame` in `target`, when both hang from one root through known links. When
  // target is an ancestor of frame (base_link above laser), only the links between them
  // are composed, so a mounting comes out as exactly the transform the bag holds.
  std::optional<Eigen::Isometry3d> lookup(const std::string& target, const std::string& frame) const {
    Eigen::Isometry3d up = Eigen::Isometry3d::Identity();
    std::string f = frame;
    for (int i = 0; i < 64 && f != target; ++i) {
      const auto it = links_.find(f);
      if (it == links_.end() || !it->second.known) break;
      up = i == 0 ? it->second.transform : it->second.transform * up;
      f = it->second.parent;
    }
    if (f == target) return up;
    const auto a = toRoot(target), b = toRoot(frame);
    if (!a || !b || a->first != b->first) return std::nullopt;
    return a->second.inverse() * b->second;
  }
  // The same, but with links that exist anywhere in the bag (known or not yet).
  bool connected(const std::string& target, const std::string& frame) const {
    const auto root = [&](std::string f) {
      for (int i = 0; i < 64; ++i) {
        const auto it = links_.find(f);
        if (it == links_.end()) return f;
        f = it->second.parent;
      }
      return std::string();
    };
    const std::string r = root(target);
    return !r.empty() && r == root(frame);
  }
  // True when `child` is a link on the way from `frame` up to `ancestor`.
  bool onPath(const std::string& child, const std::string& frame, const std::string& ancestor) const {
    std::string f = frame;
    for (int i = 0; i < 64 && f != ancestor; ++i) {
      if (f == child) return true;
      const auto it = links_.find(f);
      if (it == links_.end()) return false;
      f = it->second.parent;
    }
    return false;
  }
  std::string describe() const {
    std::string s;
    for (const auto& [child, l] : links_) {
      s += (s.empty() ? "" : ", ") + l.parent + " -> " + child + (l.is_static ? " (static)" : "");
    }
    return s.empty() ? "none" : s;
  }

 private:
  struct Link {
    std::string parent;
    Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();
    bool is_static = false;
    bool known = false;  // a value has arrived
  };
  std::optional<std::pair<std::string, Eigen::Isometry3d>> toRoot(std::string f) const {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    for (int i = 0; i < 64; ++i) {  // a tf loop is not a tree: give up
      const auto it = links_.find(f);
      if (it == links_.end()) return std::make_pair(f, T);
      if (!it->second.known) return std::nullopt;
      T = it->second.transform * T;
      f = it->second.parent;
    }
    return std::nullopt;
  }
  std::map<std::string, Link> links_;
};

Pose2D planar(const Eigen::Isometry3d& T) {
  return {T.translation().x(), T.translation().y(), std::atan2(T.linear()(1, 0), T.linear()(0, 0))};
}

double seconds(std::int64_t ns) {
  const std::int64_t s = ns / 1000000000, rest = ns % 1000000000;
  if (rest < 0) return static_cast<double>(ns) * 1e-9;
  return toSeconds(s, static_cast<std::uint32_t>(rest));
}

}  // namespace

RosbagContents readRosbag(const std::string& path, const RosbagReadOptions& options) {
  RosbagContents out;
  out.file = path;
  const std::vector<BagTopic> topics = listTopics(path);
  const BagTopic* scan = chooseTopic(path, topics, options.scan_topic, "/scan", kLaserScan,
                                     "laser scan", true);
  const bool tf_asked = !options.odom_frame.empty();
  const BagTopic* odom = nullptr;
  if (!options.odom_topic.empty() || !tf_asked) {
    odom = chooseTopic(path, topics, options.odom_topic, "/odom", kOdometry, "odometry",
                       false);
  }
  const BagTopic* imu = nullptr;
  if (options.read_compass) {
    // a bag without an Imu gives no compass (the tool then goes without); a named topic
    // that is missing is an error
    imu = chooseTopic(path, topics, options.imu_topic, "/imu", kImu, "compass", false);
  }
  std::vector<std::string> wanted = {scan->name};
  if (odom) wanted.push_back(odom->name);
  if (imu) wanted.push_back(imu->name);
  for (const char* tf : {"/tf", "/tf_static"}) {
    const BagTopic* t = findTopic(topics, tf);
    if (t && t->type == kTf) wanted.emplace_back(tf);
  }
  const BagContents bag = readBag(path, wanted);
  out.format = toString(bag.format);
  out.topics = bag.topics;
  out.error = bag.error;
  out.scan_topic = scan->name;

  const auto where = [&](const BagMessage& m) {
    return "message " + std::to_string(m.index) + " (" + bag.topics[m.topic].name + ")";
  };
  const auto decodeFailed = [&](const BagMessage& m, const DecodeError& e) {
    return io::InputError(path, where(m), "cannot decode " + bag.topics[m.topic].type + ": " +
                                              e.what());
  };

  // Static links apply from the start, wherever in the bag they were recorded; dynamic
  // ones are declared now (for the "is it connected at all" check) and set on arrival.
  TfTree tf;
  std::string base_frame = frameName(options.base_frame);
  for (const BagMessage& m : bag.messages) {
    const BagTopic& t = bag.topics[m.topic];
    if (t.type != kTf && !(odom && t.name == odom->name && base_frame.empty())) continue;
    try {
      if (t.type == kOdometry) {
        base_frame = frameName(decodeOdometry(m.data, t.encoding).child_frame_id);
        continue;
      }
      for (const TransformMsg& x : decodeTfMessage(m.data, t.encoding)) {
        if (t.name == "/tf_static") {
          tf.set(x, true);
        } else {
          tf.declare(x);
        }
      }
    } catch (const DecodeError& e) {
      throw decodeFailed(m, e);
    }
  }
  if (base_frame.empty()) base_frame = "base_link";
  out.base_frame = base_frame;
  const std::string odom_frame = options.odom_frame.empty() ? "odom" : frameName(options.odom_frame);
  const bool tf_odometry = !odom && tf.connected(odom_frame, base_frame) && odom_frame != base_frame;
  if (tf_asked && !odom && !tf_odometry) {  // (an odometry topic named as well wins)
    throw io::InputError(path, "", "tf has no chain from " + odom_frame + " to " + base_frame +
                                       " for the odometry; its links: " + tf.describe());
  }
  out.odom_source = odom ? odom->name : (tf_odometry ? "tf " + odom_frame + " -> " + base_frame : "");

  bool mount_checked = false;
  for (const BagMessage& m : bag.messages) {
    const BagTopic& t = bag.topics[m.topic];
    RosbagEvent ev;
    ev.t_bag = seconds(m.log_time_ns);
    ev.where = where(m);
    try {
      if (t.type == kTf) {
        const bool is_static = t.name == "/tf_static";
        for (const TransformMsg& x : decodeTfMessage(m.data, t.encoding)) {
          tf.set(x, is_static);
          if (!tf_odometry || is_static) continue;
          if (!tf.onPath(frameName(x.child_frame_id), base_frame, odom_frame)) continue;
          const auto pose = tf.lookup(odom_frame, base_frame);
          if (!pose) continue;  // another link of the chain has not arrived yet
          ev.type = RosbagEvent::Type::kOdometry;
          ev.t = x.header.stampSeconds();
          ev.odometry = planar(*pose);
          out.events.push_back(ev);
        }
      } else if (odom && t.name == odom->name) {
        const OdometryMsg o = decodeOdometry(m.data, t.encoding);
        ev.type = RosbagEvent::Type::kOdometry;
        ev.t = o.header.stampSeconds();
        ev.odometry = planar(o.pose);
        out.events.push_back(ev);
      } else if (imu && t.name == imu->name) {
        const ImuMsg i = decodeImu(m.data, t.encoding);
        if (i.orientation_covariance0 == -1.0) continue;  // ROS: no orientation estimate
        ev.type = RosbagEvent::Type::kCompass;
        ev.t = i.header.stampSeconds();
        ev.compass_heading_rad = yawOf(i.orientation.normalized());
        out.events.push_back(ev);
        out.has_compass = true;
      } else if (t.name == scan->name) {
        LaserScanMsg s = decodeLaserScan(m.data, t.encoding);
        const std::string frame = frameName(s.header.frame_id);
        if (!mount_checked && frame != base_frame && !tf.connected(base_frame, frame)) {
          throw io::InputError(path, ev.where, "tf has no chain from " + base_frame + " to the laser frame '" +
                                                   frame + "' (set the base frame?); its links: " +
                                                   tf.describe());
        }
        mount_checked = true;
        const auto mount = tf.lookup(base_frame, frame);
        if (!mount) {
          ++out.scans_without_tf;
          continue;
        }
        ev.type = RosbagEvent::Type::kScan;
        ev.t = s.header.stampSeconds();
        sensors::LaserScan& l = ev.scan;
        l.t = ev.t;
        l.t_logger = ev.t_bag;
        l.label = t.name;
        l.ranges = std::move(s.ranges);
        l.angle_start_rad = s.angle_min;
        l.angle_step_rad = s.angle_increment;
        l.range_min_m = s.range_min;
        l.range_max_m = s.range_max;
        l.sensor_pose = *mount;
        out.events.push_back(std::move(ev));
      }
    } catch (const DecodeError& e) {
      throw decodeFailed(m, e);
    }
  }
  for (const RosbagEvent& e : out.events) {
    out.has_odometry = out.has_odometry || e.type == RosbagEvent::Type::kOdometry;
  }
  return out;
}

std::string describeTopics(const std::vector<BagTopic>& topics) {
  std::size_t w = 5, tw = 4;
  for (const BagTopic& t : topics) {
    w = std::max(w, t.name.size());
    tw = std::max(tw, t.type.size());
  }
  std::ostringstream os;
  const auto row = [&](const std::string& a, const std::string& b, const std::string& c) {
    os << "  " << a << std::string(w - a.size() + 2, ' ') << b << std::string(tw - b.size() + 2, ' ')
       << c << "\n";
  };
  row("topic", "type", "messages");
  for (const BagTopic& t : topics) row(t.name, t.type, std::to_string(t.count));
  return os.str();
}

}  // namespace pm::rosbag
