// The window of scans (GlobalParams::window_scans, issue 27): a window that holds no older
// scan is the cycle of one scan, bit for bit; an older scan's point lands where an
// independent rigid transform puts it; and two look-alike places that only the robot's
// recent past tells apart separate with the window and not with the current scan alone.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "pm/global/global_localizer.hpp"
#include "pm/sim/world.hpp"
#include "sim_drive.hpp"

namespace pm::global {
namespace {

using test::path;
using test::rooms;

std::vector<GlobalCycle> runRooms(const GlobalParams& gp, double max_s) {
  GlobalLocalizer g(rooms().field, gp);
  std::vector<GlobalCycle> cycles;
  const auto& p = path();
  g.addOdometry(p[0].t, p[0].odometry);
  g.start(rooms().occ, {}, /*use_compass=*/false);
  for (std::size_t k = 0; k < p.size() && p[k].t - p[0].t <= max_s; ++k) {
    g.addOdometry(p[k].t, p[k].odometry);
    const auto seed = static_cast<std::uint32_t>(k);
    cycles.push_back(
        g.addScan(p[k].t, sim::simulateScan(rooms().world, p[k].truth, test::scanParams(seed))));
    if (cycles.back().decision) break;
  }
  return cycles;
}

// window_scans = 1 is the cycle without a window. The oracle: a localiser with a window
// of 4 scans none of which is ever young enough to be used (window_max_age_s = 0, the
// scans are 0.1 s apart) goes through the window's bookkeeping and must match every
// cycle of the one-scan localiser exactly (== on doubles), to the same decision.
TEST(GlobalWindow, AWindowWithoutOlderScansGivesTheCyclesOfOneScan) {
  GlobalParams one;
  one.threads = 1;
  GlobalParams empty = one;
  empty.window_scans = 4;
  empty.window_max_age_s = 0.0;
  const std::vector<GlobalCycle> a = runRooms(one, 30.0), b = runRooms(empty, 30.0);
  ASSERT_TRUE(a.back().decision) << "the comparison must reach a decision";
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t c = 0; c < a.size(); ++c) {
    const std::string at = "cycle " + std::to_string(c);
    EXPECT_EQ(a[c].live, b[c].live) << at;
    EXPECT_EQ(a[c].killed, b[c].killed) << at;
    EXPECT_EQ(a[c].merged, b[c].merged) << at;
    EXPECT_EQ(a[c].points, b[c].points) << at;
    EXPECT_EQ(a[c].note, b[c].note) << at;
    ASSERT_EQ(a[c].hypotheses.size(), b[c].hypotheses.size()) << at;
    for (std::size_t i = 0; i < a[c].hypotheses.size(); ++i) {
      const HypothesisSnapshot &ha = a[c].hypotheses[i], &hb = b[c].hypotheses[i];
      EXPECT_EQ(ha.pose.x, hb.pose.x) << at;
      EXPECT_EQ(ha.pose.y, hb.pose.y) << at;
      EXPECT_EQ(ha.pose.theta, hb.pose.theta) << at;
      EXPECT_EQ(ha.cost, hb.cost) << at;
      EXPECT_EQ(ha.state, hb.state) << at;
    }
  }
  ASSERT_TRUE(b.back().decision);
  EXPECT_EQ(a.back().decision->pose.x, b.back().decision->pose.x);
  EXPECT_EQ(a.back().decision->pose.y, b.back().decision->pose.y);
  EXPECT_EQ(a.back().decision->pose.theta, b.back().decision->pose.theta);
  // And a window that does hold older scans changes the costs (the comparison above is
  // not vacuous).
  GlobalParams three = one;
  three.window_scans = 3;
  const std::vector<GlobalCycle> w = runRooms(three, 2.0);
  ASSERT_GT(w.size(), 3u);
  EXPECT_GT(w[3].points, a[3].points) << "3 scans' points at the 4th cycle";
}

// An older scan's point, composed into the current robot frame by the odometry, against
// Eigen's rigid transforms: T(now)^-1 * T(then) * p, in double.
TEST(GlobalWindow, AComposedPointLandsWhereAnIndependentTransformPutsIt) {
  const Pose2D now{3.0, -2.0, 2.5}, then{-1.5, 4.0, -0.7};
  PointCloud pts(3, 3);
  pts << 1.0f, -2.5f, 10.0f, 0.5f, 3.0f, -7.0f, 0.0f, 1.2f, -0.4f;
  PointCloud out = PointCloud::Zero(3, 5);
  composeInto(now, then, pts, out, 2);
  const auto iso = [](const Pose2D& p) {
    return Eigen::Translation2d(p.x, p.y) * Eigen::Rotation2Dd(p.theta);
  };
  const Eigen::Isometry2d rel(iso(now).inverse() * iso(then));
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector2d want = rel * pts.col(i).head<2>().cast<double>();
    EXPECT_NEAR(out(0, 2 + i), want.x(), 1e-5) << "point " << i;
    EXPECT_NEAR(out(1, 2 + i), want.y(), 1e-5) << "point " << i;
    EXPECT_EQ(out(2, 2 + i), pts(2, i)) << "z is kept";
  }
  EXPECT_EQ(out.col(0).norm(), 0.0f) << "columns before `at` untouched";
  EXPECT_EQ(out.col(1).norm(), 0.0f);
}

