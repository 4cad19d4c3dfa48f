#include "pm/global/global_localizer.hpp"

#include "pm/common/numeric.hpp"

#include "pm/global/rules.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <unordered_map>

namespace pm::global {

const char* toString(HypothesisState s) {
  switch (s) {
    case HypothesisState::kAlive: return "alive";
    case HypothesisState::kKilled: return "killed";
    case HypothesisState::kMerged: return "merged";
    case HypothesisState::kChosen: return "chosen";
  }
  return "unknown";
}

const char* toString(KillReason r) {
  switch (r) {
    case KillReason::kNone: return "";
    case KillReason::kCompass: return "compass";
    case KillReason::kCost: return "cost";
    case KillReason::kOffFree: return "off_free";
    case KillReason::kOutsideMap: return "outside_map";
    case KillReason::kOutsidePrior: return "outside_prior";
  }
  return "unknown";
}

const char* toString(GlobalPhase p) {
  switch (p) {
    case GlobalPhase::kNotStarted: return "NOT_STARTED";
    case GlobalPhase::kWaitingForCompass: return "WAITING_FOR_COMPASS";
    case GlobalPhase::kConverging: return "CONVERGING";
    case GlobalPhase::kScoring: return "SCORING";
    case GlobalPhase::kDecided: return "DECIDED";
  }
  return "UNKNOWN";
}

namespace {

// The key of the side x side square holding p, squares aligned to multiples of the side in
// the world frame (the grid's blocks, the first cycle's regions), so that neither depends
// on how the map was cropped.
std::uint64_t squareKey(const Eigen::Vector2d& p, double side) {
  const auto sx = saturatingFloor<std::int64_t>(p.x() / side);
  const auto sy = saturatingFloor<std::int64_t>(p.y() / side);
  // CONVENTIONS §13: hash in unsigned arithmetic (a negative square shifted is UB).
  return (static_cast<std::uint64_t>(sy) << 32) ^ (static_cast<std::uint64_t>(sx) & 0xffffffffu);
}

// Per grid block: the candidate nearest the block centre among those with clearance.
struct BlockChoice {
  double d2 = INFINITY;
  Eigen::Vector2d p;
};

// The grid of METHOD §4.1 built from candidates given in any number of batches (a large
// map's free cells are hundreds of millions: never all in memory at once). The choice per
// block does not depend on the batches or their order.
class BlockGrid {
 public:
  BlockGrid(const field::DistanceField& field, const GlobalParams& params)
      : field_(field), params_(params) {
    if (!(params.grid_spacing_m > 0)) {
      throw std::invalid_argument("global: grid_spacing_m must be > 0");
    }
  }

  void add(const std::vector<Eigen::Vector2d>& batch) {
    candidates_.clear();
    for (const Eigen::Vector2d& p : batch) {
      if (inPrior(p)) candidates_.push_back(p);
    }
    lookUp(candidates_);
    for (std::size_t i = 0; i < candidates_.size(); ++i) {
      if (samples_[i].d >= params_.min_clearance_m) choose(blocks_, candidates_[i]);
    }
  }

  // The same choice as add() over the free cells of rows [iy0, iy1) of `occ`, one row of
  // blocks (`column[ix]`: cell column ix's block column, from 0): the cell nearest each
  // block's centre is looked up first, and the block's other cells only when it lacks the
  // clearance (near a wall), so that a large map's hundreds of millions of free cells are
  // not all looked up.
  void addBlockRow(const field::OccupancyGrid2D& occ, int iy0, int iy1,
                   const std::vector<std::size_t>& column, std::int64_t bx0, std::int64_t by) {
    const field::GridGeometry2D& g = occ.geometry;
    const double s = params_.grid_spacing_m;
    std::vector<BlockChoice> nearest(column.back() + 1);
    std::vector<double> cx(nearest.size());  // the blocks' centres, as closer() has them
    for (std::size_t c = 0; c < cx.size(); ++c) {
      cx[c] = (static_cast<double>(bx0 + static_cast<std::int64_t>(c)) + 0.5) * s;
    }
    const double cy = (static_cast<double>(by) + 0.5) * s;
    for (int iy = iy0; iy < iy1; ++iy) {
      for (int ix = 0; ix < g.width; ++ix) {
        if (occ.state[g.index(ix, iy)] != field::kFree) continue;
        const Eigen::Vector2d p(g.cellCenterX(ix), g.cellCenterY(iy));
        const std::size_t c = column[static_cast<std::size_t>(ix)];
        if (inPrior(p)) closer(nearest[c], p, {cx[c], cy});
      }
    }
    candidates_.clear();
    std::vector<std::size_t> which;
    for (std::size_t c = 0; c < nearest.size(); ++c) {
      if (!std::isfinite(nearest[c].d2)) continue;
      candidates_.push_back(nearest[c].p);
      which.push_back(c);
    }
    lookUp(candidates_);
    std::vector<bool> near_wall(nearest.size(), false);
    bool any = false;
    for (std::size_t i = 0; i < candidates_.size(); ++i) {
      // The nearest of all with the clearance is the nearest of those with it.
      if (samples_[i].d >= params_.min_clearance_m) {
        choose(blocks_, candidates_[i]);
      } else {
        near_wall[which[i]] = any = true;
      }
    }
    if (!any) return;
    std::vector<Eigen::Vector2d> rest;
    for (int iy = iy0; iy < iy1; ++iy) {
      for (int ix = 0; ix < g.width; ++ix) {
        if (occ.state[g.index(ix, iy)] == field::kFree &&
            near_wall[column[static_cast<std::size_t>(ix)]]) {
          rest.emplace_back(g.cellCenterX(ix), g.cellCenterY(iy));
        }
      }
    }
    add(rest);
  }

  // Row-major, x fastest, whatever the input order.
  std::vector<Eigen::Vector2d> positions() const {
    std::vector<Eigen::Vector2d> out;
    out.reserve(blocks_.size());
    for (const auto& kv : blocks_) out.push_back(kv.second.p);
    const double s = params_.grid_spacing_m;
    std::sort(out.begin(), out.end(), [s](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
      const double ay = std::floor(a.y() / s), by = std::floor(b.y() / s);
      return ay != by ? ay < by : a.x() < b.x();
    });
    return out;
  }

 private:
  bool inPrior(const Eigen::Vector2d& p) const { return params_.inPriorRegion(p.x(), p.y()); }

