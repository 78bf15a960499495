#pragma once
// The simulated robot: the rigid-body dynamics of layer 2, M q̈ + C q̇ + g = τ + Σ Jᵀ λ (eqs. 3–4),
// integrated by semi-implicit Euler (v += h q̈; q += h v) at a fine sub-step h, under a torque
// command held constant over each control period (1 ms: the paper's 1 kHz command rate, §IV).
//
// The sub-step. Default h = 0.1 ms (10 sub-steps per period), from the stability bound of
// step_stability.hpp, ωh < 2(√(1+ζ²) − ζ), ω = √(k/m), taken for
//  - the smallest effective mass a contact on the arm sees, m = 1/λ_max(J M⁻¹ Jᵀ) over the points of
//    every collision shape (on the LWR link 7's flange, which turns about joint 7, M's smallest
//    eigenvalue): the simulator checks every contact against a mass below it (SimulatorSettings), and
//    SimPlantOnEachArm.DefaultStepIsInsideTheBoundForTheSmallestEffectiveMass samples it on each arm;
//  - the stiffest contact we intend, a rigid table or wall at k = 1e5 N/m with d = 100 N s/m (the
//    scenario obstacles and the hand are far softer);
//  - the joint-limit springs below, λ_max(M⁻¹K) over q, with their damping.
// The step also keeps the contact force resolved: a push of a few tens of newtons into 1e4 N/m is
// millimetres deep, crossed in many sub-steps at the arm's speeds.
//
// Joint position limits are modelled, as the real robot's hard stops, by stiff one-sided
// spring-dampers τ = −max(0, k_l p + d_l ṗ) for a penetration p past the limit (never pulling);
// the report also says which joints went past a limit in the period. The command is clamped to
// the effort limits, and the report says which joints were clamped.
//
// It integrates the arm as it really is: the model with PlantSettings::model_errors' masses and
// payload (withMassErrors) and viscous joint damping −D q̇. It has no rotor inertia and no Coulomb
// friction (the MuJoCo plant's joint model has both), and refuses model errors that ask for them.
//
// The report's base wrench is, at each sub-step, link 0's weight less the spatial force joint 1
// passes to link 1 under that sub-step's q̈ and contact forces, from its forward dynamics' Newton–Euler
// pass (baseWrenchAfterForwardDynamics), on the arm as integrated; averaged like the joint torque.

#include <Eigen/Core>

#include "cfmpc/dynamics/point_force.hpp"
#include "cfmpc/model/data.hpp"
#include "cfmpc/model/model.hpp"
#include "cfmpc/sim/plant.hpp"
#include "cfmpc/sim/plant_settings.hpp"

namespace cfmpc {

// The joints' hard stops, as stiff one-sided spring-dampers (see above).
struct JointStops {
  // Empty vectors take the defaults; otherwise each has size nv (one per joint).
  Eigen::VectorXd stiffness;  // nv [N m/rad]; default τ_max / 0.02 rad: the full torque presses a
                              // joint 1.1° past its stop
  Eigen::VectorXd damping;    // nv [N m s/rad]; default stiffness × 0.5 ms
};

// Forces from the world, asked for at every sub-step.
class ExternalForces {
 public:
  virtual ~ExternalForces() = default;
  // `kinematics` holds forwardKinematics(q, v) at `time`, and in mass_matrix_factor the Cholesky
  // factor of M from the previous sub-step. The forces stay valid until the next call.
  virtual PointForces evaluate(double time, const Data& kinematics) noexcept = 0;
};

class RigidBodyPlant {
 public:
  // `model` is the controller's; the plant integrates it with settings.model_errors applied.
  // settings.feedback is not used (the simulator's channel takes it). Throws std::invalid_argument
  // naming the bad setting, or model errors the plant does not model (armature, friction loss).
  explicit RigidBodyPlant(const Model& model, const PlantSettings& settings = {}, const JointStops& stops = {});

  // Sets the state; computes M's factor there (the first sub-step's friction needs it).
  void reset(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v, double time = 0.0);

  // Advances one control period under `command` (size nv, clamped to the effort limits), asking
  // `external` (if any) for the contact forces at each sub-step. No allocation, no throw: a bad
  // command or a failed step is reported in the status.
  const PlantReport& step(const Eigen::Ref<const Eigen::VectorXd>& command, ExternalForces* external = nullptr) noexcept;

  // The arm as integrated, with the mass errors.
  const Model& model() const { return model_; }
  const Data& data() const { return data_; }
  const PlantSettings& settings() const { return settings_; }
  const JointStops& jointStops() const { return stops_; }
  double subStep() const { return sub_step_; }
  double time() const { return time_; }
  const Eigen::VectorXd& q() const { return q_; }
  const Eigen::VectorXd& v() const { return v_; }
  const PlantReport& report() const { return report_; }

  // The torque of the joint-limit springs at (q, v) [N m], nv.
  const Eigen::VectorXd& limitTorque(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v);

  // ½ vᵀ M v + gravity's potential + the limit springs' ½ k_l p², [J]: what is conserved without
  // damping, command or contact. Not for the real-time path (it runs a CRBA).
  double energy();

 private:
  Model model_;  // with the mass errors
  PlantSettings settings_;
  JointStops stops_;               // sized nv
  Eigen::VectorXd joint_damping_;  // nv [N m s/rad], D
  Data data_;
  Data energy_data_;
  double sub_step_;                      // h [s]
  double time_ = 0.0;                    // [s]
  Eigen::VectorXd q_;                    // nq [rad]
  Eigen::VectorXd v_;                    // nv [rad/s]
  Eigen::VectorXd torque_;               // nv [N m], scratch: the sub-step's total joint torque
  Eigen::VectorXd limit_torque_;         // nv [N m]
  PlantReport report_;
};

}  // namespace cfmpc
