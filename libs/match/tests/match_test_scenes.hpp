// Scenes shared by the matcher's tests: a smooth field with closed-form derivatives and
// the rooms world of pm::sim rasterised at 2 cm.
#pragma once

#include <cmath>

#include "pm/field/grid2d.hpp"
#include "pm/match/perfect_match.hpp"
#include "pm/sim/world.hpp"

namespace pm::match_test {

// A smooth field with a closed-form gradient and closed-form slopes, so that the chain
// rule alone is tested (gradient_test.cpp, hessian_test.cpp).
class AnalyticField final : public pm::field::DistanceField {
 public:
  int dimensions() const override { return 2; }
  float dMax() const override { return 10.0f; }
  double resolution() const override { return 0.01; }
  void sample(const Eigen::Ref<const Eigen::Matrix3Xf>& world, pm::field::Sample* out,
              std::size_t* inside) const override {
    for (Eigen::Index i = 0; i < world.cols(); ++i) {
      const double x = world(0, i), y = world(1, i);
      out[i].d = static_cast<float>(0.6 + 0.4 * std::sin(1.3 * x) * std::cos(0.7 * y) + 0.05 * x);
      out[i].gx = static_cast<float>(0.4 * 1.3 * std::cos(1.3 * x) * std::cos(0.7 * y) + 0.05);
      out[i].gy = static_cast<float>(-0.4 * 0.7 * std::sin(1.3 * x) * std::sin(0.7 * y));
    }
    if (inside) *inside = static_cast<std::size_t>(world.cols());
  }
  std::size_t sampleLocalSlopes(const Eigen::Ref<const Eigen::Matrix3Xf>& local,
                                pm::field::SampleSlopes* out) const override {
    for (Eigen::Index i = 0; i < local.cols(); ++i) {
      sample(local.col(i), &out[i].s, nullptr);
      const double x = local(0, i), y = local(1, i);
      const double sx = std::sin(1.3 * x), cx = std::cos(1.3 * x);
      const double sy = std::sin(0.7 * y), cy = std::cos(0.7 * y);
      out[i].dx = out[i].s.gx;  // closed form: the gradient is D's own derivative
      out[i].dy = out[i].s.gy;
      out[i].gxx = static_cast<float>(-0.4 * 1.3 * 1.3 * sx * cy);
      out[i].gxy = static_cast<float>(-0.4 * 1.3 * 0.7 * cx * sy);
      out[i].gyx = static_cast<float>(-0.4 * 0.7 * 1.3 * cx * sy);
      out[i].gyy = static_cast<float>(-0.4 * 0.7 * 0.7 * sx * cy);
    }
    return static_cast<std::size_t>(local.cols());
  }
};

// The rooms world and its field (2 cm cells, d_max 2 m), built once per test program.
struct Rooms {
  pm::sim::World world = pm::sim::roomsWorld();
  pm::field::GridField2D field =
      pm::field::GridField2D::build(pm::sim::rasterize(world, 0.02, 1.0), {2.0});
};

inline const Rooms& rooms() {
  static const Rooms r;
  return r;
}

}  // namespace pm::match_test
