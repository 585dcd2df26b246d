// A small facade over Bullet's collision world: static shapes, one robot
// shape, contact queries and batched ray casts. The only C++ in the package;
// Rust sees it through the #[cxx::bridge] in src/bullet/bridge.rs.
#pragma once

#include <cstdint>
#include <memory>

#include "rust/cxx.h"

namespace pro_dueling {
namespace bullet {

struct Pose;
struct ShapeDesc;
struct ContactPoint;

// A collision world holding static objects and one robot shape. Objects are
// named by the ids returned from add_static (never reused within a world).
// Everything Bullet-specific stays behind the pimpl.
class World {
 public:
  World();
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  // Adds a static object; throws (-> Err on the Rust side) on bad dimensions
  // or a malformed mesh. `vertices` is x,y,z triples, `indices` index triples,
  // both used only for meshes.
  uint32_t add_static(const ShapeDesc& shape, rust::Slice<const double> vertices,
                      rust::Slice<const uint32_t> indices);
  void remove(uint32_t id);
  void set_pose(uint32_t id, const Pose& pose);
  std::size_t object_count() const;

  // The robot is a compound shape that is not part of the world: rays never
  // hit it, and contact_test checks it against every world object.
  void clear_robot();
  void add_robot_part(const ShapeDesc& shape, rust::Slice<const double> vertices,
                      rust::Slice<const uint32_t> indices);
  void set_robot_pose(const Pose& pose);
  // Appends every penetrating contact (distance < 0) between the robot and
  // the world to `out`; returns how many were appended.
  std::size_t contact_test(rust::Vec<ContactPoint>& out);

  // Casts one ray per direction from `origin` (x,y,z) to origin + dir*max_dist.
  // `dirs` holds x,y,z triples (normalised here); `out` receives the distance
  // (metres) to the nearest surface per ray, 0 when the origin is inside a
  // solid primitive, or +infinity when nothing is hit. Boxes, cylinders,
  // spheres and planes are intersected exactly; meshes and hulls by Bullet.
  void cast_rays(rust::Slice<const double> origin, rust::Slice<const double> dirs,
                 double max_dist, rust::Slice<double> out) const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

std::unique_ptr<World> new_world();

}  // namespace bullet
}  // namespace pro_dueling
