// Contact geometry against hand computations: planes, spheres and boxes against the three shape
// kinds, with depth, normal and deepest point worked out on paper for each case; the GJK/EPA pairs
// (box obstacle vs cylinder or box) also against a brute-force minimum of the support function of
// the Minkowski difference, and by the defining property of the depth (moving the shape by it
// along the normal just separates the bodies).

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <vector>

#include "cfmpc/sim/obstacle.hpp"
#include "cfmpc/sim/penetration.hpp"

namespace cfmpc {
namespace {

constexpr double kExact = 1e-12;  // [m], closed forms: rounding only
constexpr double kEpa = 1e-8;     // [m], EPA stops within 1e-9 of ∂D; a margin for rounding
// A depth within 1e-9 m leaves EPA's witness on a curved surface within √(2 r · 1e-9) ≈ 1e-5 m.
constexpr double kWitness = 2e-5;  // [m]

Eigen::Matrix3d rotationX(double angle) { return Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitX()).toRotationMatrix(); }
Eigen::Matrix3d rotationY(double angle) { return Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitY()).toRotationMatrix(); }
Transform at(const Eigen::Vector3d& p, const Eigen::Matrix3d& R = Eigen::Matrix3d::Identity()) { return Transform{R, p}; }
// A box obstacle's solid, as Obstacle::box places it: centre, axes, half edge lengths.
CollisionShape boxAt(const Eigen::Vector3d& center, const Eigen::Matrix3d& R, const Eigen::Vector3d& half) {
  return CollisionShape::box(2.0 * half, at(center, R));
}
const HalfSpace kFloor{Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ()};

const CollisionShape kSphere = CollisionShape::sphere(0.07);
const CollisionShape kCylinder = CollisionShape::cylinder(0.065, 0.2);
const CollisionShape kBox = CollisionShape::box(Eigen::Vector3d(0.1, 0.2, 0.3));

void expectVectorNear(const Eigen::Vector3d& actual, const Eigen::Vector3d& expected, double tolerance, const char* what) {
  EXPECT_LT((actual - expected).norm(), tolerance) << what << ": " << actual.transpose() << " vs " << expected.transpose();
}

// ---- plane ----

TEST(SimPlanePenetration, SphereOnTiltedPlane) {
  const Eigen::Vector3d n = Eigen::Vector3d(0.0, 0.6, 0.8), c(0.1, 0.05, 0.02);
  Penetration p;
  ASSERT_TRUE(planePenetration(HalfSpace{Eigen::Vector3d::Zero(), n}, kSphere, at(c), p));
  EXPECT_NEAR(p.depth, 0.07 - n.dot(c), kExact);  // r − n·c = 0.07 − 0.046
  expectVectorNear(p.normal, n, kExact, "normal");
  expectVectorNear(p.point, c - 0.07 * n, kExact, "point");
  EXPECT_FALSE(planePenetration(HalfSpace{Eigen::Vector3d::Zero(), n}, kSphere, at(c + 0.03 * n), p));
}

TEST(SimPlanePenetration, TiltedCylinderTouchesWithItsLowestRimPoint) {
  // Axis a = (0, sin θ, cos θ), θ from the vertical. The lowest rim point is c − h a + r (0, cos θ,
  // −sin θ): its height is c_z − h cos θ − r sin θ.
  const double theta = 0.4, r = 0.065, h = 0.1;
  const Eigen::Vector3d c(0.2, -0.1, 0.1);
  Penetration p;
  ASSERT_TRUE(planePenetration(kFloor, kCylinder, at(c, rotationX(-theta)), p));
  const Eigen::Vector3d a(0.0, std::sin(theta), std::cos(theta));
  EXPECT_NEAR(p.depth, h * std::cos(theta) + r * std::sin(theta) - c.z(), kExact);
  expectVectorNear(p.point, c - h * a + r * Eigen::Vector3d(0.0, std::cos(theta), -std::sin(theta)), kExact, "point");
  expectVectorNear(p.normal, Eigen::Vector3d::UnitZ(), kExact, "normal");
}

