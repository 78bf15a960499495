// See cfmpc/sim/convex_penetration.hpp.

#include "cfmpc/sim/convex_penetration.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace cfmpc {

namespace {

struct MinkowskiVertex {
  Eigen::Vector3d w;     // s_A(u) − s_B(−u), a point of A − B
  Eigen::Vector3d on_a;  // s_A(u)
};

MinkowskiVertex minkowskiSupport(const CollisionShape& a, const CollisionShape& b, const Eigen::Vector3d& u) {
  MinkowskiVertex v;
  v.on_a = a.support(u);
  v.w = v.on_a - b.support(-u);
  return v;
}

// (x × y) × x, the component of y normal to x scaled by |x|²; any normal if y ∥ x.
Eigen::Vector3d towardsOriginNormalTo(const Eigen::Vector3d& x, const Eigen::Vector3d& y) {
  Eigen::Vector3d d = x.cross(y).cross(x);
  if (d.squaredNorm() > 1e-30 * x.squaredNorm() * x.squaredNorm() * (1.0 + y.squaredNorm())) return d;
  Eigen::Index least;
  x.cwiseAbs().minCoeff(&least);
  return x.cross(Eigen::Vector3d::Unit(least));
}

// One GJK simplex update; the newest vertex is last. Returns true once a tetrahedron encloses the
// origin; otherwise keeps the feature nearest the origin and sets the next search direction.
bool updateSimplex(std::array<MinkowskiVertex, 4>& s, int& n, Eigen::Vector3d& direction) {
  const auto line = [&](const MinkowskiVertex& older, const MinkowskiVertex& newest) {
    const Eigen::Vector3d ab = older.w - newest.w, ao = -newest.w;
    if (ab.dot(ao) > 0.0) {
      s[0] = older;
      s[1] = newest;
      n = 2;
      direction = towardsOriginNormalTo(ab, ao);
    } else {
      s[0] = newest;
      n = 1;
      direction = ao;
    }
  };
  const auto triangle = [&](const MinkowskiVertex& c, const MinkowskiVertex& b, const MinkowskiVertex& a) {
    const Eigen::Vector3d ab = b.w - a.w, ac = c.w - a.w, ao = -a.w;
    const Eigen::Vector3d abc = ab.cross(ac);
    if (abc.cross(ac).dot(ao) > 0.0) {
      if (ac.dot(ao) > 0.0) {
        s[0] = c;
        s[1] = a;
        n = 2;
        direction = towardsOriginNormalTo(ac, ao);
      } else {
        line(b, a);
      }
    } else if (ab.cross(abc).dot(ao) > 0.0) {
      line(b, a);
    } else if (abc.dot(ao) >= 0.0) {
      s[0] = c;
      s[1] = b;
      s[2] = a;
      n = 3;
      direction = abc;
    } else {
      s[0] = b;
      s[1] = c;
      s[2] = a;
      n = 3;
      direction = -abc;
    }
  };
  if (n == 2) {
    const MinkowskiVertex b = s[0], a = s[1];
    line(b, a);
    return false;
  }
  if (n == 3) {
    const MinkowskiVertex c = s[0], b = s[1], a = s[2];
    triangle(c, b, a);
    return false;
  }
  const MinkowskiVertex d = s[0], c = s[1], b = s[2], a = s[3];
  const Eigen::Vector3d ao = -a.w;
  // Faces through the newest vertex, each normal turned away from the opposite vertex; the face
  // opposite `a` cannot see the origin (the origin lay on a's side of it when a was added).
  const auto outside = [&](const MinkowskiVertex& p, const MinkowskiVertex& q, const MinkowskiVertex& opposite) {
    Eigen::Vector3d normal = (p.w - a.w).cross(q.w - a.w);
    if (normal.dot(opposite.w - a.w) > 0.0) normal = -normal;
    return normal.dot(ao) > 0.0;
  };
  if (outside(b, c, d)) {
    triangle(c, b, a);
    return false;
  }
  if (outside(c, d, b)) {
    triangle(d, c, a);
    return false;
  }
  if (outside(d, b, c)) {
    triangle(b, d, a);
    return false;
  }
  return true;
}

// GJK as an intersection test: true with an enclosing tetrahedron, false if the bodies are apart
// (or only touch).
bool gjkEnclosingTetrahedron(const CollisionShape& a, const CollisionShape& b, std::array<MinkowskiVertex, 4>& s) {
  Eigen::Vector3d direction = a.placement.translation - b.placement.translation;
  if (direction.squaredNorm() < 1e-24) direction = Eigen::Vector3d::UnitX();
  s[0] = minkowskiSupport(a, b, direction);
  int n = 1;
  direction = -s[0].w;
  for (int iteration = 0; iteration < 64; ++iteration) {
    if (direction.squaredNorm() < 1e-30) return false;  // the origin on a simplex feature: touching
    const MinkowskiVertex p = minkowskiSupport(a, b, direction);
    if (p.w.dot(direction) <= 0.0) return false;
    s[static_cast<size_t>(n++)] = p;
    if (updateSimplex(s, n, direction)) return true;
  }
  return false;
}

}  // namespace

