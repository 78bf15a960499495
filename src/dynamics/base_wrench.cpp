// See cfmpc/dynamics/base_wrench.hpp.

#include "cfmpc/dynamics/base_wrench.hpp"

#include "cfmpc/dynamics/argument_size.hpp"

namespace cfmpc {

namespace {

// Link 0's weight as a wrench about the origin: link 0's frame is the world frame.
Vector6d baseLinkWeight(const Model& model) {
  const Inertia& base = model.link(0).inertia;
  Vector6d out;
  out.head<3>() = base.mass * model.gravity();
  out.tail<3>() = base.com.cross(out.head<3>());
  return out;
}

}  // namespace

Vector6d baseWrench(const Model& model, const Data& data) {
  assertArgumentSizes("baseWrench", {{"data", data.n, model.nq()}});
  return baseLinkWeight(model) - data.subtree_force[1];
}

Vector6d baseWrenchAfterForwardDynamics(const Model& model, const Data& data) {
  assertArgumentSizes("baseWrenchAfterForwardDynamics", {{"data", data.n, model.nq()}});
  Vector6d joint_force = data.subtree_force[1];
  for (int k = 1; k <= data.n; ++k) joint_force += data.inertia_times_axis[static_cast<size_t>(k)] * data.ddq(k - 1);
  return baseLinkWeight(model) - joint_force;
}

}  // namespace cfmpc
