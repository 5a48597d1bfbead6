#pragma once
// The naive baseline the ray engine is measured against (issue 3, anchors.md): a
// btCollisionWorld with every solid its own collision object (boxes as btBoxShape, cylinders as
// btCylinderShapeZ, the ground, each OBJ mesh and each tunnel shell its own
// btBvhTriangleMeshShape, actors as kinematic boxes or cylinders moved to each ray's time),
// answered by one btCollisionWorld::rayTest with ClosestRayResultCallback (default flags) per
// ray on one thread. Convex shapes keep Bullet's defaults: margins and the approximate
// sub-simplex convex cast, so their hits can be centimetres off, more near edges.
// cast() is serialised by a mutex (Debian's Bullet is not thread-safe).
#include <cstddef>
#include <memory>
#include <span>

#include "sensors/ray.hpp"
#include "sim/config.hpp"

namespace afrlio::sim {

class NaiveBulletCaster final : public sensors::RayCaster {
 public:
  explicit NaiveBulletCaster(const WorldConfig& config);
  ~NaiveBulletCaster() override;
  NaiveBulletCaster(const NaiveBulletCaster&) = delete;
  NaiveBulletCaster& operator=(const NaiveBulletCaster&) = delete;

  void cast(std::span<const sensors::Ray> rays, std::span<sensors::RayHit> hits) const override;
  std::size_t object_count() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace afrlio::sim
