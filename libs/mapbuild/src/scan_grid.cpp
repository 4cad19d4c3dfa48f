#include "pm/mapbuild/scan_grid.hpp"
#include "pm/common/numeric.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>

namespace pm::mapbuild {
namespace {

enum class BeamKind { kSkip, kHit, kClear };

// What a beam contributes and how far it reaches.
BeamKind classifyBeam(float r, const RangeScan& s, const ScanGridParams& p, double* reach) {
  if (!std::isfinite(r) || r < p.min_range_m) return BeamKind::kSkip;
  const bool no_return = r >= p.max_range_m || (s.range_max_m > 0 && r >= s.range_max_m - 0.01);
  if (no_return) {
    *reach = std::min<double>(r, p.free_range_m);
    return *reach > 0 ? BeamKind::kClear : BeamKind::kSkip;
  }
  *reach = r;
  return BeamKind::kHit;
}

template <typename Visit>
void forEachBeam(const RangeScan& s, const ScanGridParams& p, Visit visit) {
  for (std::size_t i = 0; i < s.ranges.size(); ++i) {
    double reach = 0.0;
    const BeamKind kind = classifyBeam(s.ranges[i], s, p, &reach);
    if (kind == BeamKind::kSkip) continue;
    const double a = s.laser_pose.theta + s.angle_start_rad + double(i) * s.angle_step_rad;
    visit(s.laser_pose.x + reach * std::cos(a), s.laser_pose.y + reach * std::sin(a),
          kind == BeamKind::kHit);
  }
}

}  // namespace

pm::field::GridGeometry2D scanGridGeometry(const std::vector<RangeScan>& scans,
                                           double resolution, const ScanGridParams& params) {
  if (!(resolution > 0)) throw std::invalid_argument("scanGridGeometry: resolution must be > 0");
  double x_min = std::numeric_limits<double>::infinity(), y_min = x_min;
  double x_max = -x_min, y_max = -x_min;
  auto extend = [&](double x, double y) {
    x_min = std::min(x_min, x);
    x_max = std::max(x_max, x);
    y_min = std::min(y_min, y);
    y_max = std::max(y_max, y);
  };
  for (const RangeScan& s : scans) {
    extend(s.laser_pose.x, s.laser_pose.y);
    forEachBeam(s, params, [&](double x, double y, bool) { extend(x, y); });
  }
  pm::field::GridGeometry2D g;
  g.resolution = resolution;
  if (scans.empty()) return g;
  g.origin_x = std::floor((x_min - params.margin_m) / resolution) * resolution;
  g.origin_y = std::floor((y_min - params.margin_m) / resolution) * resolution;
  g.width = pm::saturatingCeil<int>((x_max + params.margin_m - g.origin_x) / resolution);
  g.height = pm::saturatingCeil<int>((y_max + params.margin_m - g.origin_y) / resolution);
  return g;
}

pm::field::OccupancyGrid2D occupancyFromScans(
    const std::vector<RangeScan>& scans, const pm::field::GridGeometry2D& g,
    const ScanGridParams& params, const std::function<void(std::size_t, std::size_t)>& progress) {
  std::vector<std::uint32_t> hits(g.cells(), 0), misses(g.cells(), 0);
  const double inv = 1.0 / g.resolution;
  auto inside = [&](long ix, long iy) {
    return ix >= 0 && iy >= 0 && ix < g.width && iy < g.height;
  };

  // Amanatides & Woo grid traversal: every cell the segment crosses, the end cell last.
  auto castRay = [&](double x0, double y0, double x1, double y1, bool hit) {
    const double fx0 = (x0 - g.origin_x) * inv, fy0 = (y0 - g.origin_y) * inv;
    const double fx1 = (x1 - g.origin_x) * inv, fy1 = (y1 - g.origin_y) * inv;
    long ix = pm::saturatingFloor<long>(fx0), iy = pm::saturatingFloor<long>(fy0);
    const long ex = pm::saturatingFloor<long>(fx1), ey = pm::saturatingFloor<long>(fy1);
    const double dx = fx1 - fx0, dy = fy1 - fy0;
    const long sx = dx > 0 ? 1 : -1, sy = dy > 0 ? 1 : -1;
    const double inf = std::numeric_limits<double>::infinity();
    const double tdx = dx != 0 ? std::abs(1.0 / dx) : inf;
    const double tdy = dy != 0 ? std::abs(1.0 / dy) : inf;
    double tx = dx > 0 ? (ix + 1 - fx0) * tdx : dx < 0 ? (fx0 - ix) * tdx : inf;
    double ty = dy > 0 ? (iy + 1 - fy0) * tdy : dy < 0 ? (fy0 - iy) * tdy : inf;
    long steps = std::abs(ex - ix) + std::abs(ey - iy);
    for (; steps > 0; --steps) {
      if (inside(ix, iy)) ++misses[g.index(int(ix), int(iy))];
      if (tx < ty) {
        ix += sx;
        tx += tdx;
      } else {
        iy += sy;
        ty += tdy;
      }
    }
    if (!inside(ix, iy)) return;
    if (hit) {
      ++hits[g.index(int(ix), int(iy))];
    } else {
      ++misses[g.index(int(ix), int(iy))];
    }
  };

  for (std::size_t k = 0; k < scans.size(); ++k) {
    const RangeScan& s = scans[k];
    forEachBeam(s, params, [&](double x, double y, bool hit) {
      castRay(s.laser_pose.x, s.laser_pose.y, x, y, hit);
    });
    if (progress) progress(k + 1, scans.size());
  }

  pm::field::OccupancyGrid2D occ(g, pm::field::kUnknown);
  for (std::size_t i = 0; i < occ.state.size(); ++i) {
    const double seen = double(hits[i]) + misses[i];
    if (seen == 0) continue;
    const bool occupied = hits[i] >= std::uint32_t(std::max(params.min_hits, 1)) &&
                          hits[i] / seen >= params.occupied_ratio;
    occ.state[i] = occupied ? pm::field::kOccupied : pm::field::kFree;
  }
  return occ;
}

}  // namespace pm::mapbuild
