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

class DistanceField {
 public:
  virtual ~DistanceField() = default;

  // 2 for a planar field (z is ignored), 3 for a volumetric one.
  virtual int dimensions() const = 0;

  // Cap of D, in metres; also the value outside the grid (METHOD §1).
  virtual float dMax() const = 0;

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
};

}  // namespace pm::field
