// Bytes → a measured state and up to 16 ContactFeedback entries → Controller::update on the LWR with
// the controller of examples/scenarios/obstacle.yaml (the paper's scenario 1). The real-time path
// must take anything: it never throws, its torque is finite and within the effort limits, its
// status is one of the enum's values, and updates from a clean state without feedback, once the
// springs' persistence has run out, are back to Ok with no contact left in the OCP (controller.hpp).
//
// Input: a byte per value. 0xFF takes the next 8 bytes as a raw double (NaN, Inf, huge, denormal);
// any other byte b is nominal + int8(b) · scale, so that most inputs stay near the robot, where
// feedback can be accepted. Missing bytes read as zero.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <exception>
#include <memory>
#include <string>
#include <vector>

#include "cfmpc/mpc/controller.hpp"
#include "cfmpc/model/urdf.hpp"
#include "cfmpc/scenario/scenario.hpp"
#include "invariant.hpp"

namespace {

using cfmpc::fuzz::require;

class Bytes {
 public:
  Bytes(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  std::uint8_t byte() { return at_ < size_ ? data_[at_++] : 0; }
  template <typename T>
  T raw() {
    T value{};
    for (std::size_t i = 0; i < sizeof(T); ++i) {
      const std::uint8_t b = byte();
      std::memcpy(reinterpret_cast<unsigned char*>(&value) + i, &b, 1);
    }
    return value;
  }
  double value(double nominal, double scale) {
    const std::uint8_t b = byte();
    if (b == 0xFF) return raw<double>();
    return nominal + static_cast<std::int8_t>(b) * scale;
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t at_ = 0;
};

struct Setup {
  std::shared_ptr<const cfmpc::Model> model;
  cfmpc::ControllerSettings settings;
  std::shared_ptr<const cfmpc::PiecewiseTrajectory> references;
  Eigen::VectorXd x0;          // 2n, the scenario's initial state
  cfmpc::Data data;            // kinematics at x0: where the links are, to aim the feedback at
  double period = 1e-3;        // [s] between updates
};

const Setup& setup() {
  static const Setup s = [] {
    const cfmpc::Scenario scenario = cfmpc::loadScenario(CFMPC_FUZZ_SCENARIO_DIR "/obstacle.yaml");
    auto model = std::make_shared<const cfmpc::Model>(cfmpc::loadUrdf(scenario.model_path));
    Eigen::VectorXd x0(2 * model->nq());
    x0 << scenario.initial_q, scenario.initial_v;
    cfmpc::Data data(*model);
    cfmpc::forwardKinematics(*model, data, scenario.initial_q);
    return Setup{model, scenario.controller, std::make_shared<const cfmpc::PiecewiseTrajectory>(scenario.reference),
                 x0, data, scenario.plant.control_period};
  }();
  return s;
}

bool validStatus(cfmpc::ControllerStatus status) {
  switch (status) {
    case cfmpc::ControllerStatus::Ok:
    case cfmpc::ControllerStatus::FeedbackRejected:
    case cfmpc::ControllerStatus::NonFiniteState:
    case cfmpc::ControllerStatus::StateOutOfRange:
    case cfmpc::ControllerStatus::InvalidReference:
    case cfmpc::ControllerStatus::SolverFailed: return true;
  }
  return false;
}

void checkCommand(const cfmpc::Command& command, const cfmpc::Model& model, const char* which) {
  const std::string where = std::string(which) + " update: ";
  require(validStatus(command.status), where + "status is a ControllerStatus value");
  require(command.torque.size() == model.nv() && command.torque.allFinite(), where + "torque finite");
  require((command.torque.array().abs() <= model.effortLimit().array()).all(), where + "torque within the effort limits");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const Setup& s = setup();
  const int n = s.model->nq();
  Bytes bytes(data, size);

  const double t = bytes.value(1.0, 0.1);  // [s]; ±12.8 s around 1 s without raw values
  Eigen::VectorXd x = s.x0;
  for (int i = 0; i < 2 * n; ++i) x(i) = bytes.value(s.x0(i), 0.02);
  const int count = bytes.byte() % 17;
  std::vector<cfmpc::ContactFeedback> feedback(static_cast<std::size_t>(count));
  for (cfmpc::ContactFeedback& f : feedback) {
    const std::uint8_t link = bytes.byte();
    f.link = link == 0xFF ? bytes.raw<std::int32_t>() : link % (n + 2);  // 0..n+1: the valid links and either side
    const int placed = f.link >= 0 && f.link <= n ? f.link : 0;
    const Eigen::Vector3d origin = s.data.link_placement[static_cast<std::size_t>(placed)].translation;
    for (int k = 0; k < 3; ++k) f.point(k) = bytes.value(origin(k), 0.002);  // ±0.26 m around the link's origin
    for (int k = 0; k < 3; ++k) f.force(k) = bytes.value(0.0, 0.5);          // ±64 N
  }

  try {
    cfmpc::Controller controller(s.model, s.settings, s.references);
    const cfmpc::Command& fuzzed = controller.update(t, x, feedback);
    checkCommand(fuzzed, *s.model, "fuzzed");
    for (std::size_t link = 1; link < fuzzed.feedback_status.size(); ++link)
      require(static_cast<int>(fuzzed.feedback_status[link]) >= 0 &&
                  fuzzed.feedback_status[link] <= cfmpc::ContactFeedbackStatus::DuplicateLink,
              "feedback status is a ContactFeedbackStatus value");

    // A finite but absurd state (q = 8e32 rad, fuzz/regressions/feedback/) was once solved and kept as
    // the warm start, and the next clean update failed from it; now it is StateOutOfRange.
    // After the springs' persistence (obstacle.yaml's contact_model), or at a time before t when t
    // is too large for that to be added: either way every spring must be gone.
    const double after = s.period + s.settings.contact_model.persistence;
    const double t_next = std::isfinite(t) && t + after - t > s.settings.contact_model.persistence ? t + after : 1.0;
    const cfmpc::Command* clean = &controller.update(t_next, s.x0, {});
    checkCommand(*clean, *s.model, "clean");
    require(clean->status == cfmpc::ControllerStatus::Ok,
            std::string("clean update after the fuzzed one is Ok, got ") + cfmpc::toString(clean->status));
    require(clean->active_contacts == 0, "no contact left in the OCP after an update without feedback");
  } catch (const std::exception& e) {
    cfmpc::fuzz::violated(std::string("Controller::update threw: ") + e.what());
  }
  return 0;
}
