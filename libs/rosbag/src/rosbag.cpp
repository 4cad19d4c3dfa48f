#include "pm/rosbag/rosbag.hpp"

#include <algorithm>
#include <cstdio>
#include <deque>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "pm/io/error.hpp"
#include "pm/rosbag/messages.hpp"
#include "tf_tree.hpp"

namespace pm::rosbag {
namespace {

using replay::ReplayEvent;

const std::string kLaserScan = "sensor_msgs/msg/LaserScan";
const std::string kOdometry = "nav_msgs/msg/Odometry";
const std::string kImu = "sensor_msgs/msg/Imu";
const std::string kTf = "tf2_msgs/msg/TFMessage";
const std::string kPointCloud2 = "sensor_msgs/msg/PointCloud2";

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

Pose2D planar(const Eigen::Isometry3d& T) {
  return {T.translation().x(), T.translation().y(), std::atan2(T.linear()(1, 0), T.linear()(0, 0))};
}

double seconds(std::int64_t ns) {
  const std::int64_t s = ns / 1000000000, rest = ns % 1000000000;
  if (rest < 0) return static_cast<double>(ns) * 1e-9;
  return toSeconds(s, static_cast<std::uint32_t>(rest));
}

bool isTf(const BagTopic& t) {
  return t.type == kTf && (t.name == "/tf" || t.name == "/tf_static");
}

std::string where(const BagMessage& m, const std::vector<BagTopic>& topics) {
  return "message " + std::to_string(m.index) + " (" + topics[m.topic].name + ")";
}

io::InputError decodeFailed(const std::string& path, const BagMessage& m,
                            const std::vector<BagTopic>& topics, const DecodeError& e) {
  return io::InputError(path, where(m, topics),
                        "cannot decode " + topics[m.topic].type + ": " + e.what());
}

// An Odometry topic's first child frame (the robot frame when none is given): decoded
// from its messages until one names a frame, or one fails to decode.
struct FirstChild {
  std::string frame;
  std::optional<io::InputError> error;
  bool settled = false;
};

// What one pass over the bag finds before any event is made: the topics with their
// counts, tf's static links (they apply from the start, wherever in the bag they were
// recorded) and the dynamic ones declared (for the "is it connected at all" checks; their
// values are set as they arrive), each Odometry topic's child frame, and the Imu topics
// that carry an orientation.
struct Survey {
  BagListing listing;
  TfTree tf;
  std::map<std::string, FirstChild> first_child;
  std::set<std::string> oriented_imu;
};

void surveyMessage(const std::string& path, const BagMessage& m,
                   const std::vector<BagTopic>& topics, Survey& s) {
  const BagTopic& t = topics[m.topic];
  if (isTf(t)) {
    try {
      for (const TransformMsg& x : decodeTfMessage(m.data, t.encoding)) {
        if (t.name == "/tf_static") {
          s.tf.set(x, true);
        } else {
          s.tf.declare(x);
        }
      }
    } catch (const DecodeError& e) {
      throw decodeFailed(path, m, topics, e);
    }
  } else if (t.type == kOdometry) {
    FirstChild& c = s.first_child[t.name];
    if (c.settled) return;
    try {
      c.frame = frameName(decodeOdometry(m.data, t.encoding).child_frame_id);
      c.settled = !c.frame.empty();
    } catch (const DecodeError& e) {
      c.error = decodeFailed(path, m, topics, e);
      c.settled = true;
    }
  } else if (t.type == kImu && !s.oriented_imu.count(t.name)) {
    try {  // a message that does not decode is the events pass's error, at its place
      if (decodeImu(m.data, t.encoding).orientation_covariance0 != -1.0)
        s.oriented_imu.insert(t.name);
    } catch (const DecodeError&) {
    }
  }
}

Survey surveyBag(const std::string& path) {
  BagReader reader(
      path, [](const BagTopic& t) { return isTf(t) || t.type == kOdometry || t.type == kImu; });
  Survey s;
  BagMessage m;
  while (reader.next(m)) surveyMessage(path, m, reader.topics(), s);
  s.listing = {reader.format(), reader.topics(), reader.error()};
  return s;
}

// What the events pass reads and how: the topics, the robot frame, the odometry source.
struct Plan {
  const BagTopic* scan = nullptr;   // none in a bag of point clouds only
  const BagTopic* cloud = nullptr;  // a 3D lidar's PointCloud2, when the bag has one
  const BagTopic* odom = nullptr;
  const BagTopic* imu = nullptr;
  std::vector<std::string> wanted;
  std::string base_frame, odom_frame;
  bool tf_odometry = false;
};

void chooseTopics(const std::string& path, const std::vector<BagTopic>& topics,
                  const RosbagReadOptions& options, Plan& p) {
  p.cloud = chooseTopic(path, topics, options.cloud_topic, "/points", kPointCloud2, "point cloud",
                        false);
  p.scan = chooseTopic(path, topics, options.scan_topic, "/scan", kLaserScan, "laser scan",
                       !p.cloud || !options.scan_topic.empty());
  if (!options.odom_topic.empty() || options.odom_frame.empty()) {
    p.odom = chooseTopic(path, topics, options.odom_topic, "/odom", kOdometry, "odometry", false);
  }
  if (options.read_compass) {
    // a bag without an Imu gives no compass (the tool then goes without); a named topic
    // that is missing is an error
    p.imu = chooseTopic(path, topics, options.imu_topic, "/imu", kImu, "compass", false);
  }
  if (p.scan) p.wanted.push_back(p.scan->name);
  if (p.cloud) p.wanted.push_back(p.cloud->name);
  if (p.odom) p.wanted.push_back(p.odom->name);
  if (p.imu) p.wanted.push_back(p.imu->name);
  for (const BagTopic& t : topics) {
    if (isTf(t)) p.wanted.push_back(t.name);
  }
}

Plan makePlan(const std::string& path, const Survey& s, const RosbagReadOptions& options) {
  Plan p;
  chooseTopics(path, s.listing.topics, options, p);
  p.base_frame = frameName(options.base_frame);
  if (p.base_frame.empty() && p.odom) {
    const auto it = s.first_child.find(p.odom->name);
    if (it != s.first_child.end()) {
      if (it->second.error) throw *it->second.error;
      p.base_frame = it->second.frame;
    }
  }
  if (p.base_frame.empty()) p.base_frame = "base_link";
  p.odom_frame = options.odom_frame.empty() ? "odom" : frameName(options.odom_frame);
  p.tf_odometry =
      !p.odom && s.tf.connected(p.odom_frame, p.base_frame) && p.odom_frame != p.base_frame;
  if (!options.odom_frame.empty() && !p.odom && !p.tf_odometry) {  // (a named topic wins)
    throw io::InputError(path, "",
                         "tf has no chain from " + p.odom_frame + " to " + p.base_frame +
                             " for the odometry; its links: " + s.tf.describe());
  }
  return p;
}

}  // namespace

// The events pass: each wanted message becomes zero or more events, in bag order.
struct RosbagSource::Impl {
  std::string path;
  Survey survey;
  Plan plan;
  RosbagChoice choice;
  BagReader reader;
  // Events in bag order; a scan waits here until tf holds its mounting at its stamp.
  struct Queued {
    ReplayEvent e;
    std::string frame;  // a waiting scan's frame
    double t_bag = 0.0;
    bool waiting = false;
  };
  // How long a scan waits (bag time) for the moving links of its mounting to pass its
  // stamp: a joint-state publisher's transforms come tens of ms late; a link that stops
  // being published is then held at its newest transform (docs/lidar3d.md).
  static constexpr double kMaxWaitSeconds = 1.0;
  std::deque<Queued> ready;
  std::size_t waiting = 0;
  replay::SweepOdometry sweep_odometry;  // for the 3D lidar's deskew
  bool mount_checked = false;
  std::size_t scans_without_tf = 0;

