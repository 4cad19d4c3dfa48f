#include "pm/field/grid2d.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "kernels.hpp"
#include "pm/field/edt.hpp"

namespace pm::field {

std::size_t OccupancyGrid2D::count(CellState s) const {
  return static_cast<std::size_t>(std::count(state.begin(), state.end(), s));
}

const char* toString(FieldLayout layout) {
  return layout == FieldLayout::kBlocks4 ? "blocks4" : "dense16";
}

bool parseFieldLayout(const std::string& text, FieldLayout* out) {
  if (text == "blocks4") {
    *out = FieldLayout::kBlocks4;
  } else if (text == "dense16") {
    *out = FieldLayout::kDense16;
  } else {
    return false;
  }
  return true;
}

QuantCell quantise(const FieldCell& c, float d_max) {
  const double to_q = 65535.0 / d_max;
  auto grad = [](float v) {
    return static_cast<std::int8_t>(std::lround(std::clamp(double(v), -1.0, 1.0) * 127.0));
  };
  const double d = std::clamp(double(c.d), 0.0, double(d_max));
  return {static_cast<std::uint16_t>(std::lround(d * to_q)), grad(c.gx), grad(c.gy)};
}

namespace {

constexpr QuantCell kConstantCell{65535, 0, 0};

bool isConstant(const QuantCell& q) {
  return q.d == kConstantCell.d && q.gx == 0 && q.gy == 0;
}

// The blocks of a w x h grid whose cell (x, y) is cell_of(x, y) (a FieldCell), quantised;
// a block whose 32 x 32 stored cells (its overlap with the next blocks included) are all
// the constant value is block 0.
template <class CellOf>
FieldBlocks packBlocks(int w, int h, float d_max, CellOf cell_of) {
  constexpr int kSide = FieldBlocks::kSide, kStride = FieldBlocks::kStride;
  FieldBlocks b;
  b.blocks_x = blocksAlong(w);
  b.blocks_y = blocksAlong(h);
  std::vector<std::uint32_t> index(static_cast<std::size_t>(b.blocks_x) * b.blocks_y, 0);
  std::vector<QuantCell> cells(FieldBlocks::kCells, kConstantCell);
  std::vector<QuantCell> block(FieldBlocks::kCells);
  for (int by = 0; by < b.blocks_y; ++by) {
    for (int bx = 0; bx < b.blocks_x; ++bx) {
      bool constant = true;
      for (int j = 0; j < kSide; ++j) {
        for (int i = 0; i < kSide; ++i) {
          const int x = bx * kStride + i, y = by * kStride + j;
          const QuantCell q = x < w && y < h ? quantise(cell_of(x, y), d_max) : kConstantCell;
          block[static_cast<std::size_t>(j * kSide + i)] = q;
          constant = constant && isConstant(q);
        }
      }
      if (constant) continue;
      index[static_cast<std::size_t>(by) * b.blocks_x + bx] =
          static_cast<std::uint32_t>(cells.size() / FieldBlocks::kCells);
      cells.insert(cells.end(), block.begin(), block.end());
    }
  }
  b.index = CellBuffer<std::uint32_t>(std::move(index));
  b.cells = CellBuffer<QuantCell>(std::move(cells));
  return b;
}

}  // namespace

GridField2D::GridField2D(GridGeometry2D geometry, float d_max, std::vector<FieldCell> cells,
                         FieldLayout layout)
    : GridField2D() {
  if (layout == FieldLayout::kDense16) {
    *this = fromBuffer(geometry, d_max, CellBuffer<FieldCell>(std::move(cells)));
    return;
  }
  if (cells.size() != geometry.cells()) {
    throw std::invalid_argument("GridField2D: cell count does not match geometry");
  }
  const auto w = static_cast<std::size_t>(geometry.width);
  *this = fromBlocks(geometry, d_max,
                     packBlocks(geometry.width, geometry.height, d_max,
                                [&](int x, int y) { return cells[std::size_t(y) * w + x]; }));
}

void GridField2D::setLookupConstants() {
  ox_ = static_cast<float>(geometry_.origin_x);
  oy_ = static_cast<float>(geometry_.origin_y);
  inv_res_ = static_cast<float>(1.0 / geometry_.resolution);
  d_scale_ = d_max_ / 65535.0f;
}

GridField2D GridField2D::fromBuffer(GridGeometry2D geometry, float d_max,
                                    CellBuffer<FieldCell> cells) {
  GridField2D f;
  f.geometry_ = geometry;
  f.d_max_ = d_max;
  f.layout_ = FieldLayout::kDense16;
  f.cells_ = std::move(cells);
  f.setLookupConstants();
  f.checkCells();
  return f;
}

GridField2D GridField2D::fromBlocks(GridGeometry2D geometry, float d_max, FieldBlocks blocks) {
  GridField2D f;
  f.geometry_ = geometry;
  f.d_max_ = d_max;
  f.layout_ = FieldLayout::kBlocks4;
  f.blocks_ = std::move(blocks);
  f.setLookupConstants();
  f.checkCells();
  return f;
}

void GridField2D::checkCells() const {
  if (layout_ == FieldLayout::kDense16) {
    if (cells_.size() != geometry_.cells()) {
      throw std::invalid_argument("GridField2D: cell count does not match geometry");
    }
    if (reinterpret_cast<std::uintptr_t>(cells_.data()) % alignof(FieldCell) != 0) {
      throw std::invalid_argument("GridField2D: cells are not 16-byte aligned");
    }
    return;
  }
  const FieldBlocks& b = blocks_;
  const bool sized = geometry_.width >= 0 && geometry_.height >= 0 &&
                     b.blocks_x == blocksAlong(geometry_.width) &&
                     b.blocks_y == blocksAlong(geometry_.height) &&
                     b.index.size() == std::size_t(b.blocks_x) * std::size_t(b.blocks_y) &&
                     b.cells.size() % FieldBlocks::kCells == 0 && b.blockCount() >= 1;
  if (!sized) {
    throw std::invalid_argument("GridField2D: block counts do not match the geometry");
  }
  if (reinterpret_cast<std::uintptr_t>(b.cells.data()) % alignof(QuantCell) != 0 ||
      reinterpret_cast<std::uintptr_t>(b.index.data()) % alignof(std::uint32_t) != 0) {
    throw std::invalid_argument("GridField2D: blocks are not 4-byte aligned");
  }
  for (std::size_t i = 0; i < b.index.size(); ++i) {
    if (b.index[i] >= b.blockCount()) {
      throw std::invalid_argument("GridField2D: block " + std::to_string(i) + " names block " +
                                  std::to_string(b.index[i]) + " of " +
                                  std::to_string(b.blockCount()));
    }
  }
  for (std::size_t i = 0; i < FieldBlocks::kCells; ++i) {
    if (!isConstant(b.cells[i])) {
      throw std::invalid_argument("GridField2D: block 0 is not the constant block");
    }
  }
}

FieldCell GridField2D::cell(int ix, int iy) const {
  if (layout_ == FieldLayout::kDense16) return cells_[geometry_.index(ix, iy)];
  const QuantCell& q = *quantAt(ix, iy);
  return {static_cast<float>(q.d) * d_scale_, static_cast<float>(q.gx) * kGradientQuantum,
          static_cast<float>(q.gy) * kGradientQuantum, 0.0f};
}

std::size_t GridField2D::memoryBytes() const {
  return layout_ == FieldLayout::kDense16 ? cells_.size() * sizeof(FieldCell)
                                          : blocks_.memoryBytes();
}

GridField2D GridField2D::withLayout(FieldLayout layout) const {
  if (layout == layout_ || empty()) return *this;
  if (layout == FieldLayout::kBlocks4) {
    return fromBlocks(geometry_, d_max_,
                      packBlocks(geometry_.width, geometry_.height, d_max_,
                                 [&](int x, int y) { return cell(x, y); }));
  }
  std::vector<FieldCell> cells(geometry_.cells());
  for (std::size_t i = 0; i < cells.size(); ++i) cells[i] = cellAt(i);
  return GridField2D(geometry_, d_max_, std::move(cells));
}

namespace {

// METHOD §1: 3x3 Sobel of D (row-major, metres), divided by 8*res so the gradient is in
// metres per metre. Borders replicate the edge cell.
struct Sobel {
  const float* d;
  int w, h;
  double scale;
  double at(int x, int y) const {
    x = std::clamp(x, 0, w - 1);
    y = std::clamp(y, 0, h - 1);
    return d[std::size_t(y) * w + x];
  }
  FieldCell cell(int x, int y) const {
    const double gx = (at(x + 1, y - 1) + 2 * at(x + 1, y) + at(x + 1, y + 1)) -
                      (at(x - 1, y - 1) + 2 * at(x - 1, y) + at(x - 1, y + 1));
    const double gy = (at(x - 1, y + 1) + 2 * at(x, y + 1) + at(x + 1, y + 1)) -
                      (at(x - 1, y - 1) + 2 * at(x, y - 1) + at(x + 1, y - 1));
    return {static_cast<float>(at(x, y)), static_cast<float>(gx * scale),
            static_cast<float>(gy * scale), 0.0f};
  }
};

// D in metres capped at d_max, in float (the cells' precision), from the exact EDT of the
// occupied cells. The capped float transform (4 bytes a cell, no site array) where the
// cap fits it, the double one beyond 4096 cells of d_max; the same values either way.
std::vector<float> distancesMetres(const OccupancyGrid2D& occ, float d_max) {
  const GridGeometry2D& g = occ.geometry;
  const double d_max_cells = double(d_max) / g.resolution;
  // Any squared distance at or above the cap is beyond d_max.
  const double cap = std::ceil(d_max_cells * d_max_cells) + 1.0;
  auto metres = [&](double sq) {
    const double m = sq >= kEdtInfinity ? d_max : std::sqrt(sq) * g.resolution;
    return static_cast<float>(std::min<double>(m, d_max));
  };
  if (cap <= double(1 << 24)) {
    std::vector<float> d =
        cappedSquaredDistanceTransform2D(occ.state, kOccupied, g.width, g.height, cap);
    for (float& v : d) v = metres(v);
    return d;
  }
  std::vector<std::uint8_t> sites(occ.state.size());
  for (std::size_t i = 0; i < sites.size(); ++i) sites[i] = occ.state[i] == kOccupied;
  const std::vector<double> sq = squaredDistanceTransform2D(sites, g.width, g.height);
  std::vector<float> d(sq.size());
  for (std::size_t i = 0; i < sq.size(); ++i) d[i] = metres(sq[i]);
  return d;
}

}  // namespace

GridField2D GridField2D::build(const OccupancyGrid2D& occ, const FieldParams& params) {
  const GridGeometry2D& g = occ.geometry;
  if (occ.state.size() != g.cells()) {
    throw std::invalid_argument("GridField2D::build: occupancy size does not match geometry");
  }
  const float d_max = static_cast<float>(params.d_max_m);
  const std::vector<float> d = distancesMetres(occ, d_max);
  const Sobel sobel{d.data(), g.width, g.height, 1.0 / (8.0 * g.resolution)};
  if (params.layout == FieldLayout::kBlocks4) {
    return fromBlocks(g, d_max, packBlocks(g.width, g.height, d_max, [&](int x, int y) {
                        return sobel.cell(x, y);
                      }));
  }
  std::vector<FieldCell> cells(g.cells());
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) cells[std::size_t(y) * g.width + x] = sobel.cell(x, y);
  }
  return GridField2D(g, d_max, std::move(cells));
}

