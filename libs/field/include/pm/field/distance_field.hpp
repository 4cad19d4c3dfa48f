#pragma once
// The seam between the map and the matcher (CONVENTIONS §10: an interface only where a
// runtime choice exists). A 2D grid implements it now; the tilting laser's 3D grid
// (trilinear, same x/y gradients, METHOD §1) implements it next without touching the
// matcher.

#include <Eigen/Core>
#include <cstddef>

namespace pm::field {

// D and its x/y gradient at one world point. No z gradient: the pose has no z (METHOD §1).
struct Sample {
  float d = 0.0f;
  float gx = 0.0f;
  float gy = 0.0f;
};

// A Sample plus the x/y slopes of the interpolants themselves (per metre): of D (dx, dy)
// and of the gradient fields (gxx = d(gx)/dx, gxy = d(gx)/dy, gyx, gyy). The matcher's
// second derivative (METHOD §2) differentiates its analytic gradient with these, in one
// pass at the solution. All zero outside the grid.
struct SampleSlopes {
  Sample s;
  float dx = 0.0f, dy = 0.0f;
  float gxx = 0.0f, gxy = 0.0f, gyx = 0.0f, gyy = 0.0f;
};

// Which implementation of the batch lookup runs. kAuto picks AVX2 (8 float lanes, gathers)
// when the CPU has AVX2 and FMA, unless the environment variable PM_FIELD_KERNEL is
// "scalar"; kScalar is the reference. The build stays at the x86-64 baseline (SSE2), so
// one binary runs everywhere and is fast where AVX2 exists (docs/performance.md).
enum class Kernel { kAuto, kScalar, kAvx2 };
const char* toString(Kernel k);
// What a request resolves to on this CPU: never kAuto; kAvx2 only where it can run.
Kernel resolveKernel(Kernel requested);

// One batch in structure-of-arrays form: n points as x[], y[], z[] (z may be null for a
// planar field), results into d[], gx[], gy[].
struct SampleBatch {
  const float* x = nullptr;
  const float* y = nullptr;
  const float* z = nullptr;
  std::size_t n = 0;
  float* d = nullptr;
  float* gx = nullptr;
  float* gy = nullptr;
};

class DistanceField {
 public:
  virtual ~DistanceField() = default;

  // 2 for a planar field (z is ignored), 3 for a volumetric one.
  virtual int dimensions() const = 0;

  // Cap of D, in metres; also the value outside the grid (METHOD §1).
  virtual float dMax() const = 0;

  // A hint after a walk over the whole field (see CellBuffer::releaseResident): the cells'
  // pages, when they are a mapped file's, leave the resident set. Lookups are unchanged.
  virtual void releaseResident() const {}

  // Cell size in metres (finite-difference steps are chosen from it).
  virtual double resolution() const = 0;

  // Interpolated D and gradient at world points (one column per point). Points outside
  // the grid get D = dMax() and zero gradient. `inside`, if given, is set to the number
  // of points that fell inside the grid. One virtual call per batch keeps the
  // per-point loop free of dispatch.
  virtual void sample(const Eigen::Ref<const Eigen::Matrix3Xf>& world, Sample* out,
                      std::size_t* inside = nullptr) const = 0;

  // CONVENTIONS §14: a map far from zero (a ROS map in UTM, 5e6 m) cannot be sampled
  // in float world coordinates (a float step there is 0.5 m). sampleLocal() takes points
  // relative to localOrigin(), a world point kept in double; callers subtract it in
  // double before going to float, so the result does not depend on where the map is.
  // The defaults suit a field whose frame is the world's.
  virtual Eigen::Vector2d localOrigin() const { return Eigen::Vector2d::Zero(); }
  virtual void sampleLocal(const Eigen::Ref<const Eigen::Matrix3Xf>& local, Sample* out,
                           std::size_t* inside = nullptr) const {
    sample(local, out, inside);
  }

  // sampleLocal() on a structure-of-arrays batch with the given kernel; returns how many
  // points fell inside. The grids override it with vectorised lookups; this default goes
  // through sampleLocal() (any field, any kernel: the results are the same).
  virtual std::size_t sampleLocalBatch(const SampleBatch& batch, Kernel kernel) const;

  // sampleLocal() with the slopes of the interpolants (SampleSlopes); returns the number
  // inside. The default takes central differences of sampleLocal() at a tenth of a cell.
  virtual std::size_t sampleLocalSlopes(const Eigen::Ref<const Eigen::Matrix3Xf>& local,
                                        SampleSlopes* out) const;
};

}  // namespace pm::field
