// The MSL scenario end to end in memory, against the simulator's ground truth: rendered
// camera images -> colour table -> transitions -> points -> the Localizer (tracking and
// global localisation with the compass), on the 18 x 12 m field at up to 3 m/s; and the
// field symmetry without a compass. Runs are short to keep ctest fast.
#include <gtest/gtest.h>

#include "pm/common/pose.hpp"
#include "pm/field/grid2d.hpp"
#include "pm/localize/localizer.hpp"
#include "pm/io/ini.hpp"
#include "pm/mapbuild/msl_field.hpp"
#include "pm/msl/camera.hpp"
#include "pm/msl/symmetry.hpp"
#include "pm/sim_msl/simulator.hpp"
#include "pm/vision/params.hpp"
#include "pm_test_util.hpp"

namespace {

struct MslSetup {
  pm::mapbuild::MslMapSpec spec;
  pm::field::OccupancyGrid2D occupancy;
  pm::field::GridField2D field;
  pm::vision::VisionParams vision;
};

const MslSetup& setup() {
  static const MslSetup s = [] {
    MslSetup x;
    x.spec = pm::mapbuild::loadMslFieldIni(std::string(PM_SOURCE_DIR) + "/configs/msl-field-18x12.ini");
    x.occupancy = pm::mapbuild::rasteriseMslField(x.spec.field, x.spec.resolution_m);
    x.field = pm::field::GridField2D::build(x.occupancy, pm::field::FieldParams{});
    pm::io::ConfigReader r(pm::io::IniDocument::load(std::string(PM_SOURCE_DIR) + "/configs/msl.ini"));
    pm::vision::readVisionParams(r, x.vision);
    return x;
  }();
  return s;
}

pm::localize::LocalizerParams localizerParams() {
  pm::localize::LocalizerParams p;
  p.global.off_free_time_s = 0;  // lines are not walls (configs/msl.ini)
  p.tracking.odometry.omnidirectional = true;
  return p;
}

double posErr(const pm::Pose2D& a, const pm::Pose2D& b) { return std::hypot(a.x - b.x, a.y - b.y); }
double headErrDeg(const pm::Pose2D& a, const pm::Pose2D& b) {
  return std::abs(pm::rad2deg(pm::wrapAngle(a.theta - b.theta)));
}

}  // namespace

TEST(MslSimulatedRun, CameraMirrorIsTheConfigsCalibration) {
  const auto a = pm::sim_msl::defaultMirror();
  const auto& b = setup().vision.mirror;
  ASSERT_EQ(a.calibration_radius_px.size(), b.calibration_radius_px.size());
  for (std::size_t i = 0; i < a.calibration_radius_px.size(); ++i) {
    EXPECT_DOUBLE_EQ(a.calibration_radius_px[i], b.calibration_radius_px[i]);
    EXPECT_NEAR(a.calibration_distance_m[i], b.calibration_distance_m[i], 1e-5);
  }
  EXPECT_EQ(a.centre_x_px, b.centre_x_px);
  EXPECT_EQ(a.centre_y_px, b.centre_y_px);
}

