#pragma once
// Every cost term in every configuration the tests exercise, from one list so that the numdiff test
// (test_costs.cpp) and the allocation test (test_cost_allocation.cpp) cover the same cases, and
// the random node each is evaluated at: q within the joint limits, v and u random, and spring
// contacts built from random contact feedback at that q via SpringContact::fromFeedback, so each
// contact's force at the node is the feedback force λ̃, whose magnitude the case chooses.
//
// The LWR, frame lwr_flange, k_env = 3500 N/m (the paper's value). Barrier cases use λ_max = 15 N
// and b = 0.9 (activation at 13.5 N); their contact forces sit at least 0.5 N from 13.5 N, far
// beyond what a finite-difference step moves them (k_env |J| h ≈ 5e-5 N), and they are mixed so
// that the barrier acts on some contacts and not on others: 14 N acts inside (b λ_max, λ_max),
// 16 … 30 N above λ_max, 5 … 13 N not at all.

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <ostream>
#include <random>
#include <string>
#include <vector>

#include "cfmpc/dynamics/kinematics.hpp"
#include "cfmpc/model/urdf.hpp"
#include "cfmpc/ocp/contact_feedback_check.hpp"
#include "cfmpc/ocp/contact_set.hpp"
#include "cfmpc/ocp/costs/contact_force_barrier_cost.hpp"
#include "cfmpc/ocp/costs/contact_force_regulation_cost.hpp"
#include "cfmpc/ocp/costs/control_cost.hpp"
#include "cfmpc/ocp/costs/frame_orientation_cost.hpp"
#include "cfmpc/ocp/costs/frame_position_cost.hpp"
#include "cfmpc/ocp/costs/joint_posture_cost.hpp"
#include "cfmpc/ocp/costs/joint_velocity_cost.hpp"
#include "cfmpc/ocp/costs/state_limit_cost.hpp"
#include "cfmpc/ocp/node_state.hpp"
#include "cfmpc/spatial/so3.hpp"
#include "support/random_states.hpp"

