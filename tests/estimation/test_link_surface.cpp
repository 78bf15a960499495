// LinkSurface (estimation/link_surface.hpp): samples on the union of a link's shapes and spread by
// area, projection onto the exposed surface, bad input. The shapes' own geometry (nearest points,
// signed distance) is tested in tests/model/test_collision_shape.cpp.

#include "cfmpc/estimation/link_surface.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "cfmpc/model/urdf.hpp"

namespace cfmpc {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A placement that is neither the identity nor axis-aligned, so the frame changes are exercised.
Transform tilted(const Eigen::Vector3d& translation) {
  Transform t;
  t.rotation = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1.0, -2.0, 0.5).normalized()).toRotationMatrix();
  t.translation = translation;
  return t;
}

// The index of the shape a surface point lies on (|signedDistance| smallest), and whether no other
// shape contains it (by more than `inside`).
int owner(const std::vector<CollisionShape>& shapes, const Eigen::Vector3d& p) {
  int best = 0;
  for (size_t s = 1; s < shapes.size(); ++s)
    if (std::abs(shapes[s].signedDistance(p)) < std::abs(shapes[static_cast<size_t>(best)].signedDistance(p)))
      best = static_cast<int>(s);
  return best;
}

bool exposed(const std::vector<CollisionShape>& shapes, const Eigen::Vector3d& p, int own, double inside) {
  for (size_t s = 0; s < shapes.size(); ++s)
    if (static_cast<int>(s) != own && shapes[s].signedDistance(p) < -inside) return false;
  return true;
}

// Every sample lies on its shape's surface (|signedDistance| ≤ 1e-12 m: the draw is a closed form,
// off only by rounding of the placement, ~1e-17 m), inside no other shape (the class's own 1e-9 m
// tolerance), with a unit normal that is the outward one: stepping 1e-6 m along it raises the
// signed distance by 1e-6 m (to 1e-9 m; the sample is on a face, not an edge, with probability 1).
void expectSamplesOnUnion(const LinkSurface& surface, const std::string& what) {
  const auto& shapes = surface.shapes();
  int bad = 0;
  for (const SurfacePoint& s : surface.samples()) {
    const int own = owner(shapes, s.point);
    const CollisionShape& shape = shapes[static_cast<size_t>(own)];
    const double h = 1e-6;
    const bool ok = std::abs(shape.signedDistance(s.point)) <= 1e-12 && exposed(shapes, s.point, own, 1e-9) &&
                    std::abs(s.outward_normal.norm() - 1.0) <= 1e-12 &&
                    std::abs(shape.signedDistance(s.point + h * s.outward_normal) - h) <= 1e-9;
    if (!ok && ++bad <= 5)
      ADD_FAILURE() << what << ": sample " << s.point.transpose() << " normal " << s.outward_normal.transpose()
                    << " on shape " << own << " sd " << shape.signedDistance(s.point);
  }
  EXPECT_EQ(bad, 0) << what;
}

TEST(LinkSurface, LwrSamplesLieOnTheUnionSurface) {
  const Model model = loadUrdf(CFMPC_MODEL_DIR "/lwr4plus.urdf");
  for (int k = 1; k <= model.nv(); ++k) {
    const LinkSurface surface(model.link(k).collision_shapes, 1500, 7 + static_cast<std::uint64_t>(k));
    ASSERT_FALSE(surface.empty()) << "link " << k;
    // Every LWR link exposes most of its area, so all the draws are found well within the
    // 100-attempts-per-sample cap.
    EXPECT_EQ(surface.samples().size(), 1500u) << "link " << k;
    expectSamplesOnUnion(surface, "link " + std::to_string(k));
    double area = 0.0;
    for (const CollisionShape& s : model.link(k).collision_shapes) area += s.surfaceArea();
    EXPECT_DOUBLE_EQ(surface.area(), area) << "link " << k;
  }
}

TEST(LinkSurface, SamplesAreRepeatableBySeed) {
  const std::vector<CollisionShape> shapes = {CollisionShape::cylinder(0.05, 0.2, tilted({0.1, 0.0, 0.0}))};
  const LinkSurface a(shapes, 50, 3), b(shapes, 50, 3), c(shapes, 50, 4);
  ASSERT_EQ(a.samples().size(), 50u);
  bool all_same = true, any_different = false;
  for (size_t i = 0; i < 50; ++i) {
    all_same = all_same && a.samples()[i].point == b.samples()[i].point;
    any_different = any_different || a.samples()[i].point != c.samples()[i].point;
  }
  EXPECT_TRUE(all_same);
  EXPECT_TRUE(any_different);
}