TEST(SimPlanePenetration, CylinderFlatOnItsCapOrSideTakesTheFaceCentre) {
  Penetration p;
  ASSERT_TRUE(planePenetration(kFloor, kCylinder, at(Eigen::Vector3d(0, 0, 0.09)), p));
  EXPECT_NEAR(p.depth, 0.01, kExact);
  expectVectorNear(p.point, Eigen::Vector3d(0, 0, -0.01), kExact, "cap centre");
  ASSERT_TRUE(planePenetration(kFloor, kCylinder,
                               at(Eigen::Vector3d(0, 0, 0.06), rotationY(M_PI / 2)), p));
  EXPECT_NEAR(p.depth, 0.005, kExact);
  expectVectorNear(p.point, Eigen::Vector3d(0, 0, -0.005), kExact, "middle of the side line");
}

TEST(SimPlanePenetration, RotatedBoxTouchesWithItsLowestEdge) {
  // Box 0.1 x 0.2 x 0.3 turned 30° about x: its lowest points form the edge along x at
  // c − h_y ŷ' − h_z ẑ', height c_z − 0.1 sin 30° − 0.15 cos 30°; the support rule takes its middle.
  const Eigen::Matrix3d R = rotationX(M_PI / 6);
  const Eigen::Vector3d c(0.0, 0.0, 0.15);
  Penetration p;
  ASSERT_TRUE(planePenetration(kFloor, kBox, at(c, R), p));
  EXPECT_NEAR(p.depth, 0.1 * 0.5 + 0.15 * std::cos(M_PI / 6) - 0.15, kExact);
  expectVectorNear(p.point, c - 0.1 * R.col(1) - 0.15 * R.col(2), kExact, "point");
}

// ---- sphere obstacle ----

TEST(SimSpherePenetration, SphereShapeAlongTheLineOfCentres) {
  const Eigen::Vector3d o(0.0, 0.0, 0.0), c(0.06, 0.08, 0.0);  // 0.1 apart
  Penetration p;
  ASSERT_TRUE(spherePenetration(o, 0.05, kSphere, at(c), p));
  EXPECT_NEAR(p.depth, 0.05 + 0.07 - 0.1, kExact);
  expectVectorNear(p.normal, Eigen::Vector3d(0.6, 0.8, 0.0), kExact, "normal");
  expectVectorNear(p.point, c - 0.07 * Eigen::Vector3d(0.6, 0.8, 0.0), kExact, "point");
}

TEST(SimSpherePenetration, CylinderSideRimAndInside) {
  Penetration p;
  // Beside the side: nearest point (0.065, 0, 0.02), 0.035 away.
  ASSERT_TRUE(spherePenetration(Eigen::Vector3d(0.1, 0, 0.02), 0.05, kCylinder, Transform{}, p));
  EXPECT_NEAR(p.depth, 0.015, kExact);
  expectVectorNear(p.normal, -Eigen::Vector3d::UnitX(), kExact, "side normal");
  expectVectorNear(p.point, Eigen::Vector3d(0.065, 0, 0.02), kExact, "side point");
  // Beyond the rim: nearest point is the rim (0.065, 0, 0.1), √(0.035² + 0.03²) away.
  ASSERT_TRUE(spherePenetration(Eigen::Vector3d(0.1, 0, 0.13), 0.05, kCylinder, Transform{}, p));
  EXPECT_NEAR(p.depth, 0.05 - std::hypot(0.035, 0.03), kExact);
  expectVectorNear(p.normal, -Eigen::Vector3d(0.035, 0, 0.03).normalized(), kExact, "rim normal");
  expectVectorNear(p.point, Eigen::Vector3d(0.065, 0, 0.1), kExact, "rim point");
  // Centre inside, 0.015 from the side and 0.1 from the caps: it leaves through the side.
  ASSERT_TRUE(spherePenetration(Eigen::Vector3d(0.05, 0, 0), 0.05, kCylinder, Transform{}, p));
  EXPECT_NEAR(p.depth, 0.065, kExact);
  expectVectorNear(p.normal, -Eigen::Vector3d::UnitX(), kExact, "inside normal");
  // The same in a rotated, shifted cylinder frame.
  const Transform pose = at(Eigen::Vector3d(0.3, -0.2, 0.5), rotationX(0.7));
  ASSERT_TRUE(spherePenetration(pose.act(Eigen::Vector3d(0.1, 0, 0.13)), 0.05, kCylinder, pose, p));
  EXPECT_NEAR(p.depth, 0.05 - std::hypot(0.035, 0.03), kExact);
  expectVectorNear(p.point, pose.act(Eigen::Vector3d(0.065, 0, 0.1)), kExact, "rotated rim point");
}

