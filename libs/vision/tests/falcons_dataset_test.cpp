// Real MSL line points (the Falcons frames in ../shared/datasets/msl/): Perfect Match
// against the field-line map that pm-map-build's MSL rasteriser makes localises each
// frame at the team's own solution from the team's starting guess, and global
// localisation without a guess finds it up to the field's 180-degree symmetry.
//
// Frames. The Falcons field frame (FCS) has x across the field (goal line direction, B)
// and y along it (A); a landmark p in the robot frame is at t + R(rz) p in the FCS
// (checked: at the team's pose the median point-to-line distance is 0.06 m this way and
// > 0.8 m with any other sign or quarter turn). This project's MSL frame has x along the
// field, so (X, Y) = (y_f, -x_f) and theta = rz - 90 deg; the robot-frame points are kept.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "pm/common/pose.hpp"
#include "pm/field/grid2d.hpp"
#include "pm/global/global_localizer.hpp"
#include "pm/mapbuild/msl_field.hpp"
#include "pm/match/perfect_match.hpp"
#include "pm_test_util.hpp"

using nlohmann::json;

namespace {

const std::string kDir = std::string(PM_SHARED_DATASETS) + "/msl/";

json load(const std::string& name) {
  std::ifstream in(kDir + name);
  EXPECT_TRUE(in.good()) << "missing dataset file " << kDir + name;
  json j;
  if (in.good()) in >> j;
  return j;
}

pm::Pose2D fromFalcons(const json& p) {
  const double x = p.value("x", 0.0), y = p.value("y", 0.0), rz = p.value("rz", 0.0);
  return {y, -x, pm::wrapAngle(rz - pm::kPi / 2)};
}

// The field model letters of the MSL rulebook, as the dataset gives them.
pm::mapbuild::MslFieldSpec specFromModel(const json& m) {
  pm::mapbuild::MslFieldSpec f;
  f.length_m = m.at("A");
  f.width_m = m.at("B");
  f.penalty_area_width_m = m.at("C");
  f.goal_area_width_m = m.at("D");
  f.penalty_area_length_m = m.at("E");
  f.goal_area_length_m = m.at("F");
  f.corner_arc_radius_m = m.at("G");
  f.centre_circle_diameter_m = m.at("H");
  f.penalty_mark_distance_m = m.at("I");
  f.mark_diameter_m = m.at("J");
  f.line_width_m = m.at("K");
  f.border_m = m.at("L");
  return f;
}

void expectSameField(const pm::mapbuild::MslFieldSpec& a, const pm::mapbuild::MslFieldSpec& b,
                     const std::string& what) {
  EXPECT_DOUBLE_EQ(a.length_m, b.length_m) << what;
  EXPECT_DOUBLE_EQ(a.width_m, b.width_m) << what;
  EXPECT_DOUBLE_EQ(a.penalty_area_width_m, b.penalty_area_width_m) << what;
  EXPECT_DOUBLE_EQ(a.goal_area_width_m, b.goal_area_width_m) << what;
  EXPECT_DOUBLE_EQ(a.penalty_area_length_m, b.penalty_area_length_m) << what;
  EXPECT_DOUBLE_EQ(a.goal_area_length_m, b.goal_area_length_m) << what;
  EXPECT_DOUBLE_EQ(a.corner_arc_radius_m, b.corner_arc_radius_m) << what;
  EXPECT_DOUBLE_EQ(a.centre_circle_diameter_m, b.centre_circle_diameter_m) << what;
  EXPECT_DOUBLE_EQ(a.penalty_mark_distance_m, b.penalty_mark_distance_m) << what;
  EXPECT_DOUBLE_EQ(a.mark_diameter_m, b.mark_diameter_m) << what;
  EXPECT_DOUBLE_EQ(a.line_width_m, b.line_width_m) << what;
}

struct Frame {
  std::string name;
  pm::PointCloud points;
  pm::Pose2D guess, expected;
  pm::mapbuild::MslFieldSpec field;
  std::string field_ini;  // the configs/ file with the same dimensions
  double tolerance_m = 0.1;
  bool symmetric = true;  // do the points fit the pose's 180-degree twin equally well?
};

Frame loadFrame(const std::string& name, const std::string& field_ini) {
  const json defaults = load("DefaultParams.json");
  const json j = load(name);
  Frame f;
  f.name = name;
  f.field_ini = field_ini;
  const json& lm = j.at("Input").at("landmarks");
  f.points.resize(3, Eigen::Index(lm.size()));
  for (std::size_t i = 0; i < lm.size(); ++i) {
    f.points.col(Eigen::Index(i)) << float(lm[i].at("x").get<double>()),
        float(lm[i].at("y").get<double>()), 0.0f;
  }
  f.guess = fromFalcons(j.at("Input").value("guess", json::object()));
  f.expected = fromFalcons(j.at("Output").at("candidates").at(0).at("pose"));
  json model = defaults.at("model");
  if (j.contains("Params") && j["Params"].contains("model")) model.update(j["Params"]["model"]);
  f.field = specFromModel(model);
  return f;
}

std::vector<Frame> frames() {
  std::vector<Frame> f = {
      loadFrame("test1_perfect_fit.json", "configs/msl-field-official.ini"),
      loadFrame("test2_shift_xy.json", "configs/msl-field-official.ini"),
      loadFrame("test3_grabs_r5_20191219_210335_bad_init.json", "configs/msl-field-18x12.ini")};
  // test2's points are test1's shifted by (1, 2) m, not re-generated: some no longer lie
  // on a line at the twin pose, so its twin is rightly worse.
  f[1].symmetric = false;
  // test1's points are exact: pose and twin both cost exactly 0, and METHOD §4.2.5's
  // "at most half the cost of every other" holds for 0 <= 0.5 x 0, so the global
  // localiser may choose there; the MSL tool's own twin check (docs/msl.md) catches it.
  f[0].symmetric = false;
  // Widened from 0.1 m for the real frame: the "expected" pose is the team's own solver
  // output (a simplex fit of a blurred line image), not ground truth. Perfect Match ends
  // 0.148 m / 1.3 deg from it at a pose with a lower METHOD §2 cost (asserted below) and
  // more points near a line: 119 vs 113 within 0.1 m of the 0.125 m line band; by an
  // independent point-to-centreline distance 128 vs 117 within 0.2 m, 84 vs 104 within
  // 0.1 m. The two objectives prefer poses 0.15 m apart across the field.
  f[2].tolerance_m = 0.2;
  return f;
}

struct Map {
  pm::field::OccupancyGrid2D occupancy;
  pm::field::GridField2D field;
};

// The map exactly as pm-map-build makes it from the field INI (after checking that the
// INI's dimensions are the dataset's).
Map buildMap(const Frame& f) {
  const auto spec = pm::mapbuild::loadMslFieldIni(std::string(PM_SOURCE_DIR) + "/" + f.field_ini);
  expectSameField(spec.field, f.field, f.name + " vs " + f.field_ini);
  Map m;
  m.occupancy = pm::mapbuild::rasteriseMslField(spec.field, spec.resolution_m);
  m.field = pm::field::GridField2D::build(m.occupancy, pm::field::FieldParams{});
  return m;
}

double headingErrorDeg(const pm::Pose2D& a, const pm::Pose2D& b) {
  return std::abs(pm::rad2deg(pm::wrapAngle(a.theta - b.theta)));
}
double positionError(const pm::Pose2D& a, const pm::Pose2D& b) { return std::hypot(a.x - b.x, a.y - b.y); }
pm::Pose2D turned(const pm::Pose2D& p) { return {-p.x, -p.y, pm::wrapAngle(p.theta + pm::kPi)}; }

}  // namespace

