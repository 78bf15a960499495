// A controller-only consumer of the installed package: the installed LWR IV+ model, its gravity
// torques at the benchmark OCP's q0, and one MPC update holding the flange where it is.

#include <Eigen/Core>
#include <iostream>
#include <memory>

#include "cfmpc/dynamics/kinematics.hpp"
#include "cfmpc/dynamics/rnea.hpp"
#include "cfmpc/model/data.hpp"
#include "cfmpc/model/urdf.hpp"
#include "cfmpc/mpc/controller.hpp"

int main() {
  const auto model = std::make_shared<const cfmpc::Model>(cfmpc::loadUrdf(CFMPC_MODEL_DIR "/lwr4plus.urdf"));
  cfmpc::Data data(*model);
  Eigen::VectorXd q(model->nq());
  q << 0.1, 0.6, -0.1, -1.2, 0.1, 0.8, 0.0;
  const Eigen::VectorXd g = cfmpc::gravityTorque(*model, data, q);
  if (model->nq() != 7 || !g.allFinite() || g.norm() < 1.0) {
    std::cerr << "unexpected model or gravity torques: nq = " << model->nq() << ", g = " << g.transpose() << "\n";
    return 1;
  }
  std::cout << "cfmpc consumer: g(q0) = " << g.transpose() << " N m\n";

  cfmpc::forwardKinematics(*model, data, q);
  cfmpc::PiecewiseTrajectory::Segment hold;
  hold.kind = cfmpc::PiecewiseTrajectory::Kind::Hold;
  hold.end = 1.0;
  hold.from = cfmpc::framePlacement(*model, data, model->frameIndex("lwr_flange")).translation;
  cfmpc::ControllerSettings settings;
  settings.ocp.running.position = settings.ocp.terminal.position = 500.0;
  settings.ocp.running.velocity = settings.ocp.terminal.velocity = 0.5;
  cfmpc::Controller controller(model, settings, std::make_shared<cfmpc::PiecewiseTrajectory>(std::vector{hold}));
  Eigen::VectorXd x = Eigen::VectorXd::Zero(model->nq() + model->nv());
  x.head(model->nq()) = q;
  const cfmpc::Command& command = controller.update(0.0, x, {});
  if (command.status != cfmpc::ControllerStatus::Ok || (command.torque - g).norm() > 1.0) {
    std::cerr << "unexpected MPC update: status " << cfmpc::toString(command.status) << ", u0 = " << command.torque.transpose()
              << "\n";
    return 1;
  }
  std::cout << "cfmpc consumer: u0 = " << command.torque.transpose() << " N m\n";
  return 0;
}