TEST(SimSpherePenetration, BoxShapeCorner) {
  // Corner (0.05, 0.1, 0.15) of the box; a sphere centred 0.02 beyond it along (1, 1, 1)/√3.
  const Eigen::Vector3d corner(0.05, 0.1, 0.15), out = Eigen::Vector3d::Ones().normalized();
  Penetration p;
  ASSERT_TRUE(spherePenetration(corner + 0.02 * out, 0.05, kBox, Transform{}, p));
  EXPECT_NEAR(p.depth, 0.03, kExact);
  expectVectorNear(p.normal, -out, kExact, "normal");
  expectVectorNear(p.point, corner, kExact, "point");
}

// ---- box obstacle vs sphere shape ----

TEST(SimBoxPenetration, SphereShapeOnFaceEdgeAndInside) {
  const Eigen::Vector3d half(0.2, 0.3, 0.1);
  const Eigen::Matrix3d R = rotationX(0.3);
  const Eigen::Vector3d center(0.5, 0.0, 0.2);
  const auto world = [&](const Eigen::Vector3d& local) { return Eigen::Vector3d(center + R * local); };
  Penetration p;
  // Above the top face: 0.06 above it.
  ASSERT_TRUE(solidPenetration(boxAt(center, R, half), kSphere, at(world(Eigen::Vector3d(0.05, 0.1, 0.16))), p));
  EXPECT_NEAR(p.depth, 0.01, kExact);
  expectVectorNear(p.normal, R.col(2), kExact, "face normal");
  expectVectorNear(p.point, world(Eigen::Vector3d(0.05, 0.1, 0.09)), kExact, "face point");
  // Off the edge x = 0.2, z = 0.1, 0.04 away along (1, 0, 1)/√2.
  const Eigen::Vector3d d = Eigen::Vector3d(1, 0, 1).normalized();
  ASSERT_TRUE(solidPenetration(boxAt(center, R, half), kSphere, at(world(Eigen::Vector3d(0.2, 0, 0.1) + 0.04 * d)), p));
  EXPECT_NEAR(p.depth, 0.03, kExact);
  expectVectorNear(p.normal, R * d, kExact, "edge normal");
  // Centre inside, 0.02 below the top face: pushed out through it.
  ASSERT_TRUE(solidPenetration(boxAt(center, R, half), kSphere, at(world(Eigen::Vector3d(0.0, 0.0, 0.08))), p));
  EXPECT_NEAR(p.depth, 0.09, kExact);
  expectVectorNear(p.normal, R.col(2), kExact, "inside normal");
}

// ---- box obstacle vs cylinder and box shapes (GJK/EPA) ----

const Eigen::Vector3d kTableHalf(0.4, 0.3, 0.05);  // top face at z = 0 for a centre at z = −0.05
const Eigen::Vector3d kTableCenter(0.0, 0.0, -0.05);
const CollisionShape kTable = boxAt(kTableCenter, Eigen::Matrix3d::Identity(), kTableHalf);

