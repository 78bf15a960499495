#pragma once
// The stand-in robot of example 04: cfmpc's built-in simulator (cfmpc/sim/simulator.hpp) behind
// RobotInterface, with the sensors a real LWR has. A lab replaces this file and simulated_robot.cpp
// with its robot's driver; the loop does not change.
//
// The readings are the plant's truth (PlantReport: τ_J, the base wrench) with white Gaussian noise
// and, on the base sensor, a constant offset: an F/T sensor is never zero when mounted, which is
// why the estimator tares it. The simulator stays behind a pointer so that the loop's file includes
// nothing of it.
//
// The world (simulated_robot.cpp): the LWR and a hand that, anchored on link 3 where it is at t = 0,
// comes in from the link's side at 1 s, presses 3 cm into it from 2 s to 3 s (30 N on an arm that
// did not yield) and leaves by 3.5 s.

#include <Eigen/Core>
#include <cstdint>
#include <memory>

#include "cfmpc/model/model.hpp"
#include "robot_interface.hpp"

// The sensors' errors (σ, white per sample) and the base sensor's offset. The noise σ are the
// figures ProprioceptiveContactEstimatorSettings assumes by default, so that its noise model is right.
struct SimulatedSensorErrors {
  double position = 1e-5;       // σ [rad]
  double velocity = 1e-3;       // σ [rad/s]
  double joint_torque = 0.05;   // σ [N m]
  double base_force = 0.25;     // σ [N]
  double base_moment = 0.025;   // σ [N m]
  Eigen::Matrix<double, 6, 1> base_offset = (Eigen::Matrix<double, 6, 1>() << 2.0, -1.5, 1.0, 0.2, -0.1, 0.15).finished();  // [N; N m]
  std::uint64_t seed = 1;
};

class SimulatedRobot final : public RobotInterface {
 public:
  // The arm at rest at q0 (nq), held there for one period by gravity compensation so that the first
  // read() has a period's torques to report, as a robot's driver comes up holding its position.
  // Throws std::invalid_argument on a bad q0 (the simulator's message).
  SimulatedRobot(const cfmpc::Model& model, const Eigen::VectorXd& q0, const SimulatedSensorErrors& errors = {});
  ~SimulatedRobot() override;

  double samplePeriod() const override;
  const RobotSensors& read() override { return sensors_; }
  // One control period of the simulator under `torque`; false if it refused the command or its
  // integration failed.
  bool send(const Eigen::VectorXd& torque) override;
  cfmpc::Span<cfmpc::TrueContact> trueContacts() const override;

 private:
  void sample();  // sensors_ from the simulator's latest step, with the errors

  struct World;
  std::unique_ptr<World> world_;
  RobotSensors sensors_;
};
