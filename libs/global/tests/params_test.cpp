// CONVENTIONS §11: GlobalParams are checked where global localisation is made
// (GlobalLocalizer's constructor), with the [global] section's ranges.
#include <gtest/gtest.h>

#include <string>

#include "pm/common/params.hpp"
#include "pm/global/global_localizer.hpp"
#include "sim_drive.hpp"

namespace pm::global {
namespace {

std::string constructorError(const GlobalParams& p, const match::MatchParams& m = {},
                             const track::OdometryModelParams& o = {}) {
  try {
    GlobalLocalizer g(test::rooms().field, p, m, o);
  } catch (const ParamError& e) {
    return e.what();
  }
  return "";
}

TEST(GlobalParams, AValueOutOfRangeThrowsFromTheConstructorWithItsKey) {
  EXPECT_EQ(constructorError({}), "");
  GlobalParams p;
  p.grid_spacing_m = 0.0;
  EXPECT_EQ(constructorError(p), "grid_spacing_m = 0: expected a value in [0.05, 100]");
  p = {};
  p.alpha_lost_rad = deg2rad(190.0);
  EXPECT_EQ(constructorError(p), "alpha_lost_deg = 190: expected a value in [0, 180] degrees");
  p = {};
  p.prior_x_min_m = 5.0;  // a prior region needs min < max on both axes
  p.prior_x_max_m = 1.0;
  p.prior_y_max_m = 3.0;
  EXPECT_NE(constructorError(p).find("prior_x_max_m"), std::string::npos) << constructorError(p);
  p.prior_x_max_m = 6.0;
  EXPECT_EQ(constructorError(p), "");
  p = {};
  p.threads = 300;
  EXPECT_EQ(constructorError(p), "threads = 300: expected an integer in [0, 256]");
  p = {};
  p.first_cycle_max_hypotheses = -1;  // 0 is "never screen"
  EXPECT_EQ(constructorError(p),
            "first_cycle_max_hypotheses = -1: expected an integer in [0, 1000000000]");
  p = {};
  p.first_cycle_screen_points = 0;
  EXPECT_EQ(constructorError(p),
            "first_cycle_screen_points = 0: expected an integer in [1, 1000000]");
  p = {};
  p.first_cycle_screen_resolution_m = 0.01;  // 0 is "the map's field"
  EXPECT_NE(constructorError(p).find("first_cycle_screen_resolution_m"), std::string::npos);
  p = {};
  p.window_scans = 0;  // 1 is the current scan alone
  EXPECT_EQ(constructorError(p), "window_scans = 0: expected an integer in [1, 100]");
  p = {};
  p.window_max_age_s = -1.0;
  EXPECT_EQ(constructorError(p), "window_max_age_s = -1: expected a value in [0, 60]");
  // The matcher's and the odometry model's params are checked too.
  match::MatchParams m;
  m.lc_m = 0.0;
  EXPECT_EQ(constructorError({}, m), "lc_m = 0: expected a value in [0.01, 100]");
  track::OdometryModelParams o;
  o.sigma_d_per_m = -1.0;
  EXPECT_EQ(constructorError({}, {}, o), "sigma_d_per_m = -1: expected a value in [0, 10]");
}

// A cap on the points per hypothesis below their minimum quietly won over it.
TEST(GlobalParams, ThePointsCapIsZeroOrAtLeastTheMinimum) {
  GlobalParams p;
  p.max_points_per_hypothesis = 0;  // the default: no cap
  EXPECT_EQ(constructorError(p), "");
  p.max_points_per_hypothesis = 12;  // below min_points_per_hypothesis = 24
  EXPECT_EQ(constructorError(p),
            "max_points_per_hypothesis: expected 0 (no cap) or a value >= "
            "min_points_per_hypothesis");
  p.min_points_per_hypothesis = 12;
  EXPECT_EQ(constructorError(p), "");
}

// With both decision rules off nothing would ever be chosen.
TEST(GlobalParams, AtLeastOneDecisionRuleIsOn) {
  GlobalParams p;
  p.margin_rule = false;  // METHOD's scoring alone: the rule before issue 27
  EXPECT_EQ(constructorError(p), "");
  p.score_rule = false;
  EXPECT_EQ(constructorError(p),
            "margin_rule: expected true when score_rule is false (one decision rule at least)");
  p.margin_rule = true;  // the margin rule alone
  EXPECT_EQ(constructorError(p), "");
  p.margin_ratio = 1.5;
  EXPECT_EQ(constructorError(p), "margin_ratio = 1.5: expected a value in [0, 1]");
  p.margin_ratio = 0.25;
  p.margin_hold_ratio = -0.1;
  EXPECT_EQ(constructorError(p), "margin_hold_ratio = -0.1: expected a value in [0, 1]");
  p.margin_hold_ratio = 0.5;
  p.margin_hold_s = -1.0;
  EXPECT_EQ(constructorError(p), "margin_hold_s = -1: expected a value in [0, 3600]");
  p.margin_hold_s = 2.0;
  p.prior_margin_m = -0.5;
  EXPECT_EQ(constructorError(p), "prior_margin_m = -0.5: expected a value in [0, 100000]");
}

}  // namespace
}  // namespace pm::global
