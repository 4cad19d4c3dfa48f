#include "pm/field/distance_field.hpp"

#include <cstdlib>
#include <cstring>
#include <vector>

namespace pm::field {

const char* toString(Kernel k) {
  switch (k) {
    case Kernel::kAuto: return "auto";
    case Kernel::kScalar: return "scalar";
    case Kernel::kAvx2: return "avx2";
  }
  return "unknown";
}

namespace {
bool cpuHasAvx2Fma() {
#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
#else
  return false;
#endif
}
}  // namespace

Kernel resolveKernel(Kernel requested) {
  // Read once: the CPU does not change, and a benchmark or a user comparing the two paths
  // sets the variable before the process starts.
  static const bool avx2 = cpuHasAvx2Fma();
  static const bool forced_scalar = [] {
    const char* v = std::getenv("PM_FIELD_KERNEL");
    return v != nullptr && std::strcmp(v, "scalar") == 0;
  }();
  switch (requested) {
    case Kernel::kScalar: return Kernel::kScalar;
    case Kernel::kAvx2: return avx2 ? Kernel::kAvx2 : Kernel::kScalar;
    case Kernel::kAuto: break;
  }
  return avx2 && !forced_scalar ? Kernel::kAvx2 : Kernel::kScalar;
}

std::size_t DistanceField::sampleLocalBatch(const SampleBatch& b, Kernel /*kernel*/) const {
  Eigen::Matrix3Xf local(3, static_cast<Eigen::Index>(b.n));
  for (std::size_t i = 0; i < b.n; ++i) {
    local.col(static_cast<Eigen::Index>(i)) << b.x[i], b.y[i], b.z ? b.z[i] : 0.0f;
  }
  std::vector<Sample> s(b.n);
  std::size_t inside = 0;
  sampleLocal(local, s.data(), &inside);
  for (std::size_t i = 0; i < b.n; ++i) {
    b.d[i] = s[i].d;
    b.gx[i] = s[i].gx;
    b.gy[i] = s[i].gy;
  }
  return inside;
}

std::size_t DistanceField::sampleLocalSlopes(const Eigen::Ref<const Eigen::Matrix3Xf>& local,
                                             SampleSlopes* out) const {
  const Eigen::Index n = local.cols();
  std::vector<Sample> c(static_cast<std::size_t>(n)), xp(c), xm(c), yp(c), ym(c);
  std::size_t inside = 0;
  sampleLocal(local, c.data(), &inside);
  const float h = static_cast<float>(0.1 * resolution());
  Eigen::Matrix3Xf shifted = local;
  shifted.row(0).array() += h;
  sampleLocal(shifted, xp.data());
  shifted.row(0).array() -= 2 * h;
  sampleLocal(shifted, xm.data());
  shifted.row(0) = local.row(0);
  shifted.row(1).array() += h;
  sampleLocal(shifted, yp.data());
  shifted.row(1).array() -= 2 * h;
  sampleLocal(shifted, ym.data());
  const float inv = 1.0f / (2 * h);
  for (Eigen::Index i = 0; i < n; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    out[k].s = c[k];
    out[k].dx = (xp[k].d - xm[k].d) * inv;
    out[k].dy = (yp[k].d - ym[k].d) * inv;
    out[k].gxx = (xp[k].gx - xm[k].gx) * inv;
    out[k].gxy = (yp[k].gx - ym[k].gx) * inv;
    out[k].gyx = (xp[k].gy - xm[k].gy) * inv;
    out[k].gyy = (yp[k].gy - ym[k].gy) * inv;
  }
  return inside;
}

}  // namespace pm::field