TEST(MslSimulatedRun, TrackingAtUpTo3MetresPerSecondMeetsThePaperTargets) {
  const MslSetup& s = setup();
  pm::sim_msl::MslSimParams sp;
  sp.seconds = 6;
  sp.seed = 7;
  pm::sim_msl::MslSimulator sim(s.spec.field, s.vision.mirror, sp);
  pm::msl::MslCamera cam(s.vision, pm::vision::ColourLut::fromHsvBoxes(s.vision.lut.boxes(),
                                                                       s.vision.lut.bits_per_channel));
  pm::localize::Localizer loc(s.field, s.occupancy, localizerParams());
  double sum_pos = 0, sum_head = 0, max_pos = 0, max_speed = 0;
  std::size_t n = 0, points = 0;
  for (std::size_t k = 0; k < sim.frameCount(); ++k) {
    const pm::sim_msl::SimFrame f = sim.frame(k);
    if (k == 0) loc.startTracking(f.truth);
    loc.addOdometry(f.t, f.odometry);
    loc.addCompass(f.t, f.compass_rad);
    const auto& scan = cam.process(f.image);
    const auto step = loc.addScan(f.t, scan.points);
    ASSERT_TRUE(step.pose_valid) << "frame " << k << ": " << step.note;
    const pm::Pose2D est = step.estimate.pose;
    sum_pos += posErr(est, f.truth);
    sum_head += headErrDeg(est, f.truth);
    max_pos = std::max(max_pos, posErr(est, f.truth));
    max_speed = std::max(max_speed, f.velocity.norm());
    points += scan.transitions.size();
    ++n;
  }
  const double mean_pos = sum_pos / n, mean_head = sum_head / n;
  std::printf("tracking: %zu frames, %.0f points per frame, max speed %.2f m/s: mean %.4f m / %.3f deg, "
              "max %.3f m\n", n, double(points) / n, max_speed, mean_pos, mean_head, max_pos);
  EXPECT_GT(max_speed, 2.9);
  EXPECT_LE(mean_pos, 0.03);
  EXPECT_LE(mean_head, 0.5);
  EXPECT_EQ(loc.state(), pm::localize::LocalizerState::kTracking);
}

namespace {
struct GlobalRun {
  bool decided = false;
  double t_decided = 0;
  pm::Pose2D decided_pose, truth_at_decision;
  bool ambiguous_flag = false;  // the symmetry check at the decision
  pm::msl::SymmetryCheck symmetry;
  bool region_tells_half = false;
  pm::Pose2D start_truth;
};

// A run started without a pose, global localisation from the first frame, 10 Hz frames.
// own_half: [global]'s prior region is the half of the field the truth starts in (x < 0 or
// x >= 0), as for a robot put on the field in its own half.
GlobalRun runGlobal(unsigned seed, bool use_compass, double seconds, bool own_half = false) {
  const MslSetup& s = setup();
  pm::sim_msl::MslSimParams sp;
  sp.seconds = seconds;
  sp.seed = seed;
  sp.frame_rate_hz = 10;
  pm::sim_msl::MslSimulator sim(s.spec.field, s.vision.mirror, sp);
  pm::msl::MslCamera cam(s.vision, pm::vision::ColourLut::fromHsvBoxes(s.vision.lut.boxes(),
                                                                       s.vision.lut.bits_per_channel));
  pm::sim_msl::SimFrame first = sim.frame(0);  // frames come in order, once each
  pm::localize::LocalizerParams lp = localizerParams();
  if (own_half) {
    // configs/msl.ini's pruning time: with the built-in 1 s a second of frames that fit
    // nowhere well prunes the true hypothesis (seed 110 here, at 1.0 s; the measurement
    // behind msl.ini's 2 s is in docs/global-localisation.md, "Deciding sooner").
    lp.global.prune_time_s = 2.0;
    pm::msl::setOwnHalfAsPrior(lp.global, first.truth.x);
  }
  pm::localize::Localizer loc(s.field, s.occupancy, lp);
  loc.startGlobal(std::nullopt, use_compass);
  GlobalRun out;
  out.start_truth = first.truth;
  for (std::size_t k = 0; k < sim.frameCount() && !out.decided; ++k) {
    const pm::sim_msl::SimFrame f = k == 0 ? std::move(first) : sim.frame(k);
    loc.addOdometry(f.t, f.odometry);
    if (use_compass) loc.addCompass(f.t, f.compass_rad);
    const auto& scan = cam.process(f.image);
    const auto step = loc.addScan(f.t, scan.points);
    if (step.global && step.global->decision) {
      out.decided = true;
      out.t_decided = f.t;
      out.decided_pose = step.global->decision->pose;
      out.truth_at_decision = f.truth;
      out.symmetry = pm::msl::checkSymmetry(s.field, scan.points, out.decided_pose);
      out.region_tells_half =
          pm::msl::regionTellsTheHalf(step.global->decision->start_pose, lp.global);
    }
  }
  return out;
}
}  // namespace

