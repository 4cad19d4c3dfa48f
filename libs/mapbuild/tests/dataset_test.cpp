// Real maps: the radish corrected logs against their corrected-map pictures, and MRPT's
// demo simplemap. Missing data is a failure (CONVENTIONS §5).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "pm/common/pose.hpp"
#include "pm/io/compressed.hpp"
#include "pm/io/error.hpp"
#include "pm/mapbuild/build.hpp"
#include "pm/mapfile/pmmap.hpp"
#include "test_util.hpp"

namespace pm::mapbuild {
namespace {

bool requireFile(const std::string& path) {
  if (std::filesystem::exists(path)) return true;
  ADD_FAILURE() << "dataset file missing: " << path;
  return false;
}

struct Point {
  double x, y;
};

std::vector<Point> occupiedPoints(const pm::field::OccupancyGrid2D& g) {
  std::vector<Point> pts;
  for (int iy = 0; iy < g.geometry.height; ++iy) {
    for (int ix = 0; ix < g.geometry.width; ++ix) {
      if (g.isOccupied(ix, iy)) {
        pts.push_back({g.geometry.cellCenterX(ix), g.geometry.cellCenterY(iy)});
      }
    }
  }
  return pts;
}

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, std::size_t(q * (v.size() - 1)))];
}

// The pictures carry no georeferencing: world -> pixel is found by a search over scale
// and offset (north up, no rotation), started from matching the robust bounding boxes
// of our occupied cells and of the picture's dark pixels.
struct Registration {
  // col = col0 + scale (x - cx), row = row0 - scale * aspect (y - cy)
  double scale = 0, aspect = 1, rot = 0, col0 = 0, row0 = 0, cx = 0, cy = 0;
  void map(const Point& p, int* c, int* r) const {
    const double dx = p.x - cx, dy = p.y - cy;
    const double u = std::cos(rot) * dx - std::sin(rot) * dy;
    const double v = std::sin(rot) * dx + std::cos(rot) * dy;
    *c = int(std::lround(col0 + scale * u));
    *r = int(std::lround(row0 - scale * aspect * v));
  }
  double precision = 0;  // fraction of our occupied cells on a dark pixel (<= 1 px)
};

