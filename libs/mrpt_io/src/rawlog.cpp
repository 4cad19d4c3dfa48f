#include "pm/mrpt_io/rawlog.hpp"

#include <mrpt/io/CStream.h>
#include <mrpt/maps/registerAllClasses.h>
#include <mrpt/obs/CActionCollection.h>
#include <mrpt/obs/CActionRobotMovement2D.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/obs/CObservationComment.h>
#include <mrpt/obs/CObservationIMU.h>
#include <mrpt/obs/CObservationImage.h>
#include <mrpt/obs/CObservationOdometry.h>
#include <mrpt/obs/CObservationPointCloud.h>
#include <mrpt/obs/CObservationVelodyneScan.h>
#include <mrpt/obs/CSensoryFrame.h>
#include <mrpt/obs/registerAllClasses.h>
#include <mrpt/poses/CPose2D.h>
#include <mrpt/serialization/CArchive.h>
#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <deque>
#include <filesystem>
#include <optional>

#include "pm/io/error.hpp"
#include "pm/mrpt_io/mrpt_convert.hpp"
#include "pm/mrpt_io/mrpt_error.hpp"

namespace pm::mrpt_io {
namespace {

using mrpt::obs::CActionCollection;
using mrpt::obs::CActionRobotMovement2D;
using mrpt::obs::CObservation;
using mrpt::obs::CObservation2DRangeScan;
using mrpt::obs::CObservationIMU;
using mrpt::obs::CObservationOdometry;
using mrpt::obs::CSensoryFrame;
using mrpt::serialization::CSerializable;
using replay::ReplayEvent;

// Rawlogs may hold any MRPT class (point clouds live in mrpt-maps); an unregistered class
// cannot be skipped because its size is unknown, so register everything readable.
void registerMrptClasses() {
  static const bool done = [] {
    mrpt::obs::registerAllClasses_mrpt_obs();
    mrpt::maps::registerAllClasses_mrpt_maps();
    return true;
  }();
  (void)done;
}

// The rawlog (plain or gzip) read once, through zlib, as an MRPT stream. Unlike
// CFileGZInputStream it remembers how the data ended: zlib reports a gzip stream cut
// short as a plain end of data, which is indistinguishable from a clean end when the cut
// falls between two objects, so cutShort() asks zlib once the end is reached.
class GzReadStream : public mrpt::io::CStream {
 public:
  explicit GzReadStream(const std::string& path) : f_(gzopen(path.c_str(), "rb")) {}
  ~GzReadStream() override {
    if (f_) gzclose(f_);
  }
  GzReadStream(const GzReadStream&) = delete;
  GzReadStream& operator=(const GzReadStream&) = delete;

  bool isOpen() const { return f_ != nullptr; }
  size_t Read(void* buffer, size_t count) override {
    const int n = gzread(f_, buffer, static_cast<unsigned>(count));
    if (n < static_cast<int>(count)) ended_ = true;
    return n > 0 ? static_cast<size_t>(n) : 0;
  }
  size_t Write(const void*, size_t) override { return 0; }
  uint64_t Seek(int64_t, mrpt::io::CStream::TSeekOrigin) override { return getPosition(); }
  uint64_t getTotalBytesCount() const override { return 0; }
  uint64_t getPosition() const override { return static_cast<uint64_t>(gztell(f_)); }
  // After the end was reached: true when the data ended inside the gzip stream.
  bool cutShort() const {
    if (!ended_) return false;
    int err = Z_OK;
    gzerror(f_, &err);
    return err != Z_OK;
  }

