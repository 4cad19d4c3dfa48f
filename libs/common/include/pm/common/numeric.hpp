#pragma once
// Float -> integer conversions without undefined behaviour (C++ [conv.fpint]: a value
// outside the target's range, or NaN, is UB). Grid sizes and indices computed from
// user numbers go through these.

#include <cmath>
#include <limits>
#include <type_traits>

namespace pm {

// True when v (after truncation toward zero) is representable in Int.
template <typename Int>
bool fitsIn(double v) {
  static_assert(std::is_integral_v<Int>);
  // Both bounds are exact in double for every integer type up to 64 bits: min is
  // -2^digits (or 0), and max + 1 is 2^digits.
  const double lo = static_cast<double>(std::numeric_limits<Int>::min());
  const double hi_excl = std::ldexp(1.0, std::numeric_limits<Int>::digits);
  return v > lo - 1.0 && v < hi_excl;
}

// std::ceil(v) as Int, saturated to [min, max]; NaN gives 0. A saturated grid side makes
// the memory check refuse the grid instead of building a wrapped one.
template <typename Int>
Int saturatingCeil(double v) {
  if (std::isnan(v)) return 0;
  const double c = std::ceil(v);
  if (!fitsIn<Int>(c)) return c > 0 ? std::numeric_limits<Int>::max() : std::numeric_limits<Int>::min();
  return static_cast<Int>(c);
}

template <typename Int>
Int saturatingFloor(double v) {
  if (std::isnan(v)) return 0;
  const double f = std::floor(v);
  if (!fitsIn<Int>(f)) return f > 0 ? std::numeric_limits<Int>::max() : std::numeric_limits<Int>::min();
  return static_cast<Int>(f);
}

}  // namespace pm
