#pragma once
// Spatial vector algebra in world coordinates (Featherstone, "Rigid Body Dynamics Algorithms",
// ch. 2). A motion m = (linear; angular) and a force f = (linear; moment) are both taken at the
// world origin, so a velocity, an acceleration or a force of any body is added to another without
// a change of frame: that is what makes the chain algorithms here short.

#include <Eigen/Core>

namespace cfmpc {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

inline Eigen::Matrix3d skew(const Eigen::Vector3d& w) {
  Eigen::Matrix3d S;
  S << 0.0, -w.z(), w.y(), w.z(), 0.0, -w.x(), -w.y(), w.x(), 0.0;
  return S;
}

// m1 × m2 (motion cross motion): (w1 × v2 + v1 × w2; w1 × w2).
inline Vector6d motionCross(const Vector6d& m1, const Vector6d& m2) {
  Vector6d out;
  const Eigen::Vector3d v1 = m1.head<3>(), w1 = m1.tail<3>();
  const Eigen::Vector3d v2 = m2.head<3>(), w2 = m2.tail<3>();
  out.head<3>() = w1.cross(v2) + v1.cross(w2);
  out.tail<3>() = w1.cross(w2);
  return out;
}

// m ×* f (motion cross force): (w × f; w × n + v × f).
inline Vector6d forceCross(const Vector6d& m, const Vector6d& f) {
  Vector6d out;
  const Eigen::Vector3d v = m.head<3>(), w = m.tail<3>();
  const Eigen::Vector3d lin = f.head<3>(), ang = f.tail<3>();
  out.head<3>() = w.cross(lin);
  out.tail<3>() = w.cross(ang) + v.cross(lin);
  return out;
}

// a·b for a 6-vector and six scalars, bracketed as Eigen 3.4's Vector6d::dot sums it (three packets of two
// lanes, the first added to the sum of the other two, then the lanes): for callers whose b is just computed,
// which Eigen's dot would first store and reload (tests/spatial/test_inertia.cpp compares the two).
inline double dotAsEigen(const Vector6d& a, const double* b) {
  return (a(0) * b[0] + (a(2) * b[2] + a(4) * b[4])) + (a(1) * b[1] + (a(3) * b[3] + a(5) * b[5]));
}

// Linear velocity, at a world point, of the motion m: v + w × point.
inline Eigen::Vector3d pointVelocityOf(const Vector6d& m, const Eigen::Vector3d& point) {
  return m.head<3>() + m.tail<3>().cross(point);
}

}  // namespace cfmpc
