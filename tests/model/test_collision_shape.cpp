// The shapes' geometry (model/collision_shape.hpp), the one home that the plants, the contact
// estimator and the controller's feedback check share: the nearest surface point and its normal
// against closed forms (the rim, edge and tie cases included), the signed distance against the
// textbook signed-distance functions, the support function's tie rules, the surface area.
//
// Tolerances 1e-12 m: closed forms in doubles on lengths of ~0.1 m.

#include "cfmpc/model/collision_shape.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

namespace cfmpc {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kExact = 1e-12;

// A placement that is neither the identity nor axis-aligned, so the frame changes are exercised.
Transform tilted(const Eigen::Vector3d& translation) {
  Transform t;
  t.rotation = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1.0, -2.0, 0.5).normalized()).toRotationMatrix();
  t.translation = translation;
  return t;
}

// The signed-distance functions of a sphere, a capped cylinder and a box in their own frames, as
// the graphics literature writes them (max/min of the per-axis excesses), independent of the
// projection under test.
double referenceSignedDistance(const CollisionShape& shape, const Eigen::Vector3d& point) {
  const Eigen::Vector3d p = shape.placement.rotation.transpose() * (point - shape.placement.translation);
  switch (shape.type) {
    case ShapeType::Sphere:
      return p.norm() - shape.radius;
    case ShapeType::Cylinder: {
      const Eigen::Vector2d d(p.head<2>().norm() - shape.radius, std::abs(p.z()) - 0.5 * shape.length);
      return std::min(std::max(d.x(), d.y()), 0.0) + d.cwiseMax(0.0).norm();
    }
    case ShapeType::Box: {
      const Eigen::Vector3d d = p.cwiseAbs() - 0.5 * shape.size;
      return std::min(d.maxCoeff(), 0.0) + d.cwiseMax(0.0).norm();
    }
  }
  return 0.0;
}

// The nearest point and normal at a point given in the shape's frame, against the expected ones
// (shape frame), with the signed distance's sign and size.
void expectNearest(const CollisionShape& shape, const Eigen::Vector3d& local_point, const Eigen::Vector3d& local_expected,
                   const Eigen::Vector3d& local_normal, double signed_distance, const std::string& what) {
  const Eigen::Vector3d p = shape.placement.act(local_point);
  const NearestSurfacePoint n = shape.nearestSurfacePoint(p);
  EXPECT_LT((n.surface.point - shape.placement.act(local_expected)).norm(), kExact) << what << ": " << n.surface.point.transpose();
  EXPECT_LT((n.surface.outward_normal - shape.placement.rotation * local_normal.normalized()).norm(), kExact)
      << what << ": " << n.surface.outward_normal.transpose();
  EXPECT_NEAR(n.signed_distance, signed_distance, kExact) << what;
  EXPECT_NEAR(shape.signedDistance(p), signed_distance, kExact) << what;
}

TEST(CollisionShapeNearestPoint, Sphere) {
  const CollisionShape sphere = CollisionShape::sphere(0.07, tilted({0.1, -0.2, 0.3}));
  const Eigen::Vector3d u = Eigen::Vector3d(0.3, -0.4, 1.2).normalized();
  expectNearest(sphere, 0.25 * u, 0.07 * u, u, 0.18, "outside");
  expectNearest(sphere, 0.02 * u, 0.07 * u, u, -0.05, "inside");
  // At the centre every direction is nearest: the rule is +z.
  expectNearest(sphere, Eigen::Vector3d::Zero(), {0.0, 0.0, 0.07}, Eigen::Vector3d::UnitZ(), -0.07, "centre");
}

