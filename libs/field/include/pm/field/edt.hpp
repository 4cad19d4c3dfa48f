#pragma once
// Exact Euclidean distance transform (Felzenszwalb & Huttenlocher 2012), METHOD §1.
// Separable: the 1D pass is shared by the 2D field and the 3D field to come.

#include <cstdint>
#include <vector>

#include "pm/field/cell_states.hpp"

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

// The same over the cells whose state is `site`, capped: a squared distance at or above
// `cap` is stored as `cap` (exact below it: a capped value only stands in for a larger
// one, and (q - p)^2 + cap >= cap never wins a minimum below cap), in float, which holds
// every integer below 2^24 exactly, so the values are the uncapped transform's below the
// cap. Half the memory of the double transform and no separate site array: the 2D
// field's build uses it. Needs 0 < cap <= 2^24 (throws std::invalid_argument otherwise).
std::vector<float> cappedSquaredDistanceTransform2D(const CellStates& state,
                                                    std::uint8_t site, int width, int height,
                                                    double cap);

}  // namespace pm::field
