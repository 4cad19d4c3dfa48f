#include "pm/rosbag/ros1_writer.hpp"

#include <cmath>
#include <cstring>
#include <utility>

#include "pm/io/atomic_file.hpp"
#include "ros1_definitions.hpp"

namespace pm::rosbag {
namespace {

namespace defs = ros1_definitions;

// Little-endian ROS 1 serialization into a byte string.
class Out {
 public:
  template <typename T>
  void put(T v) {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    s_.append(b, sizeof(T));
  }
  void str(const std::string& v) {
    put(static_cast<std::uint32_t>(v.size()));
    s_ += v;
  }
  void time(RosTime t) {
    put(t.sec);
    put(t.nsec);
  }
  void header(RosTime stamp, const std::string& frame) {
    put(std::uint32_t{0});  // seq
    time(stamp);
    str(frame);
  }
  void pose(const Eigen::Vector3d& p, const Eigen::Quaterniond& q) {
    for (double v : {p.x(), p.y(), p.z(), q.x(), q.y(), q.z(), q.w()}) put(v);
  }
  void zeros(int n) {
    for (int i = 0; i < n; ++i) put(0.0);
  }
  std::string& bytes() { return s_; }

 private:
  std::string s_;
};

// A record header field "name=value".
void field(std::string& h, const std::string& name, const std::string& value) {
  Out o;
  o.put(static_cast<std::uint32_t>(name.size() + 1 + value.size()));
  h += o.bytes() + name + "=" + value;
}
template <typename T>
std::string raw(T v) {
  std::string s(sizeof(T), '\0');
  std::memcpy(s.data(), &v, sizeof(T));
  return s;
}
std::string op(std::uint8_t code) { return std::string(1, static_cast<char>(code)); }
std::string timeBytes(RosTime t) { return raw(t.sec) + raw(t.nsec); }
std::uint64_t nanos(RosTime t) { return std::uint64_t{t.sec} * 1000000000ull + t.nsec; }

std::string record(const std::string& header, const std::string& data) {
  return raw(static_cast<std::uint32_t>(header.size())) + header +
         raw(static_cast<std::uint32_t>(data.size())) + data;
}

struct Connection {
  std::uint32_t id = 0;
  std::string topic, type, md5, text;
  std::vector<std::pair<RosTime, std::uint32_t>> index;  // this chunk's messages
  std::uint32_t total = 0;
};

std::string connectionRecord(const Connection& c) {
  std::string h, d;
  field(h, "op", op(0x07));
  field(h, "topic", c.topic);
  field(h, "conn", raw(c.id));
  field(d, "topic", c.topic);
  field(d, "type", c.type);
  field(d, "md5sum", c.md5);
  field(d, "message_definition", c.text);
  return record(h, d);
}

}  // namespace

RosTime RosTime::fromSeconds(double t) {
  const auto ns = static_cast<std::uint64_t>(std::llround(t * 1e9));
  return {static_cast<std::uint32_t>(ns / 1000000000ull), static_cast<std::uint32_t>(ns % 1000000000ull)};
}

// One chunk holds the whole bag's messages (the simulated runs are minutes long): the
// file is the bag header, that chunk with its connections and messages, its index
// records, then the connections again and the chunk info (ROS bag format 2.0).
struct Ros1BagWriter::Impl {
  std::string path;
  std::map<std::string, Connection> conns;  // by topic
  std::string chunk;
  RosTime start{~0u, ~0u}, end{0, 0};
  std::uint32_t messages = 0;

  template <typename Def>
  Connection& connection(const std::string& topic) {
    auto it = conns.find(topic);
    if (it != conns.end()) return it->second;
    Connection c{static_cast<std::uint32_t>(conns.size()), topic, Def::type, Def::md5, Def::text, {}, 0};
    chunk += connectionRecord(c);
    return conns.emplace(topic, std::move(c)).first->second;
  }

  void message(Connection& c, RosTime received, const std::string& data) {
    c.index.push_back({received, static_cast<std::uint32_t>(chunk.size())});
    ++c.total;
    std::string h;
    field(h, "op", op(0x02));
    field(h, "conn", raw(c.id));
    field(h, "time", timeBytes(received));
    chunk += record(h, data);
    if (nanos(received) < nanos(start)) start = received;
    if (nanos(received) > nanos(end)) end = received;
    ++messages;
  }

  std::string bagHeader(std::uint64_t index_pos, std::uint32_t chunks) const {
    std::string h;
    field(h, "op", op(0x03));
    field(h, "index_pos", raw(index_pos));
    field(h, "conn_count", raw(static_cast<std::uint32_t>(conns.size())));
    field(h, "chunk_count", raw(chunks));
    // the bag header record is padded to 4096 bytes, so it can be rewritten in place
    const std::size_t used = 4 + h.size() + 4;
    return record(h, std::string(4096 - used, ' '));
  }

