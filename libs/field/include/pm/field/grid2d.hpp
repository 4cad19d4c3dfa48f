#pragma once
// A 2D occupancy grid and the 2D distance/gradient field built from it (METHOD §1).

#include <cstdint>
#include <string>
#include <vector>

#include "pm/field/cell_buffer.hpp"
#include "pm/field/cell_states.hpp"
#include "pm/field/distance_field.hpp"

namespace pm::field {

// Cell (ix, iy) covers [origin_x + ix*res, origin_x + (ix+1)*res) and likewise in y;
// its value stands for the cell centre. Row-major, ix fastest.
struct GridGeometry2D {
  int width = 0;
  int height = 0;
  double resolution = 0.05;
  double origin_x = 0.0;
  double origin_y = 0.0;

  std::size_t cells() const { return static_cast<std::size_t>(width) * height; }
  std::size_t index(int ix, int iy) const {
    return static_cast<std::size_t>(iy) * width + ix;
  }
  double cellCenterX(int ix) const { return origin_x + (ix + 0.5) * resolution; }
  double cellCenterY(int iy) const { return origin_y + (iy + 0.5) * resolution; }
  bool operator==(const GridGeometry2D& o) const {
    return width == o.width && height == o.height && resolution == o.resolution &&
           origin_x == o.origin_x && origin_y == o.origin_y;
  }
};

// Cell states of a map source. Only occupied cells make the field; free cells are where
// global localisation lays its hypotheses (METHOD §4); unknown is neither.
enum CellState : std::uint8_t { kUnknown = 0, kFree = 1, kOccupied = 2 };

struct OccupancyGrid2D {
  GridGeometry2D geometry;
  CellStates state;  // one CellState per cell, row-major

  OccupancyGrid2D() = default;
  OccupancyGrid2D(const GridGeometry2D& g, CellState fill)
      : geometry(g), state(g.cells(), fill) {}

  bool isOccupied(int ix, int iy) const { return state[geometry.index(ix, iy)] == kOccupied; }
  std::size_t count(CellState s) const;
};

// How a 2D field keeps its cells (docs/performance.md "Scaling", docs/pmmap-format.md).
// kBlocks4: 4-byte quantised cells (the 3D field's record: u16 D over [0, d_max], i8 gx
// and gy over [-1, 1] m/m) in blocks of 32 x 32 cells, only where a block holds anything
// but the constant far-field value (D = d_max, zero gradient); every other block is one
// shared constant block. Memory grows with the mapped structure, not with the bounding
// box. kDense16: every cell of the bounding box as four floats (d, gx, gy, pad), the
// layout of .pmmap versions 1 and 2, kept as the option without quantisation.
enum class FieldLayout : std::uint8_t { kDense16 = 0, kBlocks4 = 1 };
const char* toString(FieldLayout layout);
// "dense16" or "blocks4"; false for anything else.
bool parseFieldLayout(const std::string& text, FieldLayout* out);

struct FieldParams {
  double d_max_m = 2.0;  // cap of D (METHOD §1: >= Lc)
  // dense16 stays the default for now: with blocks4, global localisation's margin rule
  // (docs/global-localisation.md) made one wrong decision in 50 compass-free Intel starts
  // (docs/performance.md, "Scaling"); blocks4 is pm-map-build --field-layout blocks4.
  FieldLayout layout = FieldLayout::kDense16;
};

// Interleaved per-cell record (16 bytes): one SIMD load per neighbour in the bilinear
// lookup, and the two neighbours of a row share a cache line most of the time.
struct alignas(16) FieldCell {
  float d;
  float gx;
  float gy;
  float pad;
};

// The quantised record of kBlocks4 (the same as the 3D field's voxel, grid3d.hpp).
struct alignas(4) QuantCell {
  std::uint16_t d;
  std::int8_t gx;
  std::int8_t gy;
};
static_assert(sizeof(QuantCell) == 4);
constexpr float kGradientQuantum = 1.0f / 127.0f;  // m/m per gradient step

// The sparse blocks of a kBlocks4 field. Blocks overlap by one cell so that a bilinear
// lookup's four neighbours always lie in one block (one index read, then four cells of one
// 4 KB block): block (bx, by) stores the 32 x 32 cells [31 bx, 31 bx + 32) x
// [31 by, 31 by + 32), row-major inside the block (x fastest), and cell (ix, iy) is read
// from block (ix / 31, iy / 31) at (ix % 31, iy % 31). index[by * blocks_x + bx] is the
// block's number n, cells [1024 n, 1024 n + 1024) its records. Block 0 is the shared
// constant block (D = d_max, zero gradient); cells past the grid's edge hold the constant
// value and are never read.
struct FieldBlocks {
  static constexpr int kSide = 32;           // cells stored along a block's side
  static constexpr int kStride = kSide - 1;  // cells from one block's start to the next
  static constexpr std::size_t kCells = std::size_t{kSide} * kSide;
  int blocks_x = 0;
  int blocks_y = 0;
  CellBuffer<std::uint32_t> index;
  CellBuffer<QuantCell> cells;
  std::size_t blockCount() const { return cells.size() / kCells; }
  std::size_t memoryBytes() const {
    return index.size() * sizeof(std::uint32_t) + cells.size() * sizeof(QuantCell);
  }
};
// Blocks needed along a side of n cells (every cell's own block, ix / 31).
inline int blocksAlong(int n) { return n <= 0 ? 0 : (n - 1) / FieldBlocks::kStride + 1; }

class GridField2D final : public DistanceField {
 public:
  GridField2D() = default;
  // `cells` row-major as GridGeometry2D says; quantised into blocks for kBlocks4.
  GridField2D(GridGeometry2D geometry, float d_max, std::vector<FieldCell> cells,
              FieldLayout layout = FieldLayout::kDense16);
  // Cells owned elsewhere (a map file's buffer); they must be 16-byte aligned.
  static GridField2D fromBuffer(GridGeometry2D geometry, float d_max,
                                CellBuffer<FieldCell> cells);
  // Blocks owned elsewhere or not; checked (sizes, every index below the block count,
  // block 0 constant) and thrown std::invalid_argument on.
  static GridField2D fromBlocks(GridGeometry2D geometry, float d_max, FieldBlocks blocks);