TEST(LinkSurface, EmptyLinkHasNoSurface) {
  const LinkSurface surface({}, 0, 1);  // no shapes: samples is not checked
  EXPECT_TRUE(surface.empty());
  EXPECT_TRUE(surface.samples().empty());
  EXPECT_EQ(surface.area(), 0.0);
}

// A shape wholly inside another contributes no sample: all lie on the outer one, and there are
// as many as asked (the hidden shape's draws are rejected, well within the attempt cap).
TEST(LinkSurface, HiddenShapeGetsNoSamples) {
  const std::vector<CollisionShape> shapes = {CollisionShape::sphere(0.1, tilted({0.0, 0.0, 0.0})),
                                              CollisionShape::box(Eigen::Vector3d(0.05, 0.04, 0.03), tilted({0.01, 0.0, 0.0}))};
  const LinkSurface surface(shapes, 400, 2);
  ASSERT_EQ(surface.samples().size(), 400u);
  for (const SurfacePoint& s : surface.samples()) EXPECT_NEAR(shapes[0].signedDistance(s.point), 0.0, 1e-12);
  expectSamplesOnUnion(surface, "sphere around a box");
}

// The fraction of N samples on a part of area a out of A is binomial, mean p = a/A, standard
// deviation √(p(1−p)/N). The tolerance is 4.5 of those (a chance of 7e-6 of failing for a correct
// sampler with another seed; with this fixed seed the test is deterministic). A sampler that drew
// the shape, then the face, uniformly (not by area) would be off by ≥ 0.1, many tolerances.
double binomialTolerance(double p, int n) { return 4.5 * std::sqrt(p * (1.0 - p) / n); }

TEST(LinkSurface, CylinderSamplesSpreadByArea) {
  const double r = 0.05, length = 0.2;
  const CollisionShape cylinder = CollisionShape::cylinder(r, length, tilted({0.0, 0.3, -0.1}));
  const int n = 20000;
  const LinkSurface surface({cylinder}, n, 9);
  ASSERT_EQ(surface.samples().size(), static_cast<size_t>(n));
  EXPECT_NEAR(surface.area(), 2.0 * kPi * r * (r + length), 1e-15);
  int on_caps = 0, on_top = 0;
  for (const SurfacePoint& s : surface.samples()) {
    const Eigen::Vector3d local = cylinder.placement.rotation.transpose() * (s.point - cylinder.placement.translation);
    if (std::abs(std::abs(local.z()) - 0.5 * length) < 1e-12) {
      ++on_caps;
      on_top += local.z() > 0.0 ? 1 : 0;
    }
  }
  const double p_caps = r / (r + length);  // 2πr² / (2πr² + 2πrL) = 0.2
  EXPECT_NEAR(static_cast<double>(on_caps) / n, p_caps, binomialTolerance(p_caps, n)) << on_caps;
  // The two caps alike: half of the cap samples on each.
  EXPECT_NEAR(static_cast<double>(on_top) / on_caps, 0.5, binomialTolerance(0.5, on_caps)) << on_top;
  // Uniform over the side: the fraction of side samples in the upper quarter of the length is ¼.
  int side = 0, upper_quarter = 0;
  for (const SurfacePoint& s : surface.samples()) {
    const Eigen::Vector3d local = cylinder.placement.rotation.transpose() * (s.point - cylinder.placement.translation);
    if (std::abs(std::abs(local.z()) - 0.5 * length) < 1e-12) continue;
    ++side;
    upper_quarter += local.z() > 0.25 * length ? 1 : 0;
  }
  EXPECT_NEAR(static_cast<double>(upper_quarter) / side, 0.25, binomialTolerance(0.25, side)) << upper_quarter;
  // Uniform over a cap: a disc of radius r/2 holds a quarter of its area.
  int inner = 0;
  for (const SurfacePoint& s : surface.samples()) {
    const Eigen::Vector3d local = cylinder.placement.rotation.transpose() * (s.point - cylinder.placement.translation);
    if (std::abs(std::abs(local.z()) - 0.5 * length) < 1e-12 && local.head<2>().norm() < 0.5 * r) ++inner;
  }
  EXPECT_NEAR(static_cast<double>(inner) / on_caps, 0.25, binomialTolerance(0.25, on_caps)) << inner;
}