  // Clearance of every candidate in one batch lookup (into samples_).
  void lookUp(const std::vector<Eigen::Vector2d>& c) {
    // Relative to the field's origin, subtracted in double (CONVENTIONS §14).
    const Eigen::Vector2d o = field_.localOrigin();
    local_.resize(3, static_cast<Eigen::Index>(c.size()));
    for (std::size_t i = 0; i < c.size(); ++i) {
      local_.col(static_cast<Eigen::Index>(i)) << static_cast<float>(c[i].x() - o.x()),
          static_cast<float>(c[i].y() - o.y()), 0.0f;
    }
    samples_.resize(c.size());
    if (!c.empty()) field_.sampleLocal(local_, samples_.data());
  }

  void choose(std::unordered_map<std::uint64_t, BlockChoice>& blocks, const Eigen::Vector2d& p) {
    closer(blocks[squareKey(p, params_.grid_spacing_m)], p);
  }
  // p replaces b's choice when nearer its block's centre (c, when the caller knows it).
  void closer(BlockChoice& b, const Eigen::Vector2d& p) const {
    const double s = params_.grid_spacing_m;
    closer(b, p,
           {(static_cast<double>(saturatingFloor<std::int64_t>(p.x() / s)) + 0.5) * s,
            (static_cast<double>(saturatingFloor<std::int64_t>(p.y() / s)) + 0.5) * s});
  }
  static void closer(BlockChoice& b, const Eigen::Vector2d& p, const Eigen::Vector2d& c) {
    const double d2 = (p - c).squaredNorm();
    // Ties (symmetric cells) go to the lower x, then lower y: independent of input order.
    if (d2 < b.d2 || (d2 == b.d2 && (p.y() < b.p.y() || (p.y() == b.p.y() && p.x() < b.p.x())))) {
      b = {d2, p};
    }
  }

