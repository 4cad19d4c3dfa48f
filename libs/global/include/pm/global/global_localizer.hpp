#pragma once
// Initial Position Computation (METHOD §4): global localisation by many hypotheses, each
// propagated with odometry and refined by Perfect Match, killed by the compass rule,
// merged, and scored until one is chosen. Streaming like pm::track::Tracker (one cycle
// per scan, odometry and compass as they arrive); no I/O, no clock. docs/global-localisation.md.

#include <Eigen/Core>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "pm/common/pose.hpp"
#include "pm/field/distance_field.hpp"
#include "pm/field/grid2d.hpp"
#include "pm/global/rules.hpp"
#include "pm/global/types.hpp"
#include "pm/match/perfect_match.hpp"
#include "pm/track/ekf.hpp"

namespace pm::global {

// The grid of METHOD §4.1: one position per grid block (see GlobalParams::grid_spacing_m),
// from the free cells of the grid; `field` gives the clearance. Row-major, x fastest.
std::vector<Eigen::Vector2d> gridPositions(const field::OccupancyGrid2D& occupancy,
                                           const field::DistanceField& field,
                                           const GlobalParams& params);
// The same from a list of free positions (any order).
std::vector<Eigen::Vector2d> gridPositions(const std::vector<Eigen::Vector2d>& free_positions,
                                           const field::DistanceField& field,
                                           const GlobalParams& params);

// The window of scans (GlobalParams::window_scans): the points of a scan taken at odometry
// pose `then`, in the robot frame of that time, appended to `out` from column `at` on in
// the robot frame at odometry pose `now` (between(now, then) (+) point; z is kept).
void composeInto(const Pose2D& now, const Pose2D& then, const PointCloud& points,
                 PointCloud& out, Eigen::Index at);

class GlobalLocalizer {
 public:
  // `field` must outlive the localiser. The odometry model propagates the hypotheses
  // (METHOD §3 mean only); match parameters are the tracker's, with the iteration budget
  // of GlobalParams. Throws ParamError (an std::invalid_argument) for params out of range.
  GlobalLocalizer(const field::DistanceField& field, GlobalParams params,
                  match::MatchParams match = {}, track::OdometryModelParams odometry = {});

  // Lays the hypotheses (at the first scan: the compass heading may come later). Throws
  // std::invalid_argument when the map has no free position for a hypothesis. `seed`
  // adds one hypothesis there (a LOST restart passes the last good pose). use_compass =
  // false runs the compass-free mode from the start.
  void start(const field::OccupancyGrid2D& occupancy, std::optional<Pose2D> seed = {},
             bool use_compass = true);
  void start(const std::vector<Eigen::Vector2d>& free_positions, std::optional<Pose2D> seed = {},
             bool use_compass = true);

  // Starts again on the grid of the last start() (its positions and the free cells of the
  // off-free rule): what start() with the same map would lay, without walking the map
  // again (2.5 s on a 1 km² site; the background search starts often). std::logic_error
  // before any start().
  void startAgain(std::optional<Pose2D> seed = {}, bool use_compass = true);

  // Cumulative odometry pose; the increment since the last cycle is applied at the next.
  void addOdometry(double t, const Pose2D& odometry);
  // Compass heading in the compass frame (compass_offset_rad turns it into the map's).
  void addCompass(double t, double heading_rad);
  // One cycle of METHOD §4.2.
  GlobalCycle addScan(double t, const PointCloud& points);

  bool started() const { return started_; }
  bool decided() const { return decision_.has_value(); }
  const std::optional<GlobalDecision>& decision() const { return decision_; }
  const std::vector<Hypothesis>& hypotheses() const { return live_; }
  const GlobalParams& params() const { return params_; }
  std::size_t gridSize() const { return positions_.size(); }
  // The threads a cycle's matches may use (GlobalParams::threads, 0 resolved).
  std::size_t threads() const { return matchers_.size(); }

