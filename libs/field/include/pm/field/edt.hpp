#pragma once
// Exact Euclidean distance transform (Felzenszwalb & Huttenlocher 2012), METHOD §1.
// Separable: the 1D pass is shared by the 2D field and the 3D field to come.

#include <cstdint>
#include <vector>

namespace pm::field {

// Lower envelope of parabolas: out[q] = min_p ((q - p)^2 + f[p]) over p in [0, n).
// f may hold a large value (kEdtInfinity) for "no site". Scratch buffers are reused.
struct Edt1DScratch {
  std::vector<int> v;
  std::vector<double> z;
};
constexpr double kEdtInfinity = 1e20;
void squaredDistanceTransform1D(const double* f, int n, double* out, Edt1DScratch& scratch);

// Squared distance, in cells, from each cell centre to the nearest site (site != 0).
// With no site at all every value is kEdtInfinity.
std::vector<double> squaredDistanceTransform2D(const std::vector<std::uint8_t>& sites,
                                               int width, int height);

}  // namespace pm::field
