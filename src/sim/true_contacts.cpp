// See cfmpc/sim/true_contacts.hpp.

#include "cfmpc/sim/true_contacts.hpp"

#include <Eigen/Cholesky>
#include <algorithm>

#include "cfmpc/dynamics/kinematics.hpp"

namespace cfmpc {

TrueContacts::TrueContacts(const Model& model)
    : n_(model.numLinks() - 1),
      by_link_(static_cast<size_t>(model.numLinks()), -1),
      jacobian_(3, model.nv()),
      solved_(model.nv(), 3) {
  active_.reserve(static_cast<size_t>(n_));
  point_forces_.reserve(static_cast<size_t>(n_));
}

void TrueContacts::accumulate(const Data& kinematics, int link, const Penetration& penetration,
                                     const ContactMaterial& material, const Eigen::Vector3d& source_velocity, int source,
                                     double sub_step, TrueContact& contact) {
  const Eigen::Vector3d relative_velocity =
      pointVelocityOf(kinematics.link_velocity[static_cast<size_t>(link)], penetration.point) - source_velocity;
  const Eigen::Vector3d& n = penetration.normal;
  const double depth_rate = -n.dot(relative_velocity);
  const double normal_force = normalContactForce(material, penetration.depth, depth_rate);
  if (normal_force <= 0.0) return;
  Eigen::Vector3d force = normal_force * n;
  if (material.friction_coefficient > 0.0) {
    // Friction at rest is a drag of slope c = μ λ_n / v_s; an explicit step is stable for it only
    // while h c / m < 2 (step_stability.hpp), m the contact's smallest effective mass. With
    // M = L Lᵀ, J M⁻¹ Jᵀ = YᵀY for Y = L⁻¹ Jᵀ, whose trace bounds 1/m: v_s is raised so h c / m ≤ 0.5.
    const Eigen::Vector3d point_in_link = kinematics.link_placement[static_cast<size_t>(link)].inverse().act(penetration.point);
    pointJacobian(kinematics, link, point_in_link, jacobian_);
    solved_ = jacobian_.transpose();
    kinematics.mass_matrix_factor.triangularView<Eigen::Lower>().solveInPlace(solved_);
    const double inverse_mass = solved_.squaredNorm();
    const double regularization = std::max(material.friction_regularization_velocity,
                                           2.0 * material.friction_coefficient * normal_force * sub_step * inverse_mass);
    const Eigen::Vector3d tangential = relative_velocity - n.dot(relative_velocity) * n;
    force += frictionContactForce(material, normal_force, tangential, regularization);
  }
  contact.force += force;
  ++contact.pressing_sources;
  if (penetration.depth > contact.depth) {
    contact.point = penetration.point;
    contact.normal = n;
    contact.depth = penetration.depth;
    contact.depth_rate = depth_rate;
    contact.source = source;
  }
}

void TrueContacts::evaluate(const Model& model, const Data& kinematics, const Environment& environment,
                                   const std::vector<HumanHand>& hands, double time, double sub_step) {
  active_.clear();
  point_forces_.clear();
  const auto& obstacles = environment.obstacles();
  for (int k = 1; k <= n_; ++k) {
    by_link_[static_cast<size_t>(k)] = -1;
    const auto& shapes = model.link(k).collision_shapes;
    if (shapes.empty()) continue;
    const Transform& link_placement = kinematics.link_placement[static_cast<size_t>(k)];
    TrueContact contact;
    contact.link = k;
    // The deepest of the link's shapes in a source, by the source's own penetration test.
    const auto deepest = [&](auto&& penetrate, Penetration& best) {
      bool found = false;
      for (const CollisionShape& shape : shapes) {
        Penetration p;
        if (penetrate(shape, link_placement * shape.placement, p) && (!found || p.depth > best.depth)) {
          best = p;
          found = true;
        }
      }
      return found;
    };
    for (size_t j = 0; j < obstacles.size(); ++j) {
      Penetration p;
      const Obstacle& obstacle = obstacles[j];
      if (deepest([&](const CollisionShape& s, const Transform& w, Penetration& out) { return obstaclePenetration(obstacle, s, w, out); }, p))
        accumulate(kinematics, k, p, obstacle.material, Eigen::Vector3d::Zero(), static_cast<int>(j), sub_step, contact);
    }
    for (size_t h = 0; h < hands.size(); ++h) {
      const HumanHand& hand = hands[h];
      if (hand.link() != k || !hand.placed()) continue;
      const Eigen::Vector3d center = hand.position(time);
      Penetration p;
      if (deepest([&](const CollisionShape& s, const Transform& w, Penetration& out) { return spherePenetration(center, hand.radius(), s, w, out); }, p))
        accumulate(kinematics, k, p, hand.material(), hand.velocity(time), -1 - static_cast<int>(h), sub_step, contact);
    }
    if (contact.pressing_sources == 0) continue;
    contact.point_in_link = link_placement.inverse().act(contact.point);
    by_link_[static_cast<size_t>(k)] = static_cast<int>(active_.size());
    active_.push_back(contact);
    point_forces_.push_back(PointForce{k, contact.point_in_link, contact.force});
  }
}

}  // namespace cfmpc
