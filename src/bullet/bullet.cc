// Bullet collision facade; see include/pro_dueling/bullet.h.
//
// Only Bullet's collision module is used: the robot moves kinematically (the
// diff-drive model lives in Rust), so no dynamics world is needed. Objects are
// static btCollisionObjects in one btCollisionWorld with a btDbvtBroadphase.

#include "pro_dueling/bullet.h"
#include "pro_dueling/src/bullet/bridge.rs.h"

#include <btBulletCollisionCommon.h>
#include <BulletCollision/NarrowPhaseCollision/btRaycastCallback.h>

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

// Bullet rounds the edges of boxes and cylinders by their collision margin in
// contact tests (the outer dimensions stay exact). Its default of 4 cm would
// let the robot cut a wall's corner by centimetres; 1 mm keeps contacts true
// to the geometry while leaving GJK a little margin to work with. Laser rays
// against primitives use the exact outer shape (see exact_ray).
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
  // The robot's bounding box (world frame) at the tested pose.
  btVector3 robot_lo, robot_hi;

  // A static plane (the ground) has an infinite bounding box, so the
  // broadphase hands it to every contact test, and Bullet builds and runs a
  // compound-versus-plane algorithm for it each time, about 5 % of a training
  // run (`perf`, session 24). Where the robot's whole bounding box lies above
  // the plane by more than a tenth of a millimetre, no point of the robot can
  // be below it, so there is no overlap to report: skip it. A robot resting on
  // or in a plane (no ground clearance) is still tested.
  bool needsCollision(btBroadphaseProxy* proxy) const override {
    if (!ContactResultCallback::needsCollision(proxy)) return false;
    const auto* object = static_cast<const btCollisionObject*>(proxy->m_clientObject);
    const btCollisionShape* shape = object->getCollisionShape();
    if (shape->getShapeType() != STATIC_PLANE_PROXYTYPE) return true;
    const auto* plane = static_cast<const btStaticPlaneShape*>(shape);
    const btTransform& t = object->getWorldTransform();
    const btVector3 n = t.getBasis() * plane->getPlaneNormal();
    const btScalar c = plane->getPlaneConstant() + n.dot(t.getOrigin());
    // The box corner lowest along the normal.
    const btVector3 lowest(n.x() >= 0 ? robot_lo.x() : robot_hi.x(), n.y() >= 0 ? robot_lo.y() : robot_hi.y(),
                           n.z() >= 0 ? robot_lo.z() : robot_hi.z());
    return !(n.dot(lowest) - c > btScalar(1e-4));
  }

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

// Exact ray intersections for the primitives the worlds are made of. Bullet's
// generic ray-versus-convex casts (subsimplex or GJK) stop within a tolerance
// and were measured 3-5 mm off on cylinders at 1-2 m; a laser needs better.
// Each works in the shape frame with ray o + t d, t in [0, t_max], and
// returns the entry distance (0 when o is inside) or a negative value.

// Intersects [lo, hi] with the ray interval of the slab |o + t d| <= h.
bool clip_slab(double o, double d, double h, double& lo, double& hi) {
  if (std::abs(d) < 1e-300) return std::abs(o) <= h;
  double t0 = (-h - o) / d, t1 = (h - o) / d;
  if (t0 > t1) std::swap(t0, t1);
  lo = std::max(lo, t0);
  hi = std::min(hi, t1);
  return lo <= hi;
}

// Intersects [lo, hi] with the ray interval inside the quadric
// a t^2 + 2 b t + c <= 0 (a >= 0); covers circles and spheres.
bool clip_quadric(double a, double b, double c, double& lo, double& hi) {
  if (a < 1e-300) return c <= 0.0;
  const double disc = b * b - a * c;
  if (disc < 0.0) return false;
  const double root = std::sqrt(disc);
  lo = std::max(lo, (-b - root) / a);
  hi = std::min(hi, (-b + root) / a);
  return lo <= hi;
}

double entry(double lo, double hi, double t_max) {
  lo = std::max(lo, 0.0);
  return (lo <= hi && lo <= t_max) ? lo : -1.0;
}