TEST(SimBoxPenetration, CylinderSideOnFace) {
  Penetration p;
  const Eigen::Vector3d c(0.1, 0.05, 0.065 - 0.004);
  ASSERT_TRUE(solidPenetration(kTable, kCylinder, at(c, rotationY(M_PI / 2)), p));
  EXPECT_NEAR(p.depth, 0.004, kEpa);
  expectVectorNear(p.normal, Eigen::Vector3d::UnitZ(), kEpa, "normal");
  EXPECT_NEAR(p.point.z(), -0.004, kEpa);  // on the side line, somewhere along it
  EXPECT_NEAR(p.point.y(), 0.05, kWitness);
  EXPECT_LE(std::abs(p.point.x() - 0.1), 0.1 + kEpa);
}

TEST(SimBoxPenetration, TiltedCylinderRimOnFaceMatchesThePlane) {
  const Transform pose = at(Eigen::Vector3d(0.1, 0.0, 0.1), rotationX(-0.4));
  Penetration box, plane;
  ASSERT_TRUE(solidPenetration(kTable, kCylinder, pose, box));
  ASSERT_TRUE(planePenetration(kFloor, kCylinder, pose, plane));
  EXPECT_NEAR(box.depth, plane.depth, kEpa);
  expectVectorNear(box.normal, plane.normal, kEpa, "normal");
  expectVectorNear(box.point, plane.point, kWitness, "point");  // a unique deepest point: the witness finds it
}

TEST(SimBoxPenetration, BoxEdgeIntoCylinderSide) {
  // A box turned 45° about y has a top edge along y at height c_z + h√2 (h = 0.05 for a cube of
  // half side 0.05); a horizontal cylinder along x above it is pushed up along its radius.
  const double h = 0.05, r = 0.065, depth = 0.006;
  const Eigen::Matrix3d R = rotationY(M_PI / 4);
  const Eigen::Vector3d box_center(0.0, 0.0, 0.0);
  const double edge_z = h * std::sqrt(2.0);
  const Eigen::Vector3d c(0.02, 0.01, edge_z + r - depth);  // the axis crosses over the edge
  Penetration p;
  ASSERT_TRUE(solidPenetration(boxAt(box_center, R, Eigen::Vector3d::Constant(h)), kCylinder, at(c, rotationY(M_PI / 2)), p));
  EXPECT_NEAR(p.depth, depth, kEpa);
  expectVectorNear(p.normal, Eigen::Vector3d::UnitZ(), 1e-7, "normal");
  expectVectorNear(p.point, Eigen::Vector3d(0.0, 0.01, edge_z - depth), kWitness, "point");
}

