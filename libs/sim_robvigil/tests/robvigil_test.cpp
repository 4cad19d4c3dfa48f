// RobVigil end to end on simulated runs in geb079.bt (docs/accuracy.md): tracking in a
// crowd, the tilting laser against the planar laser on the same runs, global
// localisation from ten start poses with and without the compass. Runs are 20 s (200
// scans) so the suite stays fast; the figures are printed for the docs.
#include "robvigil_run.hpp"

#include <cstdio>

namespace pm::robvigil_test {
namespace {

void print(const char* what, int people, const RunResult& r) {
  std::printf("%-8s people %2d: mean %.4f m %.3f deg, max %.3f m, lost %.1f s, %.0f points/scan\n",
              what, people, r.mean_pos_m, r.mean_head_deg, r.max_pos_m, r.lost_s, r.mean_points);
}

TEST(RobVigil, TracksWithin2cmAnd03DegAmong20People) {
  const RunResult r = localise(simulated({20, 20.0, 1}), true, false, true);
  print("tilting", 20, r);
  ASSERT_EQ(r.pose_steps, r.scans);
  EXPECT_LE(r.mean_pos_m, 0.02);
  EXPECT_LE(r.mean_head_deg, 0.3);
  EXPECT_LT(r.max_pos_m, 0.15);  // no divergence
  EXPECT_EQ(r.lost_s, 0.0);
}

TEST(RobVigil, TiltingLaserAbove18mBeatsThePlanarLaserInACrowd) {
  for (int people : {0, 10, 20, 40}) {
    const std::string dir = simulated({people, 20.0, 1});
    const RunResult tilt = localise(dir, true, false, true);
    const RunResult planar = localise(dir, false, false, true);
    print("tilting", people, tilt);
    print("planar", people, planar);
    EXPECT_EQ(tilt.lost_s, 0.0) << people << " people";
    if (people >= 20) {
      // The crowd hides the planar laser's walls; the building above 1.8 m stays.
      EXPECT_LT(tilt.mean_pos_m, planar.mean_pos_m) << people << " people";
      EXPECT_LT(tilt.lost_s + 1.0, planar.lost_s) << people << " people";
    }
  }
}

TEST(RobVigil, GlobalLocalisationFindsTheRightPoseFromTenStarts) {
  int right_with = 0, right_without = 0;
  for (std::uint32_t seed = 11; seed < 21; ++seed) {
    const std::string dir = simulated({10, 30.0, seed});
    for (bool compass : {true, false}) {
      const RunResult r = localise(dir, true, true, compass);
      std::printf("global seed %u %s compass: decided %s after %.1f s, %s; then mean %.3f m\n", seed,
                  compass ? "with" : "without", r.decision_s ? "yes" : "no",
                  r.decision_s.value_or(-1), r.decision_right ? "right" : "WRONG", r.mean_pos_m);
      EXPECT_TRUE(r.decision_s.has_value()) << "seed " << seed;
      EXPECT_TRUE(r.decision_right) << "seed " << seed;
      (compass ? right_with : right_without) += r.decision_right;
    }
  }
  std::printf("global: right %d/10 with the compass, %d/10 without\n", right_with, right_without);
}

}  // namespace
}  // namespace pm::robvigil_test
