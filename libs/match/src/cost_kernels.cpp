// The scalar and AVX2 cost sums (cost_kernels.hpp).
#include "cost_kernels.hpp"

#if defined(__GNUC__) && defined(__x86_64__)
#include <immintrin.h>
#define PM_HAVE_AVX2_KERNELS 1
#endif

namespace pm::match::detail {

void costScalar(const CostInputs& in, std::size_t begin, std::size_t end, bool with_gradient,
                CostSums* sums) {
  double cost = 0.0, gx_sum = 0.0, gy_sum = 0.0, gt_sum = 0.0;
  std::size_t inliers = 0;
  for (std::size_t i = begin; i < end; ++i) {
    const float d = in.d[i];
    const float inv_den = 1.0f / (in.lc2 + d * d);
    cost += d * d * inv_den;  // e_i = d^2 / (Lc^2 + d^2)
    inliers += d < in.inlier_threshold;
    if (with_gradient) {
      const float de = 2.0f * in.lc2 * d * inv_den * inv_den;  // de_i/dd_i
      // dd/dtheta = gx (-u sin - v cos) + gy (u cos - v sin) = -gx (y_i - y) + gy (x_i - x)
      const float rx = in.x[i] - in.px, ry = in.y[i] - in.py;
      gx_sum += de * in.gx[i];
      gy_sum += de * in.gy[i];
      gt_sum += de * (in.gy[i] * rx - in.gx[i] * ry);
    }
  }
  sums->cost += cost;
  sums->gx += gx_sum;
  sums->gy += gy_sum;
  sums->gt += gt_sum;
  sums->inliers += inliers;
}

#if defined(PM_HAVE_AVX2_KERNELS)

namespace {
#define PM_AVX2 __attribute__((target("avx2,fma")))

// acc += the 8 float lanes of v, widened to double (exact), in two 4-lane halves.
PM_AVX2 inline void accumulate(__m256d* acc, __m256 v) {
  acc[0] = _mm256_add_pd(acc[0], _mm256_cvtps_pd(_mm256_castps256_ps128(v)));
  acc[1] = _mm256_add_pd(acc[1], _mm256_cvtps_pd(_mm256_extractf128_ps(v, 1)));
}

PM_AVX2 inline double total(const __m256d* acc) {
  const __m256d s = _mm256_add_pd(acc[0], acc[1]);
  alignas(32) double lanes[4];
  _mm256_store_pd(lanes, s);
  return (lanes[0] + lanes[1]) + (lanes[2] + lanes[3]);
}
}  // namespace

PM_AVX2 void costAvx2(const CostInputs& in, std::size_t n, bool with_gradient, CostSums* sums) {
  const std::size_t n8 = n - n % 8;
  const __m256 lc2 = _mm256_set1_ps(in.lc2), one = _mm256_set1_ps(1.0f);
  const __m256 two_lc2 = _mm256_mul_ps(_mm256_set1_ps(2.0f), lc2);
  const __m256 thr = _mm256_set1_ps(in.inlier_threshold);
  const __m256 px = _mm256_set1_ps(in.px), py = _mm256_set1_ps(in.py);
  __m256d cost[2] = {_mm256_setzero_pd(), _mm256_setzero_pd()};
  __m256d gx_sum[2] = {cost[0], cost[0]}, gy_sum[2] = {cost[0], cost[0]},
          gt_sum[2] = {cost[0], cost[0]};
  std::size_t inliers = 0;
  for (std::size_t i = 0; i < n8; i += 8) {
    const __m256 d = _mm256_loadu_ps(in.d + i);
    const __m256 dd = _mm256_mul_ps(d, d);
    const __m256 inv_den = _mm256_div_ps(one, _mm256_add_ps(lc2, dd));
    accumulate(cost, _mm256_mul_ps(dd, inv_den));
    inliers += static_cast<std::size_t>(
        __builtin_popcount(_mm256_movemask_ps(_mm256_cmp_ps(d, thr, _CMP_LT_OQ))));
    if (with_gradient) {
      // ((2 Lc^2) d) / den^2, in the scalar order.
      const __m256 de = _mm256_mul_ps(_mm256_mul_ps(_mm256_mul_ps(two_lc2, d), inv_den), inv_den);
      const __m256 gx = _mm256_loadu_ps(in.gx + i), gy = _mm256_loadu_ps(in.gy + i);
      const __m256 rx = _mm256_sub_ps(_mm256_loadu_ps(in.x + i), px);
      const __m256 ry = _mm256_sub_ps(_mm256_loadu_ps(in.y + i), py);
      accumulate(gx_sum, _mm256_mul_ps(de, gx));
      accumulate(gy_sum, _mm256_mul_ps(de, gy));
      accumulate(gt_sum,
                 _mm256_mul_ps(de, _mm256_sub_ps(_mm256_mul_ps(gy, rx), _mm256_mul_ps(gx, ry))));
    }
  }
  sums->cost += total(cost);
  sums->gx += total(gx_sum);
  sums->gy += total(gy_sum);
  sums->gt += total(gt_sum);
  sums->inliers += inliers;
}

#else

void costAvx2(const CostInputs& in, std::size_t n, bool with_gradient, CostSums* sums) {
  costScalar(in, 0, n - n % 8, with_gradient, sums);
}

#endif

}  // namespace pm::match::detail
