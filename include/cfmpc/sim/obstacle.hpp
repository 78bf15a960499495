#pragma once
// A static obstacle of the simulated world, with its true contact material: a plane (the half-space
// behind it is solid) or a solid collision shape (a box, a sphere) placed in the world — the same
// CollisionShape the links carry, with the world as its parent. World frame throughout.

#include <Eigen/Core>
#include <string>

#include "cfmpc/model/collision_shape.hpp"
#include "cfmpc/sim/contact_material.hpp"

namespace cfmpc {

// The solid side of a plane: everything behind `point` along −normal.
struct HalfSpace {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();    // on the plane [m]
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // unit, from the solid into free space
};

struct Obstacle {
  enum class Kind { Plane, Solid };

  std::string name;
  Kind kind = Kind::Plane;
  HalfSpace half_space;  // Kind::Plane
  CollisionShape solid;  // Kind::Solid; its placement is its pose in the world
  ContactMaterial material;

  // Each throws std::invalid_argument naming the obstacle and the bad value.
  static Obstacle plane(const std::string& name, const Eigen::Vector3d& point, const Eigen::Vector3d& normal,
                        const ContactMaterial& material);
  static Obstacle box(const std::string& name, const Eigen::Vector3d& center, const Eigen::Matrix3d& rotation,
                      const Eigen::Vector3d& half_extents, const ContactMaterial& material);
  static Obstacle sphere(const std::string& name, const Eigen::Vector3d& center, double radius,
                         const ContactMaterial& material);
};

}  // namespace cfmpc