  // Exact EDT of the occupied cells, capped at d_max, then Sobel gradients in m/m, in
  // the layout params.layout says (kBlocks4 holds exactly kDense16's cells quantised).
  static GridField2D build(const OccupancyGrid2D& occupancy, const FieldParams& params);

  // The same field in another layout (dense -> blocks quantises; blocks -> dense holds
  // the quantised values).
  GridField2D withLayout(FieldLayout layout) const;

  int dimensions() const override { return 2; }
  float dMax() const override { return d_max_; }
  double resolution() const override { return geometry_.resolution; }
  void sample(const Eigen::Ref<const Eigen::Matrix3Xf>& world, Sample* out,
              std::size_t* inside = nullptr) const override;

  // Relative to the lower-left corner of the grid (origin_x, origin_y), in double.
  Eigen::Vector2d localOrigin() const override {
    return {geometry_.origin_x, geometry_.origin_y};
  }
  void sampleLocal(const Eigen::Ref<const Eigen::Matrix3Xf>& local, Sample* out,
                   std::size_t* inside = nullptr) const override;
  // AVX2 gathers (8 points a step) or the scalar lookup; the same numbers either way.
  std::size_t sampleLocalBatch(const SampleBatch& batch, Kernel kernel) const override;
  // The bilinear interpolants' own slopes, from the same four cells as the lookup.
  std::size_t sampleLocalSlopes(const Eigen::Ref<const Eigen::Matrix3Xf>& local,
                                SampleSlopes* out) const override;

  // Single-point bilinear lookup (same rules as sample()). Returns false outside.
  bool sampleAt(float x, float y, Sample* out) const;
  // The same at a world point given in double (exact far from zero).
  bool sampleAtWorld(double x, double y, Sample* out) const;

  const GridGeometry2D& geometry() const { return geometry_; }
  FieldLayout layout() const { return layout_; }
  // One cell's values (dequantised in kBlocks4), by (ix, iy) or by row-major index.
  FieldCell cell(int ix, int iy) const;
  FieldCell cellAt(std::size_t index) const {
    const auto w = static_cast<std::size_t>(geometry_.width);
    return cell(static_cast<int>(index % w), static_cast<int>(index / w));
  }
  // kDense16's cells (empty in kBlocks4) and kBlocks4's blocks (empty in kDense16).
  const CellBuffer<FieldCell>& denseCells() const { return cells_; }
  const FieldBlocks& blocks() const { return blocks_; }
  // Bytes the cells take (the blocks and their index, or the dense array).
  std::size_t memoryBytes() const;
  void releaseResident() const override {
    cells_.releaseResident();
    blocks_.index.releaseResident();
    blocks_.cells.releaseResident();
  }
  bool empty() const { return geometry_.width <= 0 || geometry_.height <= 0; }

 private:
  // (x, y) relative to the grid's corner.
  bool lookup(float x, float y, Sample* out) const;
  bool lookupBlocks(float x, float y, Sample* out) const;
  std::size_t sampleAvx2(const SampleBatch& b, std::size_t* inside) const;
  // The first of the stored cells of the block holding (ix, iy) at its (0, 0) position
  // plus the offset of (ix, iy) in it: the other neighbours are at +1 and +32.
  const QuantCell* quantAt(int ix, int iy) const {
    constexpr int kS = FieldBlocks::kStride;
    const std::uint32_t b = blocks_.index[static_cast<std::size_t>(iy / kS) *
                                              static_cast<std::size_t>(blocks_.blocks_x) +
                                          static_cast<std::size_t>(ix / kS)];
    return blocks_.cells.data() + static_cast<std::size_t>(b) * FieldBlocks::kCells +
           static_cast<std::size_t>((iy % kS) * FieldBlocks::kSide + ix % kS);
  }
  void checkCells() const;
  void setLookupConstants();
  GridGeometry2D geometry_;
  float d_max_ = 2.0f;
  FieldLayout layout_ = FieldLayout::kDense16;
  CellBuffer<FieldCell> cells_;
  FieldBlocks blocks_;
  // Lookup constants in float, precomputed once (the hot loop runs in float).
  float ox_ = 0.0f, oy_ = 0.0f, inv_res_ = 1.0f;
  float d_scale_ = 2.0f / 65535.0f;  // kBlocks4: metres per D step
};

// Quantises one cell as kBlocks4 and the 3D field do: D over [0, d_max] in 65535 steps,
// the gradient over [-1, 1] in 127 steps (a Sobel of a distance field stays in [-1, 1]).
QuantCell quantise(const FieldCell& c, float d_max);

}  // namespace pm::field
