#pragma once
// The contacts the simulated world really makes on the robot, evaluated from the kinematics at
// every sub-step: what the plant integrates, and what the feedback channel measures.
//
// One contact per link, as MCP-EP reports them (§II-B):
//  - per source (an obstacle or the hand) the link's deepest shape gives the depth δ, the normal n,
//    the point and, from the link's velocity there relative to the source, the rate δ̇;
//  - its force is λ = max(0, k δ + d δ̇) n + friction (contact_material.hpp);
//  - when several sources press one link, their forces are summed and applied at the deepest
//    source's point. The total force stays continuous when a source arrives or leaves; only the
//    point of application jumps, and only when the deepest source changes. (Summing at separate
//    points would be truer mechanics, but the feedback, like the estimator, has one point per link.)
// A source that is penetrated but separating fast enough that k δ + d δ̇ ≤ 0 does not press: it
// makes no contact.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <vector>

#include "cfmpc/dynamics/kinematics.hpp"
#include "cfmpc/dynamics/point_force.hpp"
#include "cfmpc/model/data.hpp"
#include "cfmpc/model/model.hpp"
#include "cfmpc/sim/environment.hpp"
#include "cfmpc/sim/human_hand.hpp"
#include "cfmpc/sim/penetration.hpp"
#include "cfmpc/span.hpp"

namespace cfmpc {

struct TrueContact {
  int link = 0;                                             // 1..n
  Eigen::Vector3d point = Eigen::Vector3d::Zero();          // world, on the link's surface [m]
  Eigen::Vector3d point_in_link = Eigen::Vector3d::Zero();  // the same point, link frame [m]
  Eigen::Vector3d force = Eigen::Vector3d::Zero();          // λ on the robot, world [N]
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();        // unit, the deepest source's outward normal
  double depth = 0.0;                                       // δ of the deepest source [m]
  double depth_rate = 0.0;                                  // δ̇ of the deepest source [m/s]
  int source = 0;            // deepest source: obstacle index ≥ 0, or −1 − h for hand h
  int pressing_sources = 0;  // how many sources press the link
};

class TrueContacts {
 public:
  explicit TrueContacts(const Model& model)
      : n_(model.nq()),
        by_link_(static_cast<size_t>(model.nq() + 1), -1),
        jacobian_(3, model.nv()),
        solved_(model.nv(), 3) {
    active_.reserve(static_cast<size_t>(n_));
    point_forces_.reserve(static_cast<size_t>(n_));
  }

  // After forwardKinematics(q, v) on `kinematics`, whose mass_matrix_factor must be M's Cholesky
  // factor at a nearby q (the plant's last sub-step): friction's regularization is raised where the
  // step `sub_step` could not integrate it (see below). No allocation.
  void evaluate(const Model& model, const Data& kinematics, const Environment& environment,
                const std::vector<HumanHand>& hands, double time, double sub_step);

  Span<TrueContact> active() const { return Span<TrueContact>(active_.data(), active_.size()); }
  PointForces pointForces() const { return PointForces(point_forces_.data(), point_forces_.size()); }
  // The contact on `link`, or nullptr.
  const TrueContact* ofLink(int link) const {
    if (link < 1 || link > n_) return nullptr;
    const int i = by_link_[static_cast<size_t>(link)];
    return i < 0 ? nullptr : &active_[static_cast<size_t>(i)];
  }

 private:
  void accumulate(const Data& kinematics, int link, const Penetration& penetration, const ContactMaterial& material,
                  const Eigen::Vector3d& source_velocity, int source, double sub_step, TrueContact& contact);

  int n_;
  std::vector<TrueContact> active_;    // ≤ n, the links in contact
  std::vector<int> by_link_;           // n+1, index into active_ or −1
  std::vector<PointForce> point_forces_;  // ≤ n, active_ as the dynamics take it
  Eigen::MatrixXd jacobian_;           // 3 x n, scratch: J of a contact point
  Eigen::MatrixXd solved_;             // n x 3, scratch: L⁻¹ Jᵀ
};

inline void TrueContacts::accumulate(const Data& kinematics, int link, const Penetration& penetration,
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

inline void TrueContacts::evaluate(const Model& model, const Data& kinematics, const Environment& environment,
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