// Two 20 x 2 m corridors, 10 m apart, the same but for a box on corridor A's left wall
// at x in [3, 4]. The robot drives along A at 0.5 m/s with a 150 deg laser looking ahead:
// once it has passed the box, its scan is the same in both corridors, and only where it
// was a second ago (the box in its older scans) tells them apart. Two hypotheses, one at
// the truth and one at its look-alike 10 m away; the margin view without the low-pass
// (margin_window_s = 0) is each cycle's cost ratio.
struct Corridors {
  sim::World world;
  field::OccupancyGrid2D occ;
  field::GridField2D field;
  static sim::World make() {
    sim::World w;
    w.addBox(0.0, 0.0, 20.0, 2.0);
    w.addBox(0.0, 10.0, 20.0, 12.0);
    w.addBox(3.0, 1.4, 4.0, 2.0, /*solid=*/true);
    return w;
  }
  Corridors() : world(make()), occ(sim::rasterize(world, 0.05, 1.0)),
                field(field::GridField2D::build(occ, {2.0})) {}
};

struct RatioAt {
  double t = 0.0;
  double ratio = 1.0;
  double best_y = 0.0;
  bool box_in_view = false;
};

std::vector<RatioAt> driveCorridor(const Corridors& c, int window_scans) {
  GlobalParams gp;
  gp.threads = 1;
  gp.window_scans = window_scans;
  gp.margin_window_s = 0.0;
  gp.prune_cost_ratio = 1000.0;  // both hypotheses stay: the ratio is what is compared
  gp.prune_cost_margin = 1000.0;
  gp.score_rule = false;
  gp.margin_min_time_s = 1000.0;  // no decision: the view is traced
  GlobalLocalizer g(c.field, gp);
  sim::ScanParams sp;
  sp.fov_rad = deg2rad(150.0);
  sp.beams = 151;
  sp.range_noise_sigma_m = 0.01;  // a floor under every cost, the same in both corridors
  std::vector<RatioAt> out;
  const Pose2D start{1.0, 1.0, 0.0};
  g.addOdometry(0.0, {});
  g.addCompass(0.0, 0.0);
  g.start(std::vector<Eigen::Vector2d>{{1.0, 1.0}, {1.0, 11.0}}, {}, /*use_compass=*/true);
  for (int k = 0; k <= 80; ++k) {
    const double t = 0.1 * k;
    const Pose2D truth{start.x + 0.5 * t, start.y, 0.0};
    g.addOdometry(t, between(start, truth));
    g.addCompass(t, 0.0);
    sp.seed = static_cast<std::uint32_t>(k + 1);
    const PointCloud scan = sim::simulateScan(c.world, truth, sp);
    RatioAt r;
    r.t = t;
    for (Eigen::Index i = 0; i < scan.cols(); ++i) {  // the box's faces, from the truth
      const Pose2D w = compose(truth, {scan(0, i), scan(1, i), 0.0});
      r.box_in_view |= w.x > 2.95 && w.x < 4.05 && w.y > 1.35 && w.y < 1.95;
    }
    const GlobalCycle cyc = g.addScan(t, scan);
    EXPECT_EQ(cyc.live, 2u) << "t " << t;
    if (cyc.margin) {
      r.ratio = cyc.margin->ratio;
      r.best_y = cyc.margin->best_pose.y;
    }
    out.push_back(r);
  }
  return out;
}

TEST(GlobalWindow, LookAlikePlacesSeparateWithTheWindowAndNotWithOneScan) {
  const Corridors c;
  const std::vector<RatioAt> one = driveCorridor(c, 1), ten = driveCorridor(c, 10);
  ASSERT_EQ(one.size(), ten.size());
  // The last scan that saw the box; the cycles checked are the next 0.5 s, within the
  // 10-scan window (1 s) of it.
  std::optional<double> last_seen;
  for (const RatioAt& r : one) {
    if (r.box_in_view) last_seen = r.t;
  }
  ASSERT_TRUE(last_seen) << "the box must be seen at first";
  ASSERT_LT(*last_seen, 6.0) << "and passed before the end";
  int checked = 0;
  for (std::size_t k = 0; k < one.size(); ++k) {
    if (one[k].t <= *last_seen + 0.05 || one[k].t > *last_seen + 0.55) continue;
    ++checked;
    const std::string at = "t " + std::to_string(one[k].t);
    EXPECT_GT(one[k].ratio, 0.9) << at << ": one scan cannot tell the corridors apart";
    EXPECT_LT(ten[k].ratio, 0.25) << at << ": the window can (the margin rule's 0.25)";
    EXPECT_NEAR(ten[k].best_y, 1.0, 0.1) << at << ": and its best is corridor A";
  }
  EXPECT_GE(checked, 4);
}

}  // namespace
}  // namespace pm::global