  std::string file() const {
    const std::string magic = "#ROSBAG V2.0\n";
    const std::uint64_t chunk_pos = magic.size() + 4096;
    std::string ch;
    field(ch, "op", op(0x05));
    field(ch, "compression", "none");
    field(ch, "size", raw(static_cast<std::uint32_t>(chunk.size())));
    std::string body = record(ch, chunk);
    for (const auto& [topic, c] : conns) {
      std::string h, d;
      field(h, "op", op(0x04));
      field(h, "ver", raw(std::uint32_t{1}));
      field(h, "conn", raw(c.id));
      field(h, "count", raw(static_cast<std::uint32_t>(c.index.size())));
      for (const auto& [t, offset] : c.index) d += timeBytes(t) + raw(offset);
      body += record(h, d);
    }
    const std::uint64_t index_pos = chunk_pos + body.size();
    for (const auto& [topic, c] : conns) body += connectionRecord(c);
    const std::uint32_t chunks = messages > 0 ? 1 : 0;
    if (chunks) {
      std::string h, d;
      field(h, "op", op(0x06));
      field(h, "ver", raw(std::uint32_t{1}));
      field(h, "chunk_pos", raw(chunk_pos));
      field(h, "start_time", timeBytes(start));
      field(h, "end_time", timeBytes(end));
      field(h, "count", raw(static_cast<std::uint32_t>(conns.size())));
      for (const auto& [topic, c] : conns) d += raw(c.id) + raw(c.total);
      body += record(h, d);
    }
    return magic + bagHeader(index_pos, chunks) + (chunks ? body : std::string());
  }
};

Ros1BagWriter::Ros1BagWriter(std::string path) : impl_(std::make_unique<Impl>()) {
  impl_->path = std::move(path);
}
Ros1BagWriter::~Ros1BagWriter() = default;

void Ros1BagWriter::tf(const std::string& topic, const std::vector<Ros1Transform>& transforms,
                       RosTime received) {
  Out o;
  o.put(static_cast<std::uint32_t>(transforms.size()));
  for (const Ros1Transform& t : transforms) {
    o.header(t.stamp, t.parent);
    o.str(t.child);
    o.pose(t.transform.translation(), Eigen::Quaterniond(t.transform.linear()));
  }
  impl_->message(impl_->connection<defs::TfMessageDef>(topic), received, o.bytes());
}

void Ros1BagWriter::odometry(const std::string& topic, RosTime stamp, const std::string& frame,
                             const std::string& child, const Pose2D& pose, RosTime received) {
  Out o;
  o.header(stamp, frame);
  o.str(child);
  o.pose({pose.x, pose.y, 0.0}, Eigen::Quaterniond(Eigen::AngleAxisd(pose.theta, Eigen::Vector3d::UnitZ())));
  o.zeros(36);      // pose covariance
  o.zeros(6 + 36);  // twist and its covariance
  impl_->message(impl_->connection<defs::OdometryDef>(topic), received, o.bytes());
}

void Ros1BagWriter::laserScan(const std::string& topic, const Ros1LaserScan& s, RosTime received) {
  Out o;
  o.header(s.stamp, s.frame);
  const float angle_max = s.angle_min + s.angle_increment * static_cast<float>(s.ranges.size() - 1);
  for (float v : {s.angle_min, angle_max, s.angle_increment, s.time_increment, s.scan_time, s.range_min,
                  s.range_max})
    o.put(v);
  o.put(static_cast<std::uint32_t>(s.ranges.size()));
  for (float r : s.ranges) o.put(r);
  o.put(std::uint32_t{0});  // no intensities
  impl_->message(impl_->connection<defs::LaserScanDef>(topic), received, o.bytes());
}

void Ros1BagWriter::pointCloud(const std::string& topic, const Ros1PointCloud& c, RosTime received) {
  Out o;
  o.header(c.stamp, c.frame);
  o.put(std::uint32_t{1});  // height
  o.put(static_cast<std::uint32_t>(c.points.size()));
  o.put(std::uint32_t{4});  // fields
  const char* names[] = {"x", "y", "z", "time"};
  for (std::uint32_t k = 0; k < 4; ++k) {
    o.str(names[k]);
    o.put(4 * k);              // offset
    o.put(std::uint8_t{7});    // FLOAT32
    o.put(std::uint32_t{1});   // count
  }
  o.put(std::uint8_t{0});  // little-endian
  o.put(std::uint32_t{16});
  o.put(static_cast<std::uint32_t>(16 * c.points.size()));
  o.put(static_cast<std::uint32_t>(16 * c.points.size()));
  for (std::size_t i = 0; i < c.points.size(); ++i) {
    for (float v : {c.points[i].x(), c.points[i].y(), c.points[i].z(), c.time_s[i]}) o.put(v);
  }
  o.put(std::uint8_t{1});  // is_dense
  impl_->message(impl_->connection<defs::PointCloud2Def>(topic), received, o.bytes());
}

void Ros1BagWriter::close() { io::writeFileAtomically(impl_->path, impl_->file()); }

}  // namespace pm::rosbag
