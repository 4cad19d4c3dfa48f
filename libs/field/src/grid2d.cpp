#include "pm/field/grid2d.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

#include "kernels.hpp"
#include "pm/field/edt.hpp"

namespace pm::field {

std::size_t OccupancyGrid2D::count(CellState s) const {
  return static_cast<std::size_t>(std::count(state.begin(), state.end(), s));
}

GridField2D::GridField2D(GridGeometry2D geometry, float d_max, std::vector<FieldCell> cells)
    : GridField2D() {
  *this = fromBuffer(geometry, d_max, CellBuffer<FieldCell>(std::move(cells)));
}

GridField2D GridField2D::fromBuffer(GridGeometry2D geometry, float d_max,
                                    CellBuffer<FieldCell> cells) {
  GridField2D f;
  f.geometry_ = geometry;
  f.d_max_ = d_max;
  f.cells_ = std::move(cells);
  f.ox_ = static_cast<float>(geometry.origin_x);
  f.oy_ = static_cast<float>(geometry.origin_y);
  f.inv_res_ = static_cast<float>(1.0 / geometry.resolution);
  f.checkCells();
  return f;
}

void GridField2D::checkCells() const {
  if (cells_.size() != geometry_.cells()) {
    throw std::invalid_argument("GridField2D: cell count does not match geometry");
  }
  if (reinterpret_cast<std::uintptr_t>(cells_.data()) % alignof(FieldCell) != 0) {
    throw std::invalid_argument("GridField2D: cells are not 16-byte aligned");
  }
}

GridField2D GridField2D::build(const OccupancyGrid2D& occ, const FieldParams& params) {
  const GridGeometry2D& g = occ.geometry;
  if (occ.state.size() != g.cells()) {
    throw std::invalid_argument("GridField2D::build: occupancy size does not match geometry");
  }
  const float d_max = static_cast<float>(params.d_max_m);
  std::vector<std::uint8_t> sites(occ.state.size());
  for (std::size_t i = 0; i < sites.size(); ++i) sites[i] = occ.state[i] == kOccupied;
  const std::vector<double> sq = squaredDistanceTransform2D(sites, g.width, g.height);
  std::vector<FieldCell> cells(g.cells());
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const double d = sq[i] >= kEdtInfinity ? d_max : std::sqrt(sq[i]) * g.resolution;
    cells[i] = {static_cast<float>(std::min<double>(d, d_max)), 0.0f, 0.0f, 0.0f};
  }
  // METHOD §1: 3x3 Sobel of D, divided by 8*res so the gradient is in metres per metre.
  // Borders replicate the edge cell.
  const int w = g.width, h = g.height;
  const double scale = 1.0 / (8.0 * g.resolution);
  auto D = [&](int x, int y) {
    x = std::clamp(x, 0, w - 1);
    y = std::clamp(y, 0, h - 1);
    return static_cast<double>(cells[std::size_t(y) * w + x].d);
  };
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const double gx = (D(x + 1, y - 1) + 2 * D(x + 1, y) + D(x + 1, y + 1)) -
                        (D(x - 1, y - 1) + 2 * D(x - 1, y) + D(x - 1, y + 1));
      const double gy = (D(x - 1, y + 1) + 2 * D(x, y + 1) + D(x + 1, y + 1)) -
                        (D(x - 1, y - 1) + 2 * D(x, y - 1) + D(x + 1, y - 1));
      FieldCell& c = cells[std::size_t(y) * w + x];
      c.gx = static_cast<float>(gx * scale);
      c.gy = static_cast<float>(gy * scale);
    }
  }
  return GridField2D(g, d_max, std::move(cells));
}

// The lookup itself, inlined into the batch loop: called out of line it was ~60% of a
// tracking step (callgrind, docs/performance.md).
[[gnu::always_inline]] inline bool GridField2D::lookup(float x, float y, Sample* out) const {
  const int w = geometry_.width, h = geometry_.height;
  // Continuous cell coordinates with cell centres at integers.
  float fx = x * inv_res_ - 0.5f;
  float fy = y * inv_res_ - 0.5f;
  // Inside = within the grid's outer boundary (NaN fails too); between the border cell
  // centres and the boundary the border value is held (clamped bilinear).
  if (!(fx >= -0.5f && fy >= -0.5f && fx < w - 0.5f && fy < h - 0.5f)) {
    *out = {d_max_, 0.0f, 0.0f};
    return false;
  }
  fx = std::clamp(fx, 0.0f, static_cast<float>(w - 1));
  fy = std::clamp(fy, 0.0f, static_cast<float>(h - 1));
  const int x0 = std::min(static_cast<int>(fx), std::max(w - 2, 0));
  const int y0 = std::min(static_cast<int>(fy), std::max(h - 2, 0));
  const int dx = w > 1 ? 1 : 0;
  const std::size_t dy = h > 1 ? static_cast<std::size_t>(w) : 0;
  const float ax = fx - x0, ay = fy - y0;
  const FieldCell* c00 = &cells_[static_cast<std::size_t>(y0) * w + x0];
  using V4 = Eigen::Array4f;
  const Eigen::Map<const V4, Eigen::Aligned16> v00(&c00->d), v10(&c00[dx].d),
      v01(&c00[dy].d), v11(&c00[dy + dx].d);
  const V4 r = (1.0f - ay) * ((1.0f - ax) * v00 + ax * v10) + ay * ((1.0f - ax) * v01 + ax * v11);
  *out = {r[0], r[1], r[2]};
  return true;
}