TEST(MslSimulatedRun, GlobalLocalisationWithTheCompassIsRightFrom10RandomStarts) {
  for (unsigned seed = 101; seed <= 110; ++seed) {
    const GlobalRun r = runGlobal(seed, true, 10.0);
    ASSERT_TRUE(r.decided) << "seed " << seed << ": no decision in 10 s";
    std::printf("seed %u: decided after %.1f s, %.3f m / %.2f deg from the truth\n", seed, r.t_decided,
                posErr(r.decided_pose, r.truth_at_decision), headErrDeg(r.decided_pose, r.truth_at_decision));
    EXPECT_LE(posErr(r.decided_pose, r.truth_at_decision), 0.2) << seed;
    EXPECT_LE(headErrDeg(r.decided_pose, r.truth_at_decision), 3.0) << seed;
  }
}

TEST(MslSimulatedRun, WithoutCompassTheHalvesCannotBeToldApart) {
  // Line points alone: the pose and its half-turn twin fit equally, so no decision is
  // taken, or one taken is flagged as ambiguous by the twin check (pm-localize reports it).
  const GlobalRun r = runGlobal(103, false, 6.0);
  if (r.decided) {
    EXPECT_TRUE(r.symmetry.ambiguous) << "cost " << r.symmetry.cost << " twin " << r.symmetry.twin_cost;
  }
  // And on a frame at the true pose, the twin check says so as well.
  const MslSetup& s = setup();
  pm::sim_msl::MslSimParams sp;
  sp.seconds = 0.1;
  sp.seed = 5;
  pm::sim_msl::MslSimulator sim(s.spec.field, s.vision.mirror, sp);
  pm::msl::MslCamera cam(s.vision, pm::vision::ColourLut::fromHsvBoxes(s.vision.lut.boxes(),
                                                                       s.vision.lut.bits_per_channel));
  const auto f = sim.frame(0);
  const auto c = pm::msl::checkSymmetry(s.field, cam.process(f.image).points, f.truth);
  EXPECT_TRUE(c.ambiguous) << "cost " << c.cost << " twin " << c.twin_cost;
}

TEST(MslSimulatedRun, WithoutCompassTheOwnHalfAsPriorRegionDecidesTheTrueHalf) {
  // The half a robot is put on the field in tells the twins apart: the hypotheses are laid
  // there only, and the decision is the truth, not its twin, on every start (issue 27; the
  // same seeds as the compass test). Where its start is clear of the halfway line the
  // region tells the half, so pm-localize does not flag the decision.
  for (unsigned seed = 101; seed <= 110; ++seed) {
    const GlobalRun r = runGlobal(seed, false, 10.0, true);
    ASSERT_TRUE(r.decided) << "seed " << seed << ": no decision in 10 s";
    std::printf("seed %u (starts at x = %.2f m): decided after %.1f s, %.3f m / %.2f deg from the "
                "truth%s\n", seed, r.start_truth.x, r.t_decided,
                posErr(r.decided_pose, r.truth_at_decision),
                headErrDeg(r.decided_pose, r.truth_at_decision),
                r.region_tells_half ? "" : " (within the margin of the halfway line: not told)");
    EXPECT_LE(posErr(r.decided_pose, r.truth_at_decision), 0.2) << seed;
    EXPECT_LE(headErrDeg(r.decided_pose, r.truth_at_decision), 3.0) << seed;
    // Told exactly when the twin's start (mirrored across the halfway line) lies more than
    // prior_margin_m (1 m) outside the half: seed 101 starts 0.88 m from the line.
    EXPECT_EQ(r.region_tells_half, std::abs(r.start_truth.x) > 1.0) << seed;
  }
}