  void push(ReplayEvent e) { ready.push_back({std::move(e), {}, 0.0, false}); }

  // The waiting scans whose mounting is now known at their stamp (or whose wait is over,
  // or the bag is): their sensor pose, or dropped when tf has none for that time.
  void resolve(double now, bool at_end) {
    for (auto it = ready.begin(); waiting > 0 && it != ready.end();) {
      if (!it->waiting) {
        ++it;
        continue;
      }
      const double t = it->e.t;  // the scan's or the cloud's header stamp
      if (!at_end && now - it->t_bag < kMaxWaitSeconds &&
          !survey.tf.covers(plan.base_frame, it->frame, t)) {
        ++it;
        continue;
      }
      --waiting;
      const auto mount = survey.tf.lookupAt(plan.base_frame, it->frame, t);
      if (!mount) {
        ++scans_without_tf;
        it = ready.erase(it);
        continue;
      }
      (it->e.type == ReplayEvent::Type::kPoints ? it->e.sweep.sensor_pose : it->e.scan.sensor_pose) =
          *mount;
      it->waiting = false;
      ++it;
    }
  }

  Impl(const std::string& p, const RosbagReadOptions& options)
      : path(p),
        survey(surveyBag(p)),
        plan(makePlan(p, survey, options)),
        reader(p, [wanted = plan.wanted](const BagTopic& t) {
          return std::find(wanted.begin(), wanted.end(), t.name) != wanted.end();
        }) {
    choice.format = toString(survey.listing.format);
    choice.topics = survey.listing.topics;
    choice.scan_topic = plan.scan ? plan.scan->name : "";
    choice.cloud_topic = plan.cloud ? plan.cloud->name : "";
    choice.base_frame = plan.base_frame;
    choice.odom_source = plan.odom          ? plan.odom->name
                         : plan.tf_odometry ? "tf " + plan.odom_frame + " -> " + plan.base_frame
                                            : "";
  }

