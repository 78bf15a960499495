#pragma once
// The contacts the simulated world really makes on the robot, evaluated from the kinematics at
// every sub-step: what the plant integrates, and what the feedback channel measures.
//
// One contact per link, as MCP-EP reports them (§II-B):
//  - per source (an obstacle or the hand) the link's deepest shape gives the depth δ, the normal n,
//    the point and, from the link's velocity there relative to the source, the rate δ̇;
//  - its force is λ = max(0, k δ + d δ̇) n + friction (contact_material.hpp), and friction sticks:
//    elasto-plastic, a tangential spring-damper k_t, d_t on the stretch s, the tangential sliding
//    (relative velocity v_t) integrated since the contact was made, s⁺ = P (s + v_t Δt), with the
//    force −k_t s − d_t v_t capped at the cone μ λ_n; at the cap the stretch is set to what the spring
//    holds at the edge (sliding). Integrating the velocity, not following the contact point, is what
//    makes a spinning or rolling link feel friction where its contact point stands still. k_t, d_t
//    are the material's k, d, lowered where the step could not integrate them on the contact's
//    smallest effective mass (below);
//  - when several sources press one link, their forces are summed and applied at the deepest
//    source's point. The total force stays continuous when a source arrives or leaves; only the
//    point of application jumps, and only when the deepest source changes. (Summing at separate
//    points would be truer mechanics, but the feedback, like the estimator, has one point per link.)
// A source that is penetrated but separating fast enough that k δ + d δ̇ ≤ 0 does not press: it
// makes no contact.

#include <Eigen/Core>
#include <vector>

#include "cfmpc/dynamics/point_force.hpp"
#include "cfmpc/messages/true_contact.hpp"
#include "cfmpc/model/data.hpp"
#include "cfmpc/model/model.hpp"
#include "cfmpc/sim/environment.hpp"
#include "cfmpc/sim/human_hand.hpp"
#include "cfmpc/sim/penetration.hpp"
#include "cfmpc/span.hpp"

namespace cfmpc {

class TrueContacts {
 public:
  // `sources`: how many obstacles and hands evaluate() will see, for the friction's stretch (more
  // are taken, at the cost of one allocation the first time).
  explicit TrueContacts(const Model& model, int sources = 0);

  // After forwardKinematics(q, v) on `kinematics`, whose mass_matrix_factor must be M's Cholesky
  // factor at a nearby q (the plant's last sub-step): friction's stick stiffness is lowered where
  // the step `sub_step` could not integrate it (see below). Each call integrates the contacts' stretch
  // over the time since the last call: call it once per state, in time order. No allocation (within
  // `sources`).
  void evaluate(const Model& model, const Data& kinematics, const Environment& environment,
                const std::vector<HumanHand>& hands, double time, double sub_step);
  // Forgets every stretch (a reset of the state): the next contacts stick where they are made.
  void clearStickPoints();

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
                  const Eigen::Vector3d& source_velocity, int source, int slot, double elapsed, double sub_step,
                  TrueContact& contact);

  int n_;                                 // links 1..n
  std::vector<TrueContact> active_;       // ≤ n, the links in contact
  std::vector<int> by_link_;              // n+1, index into active_ or −1
  std::vector<PointForce> point_forces_;  // ≤ n, active_ as the dynamics take it
  int sources_ = 0;                       // slots per link in stretch_
  std::vector<Eigen::Vector3d> stretch_;  // (n+1) x sources_, s of each link and source [m], world
  std::vector<char> stuck_;               // (n+1) x sources_: 1 while that link and source touch
  double last_time_ = 0.0;                // [s] of the last evaluation
  std::vector<char> touched_;             // (n+1) x sources_, scratch: pressed in this evaluation
  Eigen::MatrixXd jacobian_;              // 3 x nv, scratch: J of a contact point
  Eigen::MatrixXd solved_;                // nv x 3, scratch: L⁻¹ Jᵀ
};

}  // namespace cfmpc
