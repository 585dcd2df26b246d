// Bullet collision facade; see include/pro_dueling/bullet.h.
//
// Only Bullet's collision module is used: the robot moves kinematically (the
// diff-drive model lives in Rust), so no dynamics world is needed. Objects are
// static btCollisionObjects in one btCollisionWorld with a btDbvtBroadphase.

#include "pro_dueling/bullet.h"
#include "pro_dueling/src/bullet/bridge.rs.h"

#include <btBulletCollisionCommon.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace pro_dueling {
namespace bullet {

namespace {

// Bullet rounds the edges of boxes and cylinders with this collision margin
// (the outer dimensions stay exact). Bullet's default of 4 cm would bend
// laser rays near corners by centimetres; 1 mm keeps ranges within the 1 mm
// budget while leaving GJK a little margin to work with.
constexpr btScalar kMaxMargin = btScalar(0.001);

bool finite(double v) { return std::isfinite(v); }

btTransform to_bt(const Pose& p) {
  if (!(finite(p.x) && finite(p.y) && finite(p.z) && finite(p.qx) && finite(p.qy) &&
        finite(p.qz) && finite(p.qw))) {
    throw std::invalid_argument("pose has a non-finite component");
  }
  btQuaternion q(btScalar(p.qx), btScalar(p.qy), btScalar(p.qz), btScalar(p.qw));
  if (q.length2() < btScalar(1e-12)) {
    throw std::invalid_argument("pose rotation is a zero quaternion");
  }
  q.normalize();
  return btTransform(q, btVector3(btScalar(p.x), btScalar(p.y), btScalar(p.z)));
}

void require_positive(double v, const char* what) {
  if (!finite(v) || v <= 0.0) {
    throw std::invalid_argument(std::string(what) + " must be finite and > 0, got " +
                                std::to_string(v));
  }
}

void set_small_margin(btConvexInternalShape* shape, double smallest_half_extent) {
  // A margin larger than a half extent would turn the shape inside out.
  btScalar m = std::min(kMaxMargin, btScalar(0.1 * smallest_half_extent));
  shape->setMargin(m);
}

// Owns a shape and whatever it points into (a triangle mesh keeps pointers to
// its vertex storage; compound children are owned elsewhere).
struct ShapeHolder {
  std::unique_ptr<btTriangleMesh> mesh;
  std::unique_ptr<btCollisionShape> shape;
};

void check_mesh(rust::Slice<const double> vertices, rust::Slice<const uint32_t> indices) {
  if (vertices.size() % 3 != 0 || vertices.empty()) {
    throw std::invalid_argument("mesh vertices must be a non-empty list of x,y,z triples");
  }
  if (indices.size() % 3 != 0 || indices.empty()) {
    throw std::invalid_argument("mesh indices must be a non-empty list of triangles");
  }
  const std::size_t n = vertices.size() / 3;
  for (double v : vertices) {
    if (!finite(v)) throw std::invalid_argument("mesh has a non-finite vertex coordinate");
  }
  for (uint32_t i : indices) {
    if (i >= n) {
      throw std::invalid_argument("mesh index " + std::to_string(i) + " out of range (" +
                                  std::to_string(n) + " vertices)");
    }
  }
}

// Builds the Bullet shape for a description. Static meshes become BVH
// triangle meshes; robot meshes (convex_only) become convex hulls, because
// Bullet cannot collide two concave meshes.
ShapeHolder make_shape(const ShapeDesc& d, rust::Slice<const double> vertices,
                       rust::Slice<const uint32_t> indices, bool convex_only) {
  ShapeHolder h;
  switch (d.kind) {
    case ShapeKind::Box: {
      require_positive(d.a, "box half extent x");
      require_positive(d.b, "box half extent y");
      require_positive(d.c, "box half extent z");
      auto* s = new btBoxShape(btVector3(btScalar(d.a), btScalar(d.b), btScalar(d.c)));
      h.shape.reset(s);
      set_small_margin(s, std::min({d.a, d.b, d.c}));
      break;
    }
    case ShapeKind::Cylinder: {
      require_positive(d.a, "cylinder radius");
      require_positive(d.b, "cylinder half length");
      auto* s = new btCylinderShapeZ(btVector3(btScalar(d.a), btScalar(d.a), btScalar(d.b)));
      h.shape.reset(s);
      set_small_margin(s, std::min(d.a, d.b));
      break;
    }
    case ShapeKind::Sphere: {
      require_positive(d.a, "sphere radius");
      h.shape.reset(new btSphereShape(btScalar(d.a)));
      break;
    }
    case ShapeKind::Plane: {
      if (convex_only) throw std::invalid_argument("a plane cannot be part of the robot");
      btVector3 n(btScalar(d.a), btScalar(d.b), btScalar(d.c));
      if (!(finite(d.a) && finite(d.b) && finite(d.c)) || n.length2() < btScalar(1e-12)) {
        throw std::invalid_argument("plane normal must be finite and non-zero");
      }
      h.shape.reset(new btStaticPlaneShape(n.normalized(), btScalar(0)));
      break;
    }
    case ShapeKind::Mesh: {
      check_mesh(vertices, indices);
      if (convex_only) {
        auto* hull = new btConvexHullShape();
        for (std::size_t i = 0; i + 2 < vertices.size(); i += 3) {
          hull->addPoint(btVector3(btScalar(vertices[i]), btScalar(vertices[i + 1]),
                                   btScalar(vertices[i + 2])),
                         false);
        }
        hull->recalcLocalAabb();
        hull->setMargin(kMaxMargin);
        h.shape.reset(hull);
      } else {
        h.mesh.reset(new btTriangleMesh(true, false));
        auto vert = [&](uint32_t i) {
          return btVector3(btScalar(vertices[3 * i]), btScalar(vertices[3 * i + 1]),
                           btScalar(vertices[3 * i + 2]));
        };
        for (std::size_t t = 0; t + 2 < indices.size(); t += 3) {
          h.mesh->addTriangle(vert(indices[t]), vert(indices[t + 1]), vert(indices[t + 2]),
                              false);
        }
        h.shape.reset(new btBvhTriangleMeshShape(h.mesh.get(), true, true));
      }
      break;
    }
    default:
      throw std::invalid_argument("unknown shape kind");
  }
  return h;
}

struct StaticObject {
  ShapeHolder holder;
  std::unique_ptr<btCollisionObject> object;
};

// Collects penetrating contacts between the robot and world objects.
struct RobotContactCallback : public btCollisionWorld::ContactResultCallback {
  const btCollisionObject* robot;
  rust::Vec<ContactPoint>* out;
  std::size_t added = 0;