// The cylinder's rim is where a side and a cap meet: from outside beyond both, the nearest point is
// on the rim and the normal is the segment's direction (neither the side's nor the cap's); from
// inside, the point leaves through the nearer of the two, and through the cap where they are equally near.
TEST(CollisionShapeNearestPoint, CylinderSideCapsAndRim) {
  const CollisionShape cylinder = CollisionShape::cylinder(0.05, 0.2, tilted({-0.1, 0.0, 0.2}));
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), z = Eigen::Vector3d::UnitZ();
  expectNearest(cylinder, {0.08, 0.0, 0.03}, {0.05, 0.0, 0.03}, x, 0.03, "outside the side");
  expectNearest(cylinder, {0.0, 0.06, 0.03}, {0.0, 0.05, 0.03}, Eigen::Vector3d::UnitY(), 0.01, "outside the side, along y");
  expectNearest(cylinder, {0.02, 0.01, 0.15}, {0.02, 0.01, 0.1}, z, 0.05, "beyond the top cap");
  expectNearest(cylinder, {0.02, 0.01, -0.13}, {0.02, 0.01, -0.1}, -z, 0.03, "beyond the bottom cap");
  expectNearest(cylinder, {0.08, 0.0, 0.14}, {0.05, 0.0, 0.1}, {0.03, 0.0, 0.04}, 0.05, "beyond the rim");
  expectNearest(cylinder, {0.0, -0.09, -0.14}, {0.0, -0.05, -0.1}, {0.0, -0.04, -0.04}, std::hypot(0.04, 0.04),
                "beyond the bottom rim");
  expectNearest(cylinder, {0.04, 0.0, 0.0}, {0.05, 0.0, 0.0}, x, -0.01, "inside, nearer the side");
  expectNearest(cylinder, {0.0, 0.01, -0.095}, {0.0, 0.01, -0.1}, -z, -0.005, "inside, nearer the bottom cap");
  // On the axis the radial direction is undefined: the rule is +x.
  expectNearest(cylinder, {0.0, 0.0, 0.0}, {0.05, 0.0, 0.0}, x, -0.05, "on the axis, nearer the side");
}

// A box's edges and corners from outside (the normal along the segment), its faces from inside,
// and the tie of two equally near faces (the lower axis).
TEST(CollisionShapeNearestPoint, BoxFacesEdgesAndCorners) {
  const CollisionShape box = CollisionShape::box(Eigen::Vector3d(0.2, 0.1, 0.4), tilted({0.0, 0.1, 0.0}));
  expectNearest(box, {0.02, 0.04, 0.0}, {0.02, 0.05, 0.0}, Eigen::Vector3d::UnitY(), -0.01, "inside, nearest the +y face");
  expectNearest(box, {-0.09, 0.0, 0.05}, {-0.1, 0.0, 0.05}, -Eigen::Vector3d::UnitX(), -0.01, "inside, nearest the -x face");
  expectNearest(box, {0.0, 0.0, -0.3}, {0.0, 0.0, -0.2}, -Eigen::Vector3d::UnitZ(), 0.1, "outside the -z face");
  expectNearest(box, {0.15, 0.1, 0.25}, {0.1, 0.05, 0.2}, {0.05, 0.05, 0.05}, std::sqrt(3.0) * 0.05, "outside the corner");
  expectNearest(box, {0.15, 0.0, 0.25}, {0.1, 0.0, 0.2}, {0.05, 0.0, 0.05}, std::sqrt(2.0) * 0.05, "outside an edge");
}

// Where two faces are equally near an inside point, the rule decides: a box takes the lower axis, a
// cylinder its cap. The ties are exact only in the shape's own frame and in dyadic numbers (a
// rotated frame's rounding breaks them either way).
TEST(CollisionShapeNearestPoint, TiesInside) {
  const CollisionShape box = CollisionShape::box(Eigen::Vector3d(0.5, 0.25, 1.0));
  expectNearest(box, {0.125, 0.0, 0.0}, {0.25, 0.0, 0.0}, Eigen::Vector3d::UnitX(), -0.125, "the x and y faces tie");
  expectNearest(box, {0.0, 0.0, -0.4375}, {0.0, 0.0, -0.5}, -Eigen::Vector3d::UnitZ(), -0.0625, "the z face alone");
  const CollisionShape cylinder = CollisionShape::cylinder(0.25, 0.5);
  expectNearest(cylinder, {0.125, 0.0, 0.125}, {0.125, 0.0, 0.25}, Eigen::Vector3d::UnitZ(), -0.125, "the side and the cap tie");
}