TEST(LinkSurface, BoxSamplesSpreadByFaceArea) {
  const Eigen::Vector3d size(0.3, 0.1, 0.05);
  const CollisionShape box = CollisionShape::box(size, tilted({0.2, 0.0, 0.1}));
  const int n = 20000;
  const LinkSurface surface({box}, n, 13);
  ASSERT_EQ(surface.samples().size(), static_cast<size_t>(n));
  const double faces[3] = {size.y() * size.z(), size.x() * size.z(), size.x() * size.y()};
  const double total = 2.0 * (faces[0] + faces[1] + faces[2]);
  EXPECT_NEAR(surface.area(), total, 1e-15);
  int count[3] = {0, 0, 0};
  for (const SurfacePoint& s : surface.samples()) {
    const Eigen::Vector3d local_normal = box.placement.rotation.transpose() * s.outward_normal;
    int axis = 0;
    local_normal.cwiseAbs().maxCoeff(&axis);
    ++count[axis];
  }
  for (int axis = 0; axis < 3; ++axis) {
    const double p = 2.0 * faces[axis] / total;
    EXPECT_NEAR(static_cast<double>(count[axis]) / n, p, binomialTolerance(p, n)) << "axis " << axis;
  }
}

// The LWR pattern: a cylinder with a sphere of its radius at each end (a capsule). The caps lie
// inside the spheres, so the exposed surface is the side (2πrL) and two hemispheres (4πr²); the
// draw by shape area then rejection keeps it uniform over the exposed part.
TEST(LinkSurface, CapsuleSamplesSpreadByExposedArea) {
  const double r = 0.06, length = 0.25;
  const Transform base = tilted({0.0, 0.0, 0.0});
  Transform top = base, bottom = base;
  top.translation = base.act(Eigen::Vector3d(0.0, 0.0, 0.5 * length));
  bottom.translation = base.act(Eigen::Vector3d(0.0, 0.0, -0.5 * length));
  const std::vector<CollisionShape> shapes = {CollisionShape::cylinder(r, length, base), CollisionShape::sphere(r, top),
                                              CollisionShape::sphere(r, bottom)};
  const int n = 20000;
  const LinkSurface surface(shapes, n, 21);
  ASSERT_EQ(surface.samples().size(), static_cast<size_t>(n));
  expectSamplesOnUnion(surface, "capsule");
  int on_spheres = 0, on_caps = 0;
  for (const SurfacePoint& s : surface.samples()) {
    const Eigen::Vector3d local = base.rotation.transpose() * (s.point - base.translation);
    if (std::abs(local.z()) > 0.5 * length + 1e-12) ++on_spheres;
    if (std::abs(std::abs(local.z()) - 0.5 * length) < 1e-12 && local.head<2>().norm() < r - 1e-9) ++on_caps;
  }
  EXPECT_EQ(on_caps, 0);  // a cap is inside its sphere
  const double p = 4.0 * kPi * r * r / (4.0 * kPi * r * r + 2.0 * kPi * r * length);
  EXPECT_NEAR(static_cast<double>(on_spheres) / n, p, binomialTolerance(p, n)) << on_spheres;
}

// LinkSurface::project on the capsule: a point near the side goes to the side; a point just beyond
// a cylinder cap (whose own nearest point, the cap, lies inside the end sphere) goes to the sphere.
TEST(LinkSurface, ProjectOntoTheExposedSurface) {
  const double r = 0.06, length = 0.25;
  const Transform base = tilted({0.05, 0.0, 0.0});
  Transform top = base;
  top.translation = base.act(Eigen::Vector3d(0.0, 0.0, 0.5 * length));
  const std::vector<CollisionShape> shapes = {CollisionShape::cylinder(r, length, base), CollisionShape::sphere(r, top)};
  const LinkSurface surface(shapes, 10, 1);

  const SurfacePoint side = surface.project(base.act(Eigen::Vector3d(r + 0.002, 0.0, 0.05)));
  EXPECT_LT((side.point - base.act(Eigen::Vector3d(r, 0.0, 0.05))).norm(), 1e-12);
  EXPECT_LT((side.outward_normal - base.rotation * Eigen::Vector3d::UnitX()).norm(), 1e-12);

  const SurfacePoint inside_side = surface.project(base.act(Eigen::Vector3d(0.0, r - 0.003, -0.05)));
  EXPECT_LT((inside_side.point - base.act(Eigen::Vector3d(0.0, r, -0.05))).norm(), 1e-12);

  const SurfacePoint over_cap = surface.project(base.act(Eigen::Vector3d(0.0, 0.0, 0.5 * length + 0.01)));
  EXPECT_LT((over_cap.point - base.act(Eigen::Vector3d(0.0, 0.0, 0.5 * length + r))).norm(), 1e-12);
  EXPECT_LT((over_cap.outward_normal - base.rotation * Eigen::Vector3d::UnitZ()).norm(), 1e-12);

  // The uncovered bottom cap is part of the surface.
  const SurfacePoint bottom = surface.project(base.act(Eigen::Vector3d(0.01, 0.0, -0.5 * length - 0.004)));
  EXPECT_LT((bottom.point - base.act(Eigen::Vector3d(0.01, 0.0, -0.5 * length))).norm(), 1e-12);
  EXPECT_LT((bottom.outward_normal + base.rotation * Eigen::Vector3d::UnitZ()).norm(), 1e-12);
}

