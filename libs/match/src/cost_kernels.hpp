#pragma once
// Internal: the per-point cost and gradient sums of METHOD §2 over a structure-of-arrays
// batch, scalar (the reference) and AVX2 (cost_avx2.cpp, called only when
// field::resolveKernel() said the CPU has AVX2). Per-point arithmetic in float, the same
// operations in the same order in both, sums in double; only the order of the double
// additions differs (8 lanes, then the lanes together).

#include <cstddef>

namespace pm::match::detail {

struct CostInputs {
  const float* d;
  const float* gx;
  const float* gy;
  const float* x;  // the points in the field's local frame
  const float* y;
  float px, py;    // the pose's position in the same frame
  float lc2;       // Lc^2
  float inlier_threshold;
};

struct CostSums {
  double cost = 0.0, gx = 0.0, gy = 0.0, gt = 0.0;
  std::size_t inliers = 0;
};

// Points [begin, end), added to `sums`.
void costScalar(const CostInputs& in, std::size_t begin, std::size_t end, bool with_gradient,
                CostSums* sums);
// Points [0, n - n % 8), added to `sums`; the caller does the tail with costScalar().
void costAvx2(const CostInputs& in, std::size_t n, bool with_gradient, CostSums* sums);

}  // namespace pm::match::detail
