#pragma once
// The tilting laser's 3D distance field (METHOD §1, §5): exact 3D Euclidean distance
// transform of the occupied voxels in the band z >= z_min, 3x3x3 Sobel gradients along x
// and y only (the pose is planar: x, y, yaw; nothing in the match moves along z, so a
// z gradient would never be read), trilinear lookup through DistanceField.
//
// Memory (docs/robvigil.md): 4 bytes a cell, quantised. D as u16 over [0, d_max]
// (d_max / 65535 per step: 0.03 mm at d_max = 2 m), gx and gy as i8 over [-1, 1] m/m
// (1/127 per step; a Sobel of a distance field never leaves [-1, 1]). A 100 x 100 m
// building at 0.05 m with a 1.2 m band (1.8 m to a 3 m ceiling) is 2000 x 2000 x 24 cells
// = 384 MB. The grid spans only the band, where the kept points can fall.

#include <cstdint>
#include <vector>

#include "pm/field/cell_buffer.hpp"
#include "pm/field/distance_field.hpp"
#include "pm/field/grid2d.hpp"

namespace pm::field {

// Voxel (ix, iy, iz) covers [origin + i*res, origin + (i+1)*res) on each axis; its value
// stands for its centre. Row-major, x fastest, then y, then z.
struct GridGeometry3D {
  int width = 0;
  int height = 0;
  int depth = 0;
  double resolution = 0.05;
  double origin_x = 0.0;
  double origin_y = 0.0;
  double origin_z = 0.0;

  std::size_t cells() const { return static_cast<std::size_t>(width) * height * depth; }
  std::size_t index(int ix, int iy, int iz) const {
    return (static_cast<std::size_t>(iz) * height + iy) * width + ix;
  }
  double cellCenterX(int ix) const { return origin_x + (ix + 0.5) * resolution; }
  double cellCenterY(int iy) const { return origin_y + (iy + 0.5) * resolution; }
  double cellCenterZ(int iz) const { return origin_z + (iz + 0.5) * resolution; }
  double zTop() const { return origin_z + depth * resolution; }
  // The same x/y grid seen from above (the 2D free-space grid uses it).
  GridGeometry2D planar() const { return {width, height, resolution, origin_x, origin_y}; }
  bool operator==(const GridGeometry3D& o) const {
    return width == o.width && height == o.height && depth == o.depth &&
           resolution == o.resolution && origin_x == o.origin_x && origin_y == o.origin_y &&
           origin_z == o.origin_z;
  }
};

// One voxel's record: quantised D and x/y gradient (see the header comment); the 2D
// field's kBlocks4 record (grid2d.hpp).
using FieldCell3D = QuantCell;
static_assert(sizeof(FieldCell3D) == 4);

// Occupied voxels by linear index into a geometry (the band already applied by the
// caller); 4 bytes a voxel, since a building's ceiling alone is millions of them.
struct OccupiedVoxels3D {
  GridGeometry3D geometry;
  std::vector<std::uint32_t> index;  // GridGeometry3D::index of each; repeats are harmless
  std::size_t size() const { return index.size(); }
  void add(int x, int y, int z) {
    index.push_back(static_cast<std::uint32_t>(geometry.index(x, y, z)));
  }
};

class GridField3D final : public DistanceField {
 public:
  GridField3D() = default;
  GridField3D(GridGeometry3D geometry, float d_max, CellBuffer<FieldCell3D> cells);

  // Exact EDT of the occupied voxels (in place in the final cells: the build's peak is
  // the field itself), capped at d_max, then Sobel gradients. Needs d_max / resolution
  // <= 255 (squared distances in cells are held in the 16-bit D slots while they are
  // computed); throws std::invalid_argument otherwise, for a voxel outside the grid, or
  // for a grid of 2^32 cells or more.
  static GridField3D build(const OccupiedVoxels3D& occupied, const FieldParams& params);

  int dimensions() const override { return 3; }
  float dMax() const override { return d_max_; }
  double resolution() const override { return geometry_.resolution; }
  void sample(const Eigen::Ref<const Eigen::Matrix3Xf>& world, Sample* out,
              std::size_t* inside = nullptr) const override;
  bool sampleAt(float x, float y, float z, Sample* out) const;
  // The same at a world point given in double (exact far from zero).
  bool sampleAtWorld(double x, double y, double z, Sample* out) const;

  // CONVENTIONS §14, as the 2D grid: local x and y are relative to the grid's corner
  // (origin_x, origin_y), subtracted in double by the caller; z stays the world's (the
  // pose never moves it, and a building's heights are small numbers).
  Eigen::Vector2d localOrigin() const override {
    return {geometry_.origin_x, geometry_.origin_y};
  }
  void sampleLocal(const Eigen::Ref<const Eigen::Matrix3Xf>& local, Sample* out,
                   std::size_t* inside = nullptr) const override;
  // AVX2 gathers of the 4-byte records, or the scalar lookup; the same numbers either way.
  std::size_t sampleLocalBatch(const SampleBatch& batch, Kernel kernel) const override;
  // The trilinear interpolants' x/y slopes, from the same eight voxels as the lookup.
  std::size_t sampleLocalSlopes(const Eigen::Ref<const Eigen::Matrix3Xf>& local,
                                SampleSlopes* out) const override;

  const GridGeometry3D& geometry() const { return geometry_; }
  const CellBuffer<FieldCell3D>& cells() const { return cells_; }
  const FieldCell3D& cell(int ix, int iy, int iz) const {
    return cells_[geometry_.index(ix, iy, iz)];
  }
  // Dequantised values of one voxel.
  float distanceAt(int ix, int iy, int iz) const { return cell(ix, iy, iz).d * d_scale_; }
  bool empty() const { return cells_.empty(); }
  std::size_t memoryBytes() const { return cells_.size() * sizeof(FieldCell3D); }

  // The horizontal slice at height z as a planar field (for pictures: the paper's Fig. 8).
  GridField2D sliceAt(double z) const;

 private:
  // (x, y) relative to the grid's corner, z in the world frame.
  bool lookup(float x, float y, float z, Sample* out) const;
  GridGeometry3D geometry_;
  float d_max_ = 2.0f;
  float d_scale_ = 2.0f / 65535.0f;
  CellBuffer<FieldCell3D> cells_;
  float ox_ = 0.0f, oy_ = 0.0f, oz_ = 0.0f, inv_res_ = 1.0f;
};

// Squared distance in cells from each voxel centre to the nearest occupied one, capped at
// `cap` (values >= cap mean "at least cap"); the oracle-tested core of build().
std::vector<std::uint32_t> squaredDistanceTransform3D(const OccupiedVoxels3D& occupied,
                                                      std::uint32_t cap);

}  // namespace pm::field