// True if A and B overlap, with the depth, the direction that separates A and A's deepest point.
bool convexPenetration(const CollisionShape& a, const CollisionShape& b, ConvexPenetration& out) {
  std::array<MinkowskiVertex, 4> tetrahedron;
  if (!gjkEnclosingTetrahedron(a, b, tetrahedron)) return false;

  constexpr int kMaxVertices = 136, kMaxFaces = 512, kMaxEdges = 512, kMaxIterations = 128;
  constexpr double kTolerance = 1e-9;  // [m] on ∂D: the depth is exact to this
  struct Face {
    int a, b, c;
    Eigen::Vector3d normal;  // unit, outward
    double distance;         // from the origin to the face's plane
  };
  std::array<MinkowskiVertex, kMaxVertices> vertices;
  std::array<Face, kMaxFaces> faces;
  std::array<std::array<int, 2>, kMaxEdges> edges;
  int vertex_count = 4, face_count = 0;
  for (int i = 0; i < 4; ++i) vertices[static_cast<size_t>(i)] = tetrahedron[static_cast<size_t>(i)];

  const auto addFace = [&](int ia, int ib, int ic) {
    const Eigen::Vector3d& pa = vertices[static_cast<size_t>(ia)].w;
    Eigen::Vector3d normal = (vertices[static_cast<size_t>(ib)].w - pa).cross(vertices[static_cast<size_t>(ic)].w - pa);
    const double area2 = normal.norm();
    if (area2 < 1e-18 || face_count == kMaxFaces) return false;
    normal /= area2;
    faces[static_cast<size_t>(face_count++)] = Face{ia, ib, ic, normal, normal.dot(pa)};
    return true;
  };
  // The tetrahedron's faces, wound so their normals point away from the opposite vertex.
  const int tetra_faces[4][4] = {{0, 1, 2, 3}, {0, 3, 1, 2}, {0, 2, 3, 1}, {1, 3, 2, 0}};
  for (const auto& f : tetra_faces) {
    const Eigen::Vector3d& pa = vertices[static_cast<size_t>(f[0])].w;
    const Eigen::Vector3d normal = (vertices[static_cast<size_t>(f[1])].w - pa).cross(vertices[static_cast<size_t>(f[2])].w - pa);
    const bool flip = normal.dot(vertices[static_cast<size_t>(f[3])].w - pa) > 0.0;
    if (!addFace(f[0], flip ? f[2] : f[1], flip ? f[1] : f[2])) return false;  // flat tetrahedron: grazing
  }

  int nearest = 0;
  for (int iteration = 0; iteration < kMaxIterations; ++iteration) {
    nearest = 0;
    for (int i = 1; i < face_count; ++i)
      if (faces[static_cast<size_t>(i)].distance < faces[static_cast<size_t>(nearest)].distance) nearest = i;
    const Face face = faces[static_cast<size_t>(nearest)];
    const MinkowskiVertex p = minkowskiSupport(a, b, face.normal);
    if (p.w.dot(face.normal) - face.distance < kTolerance || vertex_count == kMaxVertices) break;
    bool known = false;  // a support point already in the polytope: nothing left to grow
    for (int i = 0; i < vertex_count && !known; ++i) known = (vertices[static_cast<size_t>(i)].w - p.w).squaredNorm() < 1e-24;
    if (known) break;
    const int ip = vertex_count++;
    vertices[static_cast<size_t>(ip)] = p;
    // Remove every face that sees p; the edges they do not share form the horizon.
    int edge_count = 0;
    bool overflow = false;
    const auto toggleEdge = [&](int i, int j) {
      for (int e = 0; e < edge_count; ++e)
        if (edges[static_cast<size_t>(e)][0] == j && edges[static_cast<size_t>(e)][1] == i) {
          edges[static_cast<size_t>(e)] = edges[static_cast<size_t>(--edge_count)];
          return;
        }
      if (edge_count == kMaxEdges) {
        overflow = true;
        return;
      }
      edges[static_cast<size_t>(edge_count++)] = {i, j};
    };
    for (int i = 0; i < face_count;) {
      const Face& f = faces[static_cast<size_t>(i)];
      if (f.normal.dot(p.w - vertices[static_cast<size_t>(f.a)].w) > 1e-14) {
        toggleEdge(f.a, f.b);
        toggleEdge(f.b, f.c);
        toggleEdge(f.c, f.a);
        faces[static_cast<size_t>(i)] = faces[static_cast<size_t>(--face_count)];
      } else {
        ++i;
      }
    }
    bool complete = !overflow;
    for (int e = 0; e < edge_count && complete; ++e)
      complete = addFace(edges[static_cast<size_t>(e)][0], edges[static_cast<size_t>(e)][1], ip);
    if (!complete || face_count == 0) {
      // Out of room or a sliver face: keep the last closed polytope's answer.
      if (face_count == 0) return false;
      break;
    }
  }
  nearest = 0;
  for (int i = 1; i < face_count; ++i)
    if (faces[static_cast<size_t>(i)].distance < faces[static_cast<size_t>(nearest)].distance) nearest = i;
  const Face& face = faces[static_cast<size_t>(nearest)];
  if (face.distance <= 0.0) return false;

  // Barycentric coordinates of the origin's projection on the nearest face give A's witness.
  const MinkowskiVertex& va = vertices[static_cast<size_t>(face.a)];
  const MinkowskiVertex& vb = vertices[static_cast<size_t>(face.b)];
  const MinkowskiVertex& vc = vertices[static_cast<size_t>(face.c)];
  const Eigen::Vector3d e0 = vb.w - va.w, e1 = vc.w - va.w, e2 = face.distance * face.normal - va.w;
  const double d00 = e0.dot(e0), d01 = e0.dot(e1), d11 = e1.dot(e1), d20 = e2.dot(e0), d21 = e2.dot(e1);
  const double denominator = d00 * d11 - d01 * d01;
  double beta = 0.0, gamma = 0.0;
  if (denominator > 0.0) {
    beta = std::clamp((d11 * d20 - d01 * d21) / denominator, 0.0, 1.0);
    gamma = std::clamp((d00 * d21 - d01 * d20) / denominator, 0.0, 1.0 - beta);
  }
  out.depth = face.distance;
  out.push = -face.normal;
  out.point_on_a = (1.0 - beta - gamma) * va.on_a + beta * vb.on_a + gamma * vc.on_a;
  return true;
}

}  // namespace cfmpc