// On the surface itself the point is its own nearest point, at distance 0, with the face's normal.
TEST(CollisionShapeNearestPoint, PointsOnTheSurface) {
  const CollisionShape box = CollisionShape::box(Eigen::Vector3d(0.2, 0.1, 0.4), tilted({0.0, 0.1, 0.0}));
  expectNearest(box, {0.03, 0.05, -0.1}, {0.03, 0.05, -0.1}, Eigen::Vector3d::UnitY(), 0.0, "box face");
  const CollisionShape cylinder = CollisionShape::cylinder(0.05, 0.2, tilted({-0.1, 0.0, 0.2}));
  expectNearest(cylinder, {0.0, 0.05, 0.02}, {0.0, 0.05, 0.02}, Eigen::Vector3d::UnitY(), 0.0, "cylinder side");
  expectNearest(cylinder, {0.01, 0.02, -0.1}, {0.01, 0.02, -0.1}, -Eigen::Vector3d::UnitZ(), 0.0, "cylinder cap");
}

// At random points in and around each kind of shape (fixed seed): the signed distance is the
// reference function's, the nearest point lies on the surface at that distance, and the normal is
// the unit vector along the segment, pointing out. (Points within 1e-6 m of the surface are skipped
// for the normal: there the segment's direction is ill-defined relative to the tolerance.)
TEST(CollisionShapeNearestPoint, RandomPointsMatchTheReferenceSignedDistance) {
  const std::vector<CollisionShape> shapes = {CollisionShape::sphere(0.07, tilted({0.1, 0.0, 0.0})),
                                              CollisionShape::cylinder(0.05, 0.2, tilted({0.0, 0.1, 0.0})),
                                              CollisionShape::box(Eigen::Vector3d(0.2, 0.1, 0.4), tilted({0.0, 0.0, 0.1}))};
  std::mt19937_64 random(17);
  std::uniform_real_distribution<double> uniform(-0.3, 0.3);
  int inside = 0, outside = 0;
  for (size_t s = 0; s < shapes.size(); ++s) {
    for (int trial = 0; trial < 2000; ++trial) {
      const Eigen::Vector3d p = shapes[s].placement.translation + Eigen::Vector3d(uniform(random), uniform(random), uniform(random));
      const double sd = referenceSignedDistance(shapes[s], p);
      const NearestSurfacePoint n = shapes[s].nearestSurfacePoint(p);
      ASSERT_NEAR(n.signed_distance, sd, kExact) << "shape " << s << " p " << p.transpose();
      ASSERT_NEAR((n.surface.point - p).norm(), std::abs(sd), kExact) << "shape " << s << " p " << p.transpose();
      ASSERT_NEAR(referenceSignedDistance(shapes[s], n.surface.point), 0.0, kExact) << "shape " << s << " p " << p.transpose();
      if (std::abs(sd) < 1e-6) continue;
      (sd < 0.0 ? inside : outside)++;
      const Eigen::Vector3d along =
          (sd > 0.0 ? Eigen::Vector3d(p - n.surface.point) : Eigen::Vector3d(n.surface.point - p)).normalized();
      // 1e-9: the direction of a segment ≥ 1e-6 m long from points known to ~1e-16 m.
      ASSERT_LT((n.surface.outward_normal - along).norm(), 1e-9) << "shape " << s << " p " << p.transpose();
    }
  }
  EXPECT_GT(inside, 100);  // both sides were exercised
  EXPECT_GT(outside, 1000);
}

void expectVectorNear(const Eigen::Vector3d& actual, const Eigen::Vector3d& expected, const char* what) {
  EXPECT_LT((actual - expected).norm(), kExact) << what << ": " << actual.transpose() << " vs " << expected.transpose();
}

