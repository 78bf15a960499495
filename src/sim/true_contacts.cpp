// See cfmpc/sim/true_contacts.hpp.

#include "cfmpc/sim/true_contacts.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>

#include "cfmpc/dynamics/kinematics.hpp"

namespace cfmpc {

TrueContacts::TrueContacts(const Model& model, int sources)
    : n_(model.numLinks() - 1),
      by_link_(static_cast<size_t>(model.numLinks()), -1),
      sources_(std::max(0, sources)),
      stretch_(static_cast<size_t>(model.numLinks()) * static_cast<size_t>(sources_), Eigen::Vector3d::Zero()),
      stuck_(stretch_.size(), 0),
      touched_(stretch_.size(), 0),
      jacobian_(3, model.nv()),
      solved_(model.nv(), 3) {
  active_.reserve(static_cast<size_t>(n_));
  point_forces_.reserve(static_cast<size_t>(n_));
}

void TrueContacts::clearStickPoints() {
  std::fill(stuck_.begin(), stuck_.end(), 0);
  last_time_ = -std::numeric_limits<double>::infinity();
}

void TrueContacts::accumulate(const Data& kinematics, int link, const Penetration& penetration,
                              const ContactMaterial& material, const Eigen::Vector3d& source_velocity, int source,
                              int slot, double elapsed, double sub_step, TrueContact& contact) {
  const Eigen::Vector3d relative_velocity =
      pointVelocityOf(kinematics.link_velocity[static_cast<size_t>(link)], penetration.point) - source_velocity;
  const Eigen::Vector3d& n = penetration.normal;
  const double depth_rate = -n.dot(relative_velocity);
  const double normal_force = normalContactForce(material, penetration.depth, depth_rate);
  if (normal_force <= 0.0) return;
  Eigen::Vector3d force = normal_force * n;
  if (material.friction_coefficient > 0.0) {
    // The stick spring-damper on the contact's smallest effective mass m is stable in the explicit
    // step for ωh < 2 (step_stability.hpp); k_t and d_t are lowered to keep ωh ≤ 0.5 and h d_t / m ≤ 0.5.
    // With M = L Lᵀ, J M⁻¹ Jᵀ = YᵀY for Y = L⁻¹ Jᵀ, whose trace bounds 1/m.
    const Eigen::Vector3d point_in_link = kinematics.link_placement[static_cast<size_t>(link)].inverse().act(penetration.point);
    pointJacobian(kinematics, link, point_in_link, jacobian_);
    solved_ = jacobian_.transpose();
    kinematics.mass_matrix_factor.triangularView<Eigen::Lower>().solveInPlace(solved_);
    const double smallest_mass = 1.0 / solved_.squaredNorm();
    const double stiffness = std::min(material.stiffness, smallest_mass * 0.25 / (sub_step * sub_step));
    const double damping = std::min(material.damping, 0.5 * smallest_mass / sub_step);
    const size_t s = static_cast<size_t>(slot);
    touched_[s] = 1;
    const Eigen::Vector3d tangential_velocity = relative_velocity - n.dot(relative_velocity) * n;
    Eigen::Vector3d& stretch = stretch_[s];
    if (stuck_[s]) {
      stretch += elapsed * tangential_velocity;
      stretch -= n.dot(stretch) * n;
    } else {
      stretch.setZero();  // made now: stuck where it is
      stuck_[s] = 1;
    }
    Eigen::Vector3d friction = -stiffness * stretch - damping * tangential_velocity;
    const double limit = material.friction_coefficient * normal_force, magnitude = friction.norm();
    if (magnitude > limit) {
      friction *= limit / magnitude;
      stretch = -friction / stiffness;  // sliding: the spring alone holds the cone's edge
    }
    force += friction;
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
  const int sources = static_cast<int>(obstacles.size() + hands.size());
  if (sources > sources_) {  // not sized for these (only a caller that named no sources)
    sources_ = sources;
    stretch_.assign(static_cast<size_t>(n_ + 1) * static_cast<size_t>(sources_), Eigen::Vector3d::Zero());
    stuck_.assign(stretch_.size(), 0);
    touched_.assign(stretch_.size(), 0);
  }
  std::fill(touched_.begin(), touched_.end(), 0);
  // Time that went back (a restart without clearStickPoints) integrates nothing.
  const double elapsed = std::isfinite(last_time_) ? std::max(0.0, time - last_time_) : 0.0;
  last_time_ = time;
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
        accumulate(kinematics, k, p, obstacle.material, Eigen::Vector3d::Zero(), static_cast<int>(j),
                   k * sources_ + static_cast<int>(j), elapsed, sub_step, contact);
    }
    for (size_t h = 0; h < hands.size(); ++h) {
      const HumanHand& hand = hands[h];
      if (hand.link() != k || !hand.placed()) continue;
      const Eigen::Vector3d center = hand.position(time);
      Penetration p;
      if (deepest([&](const CollisionShape& s, const Transform& w, Penetration& out) { return spherePenetration(center, hand.radius(), s, w, out); }, p))
        accumulate(kinematics, k, p, hand.material(), hand.velocity(time), -1 - static_cast<int>(h),
                   k * sources_ + static_cast<int>(obstacles.size() + h), elapsed, sub_step, contact);
    }
    if (contact.pressing_sources == 0) continue;
    contact.point_in_link = link_placement.inverse().act(contact.point);
    by_link_[static_cast<size_t>(k)] = static_cast<int>(active_.size());
    active_.push_back(contact);
    point_forces_.push_back(PointForce{k, contact.point_in_link, contact.force});
  }
  // A contact that has ended forgets where it stuck.
  for (size_t s = 0; s < stuck_.size(); ++s) stuck_[s] = stuck_[s] && touched_[s];
}

}  // namespace cfmpc