TEST(SimBoxPenetration, BoxCornerIntoCylinderCap) {
  // A cube standing on a corner: the top corner is at height h√3 above its centre.
  const double h = 0.05, depth = 0.003;
  const Eigen::Vector3d diagonal = Eigen::Vector3d::Ones().normalized();
  const Eigen::Matrix3d R = Eigen::Quaterniond::FromTwoVectors(diagonal, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const double corner_z = h * std::sqrt(3.0);
  const Eigen::Vector3d c(0.01, -0.02, corner_z + 0.1 - depth);  // a vertical cylinder, cap over the corner
  Penetration p;
  ASSERT_TRUE(solidPenetration(boxAt(Eigen::Vector3d::Zero(), R, Eigen::Vector3d::Constant(h)), kCylinder, at(c), p));
  EXPECT_NEAR(p.depth, depth, kEpa);
  expectVectorNear(p.normal, Eigen::Vector3d::UnitZ(), 1e-7, "normal");
  expectVectorNear(p.point, Eigen::Vector3d(0.0, 0.0, corner_z - depth), kWitness, "point");
}

TEST(SimBoxPenetration, CrossedBoxEdges) {
  // Two edges crossing at right angles, each box turned 45° about its edge: the obstacle's top edge
  // runs along y at height a√2, the shape's bottom edge along x; the depth is their overlap in z.
  const double a = 0.05, depth = 0.004;
  const Eigen::Matrix3d obstacle_rotation = rotationY(M_PI / 4), shape_rotation = rotationX(M_PI / 4);
  const CollisionShape cube = CollisionShape::box(Eigen::Vector3d::Constant(2 * a));
  const Eigen::Vector3d c(0.0, 0.0, 2 * a * std::sqrt(2.0) - depth);
  Penetration p;
  ASSERT_TRUE(solidPenetration(boxAt(Eigen::Vector3d::Zero(), obstacle_rotation, Eigen::Vector3d::Constant(a)), cube, at(c, shape_rotation), p));
  EXPECT_NEAR(p.depth, depth, kEpa);
  expectVectorNear(p.normal, Eigen::Vector3d::UnitZ(), 1e-7, "normal");
  expectVectorNear(p.point, Eigen::Vector3d(0, 0, a * std::sqrt(2.0) - depth), kWitness, "point");
}

// min over unit u of h_A(u) + h_B(−u): the exact depth is this minimum (the distance from the origin
// to ∂(A − B)). Sampled on a Fibonacci sphere and densely on the great circles where the support
// functions have kinks (normal to each body's axes), plus the faces' normals and edge cross products
// where a polytope's minimum sits; every sample is an upper bound, the densest within ~1e-7 m.
double bruteForceDepth(const CollisionShape& a, const CollisionShape& b) {
  double best = std::numeric_limits<double>::infinity();
  const auto f = [&](const Eigen::Vector3d& u) { best = std::min(best, u.dot(a.support(u)) - u.dot(b.support(-u))); };
  const int sphere_samples = 20000, circle_samples = 20000;
  for (int i = 0; i < sphere_samples; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / sphere_samples, r = std::sqrt(1.0 - z * z), phi = 2.399963229728653 * i;
    f(Eigen::Vector3d(r * std::cos(phi), r * std::sin(phi), z));
  }
  for (const CollisionShape* body : {&a, &b})
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector3d axis = body->placement.rotation.col(i), e1 = axis.unitOrthogonal(), e2 = axis.cross(e1);
      for (int k = 0; k < circle_samples; ++k) {
        const double t = 2.0 * M_PI * k / circle_samples;
        f(std::cos(t) * e1 + std::sin(t) * e2);
      }
      f(axis);
      f(-axis);
    }
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const Eigen::Vector3d cross = a.placement.rotation.col(i).cross(b.placement.rotation.col(j));
      if (cross.norm() < 1e-9) continue;
      f(cross.normalized());
      f(-cross.normalized());
    }
  return best;
}

Eigen::Matrix3d randomRotation(std::mt19937& rng) {
  std::normal_distribution<double> normal;
  return Eigen::Quaterniond(Eigen::Vector4d(normal(rng), normal(rng), normal(rng), normal(rng)).normalized()).toRotationMatrix();
}

TEST(SimBoxPenetration, MatchesBruteForceAndSeparatesByExactlyTheDepth) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  const Eigen::Vector3d half(0.3, 0.2, 0.1);
  int overlaps = 0;
  double worst = 0.0;
  for (int trial = 0; trial < 400; ++trial) {
    const CollisionShape& shape = trial % 2 ? kCylinder : kBox;
    const Eigen::Matrix3d R = randomRotation(rng), shape_R = randomRotation(rng);
    const Eigen::Vector3d center(0.1 * uniform(rng), 0.1 * uniform(rng), 0.0);
    // Shape centres spread so most cases are shallow (as contacts are), some deep.
    const Eigen::Vector3d shape_c = center + 0.35 * Eigen::Vector3d(uniform(rng), uniform(rng), uniform(rng));
    const Transform pose = at(shape_c, shape_R);
    const CollisionShape box = boxAt(center, R, half);
    const double reference = bruteForceDepth(shape.withPlacement(pose), box);
    Penetration p;
    const bool hit = solidPenetration(box, shape, pose, p);
    if (reference <= 1e-6) {
      EXPECT_TRUE(!hit || p.depth < 2e-6) << "trial " << trial << ": contact where the bodies are apart";
      continue;
    }
    ASSERT_TRUE(hit) << "trial " << trial << ": missed an overlap of " << reference;
    ++overlaps;
    // EPA's depth is the distance to a face of a polytope inside A − B: never above the truth.
    EXPECT_LT(p.depth - reference, kEpa) << "trial " << trial;
    EXPECT_LT(reference - p.depth, 1e-6) << "trial " << trial;
    worst = std::max(worst, std::abs(reference - p.depth));
    // The defining property: shifted by (δ + ε) along n the shape is free, by (δ − ε) it is not.
    Penetration shifted;
    const Transform out = at(shape_c + (p.depth + 1e-6) * p.normal, shape_R), in = at(shape_c + (p.depth - 1e-6) * p.normal, shape_R);
    EXPECT_FALSE(solidPenetration(box, shape, out, shifted) && shifted.depth > 1e-9) << "trial " << trial;
    EXPECT_TRUE(solidPenetration(box, shape, in, shifted)) << "trial " << trial;
    // The deepest point is on the shape's surface.
    EXPECT_LT(std::abs(shape.signedDistance(pose.inverse().act(p.point))), 1e-6) << "trial " << trial;
  }
  EXPECT_GT(overlaps, 100);  // the sample exercised the method
  RecordProperty("worst_depth_error_m", std::to_string(worst));
}

