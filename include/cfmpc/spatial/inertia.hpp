#pragma once
// Rigid-body inertia: mass, centre of mass and rotational inertia about the centre of mass,
// all expressed in one frame.

#include <Eigen/Core>

#include "cfmpc/spatial/cross.hpp"
#include "cfmpc/spatial/transform.hpp"

namespace cfmpc {

struct Inertia {
  double mass = 0.0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotational_inertia = Eigen::Matrix3d::Zero();  // about com

  static Inertia Zero() { return Inertia{}; }

  // The same body seen from the parent frame of `placement` (placement maps this frame into it).
  Inertia transformed(const Transform& placement) const {
    return Inertia{mass, placement.act(com),
                   placement.rotation * rotational_inertia * placement.rotation.transpose()};
  }

  // Two bodies welded together (parallel-axis theorem), both expressed in the same frame.
  Inertia operator+(const Inertia& other) const {
    const double m = mass + other.mass;
    if (m <= 0.0) return Inertia{0.0, Eigen::Vector3d::Zero(), rotational_inertia + other.rotational_inertia};
    const Eigen::Vector3d c = (mass * com + other.mass * other.com) / m;
    const Eigen::Vector3d d1 = com - c, d2 = other.com - c;
    const Eigen::Matrix3d I = rotational_inertia + other.rotational_inertia -
                              mass * skew(d1) * skew(d1) - other.mass * skew(d2) * skew(d2);
    return Inertia{m, c, I};
  }

  // 6×6 spatial inertia about the frame origin, (linear; angular) ordering:
  // [[m 1, −m [c]×], [m [c]×, I_c − m [c]×[c]×]].
  // (With [c]×[c]× = c cᵀ − (cᵀc) 1.)
  Matrix6d matrix() const {
    Matrix6d out;
    const Eigen::Vector3d h = mass * com;
    const Eigen::Matrix3d H = skew(h);
    out.topLeftCorner<3, 3>() = mass * Eigen::Matrix3d::Identity();
    out.topRightCorner<3, 3>() = -H;
    out.bottomLeftCorner<3, 3>() = H;
    out.bottomRightCorner<3, 3>() = rotational_inertia - h * com.transpose();
    out.bottomRightCorner<3, 3>().diagonal().array() += h.dot(com);
    return out;
  }
};

// A spatial inertia about the world origin in the form that adds: mass m, first moment h = m c and
// rotational inertia about the origin I_O = I_c − m [c]×[c]× (the blocks of Inertia::matrix()). The
// composite inertia of a subtree is the plain sum of its bodies' three parts, and applying it to a
// motion (v; ω) costs a few cross products instead of a 6 × 6 product.
struct OriginInertia {
  double mass = 0.0;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();           // h = m c
  Eigen::Matrix3d rotational = Eigen::Matrix3d::Zero();       // I_O

  // I_O = I_c − h cᵀ + (h·c) 1, entry by entry in scalars (Eigen's outer-product temporary, written as
  // scalars and read back as pairs, stalled store forwarding), each entry as Eigen bracketed it:
  // I_c,ij − h_i c_j, then + (h₀c₀ + h₁c₁) + h₂c₂ on the diagonal (tests/spatial/test_inertia.cpp keeps
  // the Eigen form and compares bit for bit).
  static OriginInertia of(const Inertia& I) {
    OriginInertia out;
    out.mass = I.mass;
    const double c[3] = {I.com(0), I.com(1), I.com(2)};
    const double h[3] = {I.mass * c[0], I.mass * c[1], I.mass * c[2]};
    const double h_dot_c = (h[0] * c[0] + h[1] * c[1]) + h[2] * c[2];
    for (int j = 0; j < 3; ++j) {
      out.moment(j) = h[j];
      for (int i = 0; i < 3; ++i) out.rotational(i, j) = I.rotational_inertia(i, j) - h[i] * c[j];
      out.rotational(j, j) += h_dot_c;
    }
    return out;
  }
  OriginInertia& operator+=(const OriginInertia& other) {
    mass += other.mass;
    moment += other.moment;
    rotational += other.rotational;
    return *this;
  }
  // (m v − h × ω; h × v + I_O ω)
  Vector6d operator*(const Vector6d& motion) const {
    Vector6d out;
    const Eigen::Vector3d v = motion.head<3>(), w = motion.tail<3>();
    out.head<3>() = mass * v - moment.cross(w);
    out.tail<3>() = moment.cross(v) + rotational * w;
    return out;
  }
};

// Why an inertia is not physical, or nullptr: mass ≥ 0, and for a body with mass its rotational
// inertia must be symmetric positive definite with principal moments obeying the triangle
// inequality (I_a + I_b ≥ I_c), which any real mass distribution does.
const char* inertiaDefect(const Inertia& inertia);

}  // namespace cfmpc
