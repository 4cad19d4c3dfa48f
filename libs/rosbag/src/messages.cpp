#include "pm/rosbag/messages.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string_view>

#include "bytes.hpp"
#include "pm/io/number.hpp"

namespace pm::rosbag {
namespace {

// One reader for both serializations. They differ in three things: CDR starts with a
// 4-byte encapsulation header and aligns each primitive to its size (counted from after
// that header, XCDR1); its strings count the terminating NUL; a ROS 1 Header starts with
// a uint32 seq. Big-endian CDR is byte-swapped.
class Reader {
 public:
  Reader(std::string_view bytes, Encoding enc) : c_(bytes), enc_(enc) {
    if (enc_ == Encoding::kCdr) {
      const std::uint8_t b0 = c_.u8("CDR encapsulation"), b1 = c_.u8("CDR encapsulation");
      c_.skip(2, "CDR options");
      if (b0 != 0 || b1 > 1) {
        throw detail::ByteError{0, "CDR encapsulation " + std::to_string(b0) + "," +
                                       std::to_string(b1) + " (expected plain CDR, 0,0 or 0,1)"};
      }
      swap_ = b1 == 0;  // 0,0 = big-endian, 0,1 = little-endian
      origin_ = 4;
    }
  }

  template <typename T>
  T get(const char* what) {
    align(sizeof(T));
    T v = c_.get<T>(what);
    if (swap_) {
      unsigned char b[sizeof(T)];
      std::memcpy(b, &v, sizeof(T));
      for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
      std::memcpy(&v, b, sizeof(T));
    }
    return v;
  }
  double f64(const char* w) { return get<double>(w); }
  float f32(const char* w) { return get<float>(w); }

  std::string string(const char* what) {
    const std::uint32_t n = get<std::uint32_t>(what);
    std::string_view s = c_.take(n, what);
    if (enc_ == Encoding::kCdr) {
      if (n == 0 || s.back() != '\0') {
        throw detail::ByteError{c_.offset() - n, std::string(what) + ": CDR string without its NUL"};
      }
      s.remove_suffix(1);
    }
    return std::string(s);
  }

  // Sequence length, checked against the bytes left (each element takes >= elem bytes).
  std::uint32_t count(std::size_t elem, const char* what) {
    const std::size_t at = c_.offset();
    const std::uint32_t n = get<std::uint32_t>(what);
    if (static_cast<std::uint64_t>(n) * elem > c_.left()) {
      throw detail::ByteError{at, std::string(what) + ": " + std::to_string(n) +
                                      " elements do not fit in the " + std::to_string(c_.left()) +
                                      " bytes left (truncated?)"};
    }
    return n;
  }

  std::vector<float> floats(const char* what) {
    const std::uint32_t n = count(4, what);
    std::vector<float> v(n);
    for (float& x : v) x = f32(what);
    return v;
  }

  Header header() {
    Header h;
    if (enc_ == Encoding::kRos1) get<std::uint32_t>("header seq");
    h.stamp_sec = get<std::int32_t>("header stamp sec");
    h.stamp_nanosec = get<std::uint32_t>("header stamp nanosec");
    h.frame_id = string("header frame_id");
    return h;
  }

  Eigen::Vector3d vector3(const char* w) {
    const double x = f64(w), y = f64(w), z = f64(w);
    return {x, y, z};
  }
  Eigen::Quaterniond quaternion(const char* w) {
    const double x = f64(w), y = f64(w), z = f64(w), qw = f64(w);
    return Eigen::Quaterniond(qw, x, y, z);
  }
  // A pose or transform: translation then rotation, both in doubles.
  Eigen::Isometry3d pose(const char* w) {
    const Eigen::Vector3d t = vector3(w);
    const Eigen::Quaterniond q = quaternion(w);
    const double n = q.norm();
    if (!(n > 0.5 && n < 2.0)) {
      throw detail::ByteError{c_.offset() - 32, std::string(w) + ": quaternion of norm " +
                                                    std::to_string(n) + " is not a rotation"};
    }
    Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
    p.linear() = q.normalized().toRotationMatrix();
    p.translation() = t;
    return p;
  }
  std::string bytes(const char* what) {
    const std::uint32_t n = count(1, what);
    return std::string(c_.take(n, what));
  }
  void skipDoubles(std::size_t n, const char* w) {
    for (std::size_t i = 0; i < n; ++i) f64(w);
  }
  void done(const char* type) {
    // CDR may pad to 4 or 8 bytes at the end; ROS 1 ends exactly.
    if (enc_ == Encoding::kRos1 ? !c_.atEnd() : c_.left() >= 8) {
      throw detail::ByteError{c_.offset(), std::to_string(c_.left()) + " bytes left after the " +
                                               type + " (not a " + type + "?)"};
    }
  }