namespace cfmpc::test {

constexpr double kEnvironmentStiffness = 3500.0;
constexpr double kMaximumForce = 15.0;
constexpr double kBarrierScale = 0.9;

inline const Model& lwr() {
  static const Model model = loadUrdf(CFMPC_MODEL_DIR "/lwr4plus.urdf");
  return model;
}

inline Eigen::Vector3d randomUnit(std::mt19937& rng) {
  std::normal_distribution<double> normal;
  return Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
}

// Sets the references that depend on the node (a target near the frame's current pose).
using PrepareReference = std::function<void(Cost&, const Model&, const Data& kinematics, std::mt19937&)>;

struct CostCase {
  std::string name;
  std::function<std::unique_ptr<Cost>(const Model&)> make;
  PrepareReference prepare;           // may be empty
  std::vector<int> contact_links;     // links with a spring contact at the node
  std::vector<double> contact_forces; // |λ̃| [N] of each of those contacts
  bool exact_in_x = false;            // Hessian exact (not Gauss–Newton) in x = (q, v)
  bool exact_in_u = false;            // Hessian exact in u (Luu and Lxu)
  double smoothing_force = 0.0;       // > 0: one-sided springs (spring_contact.hpp)
};

inline std::ostream& operator<<(std::ostream& os, const CostCase& c) { return os << c.name; }

// The orientation target R_des = R_f(q) exp(angle · a) for a random axis a: the residual's angle
// is then exactly `angle`, whatever q.
inline PrepareReference orientationAt(double angle) {
  return [angle](Cost& cost, const Model& model, const Data& kinematics, std::mt19937& rng) {
    const Eigen::Matrix3d R = framePlacement(model, kinematics, model.tipFrameIndex()).rotation;
    Eigen::Matrix3d target = R * so3::exp(angle * randomUnit(rng));
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(target, Eigen::ComputeFullU | Eigen::ComputeFullV);
    target = svd.matrixU() * svd.matrixV().transpose();  // orthogonal to rounding, for setReference's check
    static_cast<FrameOrientationCost&>(cost).setReference(target);
  };
}

inline std::vector<CostCase> costCases() {
  using F = ForceBarrierForm;
  const std::vector<int> seven = {1, 2, 3, 4, 5, 6, 7};
  const std::vector<double> mixed = {5.0, 14.0, 20.0, 8.0, 30.0, 13.0, 16.0};
  std::vector<CostCase> cases;

  cases.push_back({"joint_velocity", [](const Model& m) { return std::make_unique<JointVelocityCost>(m, 1.5); }, {}, {}, {},
                   true, true});
  cases.push_back({"joint_posture",
                   [](const Model& m) {
                     Eigen::VectorXd q_ref(m.nq());
                     for (int i = 0; i < m.nq(); ++i) q_ref(i) = 0.4 * std::cos(2.0 + i);
                     return std::make_unique<JointPostureCost>(m, 0.6, q_ref);
                   },
                   {}, {}, {}, true, true});

  const auto position = [](const Model& m) { return std::make_unique<FramePositionCost>(m, 2.0); };
  cases.push_back({"frame_position", position,
                   [](Cost& cost, const Model& model, const Data& kinematics, std::mt19937& rng) {
                     const Eigen::Vector3d p = framePlacement(model, kinematics, model.tipFrameIndex()).translation;
                     static_cast<FramePositionCost&>(cost).setReference(p + 0.1 * randomUnit(rng));
                   },
                   {}, {}});
  cases.push_back({"frame_position_at_target", position,
                   [](Cost& cost, const Model& model, const Data& kinematics, std::mt19937&) {
                     static_cast<FramePositionCost&>(cost).setReference(
                         framePlacement(model, kinematics, model.tipFrameIndex()).translation);
                   },
                   {}, {}});

  const auto orientation = [](const Model& m) { return std::make_unique<FrameOrientationCost>(m, 0.8); };
  cases.push_back({"frame_orientation_at_target", orientation, orientationAt(0.0), {}, {}});
  cases.push_back({"frame_orientation_near_identity", orientation, orientationAt(1e-4), {}, {}});
  cases.push_back({"frame_orientation_generic", orientation, orientationAt(1.7), {}, {}});
  // π − 1e-6: the steps (≈ 1.5e-8 rad of frame rotation) do not cross π, where log jumps.
  cases.push_back({"frame_orientation_near_pi", orientation, orientationAt(M_PI - 1e-6), {}, {}});

  cases.push_back({"control_constant_reference",
                   [](const Model& m) {
                     Eigen::VectorXd u0(m.nv());
                     for (int i = 0; i < m.nv(); ++i) u0(i) = 3.0 * std::sin(1.0 + i);
                     return std::make_unique<ControlCost>(ControlCost::withConstantReference(0.7, u0));
                   },
                   {}, {}, {}, true, true});
  cases.push_back({"control_gravity_reference",
                   [](const Model& m) { return std::make_unique<ControlCost>(ControlCost::withGravityReference(m, 0.3)); },
                   {}, {}, {}, false, true});

  // Margins wide enough that random states cross some limits.
  cases.push_back({"state_limits_from_model",
                   [](const Model& m) { return std::make_unique<StateLimitCost>(StateLimitCost::fromModelLimits(m, 50.0, 0.4, 0.5)); },
                   {}, {}, {}, true, true});
  cases.push_back({"state_limits_tight_with_infinite_bounds",
                   [](const Model& m) {
                     const double inf = std::numeric_limits<double>::infinity();
                     Eigen::VectorXd lower(2 * m.nv()), upper(2 * m.nv());
                     lower << -0.5, -inf, -0.2, -inf, -0.5, -inf, -1.0, -0.3, -inf, -0.2, -0.4, -inf, -0.1, -0.6;
                     upper << 0.4, 0.3, inf, inf, 0.5, 0.1, inf, 0.3, 0.2, inf, 0.5, inf, 0.2, 0.6;
                     return std::make_unique<StateLimitCost>(m, 20.0, lower, upper);
                   },
                   {}, {}, {}, true, true});

  const auto regulation = [](std::vector<int> links, Eigen::Matrix3d selection, Eigen::Vector3d desired) {
    return [=](const Model& m) { return std::make_unique<ContactForceRegulationCost>(m, 0.9, links, selection, desired); };
  };
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d x_only = Eigen::Vector3d(1.0, 0.0, 0.0).asDiagonal();
  cases.push_back({"regulation_identity_no_contacts", regulation(seven, I, {5.0, -3.0, 10.0}), {}, {}, {}});
  cases.push_back({"regulation_identity_link_7", regulation({7}, I, {20.0, 0.0, 0.0}), {}, {7}, {12.0}});
  // Scenario #2: x-force on link 7 only; the contact on link 3 is outside γ_set.
  cases.push_back({"regulation_x_only_links_3_and_7", regulation({7}, x_only, {20.0, 0.0, 0.0}), {}, {3, 7}, {9.0, 25.0}});
  cases.push_back({"regulation_identity_all_links", regulation(seven, I, {5.0, -3.0, 10.0}), {}, seven, mixed});
  cases.push_back({"regulation_x_only_all_links", regulation(seven, x_only, {20.0, 0.0, 0.0}), {}, seven, mixed});

  for (const F form : {F::Paper, F::ContinuouslyDifferentiable}) {
    const std::string tag = form == F::Paper ? "paper" : "c1";
    const auto barrier = [form](std::vector<int> links) {
      return [=](const Model& m) {
        return std::make_unique<ContactForceBarrierCost>(m, 1.2, links, kMaximumForce, kBarrierScale, form);
      };
    };
    cases.push_back({"barrier_" + tag + "_no_contacts", barrier(seven), {}, {}, {}});
    cases.push_back({"barrier_" + tag + "_link_7_above_maximum", barrier(seven), {}, {7}, {22.0}});
    cases.push_back({"barrier_" + tag + "_link_7_inactive", barrier(seven), {}, {7}, {6.0}});
    cases.push_back({"barrier_" + tag + "_links_3_and_7_in_band_and_inactive", barrier(seven), {}, {3, 7}, {14.2, 6.0}});
    cases.push_back({"barrier_" + tag + "_all_links_mixed", barrier(seven), {}, seven, mixed});
    // Scenario #2: the barrier on links 1..6 only; link 7's 16 N is not its concern.
    cases.push_back({"barrier_" + tag + "_links_1_to_6_of_7", barrier({1, 2, 3, 4, 5, 6}), {}, seven, mixed});
  }
  // One-sided springs with a 40 N smoothing force: 16 N sits in the ramp's tail (δ < 0, φ' ≈ 0.39),
  // 20 N at δ = 0 (φ' = ½), 30 N past it (φ' ≈ 0.69); the barrier acts on all three (b λ_max = 13.5 N).
  const auto c1_barrier = [](const Model& m) {
    return std::make_unique<ContactForceBarrierCost>(m, 1.2, std::vector<int>{1, 2, 3, 4, 5, 6, 7}, kMaximumForce,
                                                     kBarrierScale, F::ContinuouslyDifferentiable);
  };
  cases.push_back({"barrier_c1_one_sided_links_2_5_7", c1_barrier, {}, {2, 5, 7}, {16.0, 20.0, 30.0}, false, false, 40.0});
  cases.push_back({"regulation_x_only_one_sided_links_3_and_7", regulation({3, 7}, x_only, {20.0, 0.0, 0.0}), {}, {3, 7},
                   {16.0, 30.0}, false, false, 40.0});
  return cases;
}

// One random node for a case: draws (q, v, u) and the contacts, evaluates the node with
// derivatives, and sets the cost's node-dependent references.
class CaseNode {
 public:
  CaseNode(const Model& model, const Cost& cost, unsigned seed)
      : model_(model),
        states(model, seed),
        rng(seed + 1000),
        contacts(model.nq()),
        workspace(model, cost.needsGravityTorque()),
        feedback_kinematics(model) {}

  void draw(const CostCase& c, Cost& cost) {
    q = states.configuration();
    v = states.vector(2.0);
    u = states.vector(30.0);
    forwardKinematics(model_, feedback_kinematics, q);
    contacts.clear();
    for (size_t i = 0; i < c.contact_links.size(); ++i) {
      const int link = c.contact_links[i];
      const Transform& placement = feedback_kinematics.link_placement[static_cast<size_t>(link)];
      ContactFeedback feedback;
      feedback.link = link;
      feedback.point = placement.act(states.vector3(0.06));
      feedback.force = c.contact_forces[i] * randomUnit(rng);
      contacts.set(SpringContact::fromFeedback(feedback, placement, kEnvironmentStiffness, c.smoothing_force));
    }
    workspace.evaluate(model_, contacts, q, true);
    if (c.prepare) c.prepare(cost, model_, workspace.kinematics, rng);
  }

  NodeState node(bool terminal) const { return workspace.state(model_, q, v, terminal ? nullptr : &u); }

  const Model& model_;
  RandomStates states;
  std::mt19937 rng;
  ContactSet contacts;
  NodeStateEvaluator workspace;
  Data feedback_kinematics;
  Eigen::VectorXd q, v, u;
};

}  // namespace cfmpc::test