namespace {

// Where a point falls: the lower-left neighbour (x0, y0), the steps to the others (0 on
// a one-cell axis) and the bilinear weights.
struct Corner {
  int x0, y0, dx, dy;
  float ax, ay;
};

// Inside = within the grid's outer boundary (NaN fails too); between the border cell
// centres and the boundary the border value is held (clamped bilinear). (x, y) relative
// to the grid's corner, in cells with cell centres at integers once `inv_res` applied.
[[gnu::always_inline]] inline bool locate(float x, float y, float inv_res, int w, int h,
                                          Corner* c) {
  float fx = x * inv_res - 0.5f;
  float fy = y * inv_res - 0.5f;
  if (!(fx >= -0.5f && fy >= -0.5f && fx < w - 0.5f && fy < h - 0.5f)) return false;
  fx = std::clamp(fx, 0.0f, static_cast<float>(w - 1));
  fy = std::clamp(fy, 0.0f, static_cast<float>(h - 1));
  c->x0 = std::min(static_cast<int>(fx), std::max(w - 2, 0));
  c->y0 = std::min(static_cast<int>(fy), std::max(h - 2, 0));
  c->dx = w > 1 ? 1 : 0;
  c->dy = h > 1 ? 1 : 0;
  c->ax = fx - c->x0;
  c->ay = fy - c->y0;
  return true;
}

}  // namespace