// Returns the hit distance along the world ray, -1 for a miss, or NAN when
// the shape has no exact routine here.
double exact_ray(const btCollisionObject* obj, const btVector3& from, const btVector3& dir,
                 double t_max) {
  const btCollisionShape* shape = obj->getCollisionShape();
  const int type = shape->getShapeType();
  if (type != BOX_SHAPE_PROXYTYPE && type != CYLINDER_SHAPE_PROXYTYPE &&
      type != SPHERE_SHAPE_PROXYTYPE && type != STATIC_PLANE_PROXYTYPE) {
    return std::nan("");
  }
  const btTransform& t = obj->getWorldTransform();
  const btVector3 lo3 = t.invXform(from);
  const btVector3 ld3 = t.getBasis().transpose() * dir;
  if (type == STATIC_PLANE_PROXYTYPE) {
    // The plane's surface only: a level ray above the ground never meets it,
    // which is every ray of a level laser, so this early exit is the common case.
    const auto* plane = static_cast<const btStaticPlaneShape*>(shape);
    const btVector3& n = plane->getPlaneNormal();
    const double nd = n.dot(ld3);
    if (std::abs(nd) < 1e-12) return -1.0;
    const double tp = (double(plane->getPlaneConstant()) - double(n.dot(lo3))) / nd;
    return (tp >= 0.0 && tp <= t_max) ? tp : -1.0;
  }
  const double o[3] = {lo3.x(), lo3.y(), lo3.z()};
  const double d[3] = {ld3.x(), ld3.y(), ld3.z()};
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  if (type == BOX_SHAPE_PROXYTYPE) {
    const btVector3 h = static_cast<const btBoxShape*>(shape)->getHalfExtentsWithMargin();
    for (int k = 0; k < 3; ++k) {
      if (!clip_slab(o[k], d[k], h[k], lo, hi)) return -1.0;
    }
  } else if (type == CYLINDER_SHAPE_PROXYTYPE) {
    const auto* cyl = static_cast<const btCylinderShape*>(shape);
    if (cyl->getUpAxis() != 2) return std::nan("");
    const btVector3 h = cyl->getHalfExtentsWithMargin();
    const double r = h.x();
    if (!clip_slab(o[2], d[2], h.z(), lo, hi)) return -1.0;
    if (!clip_quadric(d[0] * d[0] + d[1] * d[1], o[0] * d[0] + o[1] * d[1],
                      o[0] * o[0] + o[1] * o[1] - r * r, lo, hi)) {
      return -1.0;
    }
  } else {
    const double r = static_cast<const btSphereShape*>(shape)->getRadius();
    if (!clip_quadric(d[0] * d[0] + d[1] * d[1] + d[2] * d[2],
                      o[0] * d[0] + o[1] * d[1] + o[2] * d[2],
                      o[0] * o[0] + o[1] * o[1] + o[2] * o[2] - r * r, lo, hi)) {
      return -1.0;
    }
  }
  return entry(lo, hi, t_max);
}

// Visits the broadphase candidates of one ray and keeps the nearest hit:
// exact routines for primitives and planes, Bullet's own ray test for the
// rest (meshes use Bullet's exact triangle test, hulls its GJK cast).
struct NearestHit : public btBroadphaseRayCallback {
  btVector3 from, to, dir;
  double length;
  double best;

  NearestHit(const btVector3& f, const btVector3& t) : from(f), to(t) {
    const btVector3 delta = to - from;
    length = delta.length();
    dir = delta / btScalar(length);
    for (int i = 0; i < 3; ++i) {
      m_rayDirectionInverse[i] = dir[i] == btScalar(0) ? btScalar(BT_LARGE_FLOAT) : btScalar(1) / dir[i];
      m_signs[i] = m_rayDirectionInverse[i] < 0.0;
    }
    m_lambda_max = btScalar(length);
    best = std::numeric_limits<double>::infinity();
  }

  bool process(const btBroadphaseProxy* proxy) override {
    const auto* obj = static_cast<const btCollisionObject*>(proxy->m_clientObject);
    double t = exact_ray(obj, from, dir, length);
    if (std::isnan(t)) {
      btCollisionWorld::ClosestRayResultCallback cb(from, to);
      cb.m_flags |= btTriangleRaycastCallback::kF_UseGjkConvexCastRaytest;
      btTransform a, b;
      a.setIdentity();
      b.setIdentity();
      a.setOrigin(from);
      b.setOrigin(to);
      btCollisionWorld::rayTestSingle(a, b, const_cast<btCollisionObject*>(obj),
                                      obj->getCollisionShape(), obj->getWorldTransform(), cb);
      t = cb.hasHit() ? double(cb.m_closestHitFraction) * length : -1.0;
    }
    if (t >= 0.0 && t < best) best = t;
    return true;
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
  impl_->robot_shape->getAabb(impl_->robot.getWorldTransform(), cb.robot_lo, cb.robot_hi);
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
    NearestHit hit(from, to);
    impl_->broadphase.rayTest(from, to, hit);
    out[i] = hit.best <= max_dist ? hit.best : inf;
  }
}

std::unique_ptr<World> new_world() { return std::unique_ptr<World>(new World()); }

}  // namespace bullet
}  // namespace pro_dueling