 private:
  gzFile f_;
  bool ended_ = false;
};

// What a file that is no rawlog holds, from its first (uncompressed) bytes, so the
// message says what it is instead of echoing them. Empty when they look like an MRPT
// object: a byte 0x80 + the length of the class name that follows ("\x91CActionCollection",
// "\xa2mrpt::obs::CObservation2DRangeScan").
std::string notMrptObject(const std::string& path) {
  std::string head(64, '\0');
  gzFile f = gzopen(path.c_str(), "rb");
  const int n = f ? gzread(f, head.data(), static_cast<unsigned>(head.size())) : 0;
  if (f) gzclose(f);
  head.resize(n > 0 ? static_cast<std::size_t>(n) : 0);
  const auto u = [&](std::size_t i) { return static_cast<unsigned char>(head[i]); };
  if (head.rfind("\x89PNG", 0) == 0) return "it holds a PNG image";
  if (head.size() >= 3 && u(0) == 0xff && u(1) == 0xd8 && u(2) == 0xff)
    return "it holds a JPEG image";
  const std::size_t name = head.empty() ? 0 : u(0) & 0x7f;
  const bool object =
      !head.empty() && (u(0) & 0x80) && name > 0 && name < head.size() &&
      std::all_of(head.begin() + 1, head.begin() + 1 + static_cast<long>(name), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == ':';
      });
  if (object) return "";
  const bool text = std::all_of(head.begin(), head.end(), [](char c) {
    return std::isprint(static_cast<unsigned char>(c)) ||
           std::isspace(static_cast<unsigned char>(c));
  });
  return text ? "it holds text" : "its first bytes are no MRPT serialized object";
}

// The serialized objects of a rawlog, one at a time. A cut or corrupt entry ends the
// stream with error() saying where; one before any entry was read is an InputError
// (there is nothing to keep), as is a file without a single object.
class ObjectStream {
 public:
  explicit ObjectStream(const std::string& path)
      : path_(path), in_(path), archive_(mrpt::serialization::archiveFrom(in_)) {
    if (!in_.isOpen()) throw io::InputError(path, "", "cannot open rawlog for reading");
  }
  ObjectStream(const ObjectStream&) = delete;
  ObjectStream& operator=(const ObjectStream&) = delete;

  // The next entry (null when MRPT stored a null object), false at the end or an error.
  bool next(CSerializable::Ptr& obj) {
    if (ended_) return false;
    const std::uint64_t start = in_.getPosition();
    try {
      archive_ >> obj;
    } catch (const mrpt::serialization::CExceptionEOF& e) {
      // CArchive reports truncation inside an object as EOF too; only an EOF before the
      // first byte of an object is the file's clean end.
      if (in_.getPosition() != start) {
        fail(start, describeMrptError(e.what()));
      } else if (in_.cutShort()) {
        fail(start, "the gzip stream ends early (file cut short)");
      } else if (entries_ == 0) {
        throw io::InputError(path_, "", "empty rawlog (it holds no MRPT object)");
      }
      return end();
    } catch (const std::exception& e) {
      fail(start, describeMrptError(e.what()));
      return end();
    }
    index_ = entries_++;
    return true;
  }
  std::size_t index() const { return index_; }  // of the entry next() returned last
  std::size_t entries() const { return entries_; }
  const std::string& error() const { return error_; }

 private:
  bool end() {
    ended_ = true;
    return false;
  }
  void fail(std::uint64_t byte, const std::string& what) {
    if (entries_ == 0) {
      const std::string kind = notMrptObject(path_);
      if (!kind.empty()) throw io::InputError(path_, "", "not an MRPT rawlog: " + kind);
      throw io::InputError(path_, "entry 0",
                           "the rawlog breaks off inside its first entry (cut short or "
                           "corrupt): " +
                               what);
    }
    const std::string place = "entry " + std::to_string(entries_) + " (byte " +
                              std::to_string(byte) + " of the uncompressed stream)";
    error_ = io::InputError(path_, place,
                            "truncated or corrupt rawlog, " + std::to_string(entries_) +
                                " entries read before it: " + what)
                 .what();
  }

  std::string path_;
  GzReadStream in_;
  mrpt::serialization::CArchiveStreamBase<GzReadStream> archive_;
  std::size_t entries_ = 0, index_ = 0;
  bool ended_ = false;
  std::string error_;
};

enum class OdometrySource { kNone, kAction, kObservation };

// An event as the converter makes it, with what the choice of sensors needs: the label
// of its sensor and, for odometry, which kind it is.
struct Tagged {
  ReplayEvent event;
  OdometrySource source = OdometrySource::kNone;
  std::string label;
};

// An odometry increment read from an action collection; in the action/sensory-frame
// layout it may take its timestamp from the sensory frame that follows.
struct PendingAction {
  mrpt::poses::CPose2D increment;
  std::optional<double> t;
  std::size_t index = 0;
};

std::string entry(std::size_t index) { return "entry " + std::to_string(index); }

// An embedded image's pixels as 8-bit BGR (grey images are expanded).
void embeddedImage(const mrpt::img::CImage& img, sensors::CameraImage& out) {
  out.width = int(img.getWidth());
  out.height = int(img.getHeight());
  out.bgr.resize(std::size_t(out.width) * out.height * 3);
  const bool colour = img.isColor();
  for (int y = 0; y < out.height; ++y) {
    for (int x = 0; x < out.width; ++x) {
      std::uint8_t* o = &out.bgr[(std::size_t(y) * out.width + x) * 3];
      const auto* px = img.ptr<std::uint8_t>(x, y, 0);  // MRPT keeps OpenCV's BGR order
      o[0] = px[0];
      o[1] = colour ? px[1] : px[0];
      o[2] = colour ? px[2] : px[0];
    }
  }
}

// MRPT objects -> events, in log order, appended to `out`.
class Converter {
 public:
  Converter(const std::string& path, std::deque<Tagged>& out) : path_(path), out_(out) {}

