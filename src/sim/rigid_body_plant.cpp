// See cfmpc/sim/rigid_body_plant.hpp.

#include "cfmpc/sim/rigid_body_plant.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "cfmpc/dynamics/base_wrench.hpp"
#include "cfmpc/dynamics/crba.hpp"
#include "cfmpc/dynamics/forward_dynamics.hpp"
#include "cfmpc/dynamics/kinematics.hpp"
#include "cfmpc/model/effort_limits.hpp"
#include "cfmpc/sim/model_errors.hpp"

namespace cfmpc {

namespace {

// The arm as the plant integrates it; throws on the errors it cannot model.
Model truthOf(const Model& model, const PlantSettings& settings) {
  settings.validate(model, "PlantSettings");
  const ModelErrors& e = settings.model_errors;
  const auto unmodelled = [](const Eigen::VectorXd& values, const char* name) {
    if ((values.array() > 0.0).any())
      throw std::invalid_argument(std::string("PlantSettings.model_errors: ") + name +
                                  " is not modelled by the built-in plant (the MuJoCo plant models it); expected none or 0");
  };
  unmodelled(e.armature, "armature");
  unmodelled(e.friction_loss, "friction_loss");
  return e.hasMassErrors() ? withMassErrors(model, e) : model;
}

}  // namespace

RigidBodyPlant::RigidBodyPlant(const Model& model, const PlantSettings& settings, const JointStops& stops)
    : model_(truthOf(model, settings)), settings_(settings), stops_(stops), data_(model_), energy_data_(model_) {
  const int nv = model_.nv();
  sub_step_ = settings_.subStep();
  const auto check = [&](Eigen::VectorXd& values, const char* name, const Eigen::VectorXd& fallback) {
    if (values.size() == 0) values = fallback;
    if (values.size() != nv)
      throw std::invalid_argument(std::string("JointStops: ") + name + " has size " + std::to_string(values.size()) +
                                  ", expected " + std::to_string(nv) + " (one per joint) or 0 for the default");
    for (int i = 0; i < nv; ++i)
      if (!(std::isfinite(values(i)) && values(i) >= 0.0))
        throw std::invalid_argument(std::string("JointStops: ") + name + "(" + std::to_string(i) + ") = " +
                                    std::to_string(values(i)) + " for joint '" + model_.joint(i + 1).name +
                                    "', expected finite and >= 0");
  };
  const Eigen::VectorXd& damping = settings_.model_errors.joint_damping;
  joint_damping_ = damping.size() ? damping : Eigen::VectorXd::Zero(nv);
  Eigen::VectorXd default_stiffness(nv);
  for (int i = 0; i < nv; ++i) {
    const double effort = model_.effortLimit()(i);
    default_stiffness(i) = std::isfinite(effort) ? effort / 0.02 : 5.0e3;
  }
  check(stops_.stiffness, "stiffness", default_stiffness);
  check(stops_.damping, "damping", stops_.stiffness * 0.5e-3);
  q_ = Eigen::VectorXd::Zero(model_.nq());
  v_ = Eigen::VectorXd::Zero(nv);
  torque_ = Eigen::VectorXd::Zero(nv);
  limit_torque_ = Eigen::VectorXd::Zero(nv);
  report_.applied_torque = Eigen::VectorXd::Zero(nv);
  report_.joint_torque = Eigen::VectorXd::Zero(nv);
  report_.torque_clamped = Eigen::Array<bool, Eigen::Dynamic, 1>::Constant(nv, false);
  report_.beyond_limit = Eigen::Array<bool, Eigen::Dynamic, 1>::Constant(nv, false);
  reset(q_, v_, 0.0);
}

void RigidBodyPlant::reset(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v, double time) {
  if (q.size() != model_.nq() || v.size() != model_.nv())
    throw std::invalid_argument("RigidBodyPlant::reset: q has size " + std::to_string(q.size()) + " and v " +
                                std::to_string(v.size()) + ", expected " + std::to_string(model_.nq()) + " and " +
                                std::to_string(model_.nv()));
  if (!q.allFinite() || !v.allFinite()) throw std::invalid_argument("RigidBodyPlant::reset: the state is not finite");
  q_ = q;
  v_ = v;
  time_ = time;
  torque_.setZero();
  if (!forwardDynamics(model_, data_, q_, v_, torque_))
    throw std::invalid_argument("RigidBodyPlant::reset: M(q) is not positive definite at this q");
  forwardKinematics(model_, data_, q_, v_);
}

const Eigen::VectorXd& RigidBodyPlant::limitTorque(const Eigen::Ref<const Eigen::VectorXd>& q,
                                                   const Eigen::Ref<const Eigen::VectorXd>& v) {
  // One revolute joint per degree of freedom: q(i), v(i) and τ(i) are joint i's.
  for (int i = 0; i < model_.nv(); ++i) {
    const double k = stops_.stiffness(i), d = stops_.damping(i);
    const double above = q(i) - model_.positionUpper()(i), below = model_.positionLower()(i) - q(i);
    if (above > 0.0)
      limit_torque_(i) = -std::max(0.0, k * above + d * v(i));
    else if (below > 0.0)
      limit_torque_(i) = std::max(0.0, k * below - d * v(i));
    else
      limit_torque_(i) = 0.0;
  }
  return limit_torque_;
}

const PlantReport& RigidBodyPlant::step(const Eigen::Ref<const Eigen::VectorXd>& command, ExternalForces* external) noexcept {
  const int nv = model_.nv();
  report_.status = PlantStatus::Ok;
  report_.any_torque_clamped = false;
  report_.any_beyond_limit = false;
  report_.beyond_limit.setConstant(false);
  if (command.size() != nv || !command.allFinite()) {
    report_.status = PlantStatus::InvalidCommand;
    return report_;
  }
  clampToEffortLimits(model_, command, report_.applied_torque);
  report_.torque_clamped = command.array().abs() > model_.effortLimit().array();
  report_.any_torque_clamped = report_.torque_clamped.any();
  report_.joint_torque.setZero();
  report_.base_wrench.setZero();
  for (int s = 0; s < settings_.sub_steps; ++s) {
    // data_ holds the kinematics at (q, v) here: from reset() or the end of the previous sub-step.
    const PointForces forces = external ? external->evaluate(time_, data_) : PointForces{};
    torque_ = report_.applied_torque - joint_damping_.cwiseProduct(v_) + limitTorque(q_, v_);
    report_.joint_torque += torque_ / static_cast<double>(settings_.sub_steps);
    for (int i = 0; i < model_.nq(); ++i) {
      if (q_(i) > model_.positionUpper()(i) || q_(i) < model_.positionLower()(i)) {
        report_.beyond_limit(i) = true;
        report_.any_beyond_limit = true;
      }
    }
    if (!forwardDynamics(model_, data_, q_, v_, torque_, forces) || !data_.ddq.allFinite()) {
      report_.status = PlantStatus::DynamicsFailed;
      forwardKinematics(model_, data_, q_, v_);
      return report_;
    }
    report_.base_wrench += baseWrenchAfterForwardDynamics(model_, data_) / static_cast<double>(settings_.sub_steps);
    v_ += sub_step_ * data_.ddq;
    q_ += sub_step_ * v_;  // q̇ = v: one revolute joint per degree of freedom
    time_ += sub_step_;
    forwardKinematics(model_, data_, q_, v_);
  }
  return report_;
}

double RigidBodyPlant::energy() {
  crba(model_, energy_data_, q_);
  double potential = 0.0;
  for (int k = 1; k < model_.numLinks(); ++k) {
    const Inertia& body = model_.link(k).inertia;
    potential -= body.mass * model_.gravity().dot(energy_data_.link_placement[static_cast<size_t>(k)].act(body.com));
  }
  double springs = 0.0;
  for (int i = 0; i < model_.nq(); ++i) {
    const double past = std::max({0.0, q_(i) - model_.positionUpper()(i), model_.positionLower()(i) - q_(i)});
    springs += 0.5 * stops_.stiffness(i) * past * past;
  }
  return 0.5 * v_.dot(energy_data_.M * v_) + potential + springs;
}

}  // namespace cfmpc
