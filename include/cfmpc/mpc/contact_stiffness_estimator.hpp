#pragma once
// The stiffness of one contact, estimated online from its feedback (the paper's §V names the online
// determination of k_env as future work). The paper's spring has one fixed k_env (3500 N/m, §IV-A.2),
// and the force loop it closes depends on it: each update the MPC plans to move r_c by about
// (|λ̃| − λ*)/k_env, and on a rigid object, where the torque sets the force directly, that motion
// turns into a force change of about m_eff (|λ̃| − λ*) / (k_env Δt²), m_eff the mass the contact
// normal sees; at m_eff ≈ 2 kg and Δt = 25 ms that gain is ≈ 1 per update, and with the feedback's
// latency the loop rings and bounces (docs/notes/rigid-contacts.md). A stiffer k lowers the gain but
// the Euler node must still carry it: ω = √(k/m_eff) with ωΔt bounded.
//
// The estimate: along the contact's first normal n₀, the depth coordinate d = n₀ᵀ r_a(q̃) of a point
// r_a fixed on the link where the contact was first felt (by forward kinematics of the measured q,
// not the estimator's noisy r̃) against the normal force f = n₀ᵀ λ̃; a spring f = k (s − d) gives
// compliance c = 1/k = −cov(d, f)/var(f). Regressing d on f, not f on d, keeps a rigid contact
// identifiable: there f varies and d does not, and c → 0. With the sums of the episode (from the first
// feedback on, no forgetting: an impact's force swing stays the evidence) and a prior c₀ = 1/k_env
// worth a force variation ε:
//     c = (ε² c₀ − Σ δd δf) / (ε² + Σ δf²),     k = 1/c clamped to [k_env, k_max].
// Force noise biases c towards 0 (stiff), the safe side for the loop gain. An environment that pushes
// (force rising while the point retreats) gives c < 0 and falls back to k_env. Sized once; no
// allocation.

#include <Eigen/Core>
#include <algorithm>
#include <limits>

namespace cfmpc {

class ContactStiffnessEstimator {
 public:
  // Starts an episode at a point fixed on the link [m, link frame] along the unit normal n₀ (world).
  void restart(const Eigen::Vector3d& point_in_link, const Eigen::Vector3d& normal);

  const Eigen::Vector3d& anchor() const { return anchor_; }   // r_a, link frame
  const Eigen::Vector3d& normal() const { return normal_; }   // n₀, world
  long samples() const { return count_; }

  // One feedback sample: the anchor's world position by forward kinematics and the fed-back force.
  void add(const Eigen::Vector3d& anchor_world, const Eigen::Vector3d& force);

  // c [m/N] from the samples and the prior c₀ = 1/k₀ worth a force variation ε [N].
  double compliance(double prior_stiffness, double prior_force) const;
  // k = 1/c within [lowest, highest] [N/m]: the highest for 0 < c ≤ 1/highest (a rigid contact), the
  // lowest for c ≤ 0 — a force that grows as the point retreats is an environment that moves (a hand
  // pushing the link), not a spring, and the prior's k_env is the paper's answer to it.
  double stiffness(double prior_stiffness, double prior_force, double lowest, double highest) const;

 private:
  Eigen::Vector3d anchor_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal_ = Eigen::Vector3d::UnitZ();
  long count_ = 0;
  double mean_depth_ = 0.0, mean_force_ = 0.0;     // [m], [N]
  double depth_force_ = 0.0, force_force_ = 0.0;   // Σ δd δf [m N], Σ δf² [N²]
};

}  // namespace cfmpc