  void onObject(const CSerializable::Ptr& obj, std::size_t index) {
    if (!obj) return;
    if (auto acts = std::dynamic_pointer_cast<CActionCollection>(obj)) {
      onActions(*acts, index);
    } else if (auto sf = std::dynamic_pointer_cast<CSensoryFrame>(obj)) {
      onSensoryFrame(*sf, index);
    } else if (auto obs = std::dynamic_pointer_cast<CObservation>(obj)) {
      onObservation(*obs, index);
    }
  }
  // An increment whose sensory frame never came is kept only if it carries its own time.
  void finish() { flushPending(std::nullopt); }
  bool actionSfLayout() const { return action_sf_layout_; }

 private:
  void onActions(CActionCollection& acts, std::size_t index) {
    action_sf_layout_ = true;
    flushPending(std::nullopt);
    auto move = acts.getMovementEstimationByType(CActionRobotMovement2D::emOdometry);
    if (!move) move = acts.getBestMovementEstimation();
    if (!move) return;
    PendingAction p;
    p.increment = move->poseChange ? move->poseChange->getMeanVal()
                                   : move->rawOdometryIncrementReading;
    if (move->timestamp != INVALID_TIMESTAMP) p.t = mrpt::Clock::toDouble(move->timestamp);
    p.index = index;
    pending_ = p;
  }

  void onSensoryFrame(const CSensoryFrame& sf, std::size_t index) {
    action_sf_layout_ = true;
    std::optional<double> t;
    for (const auto& obs : sf) {
      if (obs && obs->timestamp != INVALID_TIMESTAMP) {
        t = mrpt::Clock::toDouble(obs->timestamp);
        break;
      }
    }
    flushPending(t);
    for (const auto& obs : sf) {
      if (obs) onObservation(*obs, index);
    }
  }

  void onObservation(const CObservation& obs, std::size_t index) {
    if (const auto* scan = dynamic_cast<const CObservation2DRangeScan*>(&obs)) {
      sensors::LaserScan s = toLaserScan(*scan);
      const double t = s.t;
      push(ReplayEvent::scanAt(t, t, std::move(s), entry(index)), scan->sensorLabel);
    } else if (const auto* odo = dynamic_cast<const CObservationOdometry*>(&obs)) {
      pushOdometry(mrpt::Clock::toDouble(odo->timestamp), odo->odometry, index,
                   OdometrySource::kObservation);
    } else if (const auto* cam = dynamic_cast<const mrpt::obs::CObservationImage*>(&obs)) {
      onImage(*cam, index);
    } else if (const auto* pc = dynamic_cast<const mrpt::obs::CObservationPointCloud*>(&obs)) {
      pushSweep(toPointSweep(*pc), index);
    } else if (const auto* vel = dynamic_cast<const mrpt::obs::CObservationVelodyneScan*>(&obs)) {
      pushSweep(toPointSweep(*vel), index);
    } else if (const auto* c = dynamic_cast<const mrpt::obs::CObservationComment*>(&obs)) {
      // pm-robot's session rawlog: an accepted runtime command, the body of its command
      // datagram (MRPT does not store a comment's sensor label; other comments are notes).
      if (c->text.rfind("PMCMD1 ", 0) != 0) return;
      const double t = mrpt::Clock::toDouble(c->timestamp);
      push(ReplayEvent::commandAt(t, c->text, entry(index)), "COMMAND");
    } else if (const auto* imu = dynamic_cast<const CObservationIMU*>(&obs)) {
      if (!imu->has(mrpt::obs::IMU_YAW) || !std::isfinite(imu->get(mrpt::obs::IMU_YAW))) return;
      const double t = mrpt::Clock::toDouble(imu->timestamp);
      push(ReplayEvent::compassAt(t, t, wrapAngle(imu->get(mrpt::obs::IMU_YAW)), entry(index)),
           imu->sensorLabel);
    }
  }

  void pushSweep(sensors::PointSweep sw, std::size_t index) {
    const double t = sw.t;
    std::string label = sw.label;
    push(ReplayEvent::pointsAt(t, t, std::move(sw), entry(index)), label);
  }