  const field::DistanceField& field_;
  const GlobalParams& params_;
  std::unordered_map<std::uint64_t, BlockChoice> blocks_;
  std::vector<Eigen::Vector2d> candidates_;
  Eigen::Matrix3Xf local_;
  std::vector<field::Sample> samples_;
};

// Candidates are looked up in batches of this many (a few MB of scratch).
constexpr std::size_t kGridBatch = std::size_t{1} << 16;

std::vector<Eigen::Vector2d> chooseInBlocks(const std::vector<Eigen::Vector2d>& candidates,
                                            const field::DistanceField& field,
                                            const GlobalParams& params) {
  BlockGrid grid(field, params);
  std::vector<Eigen::Vector2d> batch;
  for (std::size_t b = 0; b < candidates.size(); b += kGridBatch) {
    const std::size_t e = std::min(candidates.size(), b + kGridBatch);
    batch.assign(candidates.begin() + static_cast<std::ptrdiff_t>(b),
                 candidates.begin() + static_cast<std::ptrdiff_t>(e));
    grid.add(batch);
  }
  return grid.positions();
}

std::size_t resolveThreads(int threads) {
  if (threads > 0) return static_cast<std::size_t>(threads);
  return std::max(1u, std::thread::hardware_concurrency());
}

// fn(i, worker) for every i in [0, n), on up to `workers` threads (worker 0 is the calling
// thread), each taking blocks of kBlock indices in turn. The caller writes results by
// index, so the outcome does not depend on which thread did what. A thread is started
// only for every `min_per_worker` items: a start costs tens of microseconds.
constexpr std::size_t kBlock = 4;

template <typename Fn>
void parallelFor(std::size_t n, std::size_t workers, std::size_t min_per_worker, Fn&& fn) {
  workers = std::min(workers, std::max<std::size_t>(1, n / std::max<std::size_t>(1, min_per_worker)));
  if (workers <= 1) {
    for (std::size_t i = 0; i < n; ++i) fn(i, std::size_t{0});
    return;
  }
  std::atomic<std::size_t> next{0};
  std::vector<std::exception_ptr> errors(workers);
  const auto run = [&](std::size_t w) {
    try {
      for (;;) {
        const std::size_t b = next.fetch_add(kBlock);
        if (b >= n) break;
        for (std::size_t i = b; i < std::min(n, b + kBlock); ++i) fn(i, w);
      }
    } catch (...) {
      errors[w] = std::current_exception();
      next = n;
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(workers - 1);
  for (std::size_t w = 1; w < workers; ++w) pool.emplace_back(run, w);
  run(0);
  for (std::thread& t : pool) t.join();
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
}

// The columns of `points` with no NaN or infinity (a laser's no-returns), in order.
PointCloud finiteColumns(const PointCloud& points) {
  PointCloud out(3, points.cols());
  Eigen::Index n = 0;
  for (Eigen::Index i = 0; i < points.cols(); ++i) {
    if (points.col(i).allFinite()) out.col(n++) = points.col(i);
  }
  out.conservativeResize(3, n);
  return out;
}

// n points evenly spread over the scan, so every part of the field of view keeps its share
// (all of them when there are no more than n).
void evenSubset(const PointCloud& points, std::size_t n, PointCloud& out) {
  const std::size_t all = static_cast<std::size_t>(points.cols());
  if (n >= all) {
    out = points;
    return;
  }
  out.resize(3, static_cast<Eigen::Index>(n));
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t k = std::min(all - 1, static_cast<std::size_t>((i + 0.5) * all / n));
    out.col(static_cast<Eigen::Index>(i)) = points.col(static_cast<Eigen::Index>(k));
  }
}

// The first cycle's screen (GlobalParams::first_cycle_max_hypotheses): METHOD §2's
// E = sum d^2 / (Lc^2 + d^2) of the points at every position x heading (index position x
// headings + heading), without the match. The points turned by each heading are turned
// once for all positions; a position's headings are one batch of lookups.
struct ScreenPoints {
  std::size_t nh = 0, np = 0;
  std::vector<float> ox, oy, oz;  // heading j, point i at j * np + i
  ScreenPoints(const std::vector<double>& headings, const PointCloud& points)
      : nh(headings.size()), np(static_cast<std::size_t>(points.cols())) {
    for (std::vector<float>* v : {&ox, &oy, &oz}) v->resize(nh * np);
    for (std::size_t j = 0; j < nh; ++j) {
      const double c = std::cos(headings[j]), s = std::sin(headings[j]);
      for (std::size_t i = 0; i < np; ++i) {
        const auto col = points.col(static_cast<Eigen::Index>(i));
        ox[j * np + i] = static_cast<float>(c * col.x() - s * col.y());
        oy[j * np + i] = static_cast<float>(s * col.x() + c * col.y());
        oz[j * np + i] = col.z();
      }
    }
  }
  float reach() const {  // the farthest point from the robot
    float r = 0.0f;
    for (std::size_t k = 0; k < ox.size(); ++k) r = std::max(r, std::hypot(ox[k], oy[k]));
    return r;
  }
};

// The coarse field of the screen (first_cycle_screen_resolution_m): the distance at the
// centre of every res x res cell, sampled from the map's field, in steps of kCoarseStep
// (a byte a cell, so that a 1 km² site at 0.25 m is 16 MB and mostly in the caches; the
// full field's lookups are cache misses, ~40 ns each), over the box the screen's points can
// reach. The cost of a byte is a table. A lookup is off the field's by at most
// res / sqrt(2) + kCoarseStep / 2 (the distance is 1-Lipschitz): a ranking, not a match.
constexpr float kCoarseStep = 0.02f;  // m; 255 steps = 5.1 m, above any d_max used

// A walk over a whole large map (the grid's clearance, the coarse field) hands the field's
// pages back every this many metres of rows (DistanceField::releaseResident), so that its
// resident set stays a band of the map, not the map (a 1 km² site's 520 MB of blocks).
constexpr double kReleaseRowsM = 64.0;

class CoarseField {
 public:
  CoarseField(const field::DistanceField& field, const std::vector<Eigen::Vector2d>& positions,
              double reach, double res, double lc2)
      : res_(res) {
    Eigen::Vector2d lo = positions.front(), hi = lo;
    for (const Eigen::Vector2d& p : positions) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    const Eigen::Vector2d o = field.localOrigin();  // CONVENTIONS §14
    x0_ = lo.x() - reach - res - o.x();
    y0_ = lo.y() - reach - res - o.y();
    w_ = static_cast<int>(std::ceil((hi.x() - lo.x() + 2 * (reach + res)) / res)) + 1;
    h_ = static_cast<int>(std::ceil((hi.y() - lo.y() + 2 * (reach + res)) / res)) + 1;
    cells_.resize(static_cast<std::size_t>(w_) * static_cast<std::size_t>(h_));
    Eigen::Matrix3Xf row(3, w_);
    std::vector<field::Sample> s(static_cast<std::size_t>(w_));
    const int release_rows = std::max(1, static_cast<int>(kReleaseRowsM / res));
    for (int iy = 0; iy < h_; ++iy) {
      if (iy % release_rows == release_rows - 1) field.releaseResident();
      for (int ix = 0; ix < w_; ++ix) {
        row.col(ix) << static_cast<float>(x0_ + (ix + 0.5) * res),
            static_cast<float>(y0_ + (iy + 0.5) * res), 0.0f;
      }
      field.sampleLocal(row, s.data());
      std::uint8_t* out = &cells_[static_cast<std::size_t>(iy) * static_cast<std::size_t>(w_)];
      for (std::size_t ix = 0; ix < s.size(); ++ix) {
        const float d = std::clamp(s[ix].d, 0.0f, 5.1f);
        out[ix] = static_cast<std::uint8_t>(std::round(d / kCoarseStep));
      }
    }
    field.releaseResident();
    for (int q = 0; q < 256; ++q) {
      const double d = q * static_cast<double>(kCoarseStep);
      cost_[q] = static_cast<float>(d * d / (lc2 + d * d));
    }
  }
  // E of `n` points at (x[k], y[k]) in the field's local frame, all inside the box.
  float cost(const float* x, const float* y, std::size_t n) const {
    float e = 0.0f;
    const auto inv = static_cast<float>(1.0 / res_);
    const auto fx = static_cast<float>(x0_), fy = static_cast<float>(y0_);
    for (std::size_t k = 0; k < n; ++k) {
      const auto ix = static_cast<std::size_t>((x[k] - fx) * inv);
      const auto iy = static_cast<std::size_t>((y[k] - fy) * inv);
      e += cost_[cells_[iy * static_cast<std::size_t>(w_) + ix]];
    }
    return e;
  }

 private:
  double res_, x0_ = 0.0, y0_ = 0.0;
  int w_ = 0, h_ = 0;
  std::vector<std::uint8_t> cells_;
  float cost_[256] = {};
};

// The screen's cost of every position x heading: on the coarse field when `coarse` is
// given, otherwise on the map's field (a batch lookup, METHOD §2's cost in float).
std::vector<float> screenCosts(const field::DistanceField& field, const CoarseField* coarse,
                               const std::vector<Eigen::Vector2d>& positions,
                               const ScreenPoints& pts, double lc2, std::size_t workers) {
  const std::size_t nh = pts.nh, np = pts.np, n = nh * np;
  struct Scratch {
    std::vector<float> x, y, d, gx, gy;
  };
  std::vector<Scratch> scratch(workers);
  for (Scratch& b : scratch) {
    for (std::vector<float>* v : {&b.x, &b.y, &b.d, &b.gx, &b.gy}) v->resize(n);
  }
  const Eigen::Vector2d o = field.localOrigin();  // CONVENTIONS §14
  const auto lc2f = static_cast<float>(lc2);
  std::vector<float> cost(positions.size() * nh);
  // A position's headings are a few hundred lookups, about 1 us: a thread is worth
  // starting for 64 of them.
  parallelFor(positions.size(), workers, 64, [&](std::size_t p, std::size_t w) {
    Scratch& b = scratch[w];
    const auto px = static_cast<float>(positions[p].x() - o.x());
    const auto py = static_cast<float>(positions[p].y() - o.y());
    for (std::size_t k = 0; k < n; ++k) {
      b.x[k] = px + pts.ox[k];
      b.y[k] = py + pts.oy[k];
    }
    if (coarse != nullptr) {
      for (std::size_t j = 0; j < nh; ++j) {
        cost[p * nh + j] = coarse->cost(&b.x[j * np], &b.y[j * np], np);
      }
      return;
    }
    field.sampleLocalBatch(
        {b.x.data(), b.y.data(), pts.oz.data(), n, b.d.data(), b.gx.data(), b.gy.data()},
        field::Kernel::kAuto);
    for (std::size_t j = 0; j < nh; ++j) {
      float e = 0.0f;
      for (std::size_t i = j * np; i < (j + 1) * np; ++i) {
        e += b.d[i] * b.d[i] / (lc2f + b.d[i] * b.d[i]);
      }
      cost[p * nh + j] = e;
    }
  });
  return cost;
}

// The first cycle's quota per region (GlobalParams::first_cycle_region_keep): in every
// region x region square (aligned to the world frame, like the grid's blocks) the `keep`
// best hypotheses by `better`, as indices position x nh + heading, in no order. A cost at
// the laid pose favours cluttered places, where any pose finds a wall near every point;
// the quota keeps candidates everywhere, the robot's sparse surroundings included.
template <typename Better>
std::vector<std::size_t> bestPerRegion(const std::vector<Eigen::Vector2d>& positions,
                                       std::size_t nh, double region, std::size_t keep,
                                       const Better& better) {
  std::vector<std::size_t> out;
  if (keep == 0) return out;
  std::unordered_map<std::uint64_t, std::vector<std::size_t>> best;
  for (std::size_t p = 0; p < positions.size(); ++p) {
    std::vector<std::size_t>& b = best[squareKey(positions[p], region)];
    for (std::size_t i = p * nh; i < (p + 1) * nh; ++i) {
      // b sorted by `better`, at most `keep` long.
      const auto at = std::upper_bound(b.begin(), b.end(), i, better);
      if (at == b.end() && b.size() >= keep) continue;
      b.insert(at, i);
      if (b.size() > keep) b.pop_back();
    }
  }
  for (const auto& kv : best) out.insert(out.end(), kv.second.begin(), kv.second.end());
  return out;
}

HypothesisSnapshot snapshot(const Hypothesis& h) {
  HypothesisSnapshot s;
  s.id = h.id;
  s.pose = h.pose;
  s.cost = h.cost;
  s.inlier_fraction = h.inlier_fraction;
  s.score = h.score;
  s.state = h.state;
  s.reason = h.reason;
  return s;
}

}  // namespace

std::vector<Eigen::Vector2d> gridPositions(const field::OccupancyGrid2D& occ,
                                           const field::DistanceField& field,
                                           const GlobalParams& params) {
  const field::GridGeometry2D& g = occ.geometry;
  if (occ.state.size() != g.cells()) {
    throw std::invalid_argument("global: occupancy size does not match its geometry");
  }
  // A row of blocks at a time (a 1 km² site at 0.05 m has 350 M free cells): each
  // block's nearest cell to its centre is looked up first (addBlockRow).
  BlockGrid grid(field, params);
  if (g.width <= 0 || g.height <= 0) return grid.positions();
  const double s = params.grid_spacing_m;
  std::vector<std::size_t> column(static_cast<std::size_t>(g.width));
  const auto bx0 = saturatingFloor<std::int64_t>(g.cellCenterX(0) / s);
  for (int ix = 0; ix < g.width; ++ix) {
    column[static_cast<std::size_t>(ix)] =
        static_cast<std::size_t>(saturatingFloor<std::int64_t>(g.cellCenterX(ix) / s) - bx0);
  }
  int iy0 = 0;
  std::int64_t row0 = saturatingFloor<std::int64_t>(g.cellCenterY(0) / s);
  const auto release_rows = std::max<std::int64_t>(1, std::llround(kReleaseRowsM / s));
  for (int iy = 1; iy <= g.height; ++iy) {
    const std::int64_t row =
        iy < g.height ? saturatingFloor<std::int64_t>(g.cellCenterY(iy) / s) : row0 + 1;
    if (row == row0) continue;
    if (row % release_rows == 0) {
      field.releaseResident();
      occ.state.releaseResident();
    }
    grid.addBlockRow(occ, iy0, iy, column, bx0, row0);
    iy0 = iy;
    row0 = row;
  }
  return grid.positions();
}

std::vector<Eigen::Vector2d> gridPositions(const std::vector<Eigen::Vector2d>& free_positions,
                                           const field::DistanceField& field,
                                           const GlobalParams& params) {
  return chooseInBlocks(free_positions, field, params);
}

GlobalLocalizer::GlobalLocalizer(const field::DistanceField& field, GlobalParams params,
                                 match::MatchParams match, track::OdometryModelParams odometry)
    : field_(&field), params_(params), odometry_params_(odometry) {
  params_.validate();
  odometry_params_.validate();
  match::MatchParams m = match;
  m.rprop.max_iterations = std::max(1, params_.max_iterations_per_cycle);
  const std::size_t n = resolveThreads(params_.threads);
  matchers_.assign(n, match::PerfectMatcher(m));
  polish_matchers_.assign(n, match::PerfectMatcher(match));
}

void GlobalLocalizer::start(const field::OccupancyGrid2D& occ, std::optional<Pose2D> seed,
                            bool use_compass) {
  std::vector<Eigen::Vector2d> pos = gridPositions(occ, *field_, params_);
  // The walk looked up a cell of every block with free cells: on a large site nearly the
  // whole field, which matching then touches only near the hypotheses.
  field_->releaseResident();
  if (pos.empty()) {
    const std::size_t n_free = occ.count(field::kFree);
    std::ostringstream msg;
    msg << "global localisation: the map has no free position for a hypothesis (" << n_free
        << " free cells";
    if (n_free > 0) msg << ", none at least " << params_.min_clearance_m << " m from an obstacle";
    if (params_.hasPriorRegion()) msg << " inside the prior region";
    msg << ")";
    throw std::invalid_argument(msg.str());
  }
  begin(std::move(pos), seed, use_compass);
  free_ = FreeMask(occ);
  occ.state.releaseResident();  // the walks read it all; the grid and the mask hold it now
}

void GlobalLocalizer::start(const std::vector<Eigen::Vector2d>& free_positions,
                            std::optional<Pose2D> seed, bool use_compass) {
  std::vector<Eigen::Vector2d> pos = chooseInBlocks(free_positions, *field_, params_);
  if (pos.empty()) {
    std::ostringstream msg;
    msg << "global localisation: no free position for a hypothesis (" << free_positions.size()
        << " positions given, none at least " << params_.min_clearance_m << " m from an obstacle)";
    throw std::invalid_argument(msg.str());
  }
  begin(std::move(pos), seed, use_compass);
}

void GlobalLocalizer::startAgain(std::optional<Pose2D> seed, bool use_compass) {
  if (!started_) throw std::logic_error("GlobalLocalizer::startAgain before start()");
  FreeMask free = std::move(free_);
  std::vector<Eigen::Vector2d> positions = std::move(positions_);
  begin(std::move(positions), seed, use_compass);
  free_ = std::move(free);
}

void GlobalLocalizer::begin(std::vector<Eigen::Vector2d> positions, std::optional<Pose2D> seed,
                            bool use_compass) {
  positions_ = std::move(positions);
  free_ = FreeMask();
  seed_ = seed;
  started_ = true;
  want_compass_ = use_compass;
  with_compass_ = false;
  laid_ = false;
  attempt_ = 0;
  start_t_.reset();
  last_t_.reset();
  attempt_t_ = 0.0;
  live_.clear();
  convergence_.reset(0.0);
  converged_ = false;
  decision_.reset();
  held_ = 0;
  margin_hold_.reset();
  odom_last_cycle_ = odom_latest_;
  window_.clear();  // a restart elsewhere (the background search) is no continuation
  use_window_ = false;
}

void GlobalLocalizer::addOdometry(double /*t*/, const Pose2D& odometry) {
  odom_latest_ = odometry;
  if (!odom_last_cycle_) odom_last_cycle_ = odometry;
}

void GlobalLocalizer::addCompass(double t, double heading_rad) {
  if (!std::isfinite(t) || !std::isfinite(heading_rad)) return;
  compass_ = std::make_pair(t, wrapAngle(heading_rad + params_.compass_offset_rad));
}

std::optional<double> GlobalLocalizer::freshCompass(double t) const {
  if (!compass_ || std::abs(t - compass_->first) > params_.compass_max_age_s) return {};
  return compass_->second;
}

void GlobalLocalizer::layHypotheses(double t, bool with_compass, const std::string& why,
                                    const PointCloud& points, GlobalCycle& out) {
  with_compass_ = with_compass;
  laid_ = true;
  attempt_t_ = t;
  live_.clear();
  convergence_.reset(t);
  converged_ = false;
  margin_hold_.reset();
  odom_laid_ = odom_latest_;
  std::vector<double> headings;
  if (with_compass) {
    headings.push_back(*freshCompass(t));  // METHOD §4.1: the compass reading
  } else {
    const int n = std::max(1, params_.headings_without_compass);
    for (int k = 0; k < n; ++k) headings.push_back(wrapAngle(2.0 * kPi * k / n));
  }
  const std::size_t nh = headings.size(), all = positions_.size() * nh;
  const std::vector<std::size_t> kept = screenFirstCycle(headings, points);
  const std::size_t n = kept.empty() ? all : kept.size();
  live_.reserve(n + 1);
  for (std::size_t q = 0; q < n; ++q) {
    const std::size_t i = kept.empty() ? q : kept[q];  // row-major: position, then heading
    const Eigen::Vector2d& p = positions_[i / nh];
    Hypothesis h;
    h.pose = {p.x(), p.y(), headings[i % nh]};
    h.id = next_id_++;
    live_.push_back(h);
  }
  if (seed_) {
    Hypothesis h;
    h.pose = *seed_;
    h.id = next_id_++;
    live_.push_back(h);
  }
  out.restarted = true;
  std::ostringstream note;
  if (!why.empty()) note << why << "; ";
  note << "attempt " << attempt_ << ": " << live_.size() << " hypotheses (" << positions_.size()
       << " grid positions x " << headings.size()
       << (with_compass ? " compass heading" : " headings, no compass")
       << (seed_ ? ", plus the seed" : "") << ")";
  if (!kept.empty()) {
    note << "; first cycle screened: " << kept.size() << " of " << all
         << " laid, the best " << params_.first_cycle_max_hypotheses << " and the best "
         << params_.first_cycle_region_keep << " per " << params_.first_cycle_region_m
         << " m square by the cost at the laid pose ("
         << std::min<std::size_t>(static_cast<std::size_t>(params_.first_cycle_screen_points),
                                  static_cast<std::size_t>(points.cols()))
         << " points)";
  }
  out.note += (out.note.empty() ? "" : "; ") + note.str();
  for (const Hypothesis& h : live_) out.hypotheses.push_back(snapshot(h));
}

void GlobalLocalizer::restart(double t, const std::string& why, const PointCloud& points,
                              GlobalCycle& out) {
  ++attempt_;
  out.attempt = attempt_;
  // A restart never uses the compass: the attempt with it failed (see GlobalParams).
  layHypotheses(t, false, why, points, out);
}

// Issue 26: on a large map most of the first cycle's hypotheses are far from anything the
// scan fits, and telling them so costs a full match each (about 9 us). Their cost at the
// laid pose with a few points, one lookup each (no RPROP), ranks them; the best
// first_cycle_max_hypotheses are kept for the full match. Ties go to the lower index, and
// each cost is computed alone: the same hypotheses whatever the thread count.
std::vector<std::size_t> GlobalLocalizer::screenFirstCycle(const std::vector<double>& headings,
                                                           const PointCloud& points) {
  const std::size_t all = positions_.size() * headings.size();
  const auto k = static_cast<std::size_t>(std::max(0, params_.first_cycle_max_hypotheses));
  if (k == 0 || all <= k || points.cols() == 0) return {};
  PointCloud pts;
  evenSubset(finiteColumns(points), static_cast<std::size_t>(params_.first_cycle_screen_points), pts);
  const double lc2 = matchers_.front().params().lc_m * matchers_.front().params().lc_m;
  const ScreenPoints turned(headings, pts);
  std::optional<CoarseField> coarse;
  if (params_.first_cycle_screen_resolution_m > 0 && field_->dimensions() == 2) {
    coarse.emplace(*field_, positions_, turned.reach(), params_.first_cycle_screen_resolution_m,
                   lc2);
  }
  const std::vector<float> cost = screenCosts(*field_, coarse ? &*coarse : nullptr, positions_,
                                              turned, lc2, matchers_.size());
  const auto better = [&](std::size_t a, std::size_t b) {
    return cost[a] != cost[b] ? cost[a] < cost[b] : a < b;
  };
  std::vector<std::size_t> kept =
      bestPerRegion(positions_, headings.size(), params_.first_cycle_region_m,
                    static_cast<std::size_t>(params_.first_cycle_region_keep), better);
  std::vector<std::size_t> order(all);
  for (std::size_t i = 0; i < all; ++i) order[i] = i;
  std::nth_element(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(k - 1), order.end(),
                   better);
  kept.insert(kept.end(), order.begin(), order.begin() + static_cast<std::ptrdiff_t>(k));
  std::sort(kept.begin(), kept.end());
  kept.erase(std::unique(kept.begin(), kept.end()), kept.end());
  return kept;
}

bool GlobalLocalizer::polish(Hypothesis& w, const PointCloud& points, GlobalDecision* d,
                             std::string* why) {
  d->hypothesis_pose = d->pose = w.pose;
  d->hypothesis_id = w.id;
  d->score = w.score;
  d->survivors = static_cast<int>(live_.size());
  d->cost = w.cost;
  d->inlier_fraction = w.inlier_fraction;
  const double sxy = params_.decision_sigma_fraction * params_.d_merge_m;
  const double sth = params_.decision_sigma_fraction * params_.alpha_merge_rad;
  d->covariance = Eigen::Vector3d(sxy * sxy, sxy * sxy, sth * sth).asDiagonal();

  const double r = params_.polish_radius_m;
  const double step = params_.polish_step_m > 0 ? params_.polish_step_m : std::max(r, 1.0);
  const double hr = std::max(0.0, params_.polish_heading_rad);
  const double hstep =
      params_.polish_heading_step_rad > 0 ? params_.polish_heading_step_rad : std::max(hr, 1.0);
  const int nxy = static_cast<int>(std::floor(r / step + 1e-9));
  const int nth = static_cast<int>(std::floor(hr / hstep + 1e-9));
  std::vector<Pose2D> starts;
  for (int iy = -nxy; iy <= nxy; ++iy) {
    for (int ix = -nxy; ix <= nxy; ++ix) {
      const double dx = ix * step, dy = iy * step;
      if (dx * dx + dy * dy > r * r + 1e-9) continue;
      for (int it = -nth; it <= nth; ++it) {
        starts.push_back({w.pose.x + dx, w.pose.y + dy, wrapAngle(w.pose.theta + it * hstep)});
      }
    }
  }
  // Each start matched alone (all points, a full match each: worth a thread).
  std::vector<match::MatchResult> all(starts.size());
  parallelFor(starts.size(), polish_matchers_.size(), 1, [&](std::size_t i, std::size_t t) {
    all[i] = polish_matchers_[t].match(*field_, points, starts[i]);
  });
  std::vector<match::MatchResult> results;
  for (match::MatchResult& m : all) {
    if (m.ok()) results.push_back(std::move(m));
  }
  if (results.empty()) return true;
  const auto best = std::min_element(
      results.begin(), results.end(),
      [](const match::MatchResult& a, const match::MatchResult& b) { return a.cost < b.cost; });
  // The winner moves to the best minimum of its neighbourhood, held or not.
  w.pose = d->pose = best->pose;
  d->match_covariance = best->covariance;
  d->cost = best->cost;
  d->inlier_fraction = best->inlier_fraction;
  for (const match::MatchResult& m : results) {
    const double dist = std::hypot(m.pose.x - best->pose.x, m.pose.y - best->pose.y);
    const double dth = std::abs(wrapAngle(m.pose.theta - best->pose.theta));
    if (dist < params_.polish_distinct_m && dth < params_.polish_distinct_rad) continue;
    if (best->cost > params_.score_ratio * m.cost) {
      std::ostringstream msg;
      msg.precision(3);
      msg << "decision held: hypothesis " << w.id << " has a rival minimum " << dist << " m, "
          << rad2deg(dth) << " deg away with cost " << m.cost << " (best " << best->cost << ")";
      *why = msg.str();
      return false;
    }
  }
  return true;
}

// The hypotheses that die in a cycle: reported with their reason, counted for the
// convergence rule (the paper's removals, and the extensions' when they count).
struct GlobalLocalizer::CycleKills {
  GlobalCycle* out;
  const GlobalParams* params;
  std::size_t killed = 0, counted = 0;
  void operator()(Hypothesis& h, KillReason why) {
    h.state = HypothesisState::kKilled;
    h.reason = why;
    out->hypotheses.push_back(snapshot(h));
    ++killed;
    counted += why == KillReason::kCompass || params->convergence_counts_extensions;
  }
};

// One cycle of METHOD §4.2 as named steps: odometry since the last cycle, the
// hypotheses laid when it is time, the points, then per hypothesis the compass rule,
// propagation, Perfect Match and the off-free rule; over the set pruning by cost,
// merging, convergence and scoring; the decision or a restart.
GlobalCycle GlobalLocalizer::addScan(double t, const PointCloud& points) {
  GlobalCycle out;
  out.t = t;
  out.attempt = attempt_;
  if (!started_) {
    out.note = "global localisation not started";
    return out;
  }
  if (decision_) {
    out.phase = GlobalPhase::kDecided;
    out.with_compass = with_compass_;
    out.decision = decision_;
    out.converged = converged_;
    return out;
  }
  if (!start_t_) start_t_ = t;
  const double dt = last_t_ ? std::max(0.0, t - *last_t_) : 0.0;
  last_t_ = t;
  track::OdometryIncrement inc = takeOdometryIncrement();
  if (!laid_) {
    if (!layWhenReady(t, points, out)) return out;  // waiting for the compass
    inc = {};  // laid at this scan's time: nothing to propagate
  }
  const bool empty_scan = points.cols() == 0;
  choosePoints(points, out);
  use_window_ = !empty_scan && composeWindow(t, subset_, per_scan_, window_cloud_);
  if (use_window_) out.points = static_cast<std::size_t>(window_cloud_.cols());

  const CycleContext cycle{t, dt, with_compass_ ? freshCompass(t) : std::nullopt};
  CycleKills kills{&out, &params_};
  updateHypotheses(cycle, inc, empty_scan, kills);
  if (!empty_scan) CostPruneRule{&params_}.apply(live_, cycle, kills);
  live_.erase(
      std::remove_if(live_.begin(), live_.end(),
                     [](const Hypothesis& h) { return h.state != HypothesisState::kAlive; }),
      live_.end());
  const std::size_t merged = empty_scan ? 0 : merge(out);
  out.killed = kills.killed;
  out.merged = merged;
  // METHOD §4.2.4 convergence.
  converged_ = convergence_.add(t, kills.counted + merged, params_);
  const MarginView margin = marginOf(live_);  // the cycle's one view, for every rule
  reportMargin(margin, out);
  if (!empty_scan) decideByRules(t, margin, points, out);
  for (const Hypothesis& h : live_) out.hypotheses.push_back(snapshot(h));

  out.with_compass = with_compass_;
  out.converged = converged_;
  out.live = live_.size();
  out.phase = decision_ ? GlobalPhase::kDecided
                        : (converged_ ? GlobalPhase::kScoring : GlobalPhase::kConverging);
  out.decision = decision_;
  if (!decision_) restartIfStuck(t, kills.killed, points, out);
  rememberScan(t, points);
  return out;
}

// METHOD §3 odometry increment since the previous cycle.
track::OdometryIncrement GlobalLocalizer::takeOdometryIncrement() {
  track::OdometryIncrement inc;
  if (odom_latest_ && odom_last_cycle_) {
    inc = track::incrementBetween(*odom_last_cycle_, *odom_latest_, odometry_params_.omnidirectional);
  }
  odom_last_cycle_ = odom_latest_;
  return inc;
}

// METHOD §4.1 at the first scan: with the compass heading when one is asked for and
// fresh, without after compass_wait_s. False while waiting.
bool GlobalLocalizer::layWhenReady(double t, const PointCloud& points, GlobalCycle& out) {
  if (!want_compass_) {
    layHypotheses(t, false, "", points, out);
  } else if (freshCompass(t)) {
    layHypotheses(t, true, "", points, out);
  } else if (t - *start_t_ >= params_.compass_wait_s) {
    std::ostringstream why;
    why << "no compass reading within compass_wait_s = " << params_.compass_wait_s
        << " s: running without the compass";
    layHypotheses(t, false, why.str(), points, out);
  } else {
    out.phase = GlobalPhase::kWaitingForCompass;
    out.with_compass = true;
    out.note = "waiting for a compass reading";
    return false;
  }
  out.hypotheses.clear();  // matched below, reported with their states after this cycle
  return true;
}

// The same evenly subsampled points for every hypothesis: cycle_point_budget / live,
// clamped to [min, max].
void GlobalLocalizer::choosePoints(const PointCloud& points, GlobalCycle& out) {
  const std::size_t all_points = static_cast<std::size_t>(points.cols());
  const std::size_t live0 = std::max<std::size_t>(1, live_.size());
  std::size_t n = static_cast<std::size_t>(std::max(0, params_.cycle_point_budget)) / live0;
  n = std::max(n, static_cast<std::size_t>(std::max(1, params_.min_points_per_hypothesis)));
  if (params_.max_points_per_hypothesis > 0) {
    n = std::min(n, static_cast<std::size_t>(params_.max_points_per_hypothesis));
  }
  evenSubset(points, n, subset_);
  per_scan_ = n;
  out.points = std::min(n, all_points);
}

void composeInto(const Pose2D& now, const Pose2D& then, const PointCloud& points,
                 PointCloud& out, Eigen::Index at) {
  const Pose2D rel = between(now, then);
  const double c = std::cos(rel.theta), s = std::sin(rel.theta);
  for (Eigen::Index i = 0; i < points.cols(); ++i) {
    const auto p = points.col(i);
    out.col(at + i) << static_cast<float>(rel.x + c * p.x() - s * p.y()),
        static_cast<float>(rel.y + s * p.x() + c * p.y()), p.z();
  }
}

// The older scans' points x_j in the robot frame of their time j land in this scan's
// frame at between(o_now, o_j) (+) x_j, o the odometry poses: the robot's motion between
// the two scans as its odometry measured it. A hypothesis' pose (+) that is where the
// point would be in the map if the hypothesis is the robot.
bool GlobalLocalizer::composeWindow(double t, const PointCloud& current, std::size_t per_scan,
                                    PointCloud& out) const {
  if (window_.empty() || !odom_latest_) return false;
  std::vector<const WindowScan*> older;
  for (const WindowScan& w : window_) {
    if (t - w.t <= params_.window_max_age_s) older.push_back(&w);
  }
  if (older.empty()) return false;
  const PointCloud now = finiteColumns(current);
  Eigen::Index n = now.cols();
  std::vector<PointCloud> parts(older.size());
  for (std::size_t j = 0; j < older.size(); ++j) {
    const PointCloud& all = older[j]->points;
    evenSubset(all, per_scan > 0 ? per_scan : static_cast<std::size_t>(all.cols()), parts[j]);
    n += parts[j].cols();
  }
  out.resize(3, n);
  out.leftCols(now.cols()) = now;
  Eigen::Index k = now.cols();
  for (std::size_t j = 0; j < older.size(); ++j) {
    composeInto(*odom_latest_, older[j]->odometry, parts[j], out, k);
    k += parts[j].cols();
  }
  return true;
}

// Only scans with odometry (without it the older scans cannot be placed) and with points;
// at most window_scans - 1 are kept, the current scan being the window's last.
void GlobalLocalizer::rememberScan(double t, const PointCloud& points) {
  if (params_.window_scans <= 1) return;
  if (!odom_latest_) {
    window_.clear();
    return;
  }
  if (points.cols() == 0) return;
  WindowScan w;
  w.t = t;
  w.odometry = *odom_latest_;
  w.points = finiteColumns(points);
  window_.push_back(std::move(w));
  while (window_.size() > static_cast<std::size_t>(params_.window_scans - 1) ||
         (!window_.empty() && t - window_.front().t > params_.window_max_age_s)) {
    window_.pop_front();
  }
}

// Per hypothesis: the compass rule (METHOD §4.2.1), odometry propagation with the model
// of METHOD §3 (its covariance is not kept: the match result is the hypothesis' new
// pose), Perfect Match (METHOD §4.2.2), then the off-free rule.
//
// The hypotheses are independent, so they are updated on the matchers' threads, each
// its own; the kills are then reported in the hypotheses' order, as one thread would.
void GlobalLocalizer::updateHypotheses(const CycleContext& cycle,
                                       const track::OdometryIncrement& inc, bool empty_scan,
                                       CycleKills& kills) {
  const CompassRule compass_rule{&params_};
  const OffFreeRule off_free_rule{&params_, &free_};
  const PriorRule prior_rule{&params_, backToLaying()};
  const double a_cost = lowPassGain(cycle.dt, params_.cost_filter_tau_s);
  const double a_window = lowPassGain(cycle.dt, params_.margin_window_s);
  const auto update = [&](Hypothesis& h, match::PerfectMatcher& matcher) -> KillReason {
    if (const KillReason why = compass_rule.check(h, cycle); why != KillReason::kNone) {
      return why;
    }
    track::EkfState s;
    s.pose = h.pose;
    track::predict(s, inc, odometry_params_);
    h.pose = s.pose;
    if (empty_scan) return KillReason::kNone;
    const bool match_window = use_window_ && params_.window_match;
    const match::MatchResult r =
        matcher.match(*field_, match_window ? window_cloud_ : subset_, h.pose);
    if (r.status == match::MatchStatus::kOutsideMap) return KillReason::kOutsideMap;
    if (!r.ok()) return KillReason::kNone;
    h.pose = r.pose;
    if (const KillReason why = prior_rule.check(h); why != KillReason::kNone) return why;
    h.cost = r.cost;
    h.inlier_fraction = static_cast<float>(r.inlier_fraction);
    std::size_t used = r.points_used;
    if (use_window_ && !match_window) {  // the costs on the window at the matched pose
      const match::CostAndGradient e = matcher.evaluate(*field_, window_cloud_, h.pose, false);
      used = static_cast<std::size_t>(window_cloud_.cols());
      h.cost = e.cost;
      h.inlier_fraction =
          static_cast<float>(static_cast<double>(e.inliers) / static_cast<double>(used));
    }
    const double mean = used ? h.cost / static_cast<double>(used) : 0.0;
    if (h.mean_cost_filtered < 0) {
      h.mean_cost_filtered = static_cast<float>(mean);
    } else {
      h.mean_cost_filtered += static_cast<float>(a_cost * (mean - h.mean_cost_filtered));
    }
    // The margin rule's window: every scan's fit counts (issue 27).
    if (h.window_cost < 0) {
      h.window_cost = static_cast<float>(mean);
    } else {
      h.window_cost += static_cast<float>(a_window * (mean - h.window_cost));
    }
    return off_free_rule.check(h, cycle);
  };
  std::vector<KillReason> why(live_.size(), KillReason::kNone);
  // A hypothesis' match takes about 10 us (24 points, up to 25 iterations): a thread is
  // worth starting for 32 of them. On a large site the live hypotheses (row-major, as the
  // grid lays them) cover the whole map: the field's pages are handed back after every
  // kReleaseHypotheses of them, so the resident set is the band being matched, not the
  // map (a 1 km² site's 520 MB of blocks; docs/performance.md, "Scaling").
  constexpr std::size_t kReleaseHypotheses = 8192;
  for (std::size_t c0 = 0; c0 < live_.size(); c0 += kReleaseHypotheses) {
    const std::size_t n = std::min(kReleaseHypotheses, live_.size() - c0);
    parallelFor(n, matchers_.size(), 32, [&](std::size_t i, std::size_t t) {
      why[c0 + i] = update(live_[c0 + i], matchers_[t]);
    });
    if (live_.size() > kReleaseHypotheses) field_->releaseResident();
  }
  for (std::size_t i = 0; i < live_.size(); ++i) {
    if (why[i] != KillReason::kNone) kills(live_[i], why[i]);
  }
}

// METHOD §4.2.3: merged hypotheses are reported with the one they joined.
std::size_t GlobalLocalizer::merge(GlobalCycle& out) {
  std::size_t merged = 0;
  for (const MergeRecord& m : MergeRule{&params_}.apply(live_)) {
    HypothesisSnapshot snap = snapshot(m.merged);
    snap.merged_into = m.into;
    out.hypotheses.push_back(snap);
    ++merged;
  }
  return merged;
}

// METHOD §4.2.5 after convergence: the first hypothesis at h_score (or kNone).
std::size_t GlobalLocalizer::scoreChoice() {
  const Hypothesis* chosen = ScoringRule{&params_}.apply(live_);
  return chosen ? static_cast<std::size_t>(chosen - live_.data()) : kNone;
}

// METHOD §4.2.5 after convergence and the margin rule, each when it is on: the first to
// choose decides (the scores are counted every cycle after convergence either way).
void GlobalLocalizer::decideByRules(double t, const MarginView& margin, const PointCloud& points,
                                    GlobalCycle& out) {
  const std::size_t by_score = params_.score_rule && converged_ ? scoreChoice() : kNone;
  std::size_t by_margin = kNone;
  if (params_.margin_rule) {
    const std::size_t held = margin_hold_.update(live_, margin, t, t - attempt_t_, params_);
    by_margin = marginChoice(live_, margin, t - attempt_t_, params_);
    if (by_margin == kNone) by_margin = held;
  }
  decide(by_margin != kNone ? by_margin : by_score, points, out);
}

// The margin rule's view of the cycle, reported whichever rule decides.
void GlobalLocalizer::reportMargin(const MarginView& v, GlobalCycle& out) const {
  if (v.best == kNone) return;
  GlobalCycle::Margin m;
  m.best_id = live_[v.best].id;
  m.best_pose = live_[v.best].pose;
  m.ratio = v.ratio;
  m.inlier_fraction = live_[v.best].inlier_fraction;
  out.margin = m;
}

// The hypothesis a rule chose (kNone: none) is the robot's pose once the polish and
// local check let it through.
void GlobalLocalizer::decide(std::size_t index, const PointCloud& points, GlobalCycle& out) {
  if (index == kNone) return;
  Hypothesis* chosen = &live_[index];
  GlobalDecision d;
  std::string why;
  // With the window, the polish and its local check weigh every point of it too.
  PointCloud window;
  const bool windowed = use_window_ && composeWindow(last_t_.value_or(0.0), points, 0, window);
  if (polish(*chosen, windowed ? window : points, &d, &why)) {
    d.start_pose = compose(d.pose, backToLaying());
    chosen->state = HypothesisState::kChosen;
    d.held = held_;
    decision_ = d;
  } else {
    // It has to earn its h_score points (or its margin) again, with the robot seeing
    // more meanwhile.
    ++held_;
    chosen->score = 0;
    margin_hold_.reset();
    out.note += (out.note.empty() ? "" : "; ") + why;
  }
}

Pose2D GlobalLocalizer::backToLaying() const {
  return odom_laid_ && odom_latest_ ? inverse(between(*odom_laid_, *odom_latest_)) : Pose2D{};
}

// Restarts: every hypothesis died, or the compass attempt took too long.
void GlobalLocalizer::restartIfStuck(double t, std::size_t killed, const PointCloud& points,
                                     GlobalCycle& out) {
  std::ostringstream why;
  if (live_.empty()) {
    why << "all hypotheses died (" << killed << " killed in the last cycle): restart"
        << (with_compass_ ? " without the compass" : "");
  } else if (with_compass_ && t - attempt_t_ >= params_.compass_attempt_timeout_s) {
    why << "no decision within compass_attempt_timeout_s = " << params_.compass_attempt_timeout_s
        << " s with the compass: restart without it";
  } else {
    return;
  }
  restart(t, why.str(), points, out);
  out.live = live_.size();
  out.phase = GlobalPhase::kConverging;
  out.converged = false;
  out.with_compass = with_compass_;
}

}  // namespace pm::global
