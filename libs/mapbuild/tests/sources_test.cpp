// Map sources on small synthetic inputs whose answer is known by construction.
#include <gtest/gtest.h>

#include <cmath>

#include "pm/io/error.hpp"
#include "pm/common/pose.hpp"
#include "pm/mapbuild/build.hpp"
#include "pm/mapbuild/image_grid.hpp"
#include "pm/mapbuild/msl_field.hpp"
#include "pm/mapbuild/scan_grid.hpp"
#include "test_util.hpp"

namespace pm::mapbuild {
namespace {

using pm::field::kFree;
using pm::field::kOccupied;
using pm::field::kUnknown;
using pm::field::OccupancyGrid2D;
using test::makeTempDir;
using test::writeFile;
using test::writePgm;

// State of the cell containing world point (x, y); 255 outside the grid.
int stateAt(const OccupancyGrid2D& g, double x, double y) {
  const auto& geo = g.geometry;
  const long ix = long(std::floor((x - geo.origin_x) / geo.resolution));
  const long iy = long(std::floor((y - geo.origin_y) / geo.resolution));
  if (ix < 0 || iy < 0 || ix >= geo.width || iy >= geo.height) return 255;
  return g.state[geo.index(int(ix), int(iy))];
}

std::string yamlText(const std::string& image, const std::string& origin) {
  return "image: " + image + "\nresolution: 0.1\norigin: " + origin +
         "\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
}

// ---------------------------------------------------------------- ROS map_server

TEST(RosYaml, ParsesEveryKey) {
  const RosMapYaml y = parseRosMapYaml(
      "# comment\nimage: \"maps/lab.pgm\"  # the picture\nresolution: 0.025\n"
      "origin: [-1.5, 2.25, 0.5]\nnegate: 1\noccupied_thresh: 0.7\nfree_thresh: 0.2\n"
      "mode: scale\n",
      "dir/lab.yaml");
  EXPECT_EQ(y.image, "maps/lab.pgm");
  EXPECT_EQ(y.image_path, "dir/maps/lab.pgm");  // relative to the yaml
  EXPECT_DOUBLE_EQ(y.resolution, 0.025);
  EXPECT_DOUBLE_EQ(y.origin.x, -1.5);
  EXPECT_DOUBLE_EQ(y.origin.y, 2.25);
  EXPECT_DOUBLE_EQ(y.origin.theta, 0.5);
  EXPECT_TRUE(y.negate);
  EXPECT_DOUBLE_EQ(y.occupied_thresh, 0.7);
  EXPECT_DOUBLE_EQ(y.free_thresh, 0.2);
  EXPECT_EQ(y.mode, RosMapYaml::Mode::kScale);
}

TEST(RosYaml, MissingAndWrongFieldsNameTheKeyAndLine) {
  auto err = [](const std::string& text) -> std::string {
    try {
      parseRosMapYaml(text, "m.yaml");
    } catch (const pm::io::InputError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(err("image: a.pgm\norigin: [0,0,0]\nnegate: 0\noccupied_thresh: 0.65\n"
                "free_thresh: 0.2\n")
                .find("missing key 'resolution'"),
            std::string::npos);
  std::string e = err("image: a.pgm\nresolution: fast\norigin: [0,0,0]\nnegate: 0\n"
                      "occupied_thresh: 0.65\nfree_thresh: 0.2\n");
  EXPECT_NE(e.find("m.yaml:line 2: resolution: expected a number"), std::string::npos) << e;
  e = err(yamlText("a.pgm", "[0, 0]"));
  EXPECT_NE(e.find("origin: expected [x, y, yaw]"), std::string::npos) << e;
  e = err("image: a.pgm\nresolution: -0.1\norigin: [0,0,0]\nnegate: 0\n"
          "occupied_thresh: 0.65\nfree_thresh: 0.2\n");
  EXPECT_NE(e.find("resolution > 0"), std::string::npos) << e;
  e = err(yamlText("a.pgm", "[0,0,0]") + "mode: raw\n");
  EXPECT_NE(e.find("mode: expected trinary or scale"), std::string::npos) << e;
  e = err(yamlText("a.pgm", "[0,0,0]") + "negate: 0\n");
  EXPECT_NE(e.find("duplicate key 'negate'"), std::string::npos) << e;
  e = err("image: a.pgm\nresolution: 0.1\norigin: [0,0,0]\nnegate: 2\n"
          "occupied_thresh: 0.65\nfree_thresh: 0.2\n");
  EXPECT_NE(e.find("negate: expected 0 or 1"), std::string::npos) << e;
  e = err("image: a.pgm\nresolution: 0.1\norigin: [0,0,0]\nnegate: 0\n"
          "occupied_thresh: 0.5\nfree_thresh: 0.6\n");
  EXPECT_NE(e.find("free_thresh"), std::string::npos) << e;
}

TEST(RosYaml, ThresholdsAndNegateFollowMapServer) {
  GreyImage im;
  im.width = 4;
  im.height = 1;
  im.grey = {0, 254, 128, 255};  // occ = 1.0, 0.004, 0.498, 0.0
  RosMapYaml rules;
  std::vector<std::uint8_t> s = classifyPixels(im, rules);
  EXPECT_EQ(s, (std::vector<std::uint8_t>{kOccupied, kFree, kUnknown, kFree}));
  rules.negate = true;
  s = classifyPixels(im, rules);
  EXPECT_EQ(s, (std::vector<std::uint8_t>{kFree, kOccupied, kUnknown, kOccupied}));
  rules.negate = false;
  rules.mode = RosMapYaml::Mode::kScale;
  im.alpha = {255, 0, 255, 255};  // a transparent pixel is unknown in scale mode
  s = classifyPixels(im, rules);
  EXPECT_EQ(s, (std::vector<std::uint8_t>{kOccupied, kUnknown, kUnknown, kFree}));
}

// 20 x 10 px at 0.1 m with one black pixel at column 15, row 7 (= local j 2).
void writeOnePixelMap(const std::string& dir) {
  std::vector<std::uint8_t> grey(20 * 10, 255);
  grey[7 * 20 + 15] = 0;
  writePgm(dir + "/one.pgm", 20, 10, grey);
}

TEST(RosYaml, UnrotatedOriginPlacesPixelsAtTheirWorldPosition) {
  const std::string dir = makeTempDir("yaml0");
  writeOnePixelMap(dir);
  writeFile(dir + "/one.yaml", yamlText("one.pgm", "[1.0, 2.0, 0.0]"));
  const SourceGrid s = loadSourceGrid(dir + "/one.yaml", BuildParams{});
  const auto& g = s.occupancy.geometry;
  EXPECT_EQ(g.width, 20);
  EXPECT_EQ(g.height, 10);
  EXPECT_DOUBLE_EQ(g.origin_x, 1.0);
  EXPECT_DOUBLE_EQ(g.origin_y, 2.0);
  EXPECT_EQ(s.occupancy.count(kOccupied), 1u);
  EXPECT_EQ(stateAt(s.occupancy, 1.0 + 1.55, 2.0 + 0.25), kOccupied);
}

TEST(RosYaml, RotatedOriginIsResampledIntoAnAxisAlignedGrid) {
  const std::string dir = makeTempDir("yawrot");
  writeOnePixelMap(dir);
  for (const double yaw_deg : {90.0, 30.0, -135.0}) {
    const double yaw = yaw_deg * pm::kPi / 180.0;
    writeFile(dir + "/rot.yaml", yamlText("one.pgm", "[1.0, 2.0, " + std::to_string(yaw) + "]"));
    const SourceGrid s = loadSourceGrid(dir + "/rot.yaml", BuildParams{});
    // The pixel centre, local (1.55, 0.25), rotated by yaw about the origin.
    const double c = std::cos(yaw), sn = std::sin(yaw);
    const double px = 1.0 + c * 1.55 - sn * 0.25, py = 2.0 + sn * 1.55 + c * 0.25;
    EXPECT_EQ(stateAt(s.occupancy, px, py), kOccupied) << yaw_deg;
    EXPECT_GE(s.occupancy.count(kOccupied), 1u);
    EXPECT_LE(s.occupancy.count(kOccupied), 3u) << yaw_deg;
    // The image's far corner region is free; beyond the rotated rectangle is unknown.
    const double fx = 1.0 + c * 0.55 - sn * 0.85, fy = 2.0 + sn * 0.55 + c * 0.85;
    EXPECT_EQ(stateAt(s.occupancy, fx, fy), kFree) << yaw_deg;
    const double ox = 1.0 + c * -0.3 - sn * 0.5, oy = 2.0 + sn * -0.3 + c * 0.5;
    const int outside = stateAt(s.occupancy, ox, oy);
    EXPECT_TRUE(outside == kUnknown || outside == 255) << yaw_deg;
  }
  // At 90 degrees the 2 x 1 m image becomes a 1 x 2 m grid left of the origin.
  writeFile(dir + "/rot.yaml", yamlText("one.pgm", "[1.0, 2.0, 1.5707963267948966]"));
  const auto g = loadSourceGrid(dir + "/rot.yaml", BuildParams{}).occupancy.geometry;
  EXPECT_EQ(g.width, 10);
  EXPECT_EQ(g.height, 20);
  EXPECT_NEAR(g.origin_x, 0.0, 1e-9);
  EXPECT_NEAR(g.origin_y, 2.0, 1e-9);
}

TEST(PlaceLocalGrid, DownsamplingKeepsThinWalls) {
  // A 1-cell wide wall at column 5 of a 40 x 40 grid at 0.01 m, resampled to 0.05 m.
  std::vector<std::uint8_t> local(40 * 40, kFree);
  for (int j = 0; j < 40; ++j) local[j * 40 + 5] = kOccupied;
  const OccupancyGrid2D g = placeLocalGrid(local, 40, 40, 0.01, {0, 0, 0}, 0.05);
  EXPECT_EQ(g.geometry.width, 8);
  for (int iy = 0; iy < 8; ++iy) EXPECT_EQ(g.state[g.geometry.index(1, iy)], kOccupied) << iy;
  EXPECT_EQ(g.count(kOccupied), 8u);
}

// ---------------------------------------------------------------- known distances

TEST(KnownDistances, SinglePixelAndWallInAPlainImage) {
  const std::string dir = makeTempDir("dist");
  // 40 x 30 px, one black pixel at column 10, row 19 (local j = 10), and a wall on
  // column 35.
  std::vector<std::uint8_t> grey(40 * 30, 255);
  grey[19 * 40 + 10] = 0;
  for (int r = 0; r < 30; ++r) grey[r * 40 + 35] = 0;
  writePgm(dir + "/d.pgm", 40, 30, grey);
  BuildParams p;
  p.resolution_m = 0.05;
  p.origin_given = true;
  p.origin_x_m = -1.0;
  p.origin_y_m = 0.5;
  p.d_max_m = 3.0;
  const pm::mapfile::MapData m = buildMap(dir + "/d.pgm", p);
  const auto& g = m.field.geometry();
  for (const auto& [ix, iy] : {std::pair{10, 10}, {13, 14}, {0, 0}, {18, 4}, {22, 29}}) {
    const double to_pixel = std::hypot(ix - 10, iy - 10) * 0.05;
    const double to_wall = std::abs(ix - 35) * 0.05;
    // Widened from 1e-5: the default field keeps D in 65535 steps of d_max (half a step
    // is 2.3e-5 m at 3 m, pm/field/grid2d.hpp QuantCell).
    EXPECT_NEAR(m.field.cell(ix, iy).d, std::min({to_pixel, to_wall, 3.0}), 2.4e-5)
        << ix << "," << iy;
  }
  // And at world coordinates: the pixel's centre is at origin + (10.5, 10.5) * res.
  pm::field::Sample s;
  ASSERT_TRUE(m.field.sampleAt(float(-1.0 + 10.5 * 0.05), float(0.5 + 10.5 * 0.05), &s));
  EXPECT_NEAR(s.d, 0.0, 1e-5);
  ASSERT_TRUE(m.field.sampleAt(float(-1.0 + 10.5 * 0.05 + 0.4), float(0.5 + 10.5 * 0.05), &s));
  EXPECT_NEAR(s.d, 0.4, 1e-4);
  EXPECT_NEAR(s.gx, 1.0, 0.05);  // moving away from the pixel along +x
  EXPECT_NEAR(g.origin_x, -1.0, 1e-12);
}

// ---------------------------------------------------------------- MSL field

TEST(MslField, OfficialLinesAreWhereTheRulesPutThem) {
  const MslMapSpec spec = loadMslFieldIni(PM_SOURCE_DIR "/configs/msl-field-official.ini");
  const MslFieldSpec& f = spec.field;
  EXPECT_DOUBLE_EQ(f.length_m, 22.0);
  EXPECT_DOUBLE_EQ(f.width_m, 14.0);
  EXPECT_DOUBLE_EQ(f.line_width_m, 0.125);
  const OccupancyGrid2D g = rasteriseMslField(f, 0.025);
  // Field plus a 1 m border, centred on the centre spot.
  EXPECT_EQ(g.geometry.width, 960);
  EXPECT_EQ(g.geometry.height, 640);
  EXPECT_DOUBLE_EQ(g.geometry.origin_x, -12.0);
  EXPECT_DOUBLE_EQ(g.geometry.origin_y, -8.0);
  EXPECT_EQ(g.count(kUnknown), 0u);

  const double a = 11.0, b = 7.0, w = 0.125, eps = 0.02;
  auto occ = [&](double x, double y) { return stateAt(g, x, y) == kOccupied; };
  // Touch lines: [b - w, b]; goal lines: [a - w, a].
  EXPECT_TRUE(occ(3.0, b - eps));
  EXPECT_TRUE(occ(3.0, b - w + eps));
  EXPECT_FALSE(occ(3.0, b + eps));
  EXPECT_FALSE(occ(3.0, b - w - eps));
  EXPECT_TRUE(occ(-3.0, -b + eps));
  EXPECT_TRUE(occ(a - eps, 5.0));
  EXPECT_TRUE(occ(-a + w - eps, -5.0));
  EXPECT_FALSE(occ(a + eps, 5.0));
  // Centre line, centred on x = 0.
  EXPECT_TRUE(occ(0.04, 4.0));
  EXPECT_TRUE(occ(-0.06, 4.0));
  EXPECT_FALSE(occ(0.08, 4.0));
  EXPECT_FALSE(occ(-0.08, 4.0));
  // Centre circle: outer diameter 4 m; centre mark 0.15 m.
  EXPECT_TRUE(occ(2.0 - eps, 0.0));
  EXPECT_TRUE(occ(-(2.0 - w + eps), 0.0));
  EXPECT_TRUE(occ(1.94 * std::cos(0.7), 1.94 * std::sin(0.7)));
  EXPECT_FALSE(occ(2.0 + eps, 0.0));
  EXPECT_FALSE(occ(1.8, 0.0));
  EXPECT_TRUE(occ(0.06, 0.0));
  EXPECT_FALSE(occ(0.15, 0.0));
  // Penalty area: 6.9 wide, 2.25 deep; goal area 3.9 x 0.75.
  EXPECT_TRUE(occ(a - 2.25 + eps, 0.0));   // front line
  EXPECT_TRUE(occ(a - 2.25 + w - eps, 0.0));
  EXPECT_FALSE(occ(a - 2.25 - eps, 0.0));
  EXPECT_TRUE(occ(a - 1.0, 3.45 - eps));  // side line
  EXPECT_FALSE(occ(a - 1.0, 3.45 + eps));
  EXPECT_FALSE(occ(a - 2.25 - 0.2, 3.4));  // the side line ends at the front line
  EXPECT_TRUE(occ(-(a - 0.75 + eps), 0.0));
  EXPECT_TRUE(occ(-(a - 0.3), -(1.95 - eps)));
  EXPECT_FALSE(occ(-(a - 0.3), -(1.95 + eps)));
  // Penalty marks at 3.6 m from the goal line, 0.15 m across.
  EXPECT_TRUE(occ(a - 3.6, 0.0));
  EXPECT_TRUE(occ(-(a - 3.6) + 0.06, 0.0));
  EXPECT_FALSE(occ(a - 3.6 + 0.1, 0.0));
  // Corner arcs: radius 0.75 to the outer edge, inside the field only.
  const double r = 0.75 - w / 2;
  EXPECT_TRUE(occ(a - r * std::cos(0.8), b - r * std::sin(0.8)));
  EXPECT_TRUE(occ(-a + r * std::cos(0.3), -b + r * std::sin(0.3)));
  EXPECT_FALSE(occ(a - 0.4, b - 0.4));
  EXPECT_FALSE(occ(a + 0.3, b - 0.3));
  // The lines are five 0.025 m cells wide: count along a cut through the touch line.
  int across = 0;
  for (double y = 6.5; y < 7.5; y += 0.025) across += occ(3.0 + 0.0125, y + 0.0125);
  EXPECT_EQ(across, 5);
}

TEST(MslField, LabFieldIsNineBySix) {
  const MslMapSpec spec = loadMslFieldIni(PM_SOURCE_DIR "/configs/msl-field-lab.ini");
  EXPECT_DOUBLE_EQ(spec.field.length_m, 9.0);
  EXPECT_DOUBLE_EQ(spec.field.width_m, 6.0);
  const OccupancyGrid2D g = rasteriseMslField(spec.field, spec.resolution_m);
  EXPECT_EQ(stateAt(g, 4.5 - 0.05, 0.0), kOccupied);
  EXPECT_EQ(stateAt(g, 2.0, 3.0 - 0.05), kOccupied);
  EXPECT_EQ(stateAt(g, 2.0, 2.0), kFree);
}

TEST(MslField, BadIniKeysAndValuesAreConfigErrors) {
  const std::string dir = makeTempDir("mslbad");
  auto err = [&](const std::string& text) -> std::string {
    writeFile(dir + "/f.ini", text);
    try {
      loadMslFieldIni(dir + "/f.ini");
    } catch (const pm::io::InputError& e) {
      return e.what();
    }
    return "";
  };
  std::string e = err("[field]\nlength_m = 22\nlenght_m = 3\n");
  EXPECT_NE(e.find("lenght_m"), std::string::npos) << e;
  e = err("[field]\npenalty_area_width_m = 20\n");
  EXPECT_NE(e.find("penalty_area_width_m"), std::string::npos) << e;
  EXPECT_NE(e.find("line 2"), std::string::npos) << e;
  e = err("[field]\nline_width_m = -0.1\n");
  EXPECT_NE(e.find("line_width_m must be > 0"), std::string::npos) << e;
  e = err("[field]\n[map]\nresolution_m = 0\n");
  EXPECT_NE(e.find("resolution_m must be > 0"), std::string::npos) << e;
}

// ---------------------------------------------------------------- range scans

// A laser at (0.3, -0.2) in a 4 x 4 m square room (walls on x, y = +-2), 1440 beams
// (dense enough that every wall cell is hit).
std::vector<RangeScan> roomScans() {
  RangeScan s;
  s.laser_pose = {0.3, -0.2, 0.4};
  s.angle_start_rad = -pm::kPi;
  s.angle_step_rad = 2 * pm::kPi / 1440;
  s.range_max_m = 81.9;
  for (int i = 0; i < 1440; ++i) {
    const double a = s.laser_pose.theta + s.angle_start_rad + i * s.angle_step_rad;
    const double c = std::cos(a), sn = std::sin(a);
    const double tx = c > 0 ? (2 - 0.3) / c : c < 0 ? (-2 - 0.3) / c : 1e9;
    const double ty = sn > 0 ? (2 + 0.2) / sn : sn < 0 ? (-2 + 0.2) / sn : 1e9;
    s.ranges.push_back(float(std::min(tx, ty)));
  }
  s.ranges[0] = 81.9f;  // a "no return" beam
  s.ranges[1] = 0.0f;   // an invalid one
  return {s};
}

TEST(ScanGrid, WallsOccupiedInsideFreeBeyondUnknown) {
  const std::vector<RangeScan> scans = roomScans();
  ScanGridParams p;
  const auto geo = scanGridGeometry(scans, 0.05, p);
  // The room plus the 5 m cleared by the no-return beam plus the 1 m margin.
  EXPECT_LE(geo.origin_x, -2.0 - 1.0);
  const OccupancyGrid2D g = occupancyFromScans(scans, geo, p);
  ASSERT_GT(g.count(kOccupied), 100u);
  for (std::size_t i = 0; i < g.state.size(); ++i) {
    if (g.state[i] != kOccupied) continue;
    const int ix = int(i % geo.width), iy = int(i / geo.width);
    const double x = geo.cellCenterX(ix), y = geo.cellCenterY(iy);
    const double to_wall = std::min(std::abs(std::abs(x) - 2.0), std::abs(std::abs(y) - 2.0));
    EXPECT_LE(to_wall, 0.05 * 0.75) << x << "," << y;
  }
  EXPECT_EQ(stateAt(g, 1.0, 1.0), kFree);
  EXPECT_EQ(stateAt(g, -1.5, 0.5), kFree);
  for (const double y : {-1.5, -0.3, 0.01, 0.8, 1.7}) {  // the wall x = 2 is on a cell edge
    EXPECT_TRUE(stateAt(g, 1.975, y) == kOccupied || stateAt(g, 2.025, y) == kOccupied) << y;
  }
  EXPECT_EQ(stateAt(g, 2.5, 1.0), kUnknown);  // behind the wall
}

TEST(ScanGrid, NoReturnBeamsClearOnlyUpToTheLimit) {
  RangeScan s;
  s.laser_pose = {0, 0, 0};
  s.angle_step_rad = 0.01;
  s.range_max_m = 81.9;
  s.ranges = {81.9f};
  ScanGridParams p;
  p.free_range_m = 3.0;
  const auto geo = scanGridGeometry({s}, 0.1, p);
  const OccupancyGrid2D g = occupancyFromScans({s}, geo, p);
  EXPECT_EQ(g.count(kOccupied), 0u);
  EXPECT_EQ(stateAt(g, 2.85, 0.01), kFree);
  EXPECT_EQ(stateAt(g, 3.25, 0.01), kUnknown);
}

TEST(ScanGrid, RejectsZeroResolution) {
  EXPECT_THROW(scanGridGeometry(roomScans(), 0.0, {}), std::invalid_argument);
}

// ---------------------------------------------------------------- kinds and memory

TEST(SourceKind, ChosenByExtension) {
  EXPECT_EQ(sourceKindOf("a/b.simplemap.gz"), SourceKind::kMrptSimpleMap);
  EXPECT_EQ(sourceKindOf("b.simplemap"), SourceKind::kMrptSimpleMap);
  EXPECT_EQ(sourceKindOf("b.GRIDMAP.gz"), SourceKind::kMrptGridMap);
  EXPECT_EQ(sourceKindOf("map.yaml"), SourceKind::kRosYaml);
  EXPECT_EQ(sourceKindOf("map.pgm"), SourceKind::kImage);
  EXPECT_EQ(sourceKindOf("map.png"), SourceKind::kImage);
  EXPECT_EQ(sourceKindOf("intel.clf.bz2"), SourceKind::kCarmenLog);
  EXPECT_EQ(sourceKindOf("intel-corrected.log.gz"), SourceKind::kCarmenLog);
  EXPECT_EQ(sourceKindOf("x.log"), SourceKind::kCarmenLog);
  EXPECT_EQ(sourceKindOf("configs/msl-field-lab.ini"), SourceKind::kMslField);
  EXPECT_EQ(sourceKindOf("geb079.bt"), SourceKind::kOctoMap);
  EXPECT_THROW(sourceKindOf("map.jpg"), pm::io::InputError);
  EXPECT_THROW(sourceKindOf("noextension"), pm::io::InputError);
}

// The default layout follows the map's size: the dense cells up to 128 MB of them (8 Mi
// cells of 16 bytes), the blocks above; a layout asked for is the layout built.
TEST(Memory, TheAutomaticLayoutIsDenseUpTo128MBAndBlocksAbove) {
  BuildParams p;
  const std::size_t at_limit = std::size_t{128} << 20 >> 4;  // 8,388,608 cells
  EXPECT_EQ(layoutFor(at_limit, p), pm::field::FieldLayout::kDense16);
  EXPECT_EQ(layoutFor(at_limit + 1, p), pm::field::FieldLayout::kBlocks4);
  EXPECT_EQ(layoutFor(403'200'000, p), pm::field::FieldLayout::kBlocks4);  // 1 km² at 0.05 m
  p.field_layout = pm::field::FieldLayout::kDense16;
  EXPECT_EQ(layoutFor(403'200'000, p), pm::field::FieldLayout::kDense16);
  p.field_layout = pm::field::FieldLayout::kBlocks4;
  EXPECT_EQ(layoutFor(100, p), pm::field::FieldLayout::kBlocks4);
  // The blocks' build needs a quarter of the dense one's memory: a 1 km² site at 0.05 m
  // passes a 4 GB limit with them and not with the dense cells (16.6 GB).
  pm::field::GridGeometry2D g;
  g.width = g.height = 20080;
  g.resolution = 0.05;
  p.max_memory_mb = 4096;
  p.field_layout.reset();
  EXPECT_NO_THROW(checkMemory(g, p, "campus.png"));
  p.field_layout = pm::field::FieldLayout::kDense16;
  EXPECT_THROW(checkMemory(g, p, "campus.png"), MemoryLimitError);
}

TEST(Memory, LimitMessageSaysHowMuchIsNeeded) {
  BuildParams p;
  p.max_memory_mb = 1;
  pm::field::GridGeometry2D g;
  g.width = 1000;
  g.height = 1000;
  g.resolution = 0.01;
  try {
    checkMemory(g, p, "big.png");
    FAIL() << "expected MemoryLimitError";
  } catch (const MemoryLimitError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("1000 x 1000 cells"), std::string::npos) << m;
    EXPECT_NE(m.find(" MB"), std::string::npos) << m;
    EXPECT_NE(m.find("--max-memory-mb 1"), std::string::npos) << m;
  }
  p.max_memory_mb = 1e6;
  EXPECT_NO_THROW(checkMemory(g, p, "big.png"));
}

}  // namespace
}  // namespace pm::mapbuild