  void onImage(const mrpt::obs::CObservationImage& cam, std::size_t index) {
    sensors::CameraImage image;
    image.t = mrpt::Clock::toDouble(cam.timestamp);
    image.label = cam.sensorLabel;
    if (cam.image.isExternallyStored()) {
      const std::string f = cam.image.getExternalStorageFile();
      image.file = (!f.empty() && f[0] == '/') ? f : imagesDir() + "/" + f;
    } else {
      embeddedImage(cam.image, image);
    }
    const double t = image.t;
    push(ReplayEvent::imageAt(t, std::move(image), entry(index)), cam.sensorLabel);
  }

  // MRPT's folder of external images: "<rawlog name without extension>_Images".
  std::string imagesDir() const {
    const std::filesystem::path p(path_);
    std::string stem = p.filename().string();
    for (const std::string e : {".gz", ".rawlog"}) {
      if (stem.size() > e.size() && stem.compare(stem.size() - e.size(), e.size(), e) == 0) {
        stem.resize(stem.size() - e.size());
      }
    }
    return (p.parent_path() / (stem + "_Images")).string();
  }

  void flushPending(std::optional<double> sf_time) {
    if (!pending_) return;
    // The motion happened even when it cannot be placed in time: accumulate it anyway.
    odometry_ = odometry_ + pending_->increment;
    const std::optional<double> t = pending_->t ? pending_->t : sf_time;
    if (t) pushOdometry(*t, odometry_, pending_->index, OdometrySource::kAction);
    pending_.reset();
  }

  void pushOdometry(double t, const mrpt::poses::CPose2D& pose, std::size_t index,
                    OdometrySource source) {
    const Pose2D p{pose.x(), pose.y(), wrapAngle(pose.phi())};
    out_.push_back({ReplayEvent::odometryAt(t, t, p, entry(index)), source, ""});
  }

  void push(ReplayEvent e, const std::string& label) {
    out_.push_back({std::move(e), OdometrySource::kNone, label});
  }

  const std::string& path_;
  std::deque<Tagged>& out_;
  std::optional<PendingAction> pending_;
  mrpt::poses::CPose2D odometry_;  // cumulative pose from the increments, from (0, 0, 0)
  bool action_sf_layout_ = false;
};

// One entry through the converter; false at the end of the log (pending odometry flushed).
bool pump(ObjectStream& objects, Converter& conv) {
  CSerializable::Ptr obj;
  if (!objects.next(obj)) {
    conv.finish();
    return false;
  }
  conv.onObject(obj, objects.index());
  return true;
}

void addLabel(std::vector<std::string>& labels, const std::string& l) {
  if (std::find(labels.begin(), labels.end(), l) == labels.end()) labels.push_back(l);
}

void note(RawlogSurvey& s, const Tagged& t) {
  switch (t.event.type) {
    case ReplayEvent::Type::kOdometry:
      (t.source == OdometrySource::kAction ? s.action_odometry : s.observation_odometry) = true;
      break;
    case ReplayEvent::Type::kScan:
      addLabel(s.laser_labels, t.label);
      break;
    case ReplayEvent::Type::kCompass:
      addLabel(s.compass_labels, t.label);
      break;
    case ReplayEvent::Type::kImage:
      addLabel(s.image_labels, t.label);
      break;
    case ReplayEvent::Type::kPoints:
      addLabel(s.lidar_labels, t.label);
      break;
    case ReplayEvent::Type::kCommand:
      break;
  }
}

// The pass over the whole log that keeps no event.
RawlogSurvey surveyRawlog(const std::string& path) {
  io::requireFile(path);
  registerMrptClasses();
  ObjectStream objects(path);
  std::deque<Tagged> made;
  Converter conv(path, made);
  RawlogSurvey s;
  for (bool more = true; more;) {
    more = pump(objects, conv);
    for (const Tagged& t : made) note(s, t);
    made.clear();
  }
  s.entries = objects.entries();
  s.error = objects.error();
  s.action_sf_layout = conv.actionSfLayout();
  return s;
}

// "'A', 'B'"; an unlabelled sensor (the MRPT demo's laser) is named as such.
std::string quotedList(const std::vector<std::string>& labels) {
  if (labels.empty()) return "none";
  std::string s;
  for (const auto& l : labels) {
    s += (s.empty() ? "" : ", ") + (l.empty() ? std::string("one without a label") : "'" + l + "'");
  }
  return s;
}

// What a sensor kind is called in the messages, and where the user chooses one.
struct SensorKind {
  const char* one;
  const char* several;
  const char* option;
};

// A label chosen (or not) among the ones the log has: InputError when several exist and
// none is chosen, or the chosen one is not there.
void checkChoice(const std::string& path, const std::vector<std::string>& labels,
                 const std::string& chosen, const SensorKind& kind) {
  if (chosen.empty() && labels.size() > 1) {
    throw io::InputError(path, "",
                         std::string("several ") + kind.several + " in the log, choose one of " +
                             quotedList(labels) + kind.option);
  }
  if (!chosen.empty() && std::find(labels.begin(), labels.end(), chosen) == labels.end()) {
    throw io::InputError(path, "",
                         std::string("no ") + kind.one + " labelled '" + chosen +
                             "'; the log has " + quotedList(labels));
  }
}

// Which events of the log are handed out: the choices of RawlogReadOptions, checked
// against the survey.
class Selection {
 public:
  Selection(const RawlogSurvey& s, const RawlogReadOptions& opts, const std::string& path)
      : opts_(opts) {
    // Increments and absolute odometry observations live in different frames; mixing
    // them would fake jumps, so actions win when both are present.
    drop_ = s.action_odometry ? OdometrySource::kObservation : OdometrySource::kAction;
    checkChoice(path, s.laser_labels, opts.sensor_label,
                {"2D laser", "2D lasers", " (sensor_label / --sensor)"});
    if (opts.read_compass) {
      checkChoice(path, s.compass_labels, opts.compass_label,
                  {"compass (IMU with a yaw)", "compasses (IMUs with a yaw)", ""});
    }
    checkChoice(path, s.lidar_labels, opts.lidar_label,
                {"3D lidar", "3D lidars", " (lidar_label in [log])"});
    if (opts.read_images) {
      checkChoice(path, s.image_labels, opts.image_label,
                  {"camera", "cameras", " (camera_label in [log])"});
    }
  }
  bool keep(const Tagged& t) const {
    const auto chosen = [&](const std::string& label) { return label.empty() || t.label == label; };
    switch (t.event.type) {
      case ReplayEvent::Type::kOdometry:
        return t.source != drop_;
      case ReplayEvent::Type::kCompass:
        return opts_.read_compass && chosen(opts_.compass_label);
      case ReplayEvent::Type::kImage:
        return opts_.read_images && chosen(opts_.image_label);
      case ReplayEvent::Type::kScan:
        return chosen(opts_.sensor_label);
      case ReplayEvent::Type::kPoints:
        return chosen(opts_.lidar_label);
      case ReplayEvent::Type::kCommand:
        return true;
    }
    return false;
  }