TEST(FalconsFrames, EachLocalisesAtTheTeamsSolutionFromTheirGuess) {
  for (const Frame& f : frames()) {
    const Map m = buildMap(f);
    pm::match::PerfectMatcher matcher;
    const auto r = matcher.match(m.field, f.points, f.guess);
    ASSERT_TRUE(r.ok()) << f.name << ": " << r.reason;
    EXPECT_LE(positionError(r.pose, f.expected), f.tolerance_m) << f.name;
    EXPECT_LE(headingErrorDeg(r.pose, f.expected), 2.0) << f.name;
    // Not a failed optimisation: the team's pose costs at least as much.
    EXPECT_LE(r.cost, matcher.evaluate(m.field, f.points, f.expected, false).cost + 1e-9) << f.name;
    std::printf("%s: %ld points, guess off by %.3f m / %.1f deg, result off by %.3f m / %.2f deg, "
                "inliers %.2f\n",
                f.name.c_str(), long(f.points.cols()), positionError(f.guess, f.expected),
                headingErrorDeg(f.guess, f.expected), positionError(r.pose, f.expected),
                headingErrorDeg(r.pose, f.expected), r.inlier_fraction);
  }
}

namespace {
// Global localisation on one frame seen again at 10 Hz by a robot standing still.
pm::global::GlobalLocalizer runGlobal(const Frame& f, const Map& m, std::optional<double> compass,
                                      int cycles, std::optional<pm::global::GlobalDecision>* out) {
  pm::global::GlobalParams gp;
  gp.off_free_time_s = 0;  // MSL: a robot stands on lines; they are not walls (configs/msl.ini)
  pm::global::GlobalLocalizer g(m.field, gp);
  g.start(m.occupancy, std::nullopt, compass.has_value());
  for (int k = 0; k < cycles && !g.decided(); ++k) {
    const double t = 0.1 * k;
    g.addOdometry(t, pm::Pose2D{});
    if (compass) g.addCompass(t, *compass);
    g.addScan(t, f.points);
  }
  *out = g.decision();
  return g;
}
}  // namespace