  void onMessage(const BagMessage& m) {
    const BagTopic& t = reader.topics()[m.topic];
    const double t_bag = seconds(m.log_time_ns);
    try {
      if (t.type == kTf) {
        onTf(m, t, t_bag);
      } else if (plan.odom && t.name == plan.odom->name) {
        const OdometryMsg o = decodeOdometry(m.data, t.encoding);
        push(ReplayEvent::odometryAt(o.header.stampSeconds(), t_bag, planar(o.pose),
                                                where(m, reader.topics())));
      } else if (plan.imu && t.name == plan.imu->name) {
        const ImuMsg i = decodeImu(m.data, t.encoding);
        if (i.orientation_covariance0 == -1.0) return;  // ROS: no orientation estimate
        push(ReplayEvent::compassAt(i.header.stampSeconds(), t_bag,
                                               yawOf(i.orientation.normalized()),
                                               where(m, reader.topics())));
      } else if (plan.scan && t.name == plan.scan->name) {
        onScan(m, t, t_bag);
      } else if (plan.cloud && t.name == plan.cloud->name) {
        onCloud(m, t, t_bag);
      }
    } catch (const DecodeError& e) {
      throw decodeFailed(path, m, reader.topics(), e);
    }
  }

  // Every link is set as it arrives; with tf odometry, a link on the way from the base
  // frame up to the odometry frame gives a pose once the whole chain is known.
  void onTf(const BagMessage& m, const BagTopic& t, double t_bag) {
    const bool is_static = t.name == "/tf_static";
    for (const TransformMsg& x : decodeTfMessage(m.data, t.encoding)) {
      survey.tf.set(x, is_static);
      if (!plan.tf_odometry || is_static) continue;
      if (!survey.tf.onPath(frameName(x.child_frame_id), plan.base_frame, plan.odom_frame))
        continue;
      const auto pose = survey.tf.lookup(plan.odom_frame, plan.base_frame);
      if (!pose) continue;  // another link of the chain has not arrived yet
      push(ReplayEvent::odometryAt(x.header.stampSeconds(), t_bag, planar(*pose),
                                              where(m, reader.topics())));
    }
  }