bool GridField2D::sampleAt(float x, float y, Sample* out) const {
  return lookup(x - ox_, y - oy_, out);
}

bool GridField2D::sampleAtWorld(double x, double y, Sample* out) const {
  return lookup(static_cast<float>(x - geometry_.origin_x),
                static_cast<float>(y - geometry_.origin_y), out);
}

void GridField2D::sample(const Eigen::Ref<const Eigen::Matrix3Xf>& world, Sample* out,
                         std::size_t* inside) const {
  std::size_t count = 0;
  const Eigen::Index n = world.cols();
  if (empty()) {
    for (Eigen::Index i = 0; i < n; ++i) out[i] = {d_max_, 0.0f, 0.0f};
  } else {
    for (Eigen::Index i = 0; i < n; ++i) {
      count += lookup(world(0, i) - ox_, world(1, i) - oy_, &out[i]);
    }
  }
  if (inside) *inside = count;
}

void GridField2D::sampleLocal(const Eigen::Ref<const Eigen::Matrix3Xf>& local, Sample* out,
                              std::size_t* inside) const {
  std::size_t count = 0;
  const Eigen::Index n = local.cols();
  if (empty()) {
    for (Eigen::Index i = 0; i < n; ++i) out[i] = {d_max_, 0.0f, 0.0f};
  } else {
    for (Eigen::Index i = 0; i < n; ++i) count += lookup(local(0, i), local(1, i), &out[i]);
  }
  if (inside) *inside = count;
}

std::size_t GridField2D::sampleLocalBatch(const SampleBatch& b, Kernel kernel) const {
  if (empty()) {
    for (std::size_t i = 0; i < b.n; ++i) {
      b.d[i] = d_max_;
      b.gx[i] = b.gy[i] = 0.0f;
    }
    return 0;
  }
  std::size_t count = 0, i = 0;
  if (resolveKernel(kernel) == Kernel::kAvx2 && cells_.size() * 4 < detail::kMaxGatherWords) {
    const detail::Grid2DView view{&cells_.data()->d, geometry_.width, geometry_.height,
                                  inv_res_, d_max_};
    count = detail::sample2DAvx2(view, b);
    i = b.n - b.n % 8;
  }
  for (; i < b.n; ++i) {  // the scalar reference, and the lane tail
    Sample s;
    count += lookup(b.x[i], b.y[i], &s);
    b.d[i] = s.d;
    b.gx[i] = s.gx;
    b.gy[i] = s.gy;
  }
  return count;
}

std::size_t GridField2D::sampleLocalSlopes(const Eigen::Ref<const Eigen::Matrix3Xf>& local,
                                           SampleSlopes* out) const {
  const int w = geometry_.width, h = geometry_.height;
  std::size_t count = 0;
  for (Eigen::Index i = 0; i < local.cols(); ++i) {
    SampleSlopes& o = out[i];
    o = SampleSlopes{};
    if (empty() || !lookup(local(0, i), local(1, i), &o.s)) {
      o.s = {d_max_, 0.0f, 0.0f};
      continue;
    }
    ++count;
    // The same cells and weights as lookup(); a clamped coordinate (between the border
    // centre and the boundary) holds the border value, so its slope is zero.
    const float fx_raw = local(0, i) * inv_res_ - 0.5f, fy_raw = local(1, i) * inv_res_ - 0.5f;
    const float fx = std::clamp(fx_raw, 0.0f, static_cast<float>(w - 1));
    const float fy = std::clamp(fy_raw, 0.0f, static_cast<float>(h - 1));
    const int x0 = std::min(static_cast<int>(fx), std::max(w - 2, 0));
    const int y0 = std::min(static_cast<int>(fy), std::max(h - 2, 0));
    const int dx = w > 1 ? 1 : 0;
    const std::size_t dy = h > 1 ? static_cast<std::size_t>(w) : 0;
    const float ax = fx - x0, ay = fy - y0;
    const FieldCell* c = &cells_[static_cast<std::size_t>(y0) * w + x0];
    const FieldCell &c00 = c[0], &c10 = c[dx], &c01 = c[dy], &c11 = c[dy + dx];
    const bool free_x = dx != 0 && fx_raw == fx, free_y = dy != 0 && fy_raw == fy;
    const float sx = free_x ? inv_res_ : 0.0f, sy = free_y ? inv_res_ : 0.0f;
    // d/dx of (1-ay)((1-ax)v00 + ax v10) + ay((1-ax)v01 + ax v11), and likewise in y.
    auto slope_x = [&](float v00, float v10, float v01, float v11) {
      return sx * ((1.0f - ay) * (v10 - v00) + ay * (v11 - v01));
    };
    auto slope_y = [&](float v00, float v10, float v01, float v11) {
      return sy * ((1.0f - ax) * (v01 - v00) + ax * (v11 - v10));
    };
    o.dx = slope_x(c00.d, c10.d, c01.d, c11.d);
    o.dy = slope_y(c00.d, c10.d, c01.d, c11.d);
    o.gxx = slope_x(c00.gx, c10.gx, c01.gx, c11.gx);
    o.gxy = slope_y(c00.gx, c10.gx, c01.gx, c11.gx);
    o.gyx = slope_x(c00.gy, c10.gy, c01.gy, c11.gy);
    o.gyy = slope_y(c00.gy, c10.gy, c01.gy, c11.gy);
  }
  return count;
}

}  // namespace pm::field
