#pragma once
// What the costs of one node see: the state, the control, the link kinematics and the predicted
// contact forces λ_i(q) with their derivatives. NodeStateEvaluator computes it from (x, u) and the
// contact set, once per node, for the dynamics and all costs to share.

#include <Eigen/Core>
#include <vector>

#include "cfmpc/dynamics/kinematics.hpp"
#include "cfmpc/dynamics/rnea_derivatives.hpp"
#include "cfmpc/dynamics/rnea.hpp"
#include "cfmpc/model/data.hpp"
#include "cfmpc/ocp/contact_set.hpp"

namespace cfmpc {

// One predicted contact at a node.
struct ContactState {
  explicit ContactState(int nv) : jacobian(3, nv), force_dq(3, nv) {
    jacobian.setZero();
    force_dq.setZero();
  }
  const SpringContact* contact = nullptr;
  Eigen::Vector3d point_world = Eigen::Vector3d::Zero();  // r_c(q)
  Eigen::Vector3d force = Eigen::Vector3d::Zero();        // λ(q) = K (r_env − r_c(q)), eq. (5)
  Eigen::Matrix<double, 3, Eigen::Dynamic> jacobian;      // 3 x n, J(q) of r_c (after derivatives)
  Eigen::Matrix<double, 3, Eigen::Dynamic> force_dq;      // 3 x n, ∂λ/∂q = −K J, eq. (11) (× φ'(δ) one-sided; friction form: ∂λ/∂r_c J)
};

struct NodeState {
  const Model& model;
  const Data& kinematics;  // link placements and joint twists at q
  Eigen::Ref<const Eigen::VectorXd> q, v;
  const Eigen::VectorXd* u;               // null on the terminal node
  Span<ContactState> contacts;            // the active contacts, ordered by link
  bool has_derivatives;                   // contact jacobian/force_dq (and ∂g/∂q if requested) are current
  const Eigen::VectorXd* gravity_torque;  // g(q) if requested, else null
  const Eigen::MatrixXd* gravity_torque_dq;  // ∂g/∂q if requested and differentiating, else null
  const Eigen::VectorXd* known_torque = nullptr;  // d̂ of known_joint_torque.hpp if active, else null
};

class NodeStateEvaluator {
 public:
  NodeStateEvaluator(const Model& model, bool with_gravity_torque);

  // Kinematics at q, the contact points and forces, g(q) if requested; with `derivatives` also the
  // contact Jacobians, ∂λ/∂q and ∂g/∂q.
  void evaluate(const Model& model, const ContactSet& contact_set, const Eigen::Ref<const Eigen::VectorXd>& q,
                bool derivatives);

  // The derivatives alone, after evaluate() at the same q with the same contact set: calcDiff reuses
  // calc's kinematics, contact points and forces instead of computing them again.
  void differentiate(const Model& model);

  NodeState state(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                  const Eigen::Ref<const Eigen::VectorXd>& v, const Eigen::VectorXd* u,
                  const Eigen::VectorXd* known_torque = nullptr) const {
    return NodeState{model, kinematics, q, v, u,
                     Span<ContactState>(contacts_.data(), static_cast<size_t>(num_contacts_)), derivatives_,
                     with_gravity_ ? &kinematics.gravity_torque : nullptr,
                     gravity_dq_valid_ ? &kinematics.dtau_dq : nullptr, known_torque};
  }

  Span<ContactState> contacts() const { return Span<ContactState>(contacts_.data(), static_cast<size_t>(num_contacts_)); }

  // Forward kinematics at q (ContactDynamicsAction's forward dynamics take them from here), and, if
  // requested, g(q) in kinematics.gravity_torque and with derivatives ∂g/∂q in kinematics.dtau_dq.
  Data kinematics;

 private:
  bool with_gravity_;
  bool gravity_dq_valid_ = false;
  bool derivatives_ = false;
  std::vector<ContactState> contacts_;  // n slots, the first num_contacts_ in use
  size_t num_contacts_ = 0;
};

}  // namespace cfmpc
