// AVX2 batch lookups (see kernels.hpp). The arithmetic repeats the scalar lookups'
// operations in the same order (multiply and add, no fused multiply-add), so each lane's
// result is the scalar one bit for bit; the gathers are what make it faster: 8 points'
// neighbours at once instead of one point's.
#include "kernels.hpp"

#if defined(__GNUC__) && defined(__x86_64__)
#include <immintrin.h>
#define PM_HAVE_AVX2_KERNELS 1
#endif

namespace pm::field::detail {

#if defined(PM_HAVE_AVX2_KERNELS)

namespace {
#define PM_AVX2 __attribute__((target("avx2,fma")))

PM_AVX2 inline __m256 lerp(__m256 a, __m256 one_minus_a, __m256 v0, __m256 v1) {
  return _mm256_add_ps(_mm256_mul_ps(one_minus_a, v0), _mm256_mul_ps(a, v1));
}

// One channel of the bilinear lookup: four gathers at the neighbours' indices, then
// (1-ay)*((1-ax)*v00 + ax*v10) + ay*((1-ax)*v01 + ax*v11), as the scalar lookup.
PM_AVX2 inline __m256 bilinear(const float* base, __m256i i00, __m256i i10, __m256i i01,
                               __m256i i11, __m256 ax, __m256 bx, __m256 ay, __m256 by) {
  const __m256 v00 = _mm256_i32gather_ps(base, i00, 4);
  const __m256 v10 = _mm256_i32gather_ps(base, i10, 4);
  const __m256 v01 = _mm256_i32gather_ps(base, i01, 4);
  const __m256 v11 = _mm256_i32gather_ps(base, i11, 4);
  return lerp(ay, by, lerp(ax, bx, v00, v10), lerp(ax, bx, v01, v11));
}

// Two z layers of one channel: lo * w_lo + hi * w_hi.
PM_AVX2 inline __m256 layers(__m256i lo, __m256i hi, __m256 wlo, __m256 whi) {
  return _mm256_add_ps(_mm256_mul_ps(_mm256_cvtepi32_ps(lo), wlo),
                       _mm256_mul_ps(_mm256_cvtepi32_ps(hi), whi));
}

PM_AVX2 inline __m256 sum4(const __m256* a) {
  return _mm256_add_ps(_mm256_add_ps(a[0], a[1]), _mm256_add_ps(a[2], a[3]));
}

PM_AVX2 inline std::size_t popcount8(__m256 mask) {
  return static_cast<std::size_t>(__builtin_popcount(_mm256_movemask_ps(mask)));
}
}  // namespace

PM_AVX2 std::size_t sample2DAvx2(const Grid2DView& g, const SampleBatch& b) {
  const std::size_t n8 = b.n - b.n % 8;
  const __m256 inv_res = _mm256_set1_ps(g.inv_res), half = _mm256_set1_ps(0.5f);
  const __m256 lo = _mm256_set1_ps(-0.5f), zero = _mm256_setzero_ps(), one = _mm256_set1_ps(1.0f);
  const __m256 hi_x = _mm256_set1_ps(g.w - 0.5f), hi_y = _mm256_set1_ps(g.h - 0.5f);
  const __m256 max_x = _mm256_set1_ps(static_cast<float>(g.w - 1));
  const __m256 max_y = _mm256_set1_ps(static_cast<float>(g.h - 1));
  const __m256i x0_max = _mm256_set1_epi32(g.w > 2 ? g.w - 2 : 0);
  const __m256i y0_max = _mm256_set1_epi32(g.h > 2 ? g.h - 2 : 0);
  const __m256i width = _mm256_set1_epi32(g.w);
  // Offsets in floats (4 per record) to the x and y neighbours; 0 on a one-cell axis.
  const __m256i dx = _mm256_set1_epi32(g.w > 1 ? 4 : 0);
  const __m256i dy = _mm256_set1_epi32(g.h > 1 ? 4 * g.w : 0);
  const __m256 dmax = _mm256_set1_ps(g.d_max);
  std::size_t inside = 0;
  for (std::size_t i = 0; i < n8; i += 8) {
    __m256 fx = _mm256_sub_ps(_mm256_mul_ps(_mm256_loadu_ps(b.x + i), inv_res), half);
    __m256 fy = _mm256_sub_ps(_mm256_mul_ps(_mm256_loadu_ps(b.y + i), inv_res), half);
    // Ordered comparisons: a NaN lane is outside, as in the scalar test.
    const __m256 in = _mm256_and_ps(
        _mm256_and_ps(_mm256_cmp_ps(fx, lo, _CMP_GE_OQ), _mm256_cmp_ps(fy, lo, _CMP_GE_OQ)),
        _mm256_and_ps(_mm256_cmp_ps(fx, hi_x, _CMP_LT_OQ), _mm256_cmp_ps(fy, hi_y, _CMP_LT_OQ)));
    inside += popcount8(in);
    // Clamp (max returns its second operand for a NaN lane: 0, a valid cell to read).
    fx = _mm256_min_ps(_mm256_max_ps(fx, zero), max_x);
    fy = _mm256_min_ps(_mm256_max_ps(fy, zero), max_y);
    const __m256i x0 = _mm256_min_epi32(_mm256_cvttps_epi32(fx), x0_max);
    const __m256i y0 = _mm256_min_epi32(_mm256_cvttps_epi32(fy), y0_max);
    const __m256 ax = _mm256_sub_ps(fx, _mm256_cvtepi32_ps(x0));
    const __m256 ay = _mm256_sub_ps(fy, _mm256_cvtepi32_ps(y0));
    const __m256 bx = _mm256_sub_ps(one, ax), by = _mm256_sub_ps(one, ay);
    const __m256i i00 = _mm256_slli_epi32(_mm256_add_epi32(_mm256_mullo_epi32(y0, width), x0), 2);
    const __m256i i10 = _mm256_add_epi32(i00, dx);
    const __m256i i01 = _mm256_add_epi32(i00, dy);
    const __m256i i11 = _mm256_add_epi32(i01, dx);
    const __m256 d = bilinear(g.cells, i00, i10, i01, i11, ax, bx, ay, by);
    const __m256 gx = bilinear(g.cells + 1, i00, i10, i01, i11, ax, bx, ay, by);
    const __m256 gy = bilinear(g.cells + 2, i00, i10, i01, i11, ax, bx, ay, by);
    _mm256_storeu_ps(b.d + i, _mm256_blendv_ps(dmax, d, in));
    _mm256_storeu_ps(b.gx + i, _mm256_and_ps(gx, in));
    _mm256_storeu_ps(b.gy + i, _mm256_and_ps(gy, in));
  }
  return inside;
}

namespace {
// Per lane, the word offset of cell (x, y) in the blocks (FieldBlocks: block (x / 31,
// y / 31), 32 x 32 cells, x fastest). The division goes through float: (x + 0.5) / 31 is
// at least 0.5 / 31 from an integer, far beyond float's error below 2^20 cells.
PM_AVX2 inline __m256i blockBase(const Blocks2DView& g, __m256i x, __m256i y) {
  const __m256 half = _mm256_set1_ps(0.5f), inv = _mm256_set1_ps(1.0f / 31.0f);
  const __m256i s = _mm256_set1_epi32(31);
  const __m256i bxi = _mm256_cvttps_epi32(_mm256_mul_ps(_mm256_add_ps(_mm256_cvtepi32_ps(x), half), inv));
  const __m256i byi = _mm256_cvttps_epi32(_mm256_mul_ps(_mm256_add_ps(_mm256_cvtepi32_ps(y), half), inv));
  const __m256i block = _mm256_add_epi32(_mm256_mullo_epi32(byi, _mm256_set1_epi32(g.blocks_x)), bxi);
  const __m256i id = _mm256_i32gather_epi32(reinterpret_cast<const int*>(g.index), block, 4);
  const __m256i ox = _mm256_sub_epi32(x, _mm256_mullo_epi32(bxi, s));
  const __m256i oy = _mm256_sub_epi32(y, _mm256_mullo_epi32(byi, s));
  return _mm256_add_epi32(_mm256_slli_epi32(id, 10), _mm256_add_epi32(_mm256_slli_epi32(oy, 5), ox));
}

// The three channels of a record as floats: u16 d, then the two signed bytes.
struct Channels {
  __m256 d, gx, gy;
};
PM_AVX2 inline Channels decode(__m256i v) {
  return {_mm256_cvtepi32_ps(_mm256_and_si256(v, _mm256_set1_epi32(0xffff))),
          _mm256_cvtepi32_ps(_mm256_srai_epi32(_mm256_slli_epi32(v, 8), 24)),
          _mm256_cvtepi32_ps(_mm256_srai_epi32(v, 24))};
}
}  // namespace

PM_AVX2 std::size_t sampleBlocks2DAvx2(const Blocks2DView& g, const SampleBatch& b) {
  const std::size_t n8 = b.n - b.n % 8;
  const __m256 inv_res = _mm256_set1_ps(g.inv_res), half = _mm256_set1_ps(0.5f);
  const __m256 lo = _mm256_set1_ps(-0.5f), zero = _mm256_setzero_ps(), one = _mm256_set1_ps(1.0f);
  const __m256 hi_x = _mm256_set1_ps(g.w - 0.5f), hi_y = _mm256_set1_ps(g.h - 0.5f);
  const __m256 max_x = _mm256_set1_ps(static_cast<float>(g.w - 1));
  const __m256 max_y = _mm256_set1_ps(static_cast<float>(g.h - 1));
  const __m256i x0_max = _mm256_set1_epi32(g.w > 2 ? g.w - 2 : 0);
  const __m256i y0_max = _mm256_set1_epi32(g.h > 2 ? g.h - 2 : 0);
  const __m256i dx = _mm256_set1_epi32(g.w > 1 ? 1 : 0), dy = _mm256_set1_epi32(g.h > 1 ? 32 : 0);
  const __m256 dmax = _mm256_set1_ps(g.d_max), dscale = _mm256_set1_ps(g.d_scale),
               gscale = _mm256_set1_ps(g.g_scale);
  std::size_t inside = 0;
  for (std::size_t i = 0; i < n8; i += 8) {
    __m256 fx = _mm256_sub_ps(_mm256_mul_ps(_mm256_loadu_ps(b.x + i), inv_res), half);
    __m256 fy = _mm256_sub_ps(_mm256_mul_ps(_mm256_loadu_ps(b.y + i), inv_res), half);
    // Ordered comparisons: a NaN lane is outside, as in the scalar test.
    const __m256 in = _mm256_and_ps(
        _mm256_and_ps(_mm256_cmp_ps(fx, lo, _CMP_GE_OQ), _mm256_cmp_ps(fy, lo, _CMP_GE_OQ)),
        _mm256_and_ps(_mm256_cmp_ps(fx, hi_x, _CMP_LT_OQ), _mm256_cmp_ps(fy, hi_y, _CMP_LT_OQ)));
    inside += popcount8(in);
    // Clamp (max returns its second operand for a NaN lane: 0, a valid cell to read).
    fx = _mm256_min_ps(_mm256_max_ps(fx, zero), max_x);
    fy = _mm256_min_ps(_mm256_max_ps(fy, zero), max_y);
    const __m256i x0 = _mm256_min_epi32(_mm256_cvttps_epi32(fx), x0_max);
    const __m256i y0 = _mm256_min_epi32(_mm256_cvttps_epi32(fy), y0_max);
    const __m256 ax = _mm256_sub_ps(fx, _mm256_cvtepi32_ps(x0));
    const __m256 ay = _mm256_sub_ps(fy, _mm256_cvtepi32_ps(y0));
    const __m256 bx = _mm256_sub_ps(one, ax), by = _mm256_sub_ps(one, ay);
    // All four neighbours in the lower-left one's block: +1 along x, +32 along y.
    const __m256i w00 = blockBase(g, x0, y0), w10 = _mm256_add_epi32(w00, dx);
    const __m256i w01 = _mm256_add_epi32(w00, dy), w11 = _mm256_add_epi32(w01, dx);
    const int* cells = reinterpret_cast<const int*>(g.cells);
    const Channels c00 = decode(_mm256_i32gather_epi32(cells, w00, 4));
    const Channels c10 = decode(_mm256_i32gather_epi32(cells, w10, 4));
    const Channels c01 = decode(_mm256_i32gather_epi32(cells, w01, 4));
    const Channels c11 = decode(_mm256_i32gather_epi32(cells, w11, 4));
    // The scalar order: (1-ay)((1-ax) v00 + ax v10) + ay((1-ax) v01 + ax v11), then scale.
    const __m256 d = lerp(ay, by, lerp(ax, bx, c00.d, c10.d), lerp(ax, bx, c01.d, c11.d));
    const __m256 gx = lerp(ay, by, lerp(ax, bx, c00.gx, c10.gx), lerp(ax, bx, c01.gx, c11.gx));
    const __m256 gy = lerp(ay, by, lerp(ax, bx, c00.gy, c10.gy), lerp(ax, bx, c01.gy, c11.gy));
    _mm256_storeu_ps(b.d + i, _mm256_blendv_ps(dmax, _mm256_mul_ps(d, dscale), in));
    _mm256_storeu_ps(b.gx + i, _mm256_and_ps(_mm256_mul_ps(gx, gscale), in));
    _mm256_storeu_ps(b.gy + i, _mm256_and_ps(_mm256_mul_ps(gy, gscale), in));
  }
  return inside;
}

PM_AVX2 std::size_t sample3DAvx2(const Grid3DView& g, const SampleBatch& b) {
  const std::size_t n8 = b.n - b.n % 8;
  const __m256 inv_res = _mm256_set1_ps(g.inv_res), half = _mm256_set1_ps(0.5f);
  const __m256 lo = _mm256_set1_ps(-0.5f), zero = _mm256_setzero_ps(), one = _mm256_set1_ps(1.0f);
  const __m256 oz = _mm256_set1_ps(g.oz);
  const __m256 hi_x = _mm256_set1_ps(g.w - 0.5f), hi_y = _mm256_set1_ps(g.h - 0.5f),
               hi_z = _mm256_set1_ps(g.depth - 0.5f);
  const __m256 max_x = _mm256_set1_ps(static_cast<float>(g.w - 1)),
               max_y = _mm256_set1_ps(static_cast<float>(g.h - 1)),
               max_z = _mm256_set1_ps(static_cast<float>(g.depth - 1));
  const __m256i x0_max = _mm256_set1_epi32(g.w - 2), y0_max = _mm256_set1_epi32(g.h - 2),
                z0_max = _mm256_set1_epi32(g.depth - 2);
  const __m256i width = _mm256_set1_epi32(g.w), height = _mm256_set1_epi32(g.h);
  const __m256i sy = _mm256_set1_epi32(g.w), sz = _mm256_set1_epi32(g.w * g.h);
  const __m256i one_i = _mm256_set1_epi32(1), mask16 = _mm256_set1_epi32(0xffff);
  const __m256 dmax = _mm256_set1_ps(g.d_max), dscale = _mm256_set1_ps(g.d_scale),
               gscale = _mm256_set1_ps(g.g_scale);
  const int* base = reinterpret_cast<const int*>(g.cells);
  std::size_t inside = 0;
  for (std::size_t i = 0; i < n8; i += 8) {
    __m256 fx = _mm256_sub_ps(_mm256_mul_ps(_mm256_loadu_ps(b.x + i), inv_res), half);
    __m256 fy = _mm256_sub_ps(_mm256_mul_ps(_mm256_loadu_ps(b.y + i), inv_res), half);
    __m256 fz = _mm256_sub_ps(
        _mm256_mul_ps(_mm256_sub_ps(_mm256_loadu_ps(b.z + i), oz), inv_res), half);
    const __m256 in = _mm256_and_ps(
        _mm256_and_ps(
            _mm256_and_ps(_mm256_cmp_ps(fx, lo, _CMP_GE_OQ), _mm256_cmp_ps(fy, lo, _CMP_GE_OQ)),
            _mm256_and_ps(_mm256_cmp_ps(fz, lo, _CMP_GE_OQ), _mm256_cmp_ps(fx, hi_x, _CMP_LT_OQ))),
        _mm256_and_ps(_mm256_cmp_ps(fy, hi_y, _CMP_LT_OQ), _mm256_cmp_ps(fz, hi_z, _CMP_LT_OQ)));
    inside += popcount8(in);
    fx = _mm256_min_ps(_mm256_max_ps(fx, zero), max_x);
    fy = _mm256_min_ps(_mm256_max_ps(fy, zero), max_y);
    fz = _mm256_min_ps(_mm256_max_ps(fz, zero), max_z);
    const __m256i x0 = _mm256_min_epi32(_mm256_cvttps_epi32(fx), x0_max);
    const __m256i y0 = _mm256_min_epi32(_mm256_cvttps_epi32(fy), y0_max);
    const __m256i z0 = _mm256_min_epi32(_mm256_cvttps_epi32(fz), z0_max);
    const __m256 ax = _mm256_sub_ps(fx, _mm256_cvtepi32_ps(x0));
    const __m256 ay = _mm256_sub_ps(fy, _mm256_cvtepi32_ps(y0));
    const __m256 az = _mm256_sub_ps(fz, _mm256_cvtepi32_ps(z0));
    const __m256 bx = _mm256_sub_ps(one, ax), by = _mm256_sub_ps(one, ay),
                 bz = _mm256_sub_ps(one, az);
    const __m256i c = _mm256_add_epi32(
        _mm256_mullo_epi32(_mm256_add_epi32(_mm256_mullo_epi32(z0, height), y0), width), x0);
    // The scalar (SSE2) lookup's order: per (y, z) row pair, t = lo * w_lo + hi * w_hi with
    // w = (wx * wy) * wz, then ((t00 + t10) + (t01 + t11)).
    const __m256i r[4] = {c, _mm256_add_epi32(c, sy), _mm256_add_epi32(c, sz),
                          _mm256_add_epi32(_mm256_add_epi32(c, sz), sy)};
    __m256 acc_d[4], acc_gx[4], acc_gy[4];
    const __m256 wy[2] = {by, ay}, wx[2] = {bx, ax};
    for (int k = 0; k < 4; ++k) {
      // k: 0 = (x0, y0), 1 = (x0+1, y0), 2 = (x0, y0+1), 3 = (x0+1, y0+1); lo at z0, hi at z0+1.
      const __m256i idx_lo = _mm256_add_epi32(r[(k >> 1)], (k & 1) ? one_i : _mm256_setzero_si256());
      const __m256i idx_hi = _mm256_add_epi32(r[2 + (k >> 1)], (k & 1) ? one_i : _mm256_setzero_si256());
      const __m256i vlo = _mm256_i32gather_epi32(base, idx_lo, 4);
      const __m256i vhi = _mm256_i32gather_epi32(base, idx_hi, 4);
      const __m256 wxy = _mm256_mul_ps(wx[k & 1], wy[k >> 1]);
      const __m256 wlo = _mm256_mul_ps(wxy, bz), whi = _mm256_mul_ps(wxy, az);
      acc_d[k] = layers(_mm256_and_si256(vlo, mask16), _mm256_and_si256(vhi, mask16), wlo, whi);
      acc_gx[k] = layers(_mm256_srai_epi32(_mm256_slli_epi32(vlo, 8), 24),
                         _mm256_srai_epi32(_mm256_slli_epi32(vhi, 8), 24), wlo, whi);
      acc_gy[k] = layers(_mm256_srai_epi32(vlo, 24), _mm256_srai_epi32(vhi, 24), wlo, whi);
    }
    _mm256_storeu_ps(b.d + i, _mm256_blendv_ps(dmax, _mm256_mul_ps(sum4(acc_d), dscale), in));
    _mm256_storeu_ps(b.gx + i, _mm256_and_ps(_mm256_mul_ps(sum4(acc_gx), gscale), in));
    _mm256_storeu_ps(b.gy + i, _mm256_and_ps(_mm256_mul_ps(sum4(acc_gy), gscale), in));
  }
  return inside;
}

#else  // no AVX2 kernels on this compiler/architecture: resolveKernel() never asks for them

std::size_t sample2DAvx2(const Grid2DView&, const SampleBatch&) { return 0; }
std::size_t sampleBlocks2DAvx2(const Blocks2DView&, const SampleBatch&) { return 0; }
std::size_t sample3DAvx2(const Grid3DView&, const SampleBatch&) { return 0; }

#endif

}  // namespace pm::field::detail