 private:
  void align(std::size_t n) {
    if (enc_ != Encoding::kCdr) return;
    const std::size_t rel = c_.pos() - origin_;
    const std::size_t pad = (n - rel % n) % n;
    c_.skip(pad, "CDR alignment");
  }

  detail::ByteCursor c_;
  Encoding enc_;
  bool swap_ = false;
  std::size_t origin_ = 0;
};

template <typename Fn>
auto decode(std::string_view bytes, Encoding enc, Fn&& fn) {
  try {
    Reader r(bytes, enc);
    return fn(r);
  } catch (const detail::ByteError& e) {
    throw DecodeError(e.offset, e.what);
  }
}

// A field's value as a double, for the datatypes PointCloud2 has (little-endian data).
double fieldValue(const char* p, std::uint8_t type) {
  const auto as = [p](auto v) {
    std::memcpy(&v, p, sizeof v);
    return static_cast<double>(v);
  };
  switch (type) {
    case 1: return as(std::int8_t{});
    case 2: return as(std::uint8_t{});
    case 3: return as(std::int16_t{});
    case 4: return as(std::uint16_t{});
    case 5: return as(std::int32_t{});
    case 6: return as(std::uint32_t{});
    case 7: return as(float{});
    case 8: return as(double{});
  }
  return NAN;
}

std::size_t fieldSize(std::uint8_t type) {
  static const std::size_t sizes[] = {0, 1, 1, 2, 2, 4, 4, 4, 8};
  return type <= 8 ? sizes[type] : 0;
}

const PointFieldMsg* findField(const std::vector<PointFieldMsg>& fields, const std::string& name) {
  for (const PointFieldMsg& f : fields) {
    if (f.name == name) return &f;
  }
  return nullptr;
}

// The per-point time field and how it becomes seconds after the stamp.
struct TimeField {
  const PointFieldMsg* field = nullptr;
  double scale = 1.0;     // to seconds
  bool absolute = false;  // seconds since the epoch, not after the stamp
};
TimeField timeField(const std::vector<PointFieldMsg>& fields) {
  if (const PointFieldMsg* f = findField(fields, "time")) return {f, 1.0, false};
  if (const PointFieldMsg* f = findField(fields, "t"))
    return {f, f->datatype >= 7 ? 1.0 : 1e-9, false};
  if (const PointFieldMsg* f = findField(fields, "timestamp")) return {f, 1.0, true};
  return {};
}

}  // namespace

double toSeconds(std::int64_t sec, std::uint32_t nanosec) {
  char buf[48];
  if (sec < 0) return static_cast<double>(sec) + nanosec / 1e9;  // no decimal text for these
  const int n = std::snprintf(buf, sizeof buf, "%lld.%09u", static_cast<long long>(sec), nanosec);
  double t = 0.0;
  io::parseFinite(std::string_view(buf, static_cast<std::size_t>(n)), t);  // our own text
  return t;
}

double Header::stampSeconds() const { return toSeconds(stamp_sec, stamp_nanosec); }

double yawOf(const Eigen::Quaterniond& q) {
  return std::atan2(2.0 * (q.w() * q.z() + q.x() * q.y()),
                    1.0 - 2.0 * (q.y() * q.y() + q.z() * q.z()));
}

LaserScanMsg decodeLaserScan(std::string_view bytes, Encoding enc) {
  return decode(bytes, enc, [](Reader& r) {
    LaserScanMsg m;
    m.header = r.header();
    m.angle_min = r.f32("angle_min");
    m.angle_max = r.f32("angle_max");
    m.angle_increment = r.f32("angle_increment");
    m.time_increment = r.f32("time_increment");
    m.scan_time = r.f32("scan_time");
    m.range_min = r.f32("range_min");
    m.range_max = r.f32("range_max");
    m.ranges = r.floats("ranges");
    m.intensities = r.floats("intensities");
    r.done("LaserScan");
    return m;
  });
}

OdometryMsg decodeOdometry(std::string_view bytes, Encoding enc) {
  return decode(bytes, enc, [](Reader& r) {
    OdometryMsg m;
    m.header = r.header();
    m.child_frame_id = r.string("child_frame_id");
    m.pose = r.pose("pose.pose");
    r.skipDoubles(36, "pose.covariance");
    r.skipDoubles(6 + 36, "twist");
    r.done("Odometry");
    return m;
  });
}

ImuMsg decodeImu(std::string_view bytes, Encoding enc) {
  return decode(bytes, enc, [](Reader& r) {
    ImuMsg m;
    m.header = r.header();
    m.orientation = r.quaternion("orientation");
    m.orientation_covariance0 = r.f64("orientation_covariance");
    r.skipDoubles(8, "orientation_covariance");
    r.skipDoubles(3 + 9 + 3 + 9, "angular_velocity, linear_acceleration");
    r.done("Imu");
    return m;
  });
}

std::vector<TransformMsg> decodeTfMessage(std::string_view bytes, Encoding enc) {
  return decode(bytes, enc, [](Reader& r) {
    // a TransformStamped takes at least 4+4+4 (header) + 4 (child) + 56 bytes
    const std::uint32_t n = r.count(72, "transforms");
    std::vector<TransformMsg> v(n);
    for (TransformMsg& t : v) {
      t.header = r.header();
      t.child_frame_id = r.string("child_frame_id");
      t.transform = r.pose("transform");
    }
    r.done("TFMessage");
    return v;
  });
}


PointCloud2Msg decodePointCloud2(std::string_view bytes, Encoding enc) {
  return decode(bytes, enc, [](Reader& r) {
    PointCloud2Msg m;
    m.header = r.header();
    m.height = r.get<std::uint32_t>("height");
    m.width = r.get<std::uint32_t>("width");
    const std::uint32_t n = r.count(13, "fields");  // a PointField takes >= 4+1+4+1+4 bytes
    m.fields.resize(n);
    for (PointFieldMsg& f : m.fields) {
      f.name = r.string("field name");
      f.offset = r.get<std::uint32_t>("field offset");
      f.datatype = r.get<std::uint8_t>("field datatype");
      f.count = r.get<std::uint32_t>("field count");
    }
    m.is_bigendian = r.get<std::uint8_t>("is_bigendian") != 0;
    m.point_step = r.get<std::uint32_t>("point_step");
    m.row_step = r.get<std::uint32_t>("row_step");
    m.data = r.bytes("data");
    r.get<std::uint8_t>("is_dense");
    r.done("PointCloud2");
    return m;
  });
}

sensors::PointSweep pointCloud2ToSweep(const PointCloud2Msg& m) {
  PointCloud2View v;
  v.stamp_s = m.header.stampSeconds();
  v.height = m.height;
  v.width = m.width;
  v.point_step = m.point_step;
  v.is_bigendian = m.is_bigendian;
  v.fields = m.fields;
  v.data = m.data;
  return pointCloud2ToSweep(v);
}

sensors::PointSweep pointCloud2ToSweep(const PointCloud2View& m) {
  const PointFieldMsg* f[3] = {findField(m.fields, "x"), findField(m.fields, "y"),
                               findField(m.fields, "z")};
  const TimeField tf = timeField(m.fields);
  const std::uint64_t n = std::uint64_t{m.width} * m.height;
  if (!f[0] || !f[1] || !f[2]) throw DecodeError(0, "PointCloud2 without x, y, z fields");
  if (m.is_bigendian) throw DecodeError(0, "big-endian PointCloud2 data is not supported");
  if (n * m.point_step > m.data.size()) {
    throw DecodeError(0, "PointCloud2 data of " + std::to_string(m.data.size()) + " bytes, expected " +
                             std::to_string(n) + " points of " + std::to_string(m.point_step));
  }
  for (const PointFieldMsg* p : {f[0], f[1], f[2], tf.field}) {
    if (p && (fieldSize(p->datatype) == 0 || p->offset + fieldSize(p->datatype) > m.point_step))
      throw DecodeError(0, "PointCloud2 field '" + p->name + "' lies outside the point");
  }
  sensors::PointSweep s;
  s.t = m.stamp_s;
  s.points.resize(3, static_cast<Eigen::Index>(n));
  Eigen::Index k = 0;
  for (std::uint64_t i = 0; i < n; ++i) {
    const char* p = m.data.data() + i * m.point_step;
    const double x = fieldValue(p + f[0]->offset, f[0]->datatype);
    const double y = fieldValue(p + f[1]->offset, f[1]->datatype);
    const double z = fieldValue(p + f[2]->offset, f[2]->datatype);
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) continue;  // no return
    s.points.col(k++) << static_cast<float>(x), static_cast<float>(y), static_cast<float>(z);
    if (!tf.field) continue;
    const double v = fieldValue(p + tf.field->offset, tf.field->datatype) * tf.scale;
    s.dt_s.push_back(static_cast<float>(tf.absolute ? v - s.t : v));
  }
  s.points.conservativeResize(3, k);
  return s;
}

}  // namespace pm::rosbag
