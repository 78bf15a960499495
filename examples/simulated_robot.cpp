// See simulated_robot.hpp.

#include "simulated_robot.hpp"

#include <random>
#include <stdexcept>
#include <vector>

#include "cfmpc/dynamics/rnea.hpp"
#include "cfmpc/model/data.hpp"
#include "cfmpc/sim/simulator.hpp"

namespace {

// A hand of soft tissue (1000 N/m, as in examples/scenarios/hybrid.yaml) coming onto the side of
// link 3, its path in link 3's frame from a point of the link's cylinder (radius 65 mm, 0.1 m up the
// link): 20 cm away, at 1 s 1 cm clear of it, from 2 s to 3 s 3 cm into it, gone by 3.5 s.
cfmpc::HumanHand pressingHand(const cfmpc::Model& model) {
  constexpr double kRadius = 0.05;  // [m]
  cfmpc::ContactMaterial tissue;
  tissue.stiffness = 1000.0;
  tissue.damping = 10.0;
  const auto away = [](double gap) { return Eigen::Vector3d(0.0, kRadius + gap, 0.0); };
  cfmpc::HumanHand hand(model, 3, kRadius, tissue,
                        {{0.0, away(0.20)}, {1.0, away(0.01)}, {2.0, away(-0.03)}, {3.0, away(-0.03)}, {3.5, away(0.20)}});
  hand.setRelativeToLink(Eigen::Vector3d(0.0, 0.065, 0.1), 0.0);
  return hand;
}

cfmpc::SimulatorSettings simulatorSettings() {
  cfmpc::SimulatorSettings settings;
  // The loop estimates the contacts from the sensors; the simulator's own feedback is not used.
  settings.plant.feedback.mode = cfmpc::FeedbackMode::GroundTruth;
  return settings;
}

}  // namespace

struct SimulatedRobot::World {
  World(const cfmpc::Model& model, const SimulatedSensorErrors& e)
      : simulator(model, cfmpc::Environment(), {pressingHand(model)}, simulatorSettings()), errors(e), random(e.seed) {}

  cfmpc::Simulator simulator;
  SimulatedSensorErrors errors;
  std::mt19937_64 random;
  std::normal_distribution<double> normal{0.0, 1.0};
};

SimulatedRobot::SimulatedRobot(const cfmpc::Model& model, const Eigen::VectorXd& q0, const SimulatedSensorErrors& errors)
    : world_(std::make_unique<World>(model, errors)) {
  world_->simulator.reset(q0, Eigen::VectorXd::Zero(model.nv()));
  sensors_.q = Eigen::VectorXd::Zero(model.nq());
  sensors_.v = sensors_.joint_torque = Eigen::VectorXd::Zero(model.nv());
  cfmpc::Data data(model);
  const Eigen::VectorXd hold = cfmpc::gravityTorque(model, data, q0);
  if (!send(hold)) throw std::invalid_argument("SimulatedRobot: the simulator could not hold the arm at q0");
}

SimulatedRobot::~SimulatedRobot() = default;

double SimulatedRobot::samplePeriod() const { return world_->simulator.controlPeriod(); }

bool SimulatedRobot::send(const Eigen::VectorXd& torque) {
  const cfmpc::PlantStep& step = world_->simulator.step(torque);
  if (step.status != cfmpc::PlantStatus::Ok) return false;
  sample();
  return true;
}

cfmpc::Span<cfmpc::TrueContact> SimulatedRobot::trueContacts() const { return world_->simulator.last().contacts; }

void SimulatedRobot::sample() {
  World& w = *world_;
  const cfmpc::PlantStep& step = w.simulator.last();
  const SimulatedSensorErrors& e = w.errors;
  const auto noise = [&w](double sigma) { return sigma * w.normal(w.random); };
  sensors_.time = step.time;
  for (Eigen::Index i = 0; i < sensors_.q.size(); ++i) sensors_.q(i) = step.q(i) + noise(e.position);
  for (Eigen::Index i = 0; i < sensors_.v.size(); ++i) {
    sensors_.v(i) = step.v(i) + noise(e.velocity);
    sensors_.joint_torque(i) = step.report->joint_torque(i) + noise(e.joint_torque);
  }
  for (int a = 0; a < 6; ++a)
    sensors_.base_wrench(a) = step.report->base_wrench(a) + e.base_offset(a) + noise(a < 3 ? e.base_force : e.base_moment);
}