// Points 1 mm off the LWR's surface samples, in random directions, project onto the union surface
// (on a shape, inside no other) and no farther than the sample they came from; the projection of
// an exact sample is the sample. Near a seam (cylinder meets sphere) a shape's own nearest point
// can be hidden by the other shape; then another shape's point is taken, which may be farther than
// the true nearest exposed point; the test counts such cases and requires them to be rare (measured:
// 0 of 2100 with this seed; ≤ 1 % allowed, as a seam band 1 mm wide covers about that of the area).
TEST(LinkSurface, ProjectLwrPointsNearTheSurface) {
  const Model model = loadUrdf(CFMPC_MODEL_DIR "/lwr4plus.urdf");
  std::mt19937_64 random(29);
  std::normal_distribution<double> normal(0.0, 1.0);
  int farther = 0, total = 0;
  for (int k = 1; k <= model.nv(); ++k) {
    const LinkSurface surface(model.link(k).collision_shapes, 300, static_cast<std::uint64_t>(k));
    const auto& shapes = surface.shapes();
    for (const SurfacePoint& s : surface.samples()) {
      const SurfacePoint same = surface.project(s.point);
      EXPECT_LT((same.point - s.point).norm(), 1e-12) << "link " << k;
      const Eigen::Vector3d offset = 1e-3 * Eigen::Vector3d(normal(random), normal(random), normal(random)).normalized();
      const SurfacePoint p = surface.project(s.point + offset);
      const int own = owner(shapes, p.point);
      EXPECT_NEAR(shapes[static_cast<size_t>(own)].signedDistance(p.point), 0.0, 1e-12) << "link " << k;
      EXPECT_TRUE(exposed(shapes, p.point, own, 1e-9)) << "link " << k << " " << p.point.transpose();
      ++total;
      if ((p.point - (s.point + offset)).norm() > 1e-3 + 1e-12) ++farther;
    }
  }
  std::printf("projection farther than the source sample: %d of %d\n", farther, total);
  EXPECT_LE(farther, total / 100);
}

TEST(LinkSurface, BadInputThrows) {
  const CollisionShape sphere = CollisionShape::sphere(0.05);
  EXPECT_THROW(LinkSurface({sphere}, 0, 1), std::invalid_argument);
  EXPECT_THROW(LinkSurface({sphere}, -3, 1), std::invalid_argument);
  EXPECT_THROW(LinkSurface({sphere, CollisionShape::sphere(0.0)}, 10, 1), std::invalid_argument);
  EXPECT_THROW(LinkSurface({CollisionShape::cylinder(0.0, 0.2)}, 10, 1), std::invalid_argument);
  EXPECT_THROW(LinkSurface({CollisionShape::box(Eigen::Vector3d(0.0, 0.0, 0.3))}, 10, 1), std::invalid_argument);
  EXPECT_THROW(LinkSurface({CollisionShape::sphere(std::numeric_limits<double>::quiet_NaN())}, 10, 1),
               std::invalid_argument);
  try {
    LinkSurface({sphere}, 0, 1);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("samples"), std::string::npos) << e.what();
  }
  // A flat disc (a cylinder of zero length) and a flat box face still have area: accepted.
  EXPECT_NO_THROW(LinkSurface({CollisionShape::cylinder(0.05, 0.0)}, 10, 1));
  EXPECT_NO_THROW(LinkSurface({CollisionShape::box(Eigen::Vector3d(0.1, 0.2, 0.0))}, 10, 1));
}

}  // namespace
}  // namespace cfmpc
