#pragma once
// Internal: the AVX2 batch lookups of the 2D and 3D grids (kernels_avx2.cpp). Compiled at
// the baseline ISA with per-function target attributes, called only after
// resolveKernel() said the CPU has AVX2 and FMA. Each processes the first n - n % 8
// points (whole lanes) and returns how many of them fell inside; the caller does the tail
// with the scalar lookup, so the two paths share one reference.

#include <cstddef>
#include <cstdint>

#include "pm/field/distance_field.hpp"

namespace pm::field::detail {

// A 2D grid of interleaved 16-byte records {d, gx, gy, pad}; w, h >= 1.
struct Grid2DView {
  const float* cells = nullptr;
  int w = 0, h = 0;
  float inv_res = 1.0f, d_max = 2.0f;
};
// Whole lanes only; the point coordinates are relative to the grid's corner.
std::size_t sample2DAvx2(const Grid2DView& g, const SampleBatch& b);

// A 2D grid of kBlocks4 blocks (grid2d.hpp: FieldBlocks, 32 x 32 cells every 31):
// `index` the block numbers (blocks_x per row), `cells` the blocks' 4-byte records
// {u16 d, i8 gx, i8 gy} as words; w, h below 2^20.
struct Blocks2DView {
  const std::uint32_t* index = nullptr;
  const std::uint32_t* cells = nullptr;
  int w = 0, h = 0, blocks_x = 0;
  float inv_res = 1.0f, d_max = 2.0f, d_scale = 1.0f, g_scale = 1.0f;
};
std::size_t sampleBlocks2DAvx2(const Blocks2DView& g, const SampleBatch& b);

// A 3D grid of 4-byte records {u16 d, i8 gx, i8 gy}; w, h, depth >= 2. Points' x and y
// are relative to the grid's corner (as in 2D), z is the world's: oz is the grid's bottom.
struct Grid3DView {
  const std::uint32_t* cells = nullptr;
  int w = 0, h = 0, depth = 0;
  float oz = 0.0f, inv_res = 1.0f, d_max = 2.0f, d_scale = 1.0f, g_scale = 1.0f;
};
std::size_t sample3DAvx2(const Grid3DView& g, const SampleBatch& b);

// Gathers take 32-bit signed indices: the vector path is used only below this many
// 32-bit words of cells (a larger grid runs the scalar path).
constexpr std::size_t kMaxGatherWords = std::size_t{1} << 31;

}  // namespace pm::field::detail
