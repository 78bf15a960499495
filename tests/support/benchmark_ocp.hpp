#pragma once
// The benchmark OCP of docs/benchmark-ocp.md, the problem a peer (Crocoddyl 3.0.1 + Pinocchio 3.7.0)
// was timed on, built here so that the comparison is on the same work; the reference problem the
// tests pin down (tests/solver, tests/mpc) and the benchmarks time (benchmarks/). Its weights are
// written ½ w ‖r‖² there; cfmpc's costs are c ‖r‖², so c = w / 2 throughout.

#include <memory>
#include <string>

#include "cfmpc/dynamics/kinematics.hpp"
#include "cfmpc/model/collision_shape.hpp"
#include "cfmpc/model/urdf.hpp"
#include "cfmpc/ocp/contact_ocp.hpp"

namespace cfmpc::benchmark_ocp {

inline Eigen::VectorXd initialState() {
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(14);
  x0.head(7) << 0.1, 0.6, -0.1, -1.2, 0.1, 0.8, 0.0;
  return x0;
}

inline ContactOcpSettings settings() {
  ContactOcpSettings s;
  s.horizon = 5;
  s.time_step = 0.025;
  s.integrator = EulerIntegrator::SemiImplicit;
  s.end_effector_frame = "lwr_flange";
  s.running.position = 0.5 * 1e3;
  s.running.velocity = 0.5 * 1.0;
  s.running.state_limits = 0.5 * 1e2;
  s.terminal.position = 0.5 * 1e3;
  s.terminal.velocity = 0.5 * 1.0;
  s.control_weight = 0.5 * 1e-3;
  s.control_reference_is_gravity = true;
  // ½·10·(‖λ‖ − 13.5)² above 13.5 N on running nodes: the C¹ barrier with b λ_max = 13.5 N.
  s.barrier.weight = 0.5 * 10.0;
  s.barrier.links = {1, 2, 3, 4, 5, 6, 7};
  s.barrier.maximum_force = 15.0;
  s.barrier.smoothing_scale = 0.9;
  s.barrier.form = ForceBarrierForm::ContinuouslyDifferentiable;
  s.barrier.on_terminal = false;
  return s;
}

// The two contacts of the 1- and 2-contact rows, anchored 2 mm beyond the contact points at q₀
// (≈ 7 N each): on link 3 at (0, 0, 0.10) with normal +z, on link 7 at the flange with normal +x.
// Past the benchmark's two (which = 2..6, for the cost against the number of contacts up to one per
// link): links 4, 5, 6, 2, 1 at the surface point nearest (0, 0.3, 0.05) in the link's frame, normal +y.
inline constexpr int kMaxContacts = 7;
inline SpringContact contact(const Model& model, int which) {
  Data data(model);
  forwardKinematics(model, data, initialState().head(model.nq()));
  SpringContact c;
  constexpr int kLinks[kMaxContacts] = {3, 7, 4, 5, 6, 2, 1};
  c.link = kLinks[which];
  c.point_in_link = which == 0 ? Eigen::Vector3d(0, 0, 0.10) : Eigen::Vector3d(0, 0, 0.078);
  // On the link's surface, so that the feedback check takes it (within 5 cm of its shapes).
  if (which >= 2)
    c.point_in_link = nearestUnionSurfacePoint(model.link(c.link).collision_shapes, Eigen::Vector3d(0, 0.3, 0.05)).point;
  c.frame_rotation = which == 0   ? Eigen::Matrix3d::Identity()
                     : which == 1 ? Eigen::AngleAxisd(0.5 * M_PI, Eigen::Vector3d::UnitY()).toRotationMatrix()
                                  : Eigen::AngleAxisd(-0.5 * M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  c.environment_stiffness = 3500.0;
  const Eigen::Vector3d normal = c.frame_rotation.col(2);
  c.stiffness = c.environment_stiffness * normal * normal.transpose();
  c.environment_point = pointPosition(data, c.link, c.point_in_link) + 0.002 * normal;
  return c;
}

// The OCP with x₀, the end-effector target and `num_contacts` (the benchmark's 0, 1, 2; up to 7)
// contacts in place; `horizon` T (the benchmark's 5) for the cost against the horizon.
inline std::unique_ptr<ContactOcp> make(int num_contacts, const std::string& urdf, int horizon = 5) {
  auto model = std::make_shared<const Model>(loadUrdf(urdf));
  ContactOcpSettings s = settings();
  s.horizon = horizon;
  auto ocp = std::make_unique<ContactOcp>(model, s);
  const Eigen::VectorXd x0 = initialState();
  ocp->problem().setInitialState(x0);
  Data data(*model);
  forwardKinematics(*model, data, x0.head(model->nq()));
  const Eigen::Vector3d target =
      framePlacement(*model, data, model->frameIndex("lwr_flange")).translation + Eigen::Vector3d(0.06, 0.06, -0.05);
  for (int t = 0; t <= ocp->horizon(); ++t) ocp->setPositionReference(t, target);
  for (int i = 0; i < num_contacts; ++i) ocp->contacts().set(contact(*model, i));
  return ocp;
}

}  // namespace cfmpc::benchmark_ocp