  btScalar addSingleResult(btManifoldPoint& cp, const btCollisionObjectWrapper* w0, int, int,
                           const btCollisionObjectWrapper* w1, int, int) override {
    // GJK may report near misses (distance up to the breaking threshold);
    // only an actual overlap is a collision.
    if (cp.getDistance() >= btScalar(0)) return 0;
    const bool robot_is_0 = w0->getCollisionObject() == robot;
    const btCollisionObject* other = robot_is_0 ? w1->getCollisionObject() : w0->getCollisionObject();
    const btVector3& p = robot_is_0 ? cp.getPositionWorldOnB() : cp.getPositionWorldOnA();
    ContactPoint c;
    c.id = static_cast<uint32_t>(other->getUserIndex());
    c.x = p.x();
    c.y = p.y();
    c.z = p.z();
    c.distance = cp.getDistance();
    out->push_back(c);
    ++added;
    return 0;
  }
};

}  // namespace

class World::Impl {
 public:
  Impl()
      : dispatcher(&config),
        world(&dispatcher, &broadphase, &config),
        robot_shape(new btCompoundShape(false)) {
    robot.setCollisionShape(robot_shape.get());
  }

  ~Impl() {
    for (auto& kv : objects) world.removeCollisionObject(kv.second.object.get());
  }

  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher;
  btDbvtBroadphase broadphase;
  btCollisionWorld world;
  // Ordered by id so iteration (and therefore contact order) is reproducible.
  std::map<uint32_t, StaticObject> objects;
  uint32_t next_id = 0;

  std::unique_ptr<btCompoundShape> robot_shape;
  std::vector<ShapeHolder> robot_parts;
  btCollisionObject robot;