  // The sensor's frame must hang from the base frame somewhere in tf (checked once).
  void checkMount(const std::string& frame, const std::string& at, const char* what) {
    const TfTree& tf = survey.tf;
    if (!mount_checked && frame != plan.base_frame && !tf.connected(plan.base_frame, frame)) {
      throw io::InputError(path, at,
                           "tf has no chain from " + plan.base_frame + " to the " + what + " frame '" +
                               frame + "' (set the base frame?); its links: " + tf.describe());
    }
    mount_checked = true;
  }

  void onCloud(const BagMessage& m, const BagTopic& t, double t_bag) {
    const PointCloud2Msg c = decodePointCloud2(m.data, t.encoding);
    const std::string frame = frameName(c.header.frame_id);
    const std::string at = where(m, reader.topics());
    checkMount(frame, at, "lidar");
    sensors::PointSweep sw = pointCloud2ToSweep(c);
    sw.label = t.name;
    const double stamp = sw.t;
    ready.push_back({ReplayEvent::pointsAt(stamp, t_bag, std::move(sw), at), frame, t_bag, true});
    ++waiting;
  }

  void onScan(const BagMessage& m, const BagTopic& t, double t_bag) {
    LaserScanMsg s = decodeLaserScan(m.data, t.encoding);
    const std::string frame = frameName(s.header.frame_id);
    const std::string at = where(m, reader.topics());
    checkMount(frame, at, "laser");
    sensors::LaserScan l;
    l.t = s.header.stampSeconds();
    l.t_logger = t_bag;
    l.label = t.name;
    l.ranges = std::move(s.ranges);
    l.angle_start_rad = s.angle_min;
    l.angle_step_rad = s.angle_increment;
    l.range_min_m = s.range_min;
    l.range_max_m = s.range_max;
    const double stamp = l.t;
    ready.push_back({ReplayEvent::scanAt(stamp, t_bag, std::move(l), at), frame, t_bag, true});
    ++waiting;
  }
};

RosbagSource::RosbagSource(const std::string& path, const RosbagReadOptions& options)
    : impl_(std::make_unique<Impl>(path, options)) {
  info_.file = path;
  info_.format = impl_->choice.format;
  info_.has_compass = impl_->plan.imu && impl_->survey.oriented_imu.count(impl_->plan.imu->name);
  info_.error = impl_->survey.listing.error;
}

RosbagSource::~RosbagSource() = default;

std::optional<ReplayEvent> RosbagSource::next() {
  Impl& b = *impl_;
  while (b.ready.empty() || b.ready.front().waiting) {
    BagMessage m;
    if (!b.reader.next(m)) {
      b.resolve(0.0, true);
      if (b.ready.empty()) return std::nullopt;
      continue;
    }
    b.onMessage(m);
    if (b.waiting > 0) b.resolve(seconds(m.log_time_ns), false);
  }
  ReplayEvent e = std::move(b.ready.front().e);
  b.ready.pop_front();
  b.sweep_odometry.pass(e);
  if (e.type == ReplayEvent::Type::kOdometry) info_.has_odometry = true;
  return e;
}

const RosbagChoice& RosbagSource::choice() const { return impl_->choice; }
std::size_t RosbagSource::scansWithoutTf() const { return impl_->scans_without_tf; }

RosbagContents readRosbag(const std::string& path, const RosbagReadOptions& options) {
  RosbagSource source(path, options);
  RosbagContents out;
  while (std::optional<ReplayEvent> e = source.next()) out.events.push_back(std::move(*e));
  const RosbagChoice& c = source.choice();
  out.file = path;
  out.format = c.format;
  out.topics = c.topics;
  out.scan_topic = c.scan_topic;
  out.cloud_topic = c.cloud_topic;
  out.odom_source = c.odom_source;
  out.base_frame = c.base_frame;
  out.scans_without_tf = source.scansWithoutTf();
  out.has_odometry = source.info().has_odometry;
  out.has_compass = source.info().has_compass;
  out.error = source.info().error;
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