// The lookup itself, inlined into the batch loop: called out of line it was ~60% of a
// tracking step (callgrind, docs/performance.md).
[[gnu::always_inline]] inline bool GridField2D::lookup(float x, float y, Sample* out) const {
  if (layout_ == FieldLayout::kBlocks4) return lookupBlocks(x, y, out);
  const int w = geometry_.width, h = geometry_.height;
  Corner k{};
  if (!locate(x, y, inv_res_, w, h, &k)) {
    *out = {d_max_, 0.0f, 0.0f};
    return false;
  }
  const std::size_t dy = k.dy ? static_cast<std::size_t>(w) : 0;
  const float ax = k.ax, ay = k.ay;
  const FieldCell* c00 = &cells_[static_cast<std::size_t>(k.y0) * w + k.x0];
  using V4 = Eigen::Array4f;
  const Eigen::Map<const V4, Eigen::Aligned16> v00(&c00->d), v10(&c00[k.dx].d),
      v01(&c00[dy].d), v11(&c00[dy + k.dx].d);
  const V4 r = (1.0f - ay) * ((1.0f - ax) * v00 + ax * v10) + ay * ((1.0f - ax) * v01 + ax * v11);
  *out = {r[0], r[1], r[2]};
  return true;
}

// kBlocks4: the block of the lower-left neighbour holds all four (FieldBlocks), bilinear
// on the integer steps, then scaled; the AVX2 kernel does the same operations.
[[gnu::always_inline]] inline bool GridField2D::lookupBlocks(float x, float y,
                                                             Sample* out) const {
  Corner k{};
  if (!locate(x, y, inv_res_, geometry_.width, geometry_.height, &k)) {
    *out = {d_max_, 0.0f, 0.0f};
    return false;
  }
  // x0 <= width - 2 (or 0), so x0 % 31 <= 30 and x0 + 1 is in the same block; also in y.
  const QuantCell* c = quantAt(k.x0, k.y0);
  const QuantCell& c00 = c[0];
  const QuantCell& c10 = c[k.dx];
  const QuantCell& c01 = c[k.dy * FieldBlocks::kSide];
  const QuantCell& c11 = c[k.dy * FieldBlocks::kSide + k.dx];
  const float ax = k.ax, ay = k.ay, bx = 1.0f - ax, by = 1.0f - ay;
  auto bil = [&](float v00, float v10, float v01, float v11) {
    return by * (bx * v00 + ax * v10) + ay * (bx * v01 + ax * v11);
  };
  out->d = bil(c00.d, c10.d, c01.d, c11.d) * d_scale_;
  out->gx = bil(c00.gx, c10.gx, c01.gx, c11.gx) * kGradientQuantum;
  out->gy = bil(c00.gy, c10.gy, c01.gy, c11.gy) * kGradientQuantum;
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

// The AVX2 kernel of the layout on whole lanes; returns the points done (0 when the
// kernel cannot run: the CPU, or a grid too large for 32-bit gather indices).
std::size_t GridField2D::sampleAvx2(const SampleBatch& b, std::size_t* inside) const {
  if (layout_ == FieldLayout::kDense16) {
    if (cells_.size() * 4 >= detail::kMaxGatherWords) return 0;
    const detail::Grid2DView view{&cells_.data()->d, geometry_.width, geometry_.height,
                                  inv_res_, d_max_};
    *inside = detail::sample2DAvx2(view, b);
    return b.n - b.n % 8;
  }
  if (blocks_.cells.size() >= detail::kMaxGatherWords ||
      blocks_.index.size() >= detail::kMaxGatherWords) {
    return 0;
  }
  const detail::Blocks2DView view{
      blocks_.index.data(),  reinterpret_cast<const std::uint32_t*>(blocks_.cells.data()),
      geometry_.width,       geometry_.height,
      blocks_.blocks_x,      inv_res_,
      d_max_,                d_scale_,
      kGradientQuantum};
  *inside = detail::sampleBlocks2DAvx2(view, b);
  return b.n - b.n % 8;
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
  if (resolveKernel(kernel) == Kernel::kAvx2) i = sampleAvx2(b, &count);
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
    Corner k{};
    locate(local(0, i), local(1, i), inv_res_, w, h, &k);
    const float fx_raw = local(0, i) * inv_res_ - 0.5f, fy_raw = local(1, i) * inv_res_ - 0.5f;
    const float fx = std::clamp(fx_raw, 0.0f, static_cast<float>(w - 1));
    const float fy = std::clamp(fy_raw, 0.0f, static_cast<float>(h - 1));
    const FieldCell c00 = cell(k.x0, k.y0), c10 = cell(k.x0 + k.dx, k.y0),
                    c01 = cell(k.x0, k.y0 + k.dy), c11 = cell(k.x0 + k.dx, k.y0 + k.dy);
    const bool free_x = k.dx != 0 && fx_raw == fx, free_y = k.dy != 0 && fy_raw == fy;
    const float sx = free_x ? inv_res_ : 0.0f, sy = free_y ? inv_res_ : 0.0f;
    const float ax = k.ax, ay = k.ay;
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