TEST(FalconsFrames, GlobalLocalisationWithACompassFindsTheTeamsPose) {
  for (const Frame& f : frames()) {
    const Map m = buildMap(f);
    // A compass 15 degrees off (a disturbed magnetometer) still tells the halves apart.
    std::optional<pm::global::GlobalDecision> d;
    runGlobal(f, m, f.expected.theta + pm::deg2rad(15), 200, &d);
    ASSERT_TRUE(d.has_value()) << f.name << ": no decision in 20 s";
    EXPECT_LE(positionError(d->pose, f.expected), f.tolerance_m) << f.name;
    EXPECT_LE(headingErrorDeg(d->pose, f.expected), 2.0) << f.name;
  }
}

TEST(FalconsFrames, WithoutACompassBothHalvesSurviveAndNoneIsChosen) {
  for (const Frame& f : frames()) {
    if (!f.symmetric) continue;
    const Map m = buildMap(f);
    std::optional<pm::global::GlobalDecision> d;
    const auto g = runGlobal(f, m, std::nullopt, 100, &d);
    // The field is symmetric under a half turn: the cost of the pose and of its twin are
    // equal, so METHOD §4.2.5's "half the cost of every other" never holds.
    EXPECT_FALSE(d.has_value()) << f.name << " chose a half silently";
    bool pose = false, twin = false;
    for (const auto& h : g.hypotheses()) {
      pose = pose || (positionError(h.pose, f.expected) < f.tolerance_m &&
                      headingErrorDeg(h.pose, f.expected) < 2);
      twin = twin || (positionError(h.pose, turned(f.expected)) < f.tolerance_m &&
                      headingErrorDeg(h.pose, turned(f.expected)) < 2);
    }
    EXPECT_TRUE(pose && twin) << f.name << ": the pose and its 180-degree twin are both live";
  }
}
