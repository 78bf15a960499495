#pragma once
// What example 04's loop needs of a robot, and nothing more: its sensors at each sample and a joint
// torque command held until the next (paper Fig. 5: both at 1 kHz). A lab implements it with its
// robot's driver (FRI on an LWR, its F/T sensor's driver beside it); simulated_robot.hpp is the
// stand-in that wraps cfmpc's simulator. The loop never sees which one it drives.
//
// Real time: read() and send() are called once per sample period from the control loop; an
// implementation allocates nothing and throws nothing in them.

#include <Eigen/Core>

#include "cfmpc/messages/true_contact.hpp"
#include "cfmpc/span.hpp"

// One sample of the arm's own sensors: what ProprioceptiveContactEstimator reads
// (cfmpc/estimation/proprioceptive_contact_estimator.hpp, ArmSensorReadings).
struct RobotSensors {
  double time = 0.0;             // [s], the sample's time on the robot's clock
  Eigen::VectorXd q;             // nq [rad], the encoders
  Eigen::VectorXd v;             // nv [rad/s], the robot's joint velocity signal
  Eigen::VectorXd joint_torque;  // nv [N m], τ_J on the link side, the mean over the period just ended
  // The F/T sensor under the base: the wrench the arm exerts on its mount, force [N] then moment
  // [N m] about the base origin, base frame; the mean over the period just ended.
  Eigen::Matrix<double, 6, 1> base_wrench = Eigen::Matrix<double, 6, 1>::Zero();
};

class RobotInterface {
 public:
  virtual ~RobotInterface() = default;

  virtual double samplePeriod() const = 0;  // [s], between samples, and how long a command is held

  // The latest sample; valid until the next send().
  virtual const RobotSensors& read() = 0;
  // The joint torques [N m] (nv) to apply until the next sample, gravity included as the
  // controller's u₀ is (a driver whose robot adds its own gravity compensation subtracts g(q)
  // here). Returns once the next sample is in: false if the robot refused the command or failed
  // (the loop stops).
  virtual bool send(const Eigen::VectorXd& torque) = 0;

  // The true contacts at the latest sample, which only a simulated robot knows: the printout sets
  // the estimate beside them. A real robot has none.
  virtual cfmpc::Span<cfmpc::TrueContact> trueContacts() const { return {}; }
};