  StaticObject& find(uint32_t id) {
    auto it = objects.find(id);
    if (it == objects.end()) {
      throw std::out_of_range("no collision object with id " + std::to_string(id));
    }
    return it->second;
  }
};

World::World() : impl_(new Impl()) {}
World::~World() = default;

uint32_t World::add_static(const ShapeDesc& shape, rust::Slice<const double> vertices,
                           rust::Slice<const uint32_t> indices) {
  btTransform pose = to_bt(shape.pose);
  if (impl_->next_id > static_cast<uint32_t>(std::numeric_limits<int>::max())) {
    throw std::overflow_error("collision object ids exhausted");
  }
  StaticObject o;
  o.holder = make_shape(shape, vertices, indices, false);
  o.object.reset(new btCollisionObject());
  o.object->setCollisionShape(o.holder.shape.get());
  o.object->setWorldTransform(pose);
  o.object->setCollisionFlags(o.object->getCollisionFlags() |
                              btCollisionObject::CF_STATIC_OBJECT);
  const uint32_t id = impl_->next_id++;
  o.object->setUserIndex(static_cast<int>(id));
  impl_->world.addCollisionObject(o.object.get(), btBroadphaseProxy::StaticFilter,
                                  btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::StaticFilter);
  impl_->objects.emplace(id, std::move(o));
  return id;
}

void World::remove(uint32_t id) {
  StaticObject& o = impl_->find(id);
  impl_->world.removeCollisionObject(o.object.get());
  impl_->objects.erase(id);
}

void World::set_pose(uint32_t id, const Pose& pose) {
  btTransform t = to_bt(pose);
  StaticObject& o = impl_->find(id);
  o.object->setWorldTransform(t);
  impl_->world.updateSingleAabb(o.object.get());
}

std::size_t World::object_count() const { return impl_->objects.size(); }

void World::clear_robot() {
  impl_->robot_shape.reset(new btCompoundShape(false));
  impl_->robot.setCollisionShape(impl_->robot_shape.get());
  impl_->robot_parts.clear();
}

void World::add_robot_part(const ShapeDesc& shape, rust::Slice<const double> vertices,
                           rust::Slice<const uint32_t> indices) {
  btTransform local = to_bt(shape.pose);
  ShapeHolder h = make_shape(shape, vertices, indices, true);
  impl_->robot_shape->addChildShape(local, h.shape.get());
  impl_->robot_parts.push_back(std::move(h));
}

void World::set_robot_pose(const Pose& pose) { impl_->robot.setWorldTransform(to_bt(pose)); }

std::size_t World::contact_test(rust::Vec<ContactPoint>& out) {
  if (impl_->robot_shape->getNumChildShapes() == 0) return 0;
  RobotContactCallback cb;
  cb.robot = &impl_->robot;
  cb.out = &out;
  impl_->world.contactTest(&impl_->robot, cb);
  return cb.added;
}

void World::cast_rays(rust::Slice<const double> origin, rust::Slice<const double> dirs,
                      double max_dist, rust::Slice<double> out) const {
  if (origin.size() != 3) throw std::invalid_argument("ray origin must be x,y,z");
  if (dirs.size() % 3 != 0) throw std::invalid_argument("ray directions must be x,y,z triples");
  if (out.size() != dirs.size() / 3) {
    throw std::invalid_argument("output length must equal the number of rays");
  }
  require_positive(max_dist, "ray length");
  const btVector3 from{btScalar(origin[0]), btScalar(origin[1]), btScalar(origin[2])};
  if (!(finite(origin[0]) && finite(origin[1]) && finite(origin[2]))) {
    throw std::invalid_argument("ray origin is not finite");
  }
  const double inf = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < out.size(); ++i) {
    const btVector3 d{btScalar(dirs[3 * i]), btScalar(dirs[3 * i + 1]), btScalar(dirs[3 * i + 2])};
    if (!(finite(d.x()) && finite(d.y()) && finite(d.z())) || d.length2() < btScalar(1e-12)) {
      out[i] = inf;
      continue;
    }
    const btVector3 to = from + d.normalized() * btScalar(max_dist);
    btCollisionWorld::ClosestRayResultCallback cb(from, to);
    impl_->world.rayTest(from, to, cb);
    out[i] = cb.hasHit() ? double(cb.m_closestHitFraction) * max_dist : inf;
  }
}

std::unique_ptr<World> new_world() { return std::unique_ptr<World>(new World()); }

}  // namespace bullet
}  // namespace pro_dueling
