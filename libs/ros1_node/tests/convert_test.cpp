// ROS 1 messages into the project's types, against values written by hand; a received
// OccupancyGrid becomes the same occupancy grid (and field) as pm-map-build makes from the
// map_server yaml and image it was published from.
#include <gtest/gtest.h>
#include <sensor_msgs/point_cloud2_iterator.h>

#include <cmath>
#include <cstring>

#include "pm/io/error.hpp"
#include "pm/mapbuild/build.hpp"
#include "pm/ros1_node/convert.hpp"
#include "pm_test_util.hpp"

namespace pm::ros1_node {
namespace {

geometry_msgs::Quaternion yawQuaternion(double yaw) {
  geometry_msgs::Quaternion q;
  q.z = std::sin(yaw / 2);
  q.w = std::cos(yaw / 2);
  return q;
}

TEST(RosConvert, StampIsTheDecimalSecondsAsTheBagReaderReadsThem) {
  EXPECT_EQ(toSeconds(ros::Time(976052857, 337530000)), 976052857.33753);
  EXPECT_EQ(toSeconds(ros::Time(100, 250000000)), 100.25);
}

TEST(RosConvert, LaserScanIsCopiedFieldByField) {
  sensor_msgs::LaserScan m;
  m.header.stamp = ros::Time(100, 250000000);
  m.header.frame_id = "laser";
  m.angle_min = -1.5f;
  m.angle_increment = 0.75f;
  m.angle_max = 1.5f;
  m.range_min = 0.1f;
  m.range_max = 30.0f;
  m.ranges = {1.0f, 2.5f, std::nanf(""), 30.0f, 4.25f};
  Eigen::Isometry3d mount = Eigen::Isometry3d::Identity();
  mount.translation() << 0.25, -0.1, 0.3;
  const sensors::LaserScan s = toLaserScan(m, mount, "/base_scan");
  EXPECT_EQ(s.t, 100.25);
  EXPECT_EQ(s.label, "/base_scan");
  ASSERT_EQ(s.ranges.size(), 5u);
  EXPECT_EQ(s.ranges[1], 2.5f);
  EXPECT_TRUE(std::isnan(s.ranges[2]));  // the sensor stage drops it (as a bag's)
  EXPECT_EQ(s.angle_start_rad, -1.5);    // not re-centred: the first beam is at angle_min
  EXPECT_EQ(s.angle_step_rad, 0.75);
  EXPECT_FLOAT_EQ(static_cast<float>(s.range_min_m), 0.1f);
  EXPECT_EQ(s.range_max_m, 30.0);
  EXPECT_EQ(s.sensor_pose.translation().z(), 0.3);
}

TEST(RosConvert, PoseWithCovarianceKeepsXYYawAndTheirBlock) {
  geometry_msgs::PoseWithCovariance p;
  p.pose.position.x = 1.0;
  p.pose.position.y = 2.0;
  p.pose.orientation = yawQuaternion(0.5);
  // ROS's row-major 6x6 over x y z roll pitch yaw.
  p.covariance[0] = 0.04;
  p.covariance[1] = p.covariance[6] = 0.01;
  p.covariance[7] = 0.09;
  p.covariance[5] = p.covariance[30] = 0.002;
  p.covariance[11] = p.covariance[31] = -0.003;
  p.covariance[35] = 0.0025;
  p.covariance[14] = p.covariance[21] = p.covariance[28] = 1e3;  // z, roll, pitch: not ours
  const command::PoseWithCovariance c = fromPoseWithCovariance(p);
  EXPECT_DOUBLE_EQ(c.pose.x, 1.0);
  EXPECT_DOUBLE_EQ(c.pose.y, 2.0);
  EXPECT_NEAR(c.pose.theta, 0.5, 1e-12);
  Eigen::Matrix3d want;
  want << 0.04, 0.01, 0.002, 0.01, 0.09, -0.003, 0.002, -0.003, 0.0025;
  EXPECT_TRUE(c.covariance.isApprox(want, 1e-12)) << c.covariance;

  const geometry_msgs::PoseWithCovariance back = toPoseWithCovariance(c.pose, c.covariance);
  EXPECT_NEAR(back.pose.orientation.z, std::sin(0.25), 1e-12);
  EXPECT_NEAR(back.covariance[0], 0.04, 1e-12);
  EXPECT_NEAR(back.covariance[1], 0.01, 1e-12);
  EXPECT_NEAR(back.covariance[5], 0.002, 1e-12);
  EXPECT_NEAR(back.covariance[11], -0.003, 1e-12);
  EXPECT_NEAR(back.covariance[35], 0.0025, 1e-12);
}

TEST(RosConvert, TransformsAndPoses) {
  geometry_msgs::Transform t;
  t.translation.x = 0.25;
  t.translation.y = -0.1;
  t.translation.z = 0.3;
  t.rotation = yawQuaternion(0.5);
  const Eigen::Isometry3d m = toIsometry(t);
  EXPECT_NEAR(m.translation().x(), 0.25, 1e-15);
  EXPECT_NEAR(m.translation().z(), 0.3, 1e-15);
  const Pose2D p = planar(m);
  EXPECT_NEAR(p.theta, 0.5, 1e-12);
  const geometry_msgs::Transform back = toTransform({3.0, -4.0, -2.0});
  EXPECT_DOUBLE_EQ(back.translation.x, 3.0);
  EXPECT_NEAR(back.rotation.z, std::sin(-1.0), 1e-12);
  EXPECT_NEAR(back.rotation.w, std::cos(-1.0), 1e-12);
  geometry_msgs::Pose g;
  g.position.x = 7.0;
  g.orientation = yawQuaternion(-3.0);
  EXPECT_NEAR(toPose2D(g).theta, -3.0, 1e-12);
}

TEST(RosConvert, ImuYawIsTheCompassUnlessItHasNoOrientation) {
  sensor_msgs::Imu m;
  m.orientation = yawQuaternion(0.3);
  m.orientation_covariance[0] = 0.01;
  ASSERT_TRUE(compassHeading(m));
  EXPECT_NEAR(*compassHeading(m), 0.3, 1e-12);
  m.orientation_covariance[0] = -1.0;  // ROS: "no orientation estimate"
  EXPECT_FALSE(compassHeading(m));
}

TEST(RosConvert, PointCloud2PointsAreRead) {
  sensor_msgs::PointCloud2 c;
  sensor_msgs::PointCloud2Modifier mod(c);
  mod.setPointCloud2FieldsByString(1, "xyz");
  mod.resize(2);
  sensor_msgs::PointCloud2Iterator<float> x(c, "x"), y(c, "y"), z(c, "z");
  *x = 1.0f, *y = 2.0f, *z = 3.0f;
  ++x, ++y, ++z;
  *x = -4.0f, *y = 5.5f, *z = 0.25f;
  const PointCloud p = toPointCloud(c);
  ASSERT_EQ(p.cols(), 2);
  EXPECT_EQ(p(0, 0), 1.0f);
  EXPECT_EQ(p(2, 0), 3.0f);
  EXPECT_EQ(p(1, 1), 5.5f);
  EXPECT_EQ(p(2, 1), 0.25f);
}

// A field of a PointCloud2 laid out by hand, as a driver's struct lays it out.
sensor_msgs::PointField field(const std::string& name, std::uint32_t offset, std::uint8_t type) {
  sensor_msgs::PointField f;
  f.name = name;
  f.offset = offset;
  f.datatype = type;
  f.count = 1;
  return f;
}

template <typename T>
void put(sensor_msgs::PointCloud2& c, int point, std::uint32_t offset, T value) {
  std::memcpy(&c.data[point * c.point_step + offset], &value, sizeof value);
}

// A Velodyne driver's layout (velodyne_pointcloud's PointXYZIRT: x, y, z, intensity
// FLOAT32, ring UINT16 at 16, time FLOAT32 s after the stamp at 20, padded to 4 bytes as
// the driver's struct is; the ROS modifier would pack `time` at 18, misaligned), one
// point without a return (NaN): the sweep holds the two returns, their times, the
// mounting, the stamp and the label; the same layout with Ouster's `t` (UINT32 ns after
// the stamp) gives the same times.
TEST(RosConvert, PointCloud2BecomesASweepWithItsPerPointTimes) {
  using sensor_msgs::PointField;
  for (const bool ouster : {false, true}) {
    sensor_msgs::PointCloud2 c;
    c.header.stamp = ros::Time(100, 250000000);
    c.fields = {field("x", 0, PointField::FLOAT32), field("y", 4, PointField::FLOAT32),
                field("z", 8, PointField::FLOAT32), field("intensity", 12, PointField::FLOAT32),
                field("ring", 16, PointField::UINT16),
                field(ouster ? "t" : "time", 20, ouster ? PointField::UINT32 : PointField::FLOAT32)};
    c.point_step = 24;
    c.height = 1;
    c.width = 3;
    c.row_step = c.point_step * c.width;
    c.is_dense = false;
    c.data.assign(c.row_step, 0);
    const float xs[] = {1.0f, std::nanf(""), -4.0f}, zs[] = {3.0f, 1.0f, 0.25f};
    const double dts[] = {-0.075, -0.05, -0.025};
    for (int i = 0; i < 3; ++i) {
      put(c, i, 0, xs[i]);
      put(c, i, 4, 2.0f);
      put(c, i, 8, zs[i]);
      if (ouster) {
        put(c, i, 20, static_cast<std::uint32_t>(std::lround(-dts[i] * 1e9)));
      } else {
        put(c, i, 20, static_cast<float>(dts[i]));
      }
    }
    Eigen::Isometry3d mount = Eigen::Isometry3d::Identity();
    mount.translation() << 0.1, 0.0, 1.2;
    const sensors::PointSweep s = toPointSweep(c, mount, "/points");
    EXPECT_EQ(s.t, 100.25);
    EXPECT_EQ(s.label, "/points");
    EXPECT_EQ(s.sensor_pose.translation().z(), 1.2);
    ASSERT_EQ(s.points.cols(), 2);  // the NaN point dropped
    EXPECT_EQ(s.points(0, 0), 1.0f);
    EXPECT_EQ(s.points(0, 1), -4.0f);
    EXPECT_EQ(s.points(2, 1), 0.25f);
    ASSERT_EQ(s.dt_s.size(), 2u);
    // Ouster's nanoseconds count from the stamp forward: written here as 75 ms and 25 ms.
    EXPECT_NEAR(s.dt_s[0], ouster ? 0.075 : -0.075, 1e-7);
    EXPECT_NEAR(s.dt_s[1], ouster ? 0.025 : -0.025, 1e-7);
  }
}

TEST(RosConvert, OccupancyGridCellsByAmclsRule) {
  nav_msgs::OccupancyGrid g;
  g.info.resolution = 0.1f;
  g.info.width = 3;
  g.info.height = 2;
  g.info.origin.position.x = 1.0;
  g.info.origin.position.y = 2.0;
  g.info.origin.orientation.w = 1.0;
  g.data = {0, 100, -1, 50, 20, 80};
  const mapbuild::SourceGrid s = fromOccupancyGrid(g, {}, "/map");
  const field::OccupancyGrid2D& o = s.occupancy;
  EXPECT_EQ(o.geometry.width, 3);
  EXPECT_EQ(o.geometry.height, 2);
  EXPECT_EQ(o.geometry.resolution, 0.1);  // the float's decimal, as the yaml wrote it
  EXPECT_EQ(o.geometry.origin_x, 1.0);
  EXPECT_EQ(o.geometry.origin_y, 2.0);
  const std::vector<std::uint8_t> want = {field::kFree,    field::kOccupied, field::kUnknown,
                                          field::kUnknown, field::kUnknown,  field::kUnknown};
  EXPECT_EQ(o.state, want);
  g.data.pop_back();
  EXPECT_THROW(fromOccupancyGrid(g, {}, "/map"), io::InputError);
  g.data.push_back(0);
  g.info.resolution = 0.0f;
  EXPECT_THROW(fromOccupancyGrid(g, {}, "/map"), io::InputError);
}

// A map_server map (trinary): a PGM and its yaml, and the OccupancyGrid map_server
// publishes from them (occ = (255 - v) / 255: 100 above occupied_thresh, 0 below
// free_thresh, -1 between; row 0 of the grid is the image's bottom row).
struct MapServerMap {
  std::string yaml;
  nav_msgs::OccupancyGrid grid;
};

MapServerMap writeMapServerMap(const std::string& dir, double yaw) {
  const int w = 40, h = 30;
  std::vector<std::uint8_t> px(w * h, 254);
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      if (r == 0 || c == 0 || r == h - 1 || c == w - 1 || (c == 20 && r > 5)) px[r * w + c] = 0;
      if (r > 20 && c > 30) px[r * w + c] = 205;  // unknown
    }
  }
  std::string pgm = "P5\n" + std::to_string(w) + " " + std::to_string(h) + "\n255\n";
  pgm.append(px.begin(), px.end());
  pm::test::writeFile(dir + "/room.pgm", pgm);
  const std::string yaml = dir + "/room.yaml";
  pm::test::writeFile(yaml, "image: room.pgm\nresolution: 0.05\norigin: [-1.25, 3.5, " +
                                std::to_string(yaw) +
                                "]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
  MapServerMap m;
  m.yaml = yaml;
  nav_msgs::OccupancyGrid& g = m.grid;
  g.info.resolution = 0.05f;
  g.info.width = w;
  g.info.height = h;
  g.info.origin.position.x = -1.25;
  g.info.origin.position.y = 3.5;
  g.info.origin.orientation = yawQuaternion(std::stod(std::to_string(yaw)));
  for (int j = 0; j < h; ++j) {
    for (int i = 0; i < w; ++i) {
      const double occ = (255.0 - px[(h - 1 - j) * w + i]) / 255.0;
      g.data.push_back(occ > 0.65 ? 100 : (occ < 0.196 ? 0 : -1));
    }
  }
  return m;
}

TEST(RosConvert, ReceivedMapIsTheFieldPmMapBuildMakesFromItsYaml) {
  for (const double yaw : {0.0, 0.3}) {
    const MapServerMap m = writeMapServerMap(pm::test::makeTempDir("rosmap"), yaw);
    const mapbuild::BuildParams bp;  // each at its own resolution
    const mapbuild::SourceGrid from_yaml = mapbuild::loadSourceGrid(m.yaml, bp);
    const mapbuild::SourceGrid from_msg = fromOccupancyGrid(m.grid, bp, "/map");
    // The yaw travels as a quaternion (the yaml writes it in decimal): a rotated origin may
    // come back one bit off, which moves the placed grid by 1e-16 m; the cells are the same.
    const field::GridGeometry2D& gm = from_msg.occupancy.geometry;
    const field::GridGeometry2D& gy = from_yaml.occupancy.geometry;
    EXPECT_EQ(gm.width, gy.width);
    EXPECT_EQ(gm.height, gy.height);
    EXPECT_EQ(gm.resolution, gy.resolution);
    EXPECT_NEAR(gm.origin_x, gy.origin_x, yaw == 0.0 ? 0.0 : 1e-12);
    EXPECT_NEAR(gm.origin_y, gy.origin_y, yaw == 0.0 ? 0.0 : 1e-12);
    EXPECT_EQ(from_msg.occupancy.state, from_yaml.occupancy.state) << "yaw " << yaw;
    EXPECT_GT(from_msg.occupancy.count(field::kOccupied), 100u);
    EXPECT_GT(from_msg.occupancy.count(field::kUnknown), 50u);
    const mapfile::MapData map_yaml = mapbuild::buildMapFromGrid(from_yaml, bp, m.yaml);
    const mapfile::MapData map_msg = mapbuild::buildMapFromGrid(from_msg, bp, "/map");
    const field::GridField2D& a = map_yaml.field;
    const field::GridField2D& b = map_msg.field;
    ASSERT_EQ(a.geometry().cells(), b.geometry().cells());
    for (std::size_t i = 0; i < a.geometry().cells(); ++i) {
      ASSERT_EQ(a.cellAt(i).d, b.cellAt(i).d) << "cell " << i;
      ASSERT_EQ(a.cellAt(i).gx, b.cellAt(i).gx) << "cell " << i;
    }
  }
}

}  // namespace
}  // namespace pm::ros1_node