 private:
  void begin(std::vector<Eigen::Vector2d> positions, std::optional<Pose2D> seed, bool use_compass);
  // `points`: the scan of the cycle that lays them (the first cycle's screen).
  void layHypotheses(double t, bool with_compass, const std::string& why,
                     const PointCloud& points, GlobalCycle& out);
  // The first cycle on a large map (GlobalParams::first_cycle_max_hypotheses): indices
  // (position x headings + heading) of the hypotheses to lay, ascending; empty when all.
  std::vector<std::size_t> screenFirstCycle(const std::vector<double>& headings,
                                            const PointCloud& points);
  void restart(double t, const std::string& why, const PointCloud& points, GlobalCycle& out);
  std::optional<double> freshCompass(double t) const;
  // Polish and local check (see GlobalParams); false when held, with the reason in *why.
  bool polish(Hypothesis& winner, const PointCloud& points, GlobalDecision* d, std::string* why);
  // The steps of one cycle (addScan), in order.
  struct CycleKills;
  track::OdometryIncrement takeOdometryIncrement();
  bool layWhenReady(double t, const PointCloud& points, GlobalCycle& out);
  void choosePoints(const PointCloud& points, GlobalCycle& out);
  // The window of scans (GlobalParams::window_scans). composeWindow: `current` (the
  // scan of time t, or its subset), then per_scan points (0: all) of every older scan
  // within window_max_age_s, composed into the current robot frame by the odometry; false
  // when there is no older scan (then `current` alone is used). rememberScan: the cycle's
  // scan joins the window for the next cycles.
  bool composeWindow(double t, const PointCloud& current, std::size_t per_scan,
                     PointCloud& out) const;
  void rememberScan(double t, const PointCloud& points);
  void updateHypotheses(const CycleContext& cycle, const track::OdometryIncrement& inc,
                        bool empty_scan, CycleKills& kills);
  std::size_t merge(GlobalCycle& out);
  std::size_t scoreChoice();
  void decideByRules(double t, const MarginView& margin, const PointCloud& points,
                     GlobalCycle& out);
  void reportMargin(const MarginView& margin, GlobalCycle& out) const;
  void decide(std::size_t index, const PointCloud& points, GlobalCycle& out);
  Pose2D backToLaying() const;  // the inverse of the odometry since the hypotheses were laid
  void restartIfStuck(double t, std::size_t killed, const PointCloud& points, GlobalCycle& out);

  const field::DistanceField* field_;
  GlobalParams params_;
  // One matcher per thread (their scratch buffers are not shared).
  std::vector<match::PerfectMatcher> matchers_;         // hypotheses: max_iterations_per_cycle
  std::vector<match::PerfectMatcher> polish_matchers_;  // the decision: the tracker's budget
  track::OdometryModelParams odometry_params_;

  std::vector<Eigen::Vector2d> positions_;  // the grid of METHOD §4.1
  std::optional<Pose2D> seed_;
  FreeMask free_;  // for the off-free rule (empty without a grid)

  bool started_ = false;
  bool want_compass_ = true;   // asked for at start()
  bool with_compass_ = false;  // this attempt
  bool laid_ = false;
  int attempt_ = 0;
  std::optional<double> start_t_;  // first scan after start()
  std::optional<double> last_t_;   // the previous cycle
  double attempt_t_ = 0.0;         // first cycle of this attempt

  std::vector<Hypothesis> live_;
  std::uint32_t next_id_ = 1;
  ConvergenceMonitor convergence_;
  bool converged_ = false;
  int held_ = 0;
  MarginHold margin_hold_;
  std::optional<GlobalDecision> decision_;

  std::optional<Pose2D> odom_latest_, odom_last_cycle_;
  std::optional<Pose2D> odom_laid_;  // the odometry when the hypotheses were laid (PriorRule)
  std::optional<std::pair<double, double>> compass_;  // (t, heading in the map frame)

  PointCloud subset_;
  std::size_t per_scan_ = 0;  // points of each scan this cycle (choosePoints)

  // The last window_scans scans with the odometry at each, the newest (this cycle's) last,
  // and this cycle's window cloud: its points, then the older scans' composed into the
  // robot frame of this scan.
  struct WindowScan {
    double t = 0.0;
    Pose2D odometry;
    PointCloud points;  // finite points only
  };
  std::deque<WindowScan> window_;
  PointCloud window_cloud_;
  bool use_window_ = false;  // this cycle: window_cloud_ holds older scans' points
};

}  // namespace pm::global
