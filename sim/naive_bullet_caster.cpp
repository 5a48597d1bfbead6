#include "sim/naive_bullet_caster.hpp"

#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include <btBulletCollisionCommon.h>

#include "sim/actor.hpp"
#include "sim/scene.hpp"
#include "sim/smoke.hpp"

namespace afrlio::sim {
namespace {

btVector3 bt(const Eigen::Vector3d& v) {
  return {static_cast<btScalar>(v.x()), static_cast<btScalar>(v.y()), static_cast<btScalar>(v.z())};
}

btTransform bt(const Eigen::Isometry3d& T) {
  const Eigen::Quaterniond q(T.linear());
  return btTransform(btQuaternion(static_cast<btScalar>(q.x()), static_cast<btScalar>(q.y()),
                                  static_cast<btScalar>(q.z()), static_cast<btScalar>(q.w())),
                     bt(Eigen::Vector3d(T.translation())));
}

// A triangle mesh in Bullet's float layout, owning its arrays.
struct BulletMesh {
  std::vector<float> vertices;
  std::vector<int> indices;
  std::unique_ptr<btTriangleIndexVertexArray> array;
};

}  // namespace

struct NaiveBulletCaster::Impl {
  explicit Impl(const WorldConfig& config)
      : scene(build_scene(config)),
        dispatcher(&collision_config),
        world(&dispatcher, &broadphase, &collision_config) {
    for (const auto& b : scene.boxes) {
      if (b.body_id == 0) {
        // The ground is a plane, not a box: as a btBoxShape its grazing hits (the LiDAR's far
        // ground returns) come back up to decimetres short, which would swamp the comparison.
        add_mesh(box_mesh(b.T_world_box, b.half_extents), b.body_id, b.material);
        continue;
      }
      auto shape = std::make_unique<btBoxShape>(bt(b.half_extents));
      add_object(shape.get(), bt(b.T_world_box), b.body_id, b.material);
      shapes.push_back(std::move(shape));
    }
    for (const auto& c : scene.cylinders) {
      auto shape = std::make_unique<btCylinderShapeZ>(
          btVector3(static_cast<btScalar>(c.radius), static_cast<btScalar>(c.radius),
                    static_cast<btScalar>(0.5 * c.height)));
      btTransform T;
      T.setIdentity();
      T.setOrigin(bt(Eigen::Vector3d(c.base + Eigen::Vector3d(0.0, 0.0, 0.5 * c.height))));
      add_object(shape.get(), T, c.body_id, c.material);
      shapes.push_back(std::move(shape));
    }
    for (const auto& m : scene.meshes) add_mesh(m.mesh, m.body_id, m.material);
    for (std::size_t i = 0; i < config.actors.size(); ++i) {
      const auto& a = config.actors[i];
      actors.emplace_back(a);
      std::unique_ptr<btCollisionShape> shape;
      if (a.shape == ActorShape::kBox)
        shape = std::make_unique<btBoxShape>(bt(Eigen::Vector3d(0.5 * a.size)));
      else
        shape = std::make_unique<btCylinderShapeZ>(btVector3(
            static_cast<btScalar>(0.5 * a.size.x()), static_cast<btScalar>(0.5 * a.size.x()),
            static_cast<btScalar>(0.5 * a.size.z())));
      const auto id = scene.first_actor_id + static_cast<std::int32_t>(i);
      btCollisionObject* obj =
          add_object(shape.get(), btTransform::getIdentity(), id, to_material(a.material));
      obj->setCollisionFlags(obj->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
      actor_objects.push_back(obj);
      shapes.push_back(std::move(shape));
    }
    for (const auto& s : config.smoke) smoke.emplace_back(s);
    place_actors(0.0);
  }

  ~Impl() {
    for (auto& obj : objects) world.removeCollisionObject(obj.get());
  }

  void add_mesh(const TriangleMesh& m, std::int32_t body, const sensors::Material& material) {
    auto mesh = std::make_unique<BulletMesh>();
    for (const auto& v : m.vertices)
      for (int k = 0; k < 3; ++k) mesh->vertices.push_back(static_cast<float>(v[k]));
    for (const auto& t : m.triangles) mesh->indices.insert(mesh->indices.end(), t.begin(), t.end());
    mesh->array = std::make_unique<btTriangleIndexVertexArray>(
        static_cast<int>(m.triangles.size()), mesh->indices.data(), 3 * sizeof(int),
        static_cast<int>(m.vertices.size()), mesh->vertices.data(), 3 * sizeof(float));
    auto shape = std::make_unique<btBvhTriangleMeshShape>(mesh->array.get(), true, true);
    add_object(shape.get(), btTransform::getIdentity(), body, material);
    shapes.push_back(std::move(shape));
    meshes.push_back(std::move(mesh));
  }

  btCollisionObject* add_object(btCollisionShape* shape, const btTransform& T, std::int32_t body,
                                const sensors::Material& material) {
    auto obj = std::make_unique<btCollisionObject>();
    obj->setCollisionShape(shape);
    obj->setWorldTransform(T);
    obj->setUserIndex(body);
    materials.push_back(material);
    obj->setUserIndex2(static_cast<int>(materials.size() - 1));
    world.addCollisionObject(obj.get());
    objects.push_back(std::move(obj));
    return objects.back().get();
  }

  // Moves every actor to where it is at time t.
  void place_actors(double t) {
    for (std::size_t i = 0; i < actors.size(); ++i) {
      Eigen::Isometry3d T = actors[i].at(t).T_world_actor();
      T.translation().z() += 0.5 * actors[i].config().size.z();  // Bullet shapes are centred
      actor_objects[i]->setWorldTransform(bt(T));
      world.updateSingleAabb(actor_objects[i]);
    }
    placed_time = t;
  }

  Scene scene;
  btDefaultCollisionConfiguration collision_config;
  btCollisionDispatcher dispatcher;
  btDbvtBroadphase broadphase;
  btCollisionWorld world;
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<BulletMesh>> meshes;
  std::vector<std::unique_ptr<btCollisionObject>> objects;
  std::vector<sensors::Material> materials;
  std::vector<Actor> actors;
  std::vector<btCollisionObject*> actor_objects;
  std::vector<SmokeVolume> smoke;
  double placed_time = 0.0;
  std::mutex mutex;
};

NaiveBulletCaster::NaiveBulletCaster(const WorldConfig& config)
    : impl_(std::make_unique<Impl>(config)) {}

NaiveBulletCaster::~NaiveBulletCaster() = default;

std::size_t NaiveBulletCaster::object_count() const { return impl_->objects.size(); }

void NaiveBulletCaster::cast(std::span<const sensors::Ray> rays,
                             std::span<sensors::RayHit> hits) const {
  if (rays.size() != hits.size())
    throw std::invalid_argument("NaiveBulletCaster::cast: " + std::to_string(rays.size()) +
                                " rays but " + std::to_string(hits.size()) + " hits");
  std::lock_guard lock(impl_->mutex);
  for (std::size_t i = 0; i < rays.size(); ++i) {
    const auto& ray = rays[i];
    if (!impl_->actors.empty() && ray.t != impl_->placed_time) impl_->place_actors(ray.t);
    const btVector3 from = bt(ray.origin);
    const btVector3 to = bt(Eigen::Vector3d(ray.origin + ray.max_range * ray.direction));
    btCollisionWorld::ClosestRayResultCallback cb(from, to);
    impl_->world.rayTest(from, to, cb);
    sensors::RayHit hit;
    hit.range = ray.max_range;
    if (cb.hasHit()) {
      hit.hit = true;
      hit.range = cb.m_closestHitFraction * ray.max_range;
      hit.point = ray.origin + hit.range * ray.direction;
      Eigen::Vector3d n(cb.m_hitNormalWorld.x(), cb.m_hitNormalWorld.y(), cb.m_hitNormalWorld.z());
      n.normalize();
      hit.normal = n.dot(ray.direction) > 0.0 ? Eigen::Vector3d(-n) : n;
      hit.body_id = cb.m_collisionObject->getUserIndex();
      hit.material = impl_->materials[cb.m_collisionObject->getUserIndex2()];
      hit.dynamic = hit.body_id >= impl_->scene.first_actor_id;
      if (hit.dynamic)
        hit.body_velocity =
            impl_->actors[hit.body_id - impl_->scene.first_actor_id].at(ray.t).velocity;
    }
    if (!impl_->smoke.empty()) trace_smoke(impl_->smoke, ray, hit.range, hit);
    hits[i] = hit;
  }
}

}  // namespace afrlio::sim