 private:
  RawlogReadOptions opts_;
  OdometrySource drop_ = OdometrySource::kNone;
};

}  // namespace

struct RawlogSource::Impl {
  RawlogSurvey survey;
  Selection selection;
  ObjectStream objects;
  std::deque<Tagged> made;
  Converter conv;
  bool more = true;
  replay::SweepOdometry recent;  // for the 3D lidar's deskew
  Impl(const std::string& path, const RawlogReadOptions& opts)
      : survey(surveyRawlog(path)),
        selection(survey, opts, path),
        objects(path),
        conv(path, made) {}
};

RawlogSource::RawlogSource(const std::string& path, const RawlogReadOptions& opts)
    : impl_(std::make_unique<Impl>(path, opts)) {
  const RawlogSurvey& s = impl_->survey;
  info_.file = path;
  info_.format = "MRPT rawlog";
  info_.has_odometry = s.action_odometry || s.observation_odometry;
  info_.has_compass = opts.read_compass && !s.compass_labels.empty();
  info_.error = s.error;
}

RawlogSource::~RawlogSource() = default;

std::optional<ReplayEvent> RawlogSource::next() {
  Impl& m = *impl_;
  for (;;) {
    while (m.made.empty() && m.more) m.more = pump(m.objects, m.conv);
    if (m.made.empty()) return std::nullopt;
    Tagged t = std::move(m.made.front());
    m.made.pop_front();
    if (!m.selection.keep(t)) continue;
    m.recent.pass(t.event);
    return std::move(t.event);
  }
}

const RawlogSurvey& RawlogSource::survey() const { return impl_->survey; }

RawlogContents readRawlog(const std::string& path, const RawlogReadOptions& opts) {
  RawlogSource source(path, opts);
  RawlogContents out;
  while (std::optional<ReplayEvent> e = source.next()) out.events.push_back(std::move(*e));
  const RawlogSurvey& s = source.survey();
  out.laser_labels = s.laser_labels;
  out.compass_labels = s.compass_labels;
  out.image_labels = s.image_labels;
  out.lidar_labels = s.lidar_labels;
  out.entries = s.entries;
  out.error = s.error;
  out.has_odometry = source.info().has_odometry;
  out.action_sf_layout = s.action_sf_layout;
  return out;
}

}  // namespace pm::mrpt_io