TEST(SimBoxPenetration, DepthIsContinuousAsACylinderRollsOverAnEdge) {
  // A horizontal cylinder along y, pressed 5 mm into the table's top, moved in x across the edge
  // x = 0.4 in 0.1 mm steps: the depth (hence the force) never jumps.
  const double step = 1e-4;
  double previous = -1.0;
  Eigen::Vector3d previous_normal;
  double largest_jump = 0.0, largest_turn = 0.0;
  for (double x = 0.3; x <= 0.5; x += step) {
    Penetration p;
    const Transform pose = at(Eigen::Vector3d(x, 0.0, 0.065 - 0.005), rotationX(M_PI / 2));
    const bool hit = solidPenetration(kTable, kCylinder, pose, p);
    const double depth = hit ? p.depth : 0.0;
    if (previous >= 0.0) largest_jump = std::max(largest_jump, std::abs(depth - previous));
    if (hit && previous > 0.0) largest_turn = std::max(largest_turn, std::acos(std::min(1.0, p.normal.dot(previous_normal))));
    previous = depth;
    previous_normal = p.normal;
  }
  EXPECT_LT(largest_jump, 1.01 * step);  // the depth is 1-Lipschitz in the shape's position
  // The normal turns from the face's to the radius through the edge, ≈ 0.1 mm / 65 mm per step.
  EXPECT_LT(largest_turn, 3.0 * step / 0.06);
}

TEST(SimObstacle, ConfigurationErrorsNameTheBadValue) {
  ContactMaterial soft;
  soft.stiffness = -1.0;
  try {
    Obstacle::plane("floor", Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), soft);
    FAIL() << "negative stiffness accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("floor"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("stiffness"), std::string::npos) << e.what();
  }
  EXPECT_THROW(Obstacle::sphere("ball", Eigen::Vector3d::Zero(), 0.0, ContactMaterial{}), std::invalid_argument);
  EXPECT_THROW(Obstacle::box("crate", Eigen::Vector3d::Zero(), 2.0 * Eigen::Matrix3d::Identity(), Eigen::Vector3d::Ones(),
                             ContactMaterial{}),
               std::invalid_argument);
  EXPECT_THROW(Obstacle::box("crate", Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity(), Eigen::Vector3d(1, 0, 1),
                             ContactMaterial{}),
               std::invalid_argument);
  EXPECT_THROW(Obstacle::plane("floor", Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), ContactMaterial{}),
               std::invalid_argument);
  ContactMaterial sticky;
  sticky.friction_coefficient = -0.2;
  EXPECT_THROW(Obstacle::sphere("ball", Eigen::Vector3d::Zero(), 0.1, sticky), std::invalid_argument);
}

}  // namespace
}  // namespace cfmpc