Registration registerToPicture(const std::vector<Point>& pts, const cv::Mat& grey) {
  cv::Mat not_dark = grey >= 200;  // walls are anti-aliased greys, free space ~255
  cv::Mat dist;
  cv::distanceTransform(not_dark, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  std::vector<double> xs, ys, cols, rows;
  for (const Point& p : pts) {
    xs.push_back(p.x);
    ys.push_back(p.y);
  }
  for (int r = 0; r < grey.rows; ++r) {
    for (int c = 0; c < grey.cols; ++c) {
      if (grey.at<uchar>(r, c) < 200) {
        cols.push_back(c);
        rows.push_back(r);
      }
    }
  }
  const double wx = percentile(xs, 0.995) - percentile(xs, 0.005);
  const double wy = percentile(ys, 0.995) - percentile(ys, 0.005);
  const double wc = percentile(cols, 0.995) - percentile(cols, 0.005);
  const double wr = percentile(rows, 0.995) - percentile(rows, 0.005);
  Registration base;
  base.scale = 0.5 * (wc / wx + wr / wy);
  base.cx = 0.5 * (percentile(xs, 0.995) + percentile(xs, 0.005));
  base.cy = 0.5 * (percentile(ys, 0.995) + percentile(ys, 0.005));
  base.col0 = 0.5 * (percentile(cols, 0.995) + percentile(cols, 0.005));
  base.row0 = 0.5 * (percentile(rows, 0.995) + percentile(rows, 0.005));

  std::vector<Point> sample;  // every 4th cell is plenty
  for (std::size_t i = 0; i < pts.size(); i += 4) sample.push_back(pts[i]);
  auto score = [&](const Registration& t) {
    std::size_t good = 0;
    for (const Point& p : sample) {
      int c, r;
      t.map(p, &c, &r);
      good += c >= 0 && r >= 0 && c < dist.cols && r < dist.rows && dist.at<float>(r, c) <= 1.0f;
    }
    return double(good) / sample.size();
  };
  // Coarse (scale +-30 %, offset +-20 px), then fine around the best.
  Registration best = base;
  best.precision = score(base);
  struct Range {
    double half, step;
  };
  // Exhaustive search around `around`: relative scale, relative aspect, rotation (rad),
  // column and row offset (px).
  auto search = [&](const Registration& around, Range ds, Range da, Range dq, Range d) {
    Registration found = best;
    for (double s1 = -ds.half; s1 <= ds.half + 1e-9; s1 += ds.step) {
      for (double a1 = -da.half; a1 <= da.half + 1e-9; a1 += da.step) {
        for (double q1 = -dq.half; q1 <= dq.half + 1e-9; q1 += dq.step) {
          for (double dc = -d.half; dc <= d.half + 1e-9; dc += d.step) {
            for (double dr = -d.half; dr <= d.half + 1e-9; dr += d.step) {
              Registration t = around;
              t.scale = around.scale * (1 + s1);
              t.aspect = around.aspect * (1 + a1);
              t.rot = around.rot + q1;
              t.col0 = around.col0 + dc;
              t.row0 = around.row0 + dr;
              t.precision = score(t);
              if (t.precision > found.precision) found = t;
            }
          }
        }
      }
    }
    best = found;
  };
  // Coarse to fine. The pictures turn out rotated by a few degrees against the logged
  // poses and resized to ~200 px without keeping the aspect ratio exactly, so rotation
  // and aspect are searched too.
  const double deg = pm::kPi / 180;
  search(base, {0.30, 0.02}, {0, 1}, {0, 1}, {20, 1.0});
  search(best, {0.04, 0.01}, {0, 1}, {6 * deg, 0.5 * deg}, {4, 1.0});
  search(best, {0.01, 0.0025}, {0.02, 0.005}, {0.5 * deg, 0.125 * deg}, {1, 0.5});
  return best;
}

// Fraction of the picture's clearly dark pixels with one of our occupied cells within
// 1.5 px: the walls of the picture that our map has.
double recall(const std::vector<Point>& pts, const cv::Mat& grey, const Registration& t) {
  cv::Mat ours(grey.size(), CV_8U, cv::Scalar(255));
  for (const Point& p : pts) {
    int c, r;
    t.map(p, &c, &r);
    if (c >= 0 && r >= 0 && c < ours.cols && r < ours.rows) ours.at<uchar>(r, c) = 0;
  }
  cv::Mat dist;
  cv::distanceTransform(ours, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  std::size_t dark = 0, hit = 0;
  for (int r = 0; r < grey.rows; ++r) {
    for (int c = 0; c < grey.cols; ++c) {
      if (grey.at<uchar>(r, c) >= 128) continue;
      ++dark;
      hit += dist.at<float>(r, c) <= 1.5f;
    }
  }
  return dark ? double(hit) / dark : 0.0;
}

void checkAgainstPicture(const std::string& log, const std::string& png, double min_precision,
                         double min_recall) {
  if (!requireFile(log) || !requireFile(png)) return;
  BuildParams p;
  p.resolution_m = 0.1;
  const SourceGrid grid = loadSourceGrid(log, p);
  const std::vector<Point> pts = occupiedPoints(grid.occupancy);
  ASSERT_GT(pts.size(), 1000u);
  const cv::Mat grey = cv::imread(png, cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(grey.empty()) << png;

  const Registration t = registerToPicture(pts, grey);
  const double rec = recall(pts, grey, t);
  if (std::getenv("PM_DEBUG_OVERLAY")) {
    cv::Mat big;
    cv::cvtColor(grey, big, cv::COLOR_GRAY2BGR);
    cv::resize(big, big, {}, 4, 4, cv::INTER_NEAREST);
    for (const Point& q : pts) {
      Registration t4 = t;
      t4.scale *= 4;
      t4.col0 = 4 * t.col0 + 1.5;
      t4.row0 = 4 * t.row0 + 1.5;
      int c, r;
      t4.map(q, &c, &r);
      if (c >= 0 && r >= 0 && c < big.cols && r < big.rows) big.at<cv::Vec3b>(r, c) = {0, 0, 255};
    }
    cv::imwrite(std::string(std::getenv("PM_DEBUG_OVERLAY")) + "/" +
                std::filesystem::path(png).filename().string(), big);
  }
  ::testing::Test::RecordProperty("precision", std::to_string(t.precision));
  ::testing::Test::RecordProperty("recall", std::to_string(rec));
  ::testing::Test::RecordProperty("metres_per_pixel", std::to_string(1.0 / t.scale));
  ::testing::Test::RecordProperty("aspect", std::to_string(t.aspect));
  ::testing::Test::RecordProperty("rotation_deg", std::to_string(t.rot * 180 / pm::kPi));
  std::ostringstream how;
  how << "m/px " << 1.0 / t.scale << " aspect " << t.aspect << " rotation "
      << t.rot * 180 / pm::kPi << " deg";
  EXPECT_GE(t.precision, min_precision) << how.str();
  EXPECT_GE(rec, min_recall) << how.str();

  // Spot check: the walls match in each quarter of the picture, not only on average.
  cv::Mat not_dark = grey >= 200, dist;
  cv::distanceTransform(not_dark, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  std::size_t good[4] = {0, 0, 0, 0}, all[4] = {0, 0, 0, 0};
  for (const Point& q : pts) {
    int c, r;
    t.map(q, &c, &r);
    if (c < 0 || r < 0 || c >= dist.cols || r >= dist.rows) continue;
    const int k = (c >= dist.cols / 2) + 2 * (r >= dist.rows / 2);
    ++all[k];
    good[k] += dist.at<float>(r, c) <= 1.0f;
  }
  for (int k = 0; k < 4; ++k) {
    ASSERT_GT(all[k], 100u) << "quarter " << k;
    EXPECT_GE(double(good[k]) / all[k], min_precision - 0.05) << "quarter " << k;
  }

  // Control: the same search against the mirrored picture must do clearly worse, or the
  // score above says nothing about the map.
  cv::Mat mirrored;
  cv::flip(grey, mirrored, 1);
  const Registration m = registerToPicture(pts, mirrored);
  EXPECT_LT(m.precision, t.precision - 0.15) << "mirrored " << m.precision;
}

TEST(RadishMaps, IntelCorrectedLogMatchesItsPicture) {
  checkAgainstPicture(PM_SHARED_DATASETS "/radish/intel-corrected.log.gz",
                      PM_SHARED_DATASETS "/radish/intel-corrected.png", 0.9, 0.9);
}

TEST(RadishMaps, Fr079CorrectedLogMatchesItsPicture) {
  checkAgainstPicture(PM_SHARED_DATASETS "/radish/freiburg-079-corrected.log.gz",
                      PM_SHARED_DATASETS "/radish/freiburg-079-corrected.png", 0.9, 0.9);
}

TEST(RadishMaps, IntelMapRoundTripsThroughTheFile) {
  const std::string log = PM_SHARED_DATASETS "/radish/intel-corrected.log.gz";
  if (!requireFile(log)) return;
  BuildParams p;
  p.resolution_m = 0.05;
  const pm::mapfile::MapData m = buildMap(log, p);
  const std::string dir = test::makeTempDir("intel");
  pm::mapfile::writePmMap(dir + "/intel.pmmap", m);
  const pm::mapfile::MapData back = pm::mapfile::readPmMap(dir + "/intel.pmmap");
  EXPECT_EQ(back.occupancy.state, m.occupancy.state);
  EXPECT_EQ(back.field.geometry().cells(), m.field.geometry().cells());
  // The building is about 40 x 40 m (radish's Intel lab).
  const auto& g = m.field.geometry();
  EXPECT_GT(g.width * g.resolution, 35.0);
  EXPECT_LT(g.width * g.resolution, 50.0);
}

TEST(MrptMaps, LocalizationDemoSimplemapBuilds) {
  const std::string path = "/usr/share/mrpt/datasets/localization_demo.simplemap.gz";
  if (!requireFile(path)) return;
  BuildParams p;
  p.resolution_m = 0.05;
  const pm::mapfile::MapData m = buildMap(path, p);
  EXPECT_GT(m.occupancy.count(pm::field::kOccupied), 1000u);
  EXPECT_GT(m.occupancy.count(pm::field::kFree), 10000u);
  EXPECT_TRUE(m.meta.source.find("72 keyframes") != std::string::npos) << m.meta.source;
  // MRPT's own test ends localization_demo near (15.89, -10.0): that spot is mapped.
  pm::field::Sample s;
  EXPECT_TRUE(m.field.sampleAt(15.89f, -10.0f, &s));
}

TEST(MrptMaps, GridmapLoadsAtItsOwnResolution) {
  const std::string path = "/usr/share/mrpt/datasets/2006-MalagaCampus.gridmap.gz";
  if (!requireFile(path)) return;
  const SourceGrid g = loadSourceGrid(path, BuildParams{});
  EXPECT_NEAR(g.occupancy.geometry.resolution, 0.08, 1e-6);
  EXPECT_GT(g.occupancy.count(pm::field::kOccupied), 1000u);
}

// Issue 13: the memory limit is checked before MRPT deserialises or builds a grid. A
// gridmap whose header claims 100000 x 100000 cells (10 GB for MRPT alone) is refused
// from its header; a simplemap gridded at 1 mm is refused from its keyframes' extent,
// before COccupancyGridMap2D::loadFromSimpleMap allocates.
TEST(MrptMaps, MemoryLimitIsCheckedBeforeMrptAllocates) {
  const std::string dir = test::makeTempDir("mrptbig");
  const std::string grid = "/usr/share/mrpt/datasets/2006-MalagaCampus.gridmap.gz";
  if (requireFile(grid)) {
    std::string bytes = io::readWholeFile(grid);
    ASSERT_EQ(bytes.compare(1, 19, "COccupancyGridMap2D"), 0);
    const auto put = [&bytes](std::size_t off, auto v) { std::memcpy(&bytes[off], &v, sizeof v); };
    float x0, y0, res;
    std::memcpy(&x0, &bytes[30], 4);
    std::memcpy(&y0, &bytes[38], 4);
    std::memcpy(&res, &bytes[46], 4);
    put(22, std::uint32_t{100000});
    put(26, std::uint32_t{100000});
    put(34, static_cast<float>(x0 + 100000 * res));
    put(42, static_cast<float>(y0 + 100000 * res));
    test::writeFile(dir + "/huge.gridmap", bytes.substr(0, 4096));  // and cut short
    try {
      loadSourceGrid(dir + "/huge.gridmap", BuildParams{});
      ADD_FAILURE() << "a gridmap of 10^10 cells was accepted";
    } catch (const MemoryLimitError& e) {
      EXPECT_NE(std::string(e.what()).find("100000 x 100000"), std::string::npos) << e.what();
    }
  }
  const std::string sm = "/usr/share/mrpt/datasets/localization_demo.simplemap.gz";
  if (requireFile(sm)) {
    BuildParams p;
    p.resolution_m = 0.001;
    try {
      loadSourceGrid(sm, p);
      ADD_FAILURE() << "a simplemap at 1 mm was gridded";
    } catch (const MemoryLimitError& e) {
      EXPECT_NE(std::string(e.what()).find("more than --max-memory-mb"), std::string::npos)
          << e.what();
    }
  }
}

TEST(MrptMaps, TruncatedFilesAreInputErrors) {
  const std::string dir = test::makeTempDir("mrptcut");
  for (const std::string name :
       {"localization_demo.simplemap.gz", "2006-MalagaCampus.gridmap.gz"}) {
    const std::string path = "/usr/share/mrpt/datasets/" + name;
    if (!requireFile(path)) continue;
    const std::string bytes = test::readFile(path);
    test::writeFile(dir + "/" + name, bytes.substr(0, bytes.size() / 3));
    try {
      loadSourceGrid(dir + "/" + name, BuildParams{});
      ADD_FAILURE() << name << ": a truncated file was accepted";
    } catch (const pm::io::InputError& e) {
      EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace pm::mapbuild
