#pragma once
// A 2D occupancy grid and the 2D distance/gradient field built from it (METHOD §1).

#include <cstdint>
#include <vector>

#include "pm/field/cell_buffer.hpp"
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
  std::vector<std::uint8_t> state;  // one CellState per cell, row-major

  OccupancyGrid2D() = default;
  OccupancyGrid2D(const GridGeometry2D& g, CellState fill)
      : geometry(g), state(g.cells(), fill) {}

  bool isOccupied(int ix, int iy) const { return state[geometry.index(ix, iy)] == kOccupied; }
  std::size_t count(CellState s) const;
};

struct FieldParams {
  double d_max_m = 2.0;  // cap of D (METHOD §1: >= Lc)
};

// Interleaved per-cell record (16 bytes): one SIMD load per neighbour in the bilinear
// lookup, and the two neighbours of a row share a cache line most of the time.
struct alignas(16) FieldCell {
  float d;
  float gx;
  float gy;
  float pad;
};

class GridField2D final : public DistanceField {
 public:
  GridField2D() = default;
  GridField2D(GridGeometry2D geometry, float d_max, std::vector<FieldCell> cells);
  // Cells owned elsewhere (a map file's buffer); they must be 16-byte aligned.
  static GridField2D fromBuffer(GridGeometry2D geometry, float d_max,
                                CellBuffer<FieldCell> cells);

  // Exact EDT of the occupied cells, capped at d_max, then Sobel gradients in m/m.
  static GridField2D build(const OccupancyGrid2D& occupancy, const FieldParams& params);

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
  const CellBuffer<FieldCell>& cells() const { return cells_; }
  const FieldCell& cell(int ix, int iy) const { return cells_[geometry_.index(ix, iy)]; }
  bool empty() const { return geometry_.width <= 0 || geometry_.height <= 0; }

 private:
  // (x, y) relative to the grid's corner.
  bool lookup(float x, float y, Sample* out) const;
  void checkCells() const;
  GridGeometry2D geometry_;
  float d_max_ = 2.0f;
  CellBuffer<FieldCell> cells_;
  // Lookup constants in float, precomputed once (the hot loop runs in float).
  float ox_ = 0.0f, oy_ = 0.0f, inv_res_ = 1.0f;
};

}  // namespace pm::field
