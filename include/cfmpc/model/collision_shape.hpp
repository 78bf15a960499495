#pragma once
// Collision primitives (paper §IV: the simulator touches them to obstacles). One type for every
// solid in the simulated world: a link's shapes, placed in the link's frame, and an obstacle's solid,
// placed in the world (the world being the base, link 0). This is the one home of the shapes'
// geometry — nearest surface point, signed distance, support, area — that the plants, the contact
// estimator and the controller's feedback check share.

#include <Eigen/Core>
#include <vector>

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

// A point on a shape's surface, with the shape's outward unit normal there (the shape's parent frame).
struct SurfacePoint {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();            // [m]
  Eigen::Vector3d outward_normal = Eigen::Vector3d::UnitZ();  // unit
};

// The surface point nearest to a query point, and the query's signed distance to the surface.
struct NearestSurfacePoint {
  SurfacePoint surface;
  double signed_distance = 0.0;  // [m], negative inside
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

  // The point of the surface nearest to `point_in_parent` (parent frame) and the outward normal there:
  //  - from outside, the solid's closest point; the normal points from it to the query, so that at an
  //    edge, a corner or a cylinder's rim it is the direction of the segment, not a face's;
  //  - from inside, the point through which the query leaves the solid soonest, with that face's
  //    normal. Where two faces are equally near, a box takes the lower axis (x before y before z) and
  //    a cylinder its cap.
  // No allocation.
  NearestSurfacePoint nearestSurfacePoint(const Eigen::Vector3d& point_in_parent) const;

  // Distance from a point (parent frame) to the shape's surface; negative inside.
  double signedDistance(const Eigen::Vector3d& point_in_parent) const {
    return nearestSurfacePoint(point_in_parent).signed_distance;
  }

  // The support function, argmax over the shape of u·x for a direction u (parent frame; need not be
  // unit), in the parent frame, with ties resolved by `tie`. (The two rules are not one arithmetic:
  // each reproduces the contacts the simulator was checked with, the plane contact FaceCentre's, the
  // box contact through EPA Vertex's.)
  Eigen::Vector3d support(const Eigen::Vector3d& direction, SupportTie tie = SupportTie::Vertex) const;

  // Radius of a sphere about placement.translation that holds the shape [m].
  double boundingRadius() const;

  // The area of the surface [m²].
  double surfaceArea() const;
};

// A point this far inside another shape of a union [m] is not on the union's surface.
constexpr double kUnionInsideTolerance = 1e-9;

// The surface point of the union of `shapes` (one parent frame) nearest to `point_in_parent`, with its
// outward normal: the nearest of the shapes' surface points that is not inside another shape; if
// every candidate is inside another shape, the nearest candidate. Requires !shapes.empty(). No
// allocation.
SurfacePoint nearestUnionSurfacePoint(const std::vector<CollisionShape>& shapes, const Eigen::Vector3d& point_in_parent);

}  // namespace cfmpc
