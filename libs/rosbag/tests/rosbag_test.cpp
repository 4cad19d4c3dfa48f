// pm::rosbag on bags written by the Python rosbags package (scripts/make-test-bags.py):
// the known values below are the ones that script writes, so a reader or decoder that
// misreads a field fails here. Bad inputs: no laser topic, a topic of another type, a tf
// tree without the laser's link, truncated bags, and every cut and byte flip of a small bag.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>

#include "pm/io/error.hpp"
#include "pm/rosbag/bag.hpp"
#include "pm/rosbag/messages.hpp"
#include "pm/rosbag/rosbag.hpp"
#include "pm_test_util.hpp"

namespace pm::rosbag {
namespace {

namespace fs = std::filesystem;
using test::thrownMessage;

const std::string kUnit = std::string(PM_TEST_BAGS) + "/unit/";
const std::string kRadish = std::string(PM_TEST_BAGS) + "/radish/";

// ROS 2 bags are folders (name), ROS 1 bags files (name.bag).
std::string bagPath(const std::string& name, const std::string& kind) {
  return kUnit + name + "-" + kind + (kind.rfind("ros1", 0) == 0 ? ".bag" : "");
}

const std::vector<std::string> kKinds = {"db3",  "mcap",     "mcap-zstd", "mcap-lz4",
                                         "ros1", "ros1-bz2", "ros1-lz4"};

std::string paramName(const ::testing::TestParamInfo<std::string>& p) {
  std::string n = p.param;
  for (char& ch : n) ch = ch == '-' ? '_' : ch;
  return n;
}

double yaw(const Eigen::Isometry3d& T) { return std::atan2(T.linear()(1, 0), T.linear()(0, 0)); }

class KnownBag : public ::testing::TestWithParam<std::string> {};

TEST_P(KnownBag, TopicsAndCountsAreListed) {
  const BagListing listing = listTopics(bagPath("known", GetParam()));
  EXPECT_TRUE(listing.error.empty()) << listing.error;
  const std::vector<BagTopic>& topics = listing.topics;
  ASSERT_EQ(topics.size(), 5u);
  const std::vector<std::pair<std::string, std::string>> expected = {
      {"/tf_static", "tf2_msgs/msg/TFMessage"}, {"/tf", "tf2_msgs/msg/TFMessage"},
      {"/odom", "nav_msgs/msg/Odometry"},       {"/imu", "sensor_msgs/msg/Imu"},
      {"/scan", "sensor_msgs/msg/LaserScan"}};
  for (std::size_t i = 0; i < topics.size(); ++i) {
    EXPECT_EQ(topics[i].name, expected[i].first);
    EXPECT_EQ(topics[i].type, expected[i].second);
    EXPECT_EQ(topics[i].count, i == 0 ? 1u : 3u) << topics[i].name;
  }
  const std::string table = describeTopics(topics);
  const std::size_t at = table.find("  /scan ");
  ASSERT_NE(at, std::string::npos) << table;
  const std::string line = table.substr(at, table.find('\n', at) - at);
  EXPECT_NE(line.find(" sensor_msgs/msg/LaserScan "), std::string::npos) << line;
  EXPECT_EQ(line.substr(line.size() - 2), " 3") << line;
}

TEST_P(KnownBag, FormatIsRecognisedByContent) {
  const std::string path = bagPath("known", GetParam());
  const BagFormat f = detectBagFormat(path);
  EXPECT_EQ(f, GetParam().rfind("ros1", 0) == 0 ? BagFormat::kRos1 : BagFormat::kRos2Folder);
  if (f == BagFormat::kRos2Folder) {
    // the storage file alone, also under a name that says nothing
    const std::string ext = GetParam() == "db3" ? ".db3" : ".mcap";
    const std::string file = path + "/known-" + GetParam() + ext;
    const std::string renamed = test::makeTempDir("rosbag_name") + "/recording.dat";
    fs::copy_file(file, renamed);
    EXPECT_EQ(detectBagFormat(renamed), GetParam() == "db3" ? BagFormat::kSqlite3 : BagFormat::kMcap);
    EXPECT_EQ(readRosbag(renamed).events.size(), readRosbag(path).events.size());
  }
}

TEST_P(KnownBag, LaserScanDecodesToTheWrittenValues) {
  const std::string path = bagPath("known", GetParam());
  const BagContents bag = readBag(path, {"/scan"});
  ASSERT_EQ(bag.messages.size(), 3u);
  EXPECT_TRUE(bag.error.empty()) << bag.error;
  const Encoding enc = bag.topics[bag.messages[0].topic].encoding;
  EXPECT_EQ(enc, GetParam().rfind("ros1", 0) == 0 ? Encoding::kRos1 : Encoding::kCdr);
  for (std::size_t k = 0; k < 3; ++k) {
    const LaserScanMsg m = decodeLaserScan(bag.messages[k].data, enc);
    EXPECT_EQ(m.header.stamp_sec, 100 + static_cast<int>(k));
    EXPECT_EQ(m.header.stamp_nanosec, 250000000u);
    EXPECT_EQ(m.header.frame_id, "laser");
    EXPECT_EQ(m.angle_min, -1.5f);
    EXPECT_EQ(m.angle_increment, 0.75f);
    EXPECT_EQ(m.angle_max, 1.5f);
    EXPECT_EQ(m.range_min, 0.1f);
    EXPECT_EQ(m.range_max, 30.0f);
    ASSERT_EQ(m.ranges.size(), 5u);
    EXPECT_EQ(m.ranges[0], 1.0f + k);
    EXPECT_EQ(m.ranges[1], 2.5f);
    EXPECT_TRUE(std::isnan(m.ranges[2]));
    EXPECT_EQ(m.ranges[4], 4.25f);
    EXPECT_EQ(m.intensities, (std::vector<float>{10, 20, 30, 40, 50}));
    EXPECT_EQ(bag.messages[k].log_time_ns, (100 + static_cast<std::int64_t>(k)) * 1000000000 +
                                               250000000 + 3000);
  }
}

TEST_P(KnownBag, EventsCarryOdometryScansAndTheMountingFromTf) {
  const RosbagContents c = readRosbag(bagPath("known", GetParam()));
  EXPECT_TRUE(c.error.empty()) << c.error;
  EXPECT_EQ(c.scan_topic, "/scan");
  EXPECT_EQ(c.odom_source, "/odom");
  EXPECT_EQ(c.base_frame, "base_link");
  EXPECT_TRUE(c.has_odometry);
  EXPECT_FALSE(c.has_compass);
  ASSERT_EQ(c.events.size(), 6u);
  for (std::size_t k = 0; k < 3; ++k) {
    const RosbagEvent& o = c.events[2 * k];
    const RosbagEvent& s = c.events[2 * k + 1];
    ASSERT_EQ(o.type, RosbagEvent::Type::kOdometry);
    ASSERT_EQ(s.type, RosbagEvent::Type::kScan);
    EXPECT_DOUBLE_EQ(o.t, 100.25 + k);
    EXPECT_DOUBLE_EQ(o.odometry.x, 1.0 + k);
    EXPECT_DOUBLE_EQ(o.odometry.y, 2.0);
    EXPECT_NEAR(o.odometry.theta, 0.1 * k, 1e-15);
    EXPECT_DOUBLE_EQ(s.t, 100.25 + k);
    EXPECT_DOUBLE_EQ(s.scan.t_logger, 100.25 + k + 3e-6);
    EXPECT_EQ(s.t_logger, s.scan.t_logger);
    EXPECT_EQ(s.where, "message " + std::to_string(4 * k + 4) + " (/scan)");
    EXPECT_EQ(s.scan.label, "/scan");
    EXPECT_EQ(s.scan.ranges.size(), 5u);
    EXPECT_DOUBLE_EQ(s.scan.angle_start_rad, -1.5);
    EXPECT_DOUBLE_EQ(s.scan.angle_step_rad, 0.75);
    EXPECT_DOUBLE_EQ(s.scan.range_max_m, 30.0);
    const Eigen::Vector3d t = s.scan.sensor_pose.translation();
    EXPECT_NEAR((t - Eigen::Vector3d(0.25, -0.1, 0.3)).norm(), 0.0, 1e-15);
    EXPECT_NEAR(yaw(s.scan.sensor_pose), 0.5, 1e-15);
  }
}

TEST_P(KnownBag, OdometryFromTfEqualsTheOdometryTopic) {
  RosbagReadOptions o;
  o.odom_frame = "odom";
  const RosbagContents tf = readRosbag(bagPath("known", GetParam()), o);
  EXPECT_EQ(tf.odom_source, "tf odom -> base_link");
  const RosbagContents topic = readRosbag(bagPath("known", GetParam()));
  ASSERT_EQ(tf.events.size(), topic.events.size());
  for (std::size_t i = 0; i < tf.events.size(); ++i) {
    EXPECT_EQ(tf.events[i].type, topic.events[i].type);
    EXPECT_EQ(tf.events[i].t, topic.events[i].t);
    EXPECT_NEAR(tf.events[i].odometry.x, topic.events[i].odometry.x, 1e-15);
    EXPECT_NEAR(tf.events[i].odometry.theta, topic.events[i].odometry.theta, 1e-15);
  }
}

TEST_P(KnownBag, CompassIsTheImuYawWhereTheImuHasOne) {
  RosbagReadOptions o;
  o.read_compass = true;
  const RosbagContents c = readRosbag(bagPath("known", GetParam()), o);
  EXPECT_TRUE(c.has_compass);
  std::vector<double> yaws, times;
  for (const RosbagEvent& e : c.events) {
    if (e.type != RosbagEvent::Type::kCompass) continue;
    yaws.push_back(e.compass_heading_rad);
    times.push_back(e.t);
  }
  // the second Imu says "no orientation" (covariance[0] = -1)
  ASSERT_EQ(yaws.size(), 2u);
  EXPECT_NEAR(yaws[0], 0.0, 1e-15);
  EXPECT_NEAR(yaws[1], -0.6, 1e-15);
  EXPECT_DOUBLE_EQ(times[1], 102.25);
}

INSTANTIATE_TEST_SUITE_P(Containers, KnownBag, ::testing::ValuesIn(kKinds),
                         paramName);

// The tilting laser through tf (issue 25): a joint at 200 Hz, scans at 40 Hz between its
// samples. The mounting at each scan's stamp is the analytic one (the script's triangle
// wave, its turns on joint samples, so interpolating the samples is exact), whether the
// joint's transforms arrive on time, 30 ms late, or late and out of order.
class TiltBag : public ::testing::TestWithParam<std::string> {};

double tiltAt(double t) {  // scripts/make-test-bags.py's tilt_deg, in radians
  const double phase = std::fmod(t - 200.0, 2.0);
  return (-50.0 + 50.0 * (phase <= 1.0 ? phase : 2.0 - phase)) * M_PI / 180.0;
}

Eigen::Isometry3d tiltMount(double t) {
  return Eigen::Translation3d(0.1, 0.0, 0.5) * Eigen::AngleAxisd(tiltAt(t), Eigen::Vector3d::UnitY()) *
         Eigen::Translation3d(0.05, 0.0, 0.02);
}

std::vector<RosbagEvent> tiltScans(const std::string& variant, const std::string& kind) {
  const RosbagContents c = readRosbag(bagPath("tilt-" + variant, kind));
  EXPECT_TRUE(c.error.empty()) << c.error;
  EXPECT_EQ(c.scans_without_tf, 0u) << variant;
  std::vector<RosbagEvent> scans;
  for (const RosbagEvent& e : c.events) {
    if (e.type == RosbagEvent::Type::kScan) scans.push_back(e);
  }
  return scans;
}

TEST_P(TiltBag, MountingIsTheJointAtEachScansStampWhateverItsArrival) {
  for (const std::string variant : {"ontime", "late", "shuffled"}) {
    const std::vector<RosbagEvent> scans = tiltScans(variant, GetParam());
    ASSERT_EQ(scans.size(), 159u) << variant;
    double worst = 0.0;
    for (const RosbagEvent& s : scans) {
      const Eigen::Isometry3d want = tiltMount(s.t);
      worst = std::max({worst, (s.scan.sensor_pose.translation() - want.translation()).norm(),
                        (s.scan.sensor_pose.linear() - want.linear()).norm()});
    }
    EXPECT_LT(worst, 1e-9) << variant;
  }
}

TEST_P(TiltBag, LateAndOnTimeJointsGiveTheSamePosesAndOrder) {
  const std::vector<RosbagEvent> on = tiltScans("ontime", GetParam());
  for (const std::string variant : {"late", "shuffled"}) {
    const std::vector<RosbagEvent> late = tiltScans(variant, GetParam());
    ASSERT_EQ(late.size(), on.size());
    for (std::size_t i = 0; i < on.size(); ++i) {
      EXPECT_EQ(late[i].t, on[i].t);
      EXPECT_LT((late[i].scan.sensor_pose.matrix() - on[i].scan.sensor_pose.matrix()).norm(), 1e-12)
          << variant << " scan " << i;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Containers, TiltBag, ::testing::Values("ros1", "mcap"));

// A 3D lidar's PointCloud2 in the Ouster driver's layout (padding, intensity, `t` in ns,
// ring), written by rosbags: the points in the sensor frame without the NaN one, their
// times in seconds, the mounting from tf, the odometry read before each cloud; a bag of
// clouds needs no LaserScan topic.
class CloudBag : public ::testing::TestWithParam<std::string> {};

TEST_P(CloudBag, PointsTimesMountingAndOdometryAreTheWrittenOnes) {
  const RosbagContents c = readRosbag(bagPath("cloud", GetParam()));
  EXPECT_TRUE(c.error.empty()) << c.error;
  EXPECT_EQ(c.cloud_topic, "/points");
  EXPECT_EQ(c.scan_topic, "");
  std::vector<const RosbagEvent*> clouds;
  for (const RosbagEvent& e : c.events) {
    if (e.type == RosbagEvent::Type::kPoints) clouds.push_back(&e);
  }
  ASSERT_EQ(clouds.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    const sensors::PointSweep& s = clouds[k]->sweep;
    EXPECT_DOUBLE_EQ(clouds[k]->t, 300.0 + static_cast<double>(k));
    EXPECT_EQ(s.label, "/points");
    ASSERT_EQ(s.points.cols(), 2);
    EXPECT_EQ(s.points.col(0), Eigen::Vector3f(1.0f + static_cast<float>(k), 2.0f, 3.0f));
    EXPECT_EQ(s.points.col(1), Eigen::Vector3f(-4.0f, 0.5f, 2.5f));
    ASSERT_EQ(s.dt_s.size(), 2u);
    EXPECT_FLOAT_EQ(s.dt_s[0], 0.0f);
    EXPECT_FLOAT_EQ(s.dt_s[1], 0.099f);
    EXPECT_NEAR((s.sensor_pose.translation() - Eigen::Vector3d(0.1, 0.0, 0.8)).norm(), 0.0, 1e-15);
    EXPECT_NEAR(yaw(s.sensor_pose), 0.3, 1e-15);
    ASSERT_EQ(s.odometry.size(), k + 1);
    EXPECT_DOUBLE_EQ(s.odometry.back().pose.x, 0.5 * static_cast<double>(k));
  }
}

INSTANTIATE_TEST_SUITE_P(Containers, CloudBag, ::testing::Values("ros1", "mcap"));

class BadBag : public ::testing::TestWithParam<std::string> {};

TEST_P(BadBag, NoLaserTopicListsTheTopicsThereAre) {
  const std::string msg =
      thrownMessage<io::InputError>([&] { readRosbag(bagPath("nolaser", GetParam())); });
  EXPECT_NE(msg.find("no sensor_msgs/msg/LaserScan topic"), std::string::npos) << msg;
  EXPECT_NE(msg.find("/odom (nav_msgs/msg/Odometry, 1)"), std::string::npos) << msg;
  EXPECT_NE(msg.find("/tf (tf2_msgs/msg/TFMessage, 1)"), std::string::npos) << msg;
}

TEST_P(BadBag, ChosenTopicOfAnotherTypeIsNamed) {
  RosbagReadOptions o;
  o.scan_topic = "/scan";
  const std::string msg =
      thrownMessage<io::InputError>([&] { readRosbag(bagPath("wrongtype", GetParam()), o); });
  EXPECT_NE(msg.find("laser scan topic /scan is std_msgs/msg/String, expected "
                     "sensor_msgs/msg/LaserScan"),
            std::string::npos)
      << msg;
  o.scan_topic = "/laser";
  const std::string missing =
      thrownMessage<io::InputError>([&] { readRosbag(bagPath("wrongtype", GetParam()), o); });
  EXPECT_NE(missing.find("/laser is not in the bag; it has: /scan (std_msgs/msg/String, 1)"),
            std::string::npos)
      << missing;
  o = {};
  o.scan_topic = "/odom";
  const std::string odom =
      thrownMessage<io::InputError>([&] { readRosbag(bagPath("nolaser", GetParam()), o); });
  EXPECT_NE(odom.find("/odom is nav_msgs/msg/Odometry, expected sensor_msgs/msg/LaserScan"),
            std::string::npos)
      << odom;
}

TEST_P(BadBag, TfWithoutTheLaserLinkIsAnError) {
  const std::string msg =
      thrownMessage<io::InputError>([&] { readRosbag(bagPath("notf", GetParam())); });
  EXPECT_NE(msg.find("tf has no chain from base_link to the laser frame 'laser'"),
            std::string::npos)
      << msg;
  EXPECT_NE(msg.find("base_link -> camera (static)"), std::string::npos) << msg;
  RosbagReadOptions o;
  o.odom_frame = "map";
  const std::string odo =
      thrownMessage<io::InputError>([&] { readRosbag(bagPath("known", GetParam()), o); });
  EXPECT_NE(odo.find("tf has no chain from map to base_link for the odometry"), std::string::npos)
      << odo;
}

INSTANTIATE_TEST_SUITE_P(Containers, BadBag, ::testing::Values("db3", "mcap", "ros1"));

TEST(BadBag, NotABagSaysWhatItExpected) {
  const std::string dir = test::makeTempDir("rosbag_bad");
  test::writeFile(dir + "/x.bag", "#ROSBAG V1.2\nold");
  test::writeFile(dir + "/y.mcap", "hello world, not a bag");
  EXPECT_FALSE(looksLikeBag(dir + "/y.mcap"));
  EXPECT_FALSE(looksLikeBag(dir));  // a folder without metadata.yaml
  EXPECT_NE(thrownMessage<io::InputError>([&] { readRosbag(dir + "/x.bag"); }).find("only V2.0"),
            std::string::npos);
  EXPECT_NE(thrownMessage<io::InputError>([&] { readRosbag(dir + "/y.mcap"); })
                .find("y.mcap:byte 0: not a ROS bag"),
            std::string::npos);
}

// sqlite opens a .db3 through a file: URI, in which '#', '?' and '%' mean something: a
// path holding them is read all the same.
TEST(Sqlite, PathWithUriCharactersOpens) {
  const std::string dir = test::makeTempDir("rosbag_uri") + "/run #2 100%?";
  fs::create_directories(dir);
  const std::string db = dir + "/a%20b#c?.db3";
  fs::copy_file(bagPath("known", "db3") + "/known-db3.db3", db);
  const BagListing l = listTopics(db);
  EXPECT_TRUE(l.error.empty()) << l.error;
  EXPECT_EQ(l.topics.size(), 5u);
  EXPECT_EQ(readRosbag(db).events.size(), 6u);
}

// A bag cut anywhere: what came before is kept, and the cut is reported.
class TruncatedBag : public ::testing::TestWithParam<std::string> {};

TEST_P(TruncatedBag, KeepsWhatCameBeforeAndSaysItIsPartial) {
  const std::string name = GetParam();
  std::string file = kRadish + "intel-" + name;
  if (name == "db3") file += "/intel-db3.db3";
  if (name == "mcap-zstd") file += "/intel-mcap-zstd.mcap";
  if (name == "ros1-lz4") file += ".bag";
  const RosbagContents whole = readRosbag(file);
  ASSERT_TRUE(whole.error.empty()) << whole.error;
  const std::string bytes = test::readFile(file);
  const std::string cut = test::makeTempDir("rosbag_cut") + "/cut.bin";
  test::writeFile(cut, bytes.substr(0, bytes.size() / 2));
  const RosbagContents part = readRosbag(cut);
  EXPECT_FALSE(part.error.empty());
  EXPECT_EQ(listTopics(cut).error, part.error) << "the topic list says the bag is cut";
  EXPECT_NE(part.error.find(cut), std::string::npos) << part.error;
  ASSERT_GT(part.events.size(), whole.events.size() / 10) << part.error;
  ASSERT_LT(part.events.size(), whole.events.size());
  for (std::size_t i = 0; i < part.events.size(); ++i) {
    ASSERT_EQ(part.events[i].t, whole.events[i].t) << i;
    ASSERT_EQ(part.events[i].type, whole.events[i].type) << i;
  }
}

INSTANTIATE_TEST_SUITE_P(Containers, TruncatedBag,
                         ::testing::Values("ros1-lz4", "mcap-zstd", "db3"),
                         paramName);

// Fuzz-style: every cut and many byte flips of small bags end in a result or an
// InputError, never a crash or another exception (run under a sanitizer for the rest).
TEST(FuzzBag, CutsAndFlipsAreErrorsNotCrashes) {
  const std::string dir = test::makeTempDir("rosbag_fuzz");
  std::mt19937 rng(7);
  for (const std::string& file :
       {kUnit + "known-ros1-lz4.bag", kUnit + "known-ros1.bag",
        kUnit + "known-mcap-zstd/known-mcap-zstd.mcap", kUnit + "known-mcap-lz4/known-mcap-lz4.mcap",
        kUnit + "known-mcap/known-mcap.mcap"}) {
    const std::string bytes = test::readFile(file);
    ASSERT_FALSE(bytes.empty()) << file;
    const auto attempt = [&](const std::string& mutated) {
      test::writeFile(dir + "/f.bin", mutated);
      try {
        readRosbag(dir + "/f.bin");
      } catch (const io::InputError&) {
      }
    };
    for (std::size_t n = 0; n < bytes.size(); n += 1 + n / 50) attempt(bytes.substr(0, n));
    std::uniform_int_distribution<std::size_t> pos(0, bytes.size() - 1);
    for (int k = 0; k < 300; ++k) {
      std::string m = bytes;
      for (int j = 0; j < 3; ++j) m[pos(rng)] = static_cast<char>(rng());
      attempt(m);
    }
  }
}

TEST(FuzzMessage, EveryCutOfAMessageIsADecodeError) {
  for (const std::string& kind : {std::string("db3"), std::string("ros1")}) {
    const BagContents bag = readBag(bagPath("known", kind), {"/scan", "/odom", "/tf", "/imu"});
    for (const BagMessage& m : bag.messages) {
      const BagTopic& t = bag.topics[m.topic];
      for (std::size_t n = 0; n < m.data.size(); ++n) {
        const std::string_view cut(m.data.data(), n);
        const auto decodeIt = [&] {
          if (t.name == "/scan") decodeLaserScan(cut, t.encoding);
          if (t.name == "/odom") decodeOdometry(cut, t.encoding);
          if (t.name == "/tf") decodeTfMessage(cut, t.encoding);
          if (t.name == "/imu") decodeImu(cut, t.encoding);
        };
        // CDR may end in up to 7 bytes of padding, which may be cut off harmlessly
        if (t.encoding == Encoding::kCdr && n + 8 > m.data.size()) continue;
        EXPECT_THROW(decodeIt(), DecodeError) << t.name << " cut to " << n << " bytes";
      }
    }
  }
}

}  // namespace
}  // namespace pm::rosbag
