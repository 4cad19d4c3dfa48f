#include "pm/field/edt.hpp"

#include <algorithm>
#include <stdexcept>

namespace pm::field {

void squaredDistanceTransform1D(const double* f, int n, double* out, Edt1DScratch& s) {
  if (n <= 0) return;
  s.v.resize(n);
  s.z.resize(n + 1);
  // Sites with f = infinity never enter the envelope, so a row without sites stays at
  // infinity instead of producing inf - inf.
  int k = -1;
  for (int q = 0; q < n; ++q) {
    if (f[q] >= kEdtInfinity) continue;
    while (k >= 0) {
      const int p = s.v[k];
      const double sep = ((f[q] + double(q) * q) - (f[p] + double(p) * p)) / (2.0 * (q - p));
      if (sep <= s.z[k]) {
        --k;
      } else {
        ++k;
        s.v[k] = q;
        s.z[k] = sep;
        s.z[k + 1] = kEdtInfinity;
        break;
      }
    }
    if (k < 0) {
      k = 0;
      s.v[0] = q;
      s.z[0] = -kEdtInfinity;
      s.z[1] = kEdtInfinity;
    }
  }
  if (k < 0) {
    std::fill(out, out + n, kEdtInfinity);
    return;
  }
  int j = 0;
  for (int q = 0; q < n; ++q) {
    while (s.z[j + 1] < q) ++j;
    const double dq = q - s.v[j];
    out[q] = dq * dq + f[s.v[j]];
  }
}

std::vector<double> squaredDistanceTransform2D(const std::vector<std::uint8_t>& sites,
                                               int width, int height) {
  const std::size_t n = static_cast<std::size_t>(width) * std::max(height, 0);
  std::vector<double> grid(n);
  if (n == 0) return grid;
  for (std::size_t i = 0; i < n; ++i) grid[i] = sites[i] ? 0.0 : kEdtInfinity;

  Edt1DScratch scratch;
  std::vector<double> in(std::max(width, height)), out(std::max(width, height));
  // Columns (along y) first, then rows (along x).
  for (int x = 0; x < width; ++x) {
    for (int y = 0; y < height; ++y) in[y] = grid[std::size_t(y) * width + x];
    squaredDistanceTransform1D(in.data(), height, out.data(), scratch);
    for (int y = 0; y < height; ++y) grid[std::size_t(y) * width + x] = out[y];
  }
  for (int y = 0; y < height; ++y) {
    double* row = grid.data() + std::size_t(y) * width;
    std::copy(row, row + width, in.begin());
    squaredDistanceTransform1D(in.data(), width, row, scratch);
  }
  return grid;
}

std::vector<float> cappedSquaredDistanceTransform2D(const CellStates& state,
                                                    std::uint8_t site, int width, int height,
                                                    double cap) {
  if (!(cap > 0.0 && cap <= double(1 << 24))) {
    throw std::invalid_argument("cappedSquaredDistanceTransform2D: cap must be in (0, 2^24]");
  }
  const std::size_t n = static_cast<std::size_t>(std::max(width, 0)) * std::max(height, 0);
  std::vector<float> grid(n);
  if (n == 0) return grid;
  const auto c = static_cast<float>(cap);
  for (std::size_t i = 0; i < n; ++i) grid[i] = state[i] == site ? 0.0f : c;
  Edt1DScratch scratch;
  std::vector<double> in(std::max(width, height)), out(std::max(width, height));
  auto store = [cap](double v) { return static_cast<float>(std::min(v, cap)); };
  // Columns (along y) first, then rows (along x), as the double transform.
  for (int x = 0; x < width; ++x) {
    for (int y = 0; y < height; ++y) in[y] = grid[std::size_t(y) * width + x];
    squaredDistanceTransform1D(in.data(), height, out.data(), scratch);
    for (int y = 0; y < height; ++y) grid[std::size_t(y) * width + x] = store(out[y]);
  }
  for (int y = 0; y < height; ++y) {
    float* row = grid.data() + std::size_t(y) * width;
    std::copy(row, row + width, in.begin());
    squaredDistanceTransform1D(in.data(), width, out.data(), scratch);
    for (int x = 0; x < width; ++x) row[x] = store(out[x]);
  }
  return grid;
}

}  // namespace pm::field