// The support function's two tie rules, on a rotated, moved box and cylinder facing u squarely: a
// vertex (rim point) for GJK/EPA, the face's (side line's) centre for a face on a plane; off the ties
// both are the one extreme point.
TEST(CollisionShapeSupport, TieRulesGiveAVertexOrTheFaceCentre) {
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()) * Eigen::AngleAxisd(-0.7, Eigen::Vector3d::UnitY()))
                                .toRotationMatrix();
  const Eigen::Vector3d c(0.1, -0.2, 0.4);
  const CollisionShape box = CollisionShape::box(Eigen::Vector3d(0.1, 0.2, 0.3), Transform{R, c});
  const Eigen::Vector3d up = R.col(2);  // normal to the box's +z face
  expectVectorNear(box.support(up, SupportTie::FaceCentre), c + 0.15 * up, "box face centre");
  const Eigen::Vector3d vertex = R.transpose() * (box.support(up, SupportTie::Vertex) - c);
  expectVectorNear(vertex.cwiseAbs(), Eigen::Vector3d(0.05, 0.1, 0.15), "box vertex");
  EXPECT_NEAR(vertex.z(), 0.15, kExact);
  const Eigen::Vector3d oblique = R * Eigen::Vector3d(0.3, -0.5, 0.8);
  expectVectorNear(box.support(oblique, SupportTie::FaceCentre), box.support(oblique), "box off the ties");

  const CollisionShape cylinder = CollisionShape::cylinder(0.065, 0.2, Transform{R, c});
  expectVectorNear(cylinder.support(up, SupportTie::FaceCentre), c + 0.1 * up, "cap centre");
  const Eigen::Vector3d rim = R.transpose() * (cylinder.support(up) - c);
  EXPECT_NEAR(rim.head<2>().norm(), 0.065, kExact);  // on the cap's rim
  EXPECT_NEAR(rim.z(), 0.1, kExact);
  const Eigen::Vector3d side = R.col(0);  // normal to the side
  expectVectorNear(cylinder.support(side, SupportTie::FaceCentre), c + 0.065 * side, "side line centre");
  expectVectorNear(cylinder.support(oblique, SupportTie::FaceCentre), cylinder.support(oblique), "cylinder off the ties");
}

// The support point is the shape's farthest along u: no surface point of a fine sample beats it.
TEST(CollisionShapeSupport, NoSurfacePointLiesFurtherAlongTheDirection) {
  const std::vector<CollisionShape> shapes = {CollisionShape::sphere(0.07, tilted({0.1, 0.0, 0.0})),
                                              CollisionShape::cylinder(0.05, 0.2, tilted({0.0, 0.1, 0.0})),
                                              CollisionShape::box(Eigen::Vector3d(0.2, 0.1, 0.4), tilted({0.0, 0.0, 0.1}))};
  std::mt19937_64 random(3);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (const CollisionShape& shape : shapes)
    for (int trial = 0; trial < 200; ++trial) {
      const Eigen::Vector3d u(normal(random), normal(random), normal(random));
      const double best = u.dot(shape.support(u));
      EXPECT_NEAR(referenceSignedDistance(shape, shape.support(u)), 0.0, kExact);
      for (int k = 0; k < 200; ++k) {  // points on the surface, by projection of random points
        const Eigen::Vector3d p = shape.placement.translation + 0.5 * Eigen::Vector3d(normal(random), normal(random), normal(random));
        EXPECT_LE(u.dot(shape.nearestSurfacePoint(p).surface.point), best + kExact);
      }
    }
}

TEST(CollisionShapeArea, ClosedForms) {
  EXPECT_NEAR(CollisionShape::sphere(0.1).surfaceArea(), 4.0 * kPi * 0.01, kExact);
  EXPECT_NEAR(CollisionShape::cylinder(0.1, 0.3).surfaceArea(), 2.0 * kPi * 0.1 * 0.3 + 2.0 * kPi * 0.01, kExact);
  EXPECT_NEAR(CollisionShape::box(Eigen::Vector3d(0.1, 0.2, 0.3)).surfaceArea(), 2.0 * (0.02 + 0.06 + 0.03), kExact);
}

}  // namespace
}  // namespace cfmpc
