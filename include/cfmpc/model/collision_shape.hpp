#pragma once
// Collision primitives (paper §IV: the simulator touches them to obstacles). One type for every
// solid in the simulated world: a link's shapes, placed in the link's frame, and an obstacle's solid,
// placed in the world (the world being the base, link 0).

#include <Eigen/Core>

#include "cfmpc/spatial/transform.hpp"

namespace cfmpc {

enum class ShapeType { Sphere, Cylinder, Box };

// How CollisionShape::support resolves a tie: u normal to a box face, or to a cylinder's side or cap
// (components of u within 1e-12 |u| of zero count as zero for FaceCentre).
enum class SupportTie {
  Vertex,      // a vertex or a rim point: GJK/EPA need extreme points, or their polytopes get
               // coplanar slivers
  FaceCentre,  // the centre of the extreme face or side line: a flat face on a plane presses, as a
               // uniform pressure would, at its centre
};

struct CollisionShape {
  ShapeType type = ShapeType::Sphere;
  Transform placement;  // shape frame in its parent's (a link's, or the world's); a cylinder's axis is the shape's z
  double radius = 0.0;  // sphere, cylinder [m]
  double length = 0.0;  // cylinder, along its z [m]
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  // box, full edge lengths [m]

  static CollisionShape sphere(double radius, const Transform& placement = Transform{}) {
    CollisionShape s;
    s.type = ShapeType::Sphere;
    s.radius = radius;
    s.placement = placement;
    return s;
  }
  static CollisionShape cylinder(double radius, double length, const Transform& placement = Transform{}) {
    CollisionShape s;
    s.type = ShapeType::Cylinder;
    s.radius = radius;
    s.length = length;
    s.placement = placement;
    return s;
  }
  static CollisionShape box(const Eigen::Vector3d& size, const Transform& placement = Transform{}) {
    CollisionShape s;
    s.type = ShapeType::Box;
    s.size = size;
    s.placement = placement;
    return s;
  }

  // The same shape placed elsewhere, e.g. a link's shape at its pose in the world.
  CollisionShape withPlacement(const Transform& new_placement) const {
    CollisionShape s = *this;
    s.placement = new_placement;
    return s;
  }

  // Distance from a point (parent frame) to the shape's surface; negative inside.
  double signedDistance(const Eigen::Vector3d& point_in_parent) const;

  // The support function, argmax over the shape of u·x for a direction u (parent frame; need not be
  // unit), in the parent frame, with ties resolved by `tie`. (The two rules are not one arithmetic:
  // each reproduces the contacts the simulator was checked with, the plane contact FaceCentre's, the
  // box contact through EPA Vertex's.)
  Eigen::Vector3d support(const Eigen::Vector3d& direction, SupportTie tie = SupportTie::Vertex) const;

  // Radius of a sphere about placement.translation that holds the shape [m].
  double boundingRadius() const;
};

}  // namespace cfmpc
