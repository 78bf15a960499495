// Scenario files: YAML → Scenario, strictly (see scenario.hpp). Every value is read through a Field,
// which knows its dotted key and the file, so that every error can say where it is and what was
// expected.

#include "cfmpc/scenario/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <stdexcept>

#include "cfmpc/dynamics/kinematics.hpp"
#include "cfmpc/model/urdf.hpp"
#include "cfmpc/sim/simulator.hpp"

namespace cfmpc {
namespace {

// Bounds far beyond any experiment, so that a mistyped value fails here instead of making the runner
// allocate gigabytes (a log row and a solve time per 1 ms period, a node per horizon step) or run
// for days.
constexpr double kMaxDuration = 3600.0;  // [s]
constexpr int kMaxHorizon = 1000;
constexpr int kMaxSolverIterations = 1000;

// A bound as a message shows it: 0.01, not 0.010000.
std::string shortNumber(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", value);
  return text;
}

std::string describe(const YAML::Node& node) {
  // An absent key of a const map is an invalid node, whose Type() would throw YAML::InvalidNode.
  if (!node.IsDefined()) return "nothing";
  switch (node.Type()) {
    case YAML::NodeType::Undefined: return "nothing";
    case YAML::NodeType::Null: return "null";
    case YAML::NodeType::Scalar: return "'" + node.Scalar() + "'";
    case YAML::NodeType::Sequence: return "a list of " + std::to_string(node.size());
    case YAML::NodeType::Map: return "a map";
  }
  return "?";
}

std::string join(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

// One node of the tree with its dotted key.
class Field {
 public:
  Field(YAML::Node node, std::string key, std::string file)
      : node_(std::move(node)), key_(std::move(key)), file_(std::move(file)) {}

  const std::string& key() const { return key_; }
  bool exists() const { return node_.IsDefined() && !node_.IsNull(); }

  [[noreturn]] void fail(const std::string& expected) const {
    const std::string where = key_.empty() ? "the top level" : "key '" + key_ + "'";
    throw std::invalid_argument(file_ + ": " + where + ": expected " + expected + ", got " + describe(node_));
  }

  // A map with only these keys.
  void expectMap(std::initializer_list<const char*> allowed) const {
    if (!node_.IsMap()) fail("a map with keys " + join({allowed.begin(), allowed.end()}));
    for (const auto& entry : node_) {
      const std::string name = entry.first.Scalar();
      if (std::none_of(allowed.begin(), allowed.end(), [&](const char* a) { return name == a; }))
        throw std::invalid_argument(file_ + ": key '" + child(name) + "' is unknown: expected one of " +
                                    join({allowed.begin(), allowed.end()}));
    }
  }

  bool has(const std::string& name) const { return node_.IsMap() && node_[name].IsDefined() && !node_[name].IsNull(); }

  Field operator[](const std::string& name) const {
    if (!has(name)) throw std::invalid_argument(file_ + ": key '" + child(name) + "' is missing: expected it to be set");
    return Field(node_[name], child(name), file_);
  }
  // The child, possibly absent (then exists() is false).
  Field optional(const std::string& name) const {
    return Field(node_.IsMap() ? node_[name] : YAML::Node(), child(name), file_);
  }

  std::vector<Field> items(const std::string& expected = "a list") const {
    if (!node_.IsSequence()) fail(expected);
    std::vector<Field> out;
    for (size_t i = 0; i < node_.size(); ++i) out.emplace_back(node_[i], key_ + "." + std::to_string(i), file_);
    return out;
  }

  double number(const std::string& expected = "a finite number") const {
    if (!node_.IsScalar()) fail(expected);
    double value;
    if (!YAML::convert<double>::decode(node_, value) || !std::isfinite(value)) fail(expected);
    return value;
  }
  double positive(const std::string& unit) const {
    const double v = number("a finite number > 0" + unit);
    if (!(v > 0.0)) fail("a finite number > 0" + unit);
    return v;
  }
  double nonNegative(const std::string& unit) const {
    const double v = number("a finite number >= 0" + unit);
    if (!(v >= 0.0)) fail("a finite number >= 0" + unit);
    return v;
  }
  int integer(const std::string& expected = "an integer") const {
    if (!node_.IsScalar()) fail(expected);
    long value;
    if (!YAML::convert<long>::decode(node_, value) || value < -(1L << 30) || value > (1L << 30)) fail(expected);
    return static_cast<int>(value);
  }
  int integerIn(int lowest, int highest) const {
    const std::string expected = "an integer in " + std::to_string(lowest) + ".." + std::to_string(highest);
    const int value = integer(expected);
    if (value < lowest || value > highest) fail(expected);
    return value;
  }
  bool boolean() const {
    bool value;
    if (!node_.IsScalar() || !YAML::convert<bool>::decode(node_, value)) fail("true or false");
    return value;
  }
  std::string text(const std::string& expected = "a string") const {
    if (!node_.IsScalar()) fail(expected);
    return node_.Scalar();
  }
  // One of the named choices.
  template <typename Enum>
  Enum choice(std::initializer_list<std::pair<const char*, Enum>> choices) const {
    std::vector<std::string> names;
    for (const auto& c : choices) names.emplace_back(c.first);
    const std::string expected = "one of " + join(names);
    const std::string value = text(expected);
    for (const auto& c : choices)
      if (value == c.first) return c.second;
    fail(expected);
  }
  Eigen::VectorXd vector(int size, const std::string& unit = "") const {
    const std::string expected = "a list of " + std::to_string(size) + " finite numbers" + unit;
    if (!node_.IsSequence() || static_cast<int>(node_.size()) != size) fail(expected);
    Eigen::VectorXd v(size);
    for (int i = 0; i < size; ++i) v(i) = Field(node_[static_cast<size_t>(i)], key_ + "." + std::to_string(i), file_).number(expected);
    return v;
  }
  Eigen::Vector3d vector3(const std::string& unit = "") const { return vector(3, unit); }
  // One number >= 0 for every joint, or a list of `size` of them.
  Eigen::VectorXd jointValues(int size, const std::string& unit) const {
    const std::string expected = "a finite number >= 0" + unit + " for every joint, or a list of " + std::to_string(size) + " of them";
    Eigen::VectorXd v = node_.IsScalar() ? Eigen::VectorXd::Constant(size, number(expected)) : vector(size, unit);
    if ((v.array() < 0.0).any()) fail(expected);
    return v;
  }

 private:
  std::string child(const std::string& name) const { return key_.empty() ? name : key_ + "." + name; }

  YAML::Node node_;
  std::string key_;
  std::string file_;
};

// --- overrides -----------------------------------------------------------------------------------

std::vector<std::string> splitKey(const std::string& key) {
  std::vector<std::string> parts;
  std::stringstream stream(key);
  std::string part;
  while (std::getline(stream, part, '.')) parts.push_back(part);
  return parts;
}

// The index a path component names in a sequence: a number, or x/y/z in a 3-vector.
bool sequenceIndex(const YAML::Node& sequence, const std::string& part, size_t& index) {
  if (sequence.size() == 3 && part.size() == 1 && part[0] >= 'x' && part[0] <= 'z') {
    index = static_cast<size_t>(part[0] - 'x');
    return true;
  }
  // Ten digits and more name no list this file can hold, and could overflow std::stoul.
  if (part.empty() || part.size() > 9 || !std::all_of(part.begin(), part.end(), [](char c) { return c >= '0' && c <= '9'; }))
    return false;
  index = std::stoul(part);
  return index < sequence.size();
}

void applyOverride(YAML::Node& root, const std::string& file, const std::string& assignment) {
  const size_t equals = assignment.find('=');
  if (equals == std::string::npos || equals == 0)
    throw std::invalid_argument(file + ": override '" + assignment + "': expected KEY=VALUE with a dotted KEY");
  const std::string key = assignment.substr(0, equals);
  const std::string text = assignment.substr(equals + 1);
  const std::vector<std::string> parts = splitKey(key);
  YAML::Node value;
  try {
    value = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(file + ": override of key '" + key + "': the value '" + text + "' is not YAML: " + e.msg);
  }
  // Walk with reset(): assigning one yaml-cpp Node to another would overwrite the node, not rebind.
  YAML::Node node;
  node.reset(root);
  std::string walked;
  for (size_t i = 0; i < parts.size(); ++i) {
    const std::string& part = parts[i];
    const bool last = i + 1 == parts.size();
    const std::string here = walked.empty() ? part : walked + "." + part;
    if (node.IsMap()) {
      if (!node[part].IsDefined() && !last)
        throw std::invalid_argument(file + ": override of key '" + key + "': '" + here + "' does not exist in the file");
      if (last) {
        node[part] = value;
        return;
      }
      YAML::Node next = node[part];
      node.reset(next);
    } else if (node.IsSequence()) {
      size_t index = 0;
      if (!sequenceIndex(node, part, index))
        throw std::invalid_argument(file + ": override of key '" + key + "': '" + here + "' is not an element of the list '" +
                                    walked + "' of " + std::to_string(node.size()));
      if (last) {
        node[index] = value;
        return;
      }
      YAML::Node next = node[index];
      node.reset(next);
    } else {
      throw std::invalid_argument(file + ": override of key '" + key + "': '" + walked + "' is a value, not a map or list");
    }
    walked = here;
  }
}

// --- conversion ----------------------------------------------------------------------------------

std::string directoryOf(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? "." : path.substr(0, slash);
}
std::string stemOf(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
  const size_t dot = name.find_last_of('.');
  return dot == std::string::npos ? name : name.substr(0, dot);
}
// A regular file only: opening a FIFO would block, and a device could be read for ever.
bool readable(const std::string& path) {
  std::error_code error;
  return std::filesystem::is_regular_file(path, error) && std::ifstream(path).good();
}

// A model path relative to the scenario file's directory, or absolute. Nothing else is searched: the
// installed package keeps the source tree's layout (share/cfmpc/models beside
// share/cfmpc/examples/scenarios), so that a shipped file's relative path holds in both.
std::string resolveModel(const Field& field, const std::string& file) {
  const std::string name = field.text("a URDF path");
  const std::string path = !name.empty() && name[0] == '/' ? name : directoryOf(file) + "/" + name;
  if (!readable(path)) field.fail("a readable URDF file (looked in " + path + ")");
  return path;
}

// A link: its index 1..n or its name in the model.
int readLink(const Field& field, const Model& model) {
  std::vector<std::string> names;
  for (int k = 1; k <= model.nq(); ++k) names.push_back(model.link(k).name);
  const std::string expected = "a link 1.." + std::to_string(model.nq()) + " or one of " + join(names);
  int index = 0;
  try {
    index = field.integer(expected);
  } catch (const std::invalid_argument&) {
    const std::string name = field.text(expected);
    const auto found = std::find(names.begin(), names.end(), name);
    if (found == names.end()) field.fail(expected);
    return static_cast<int>(found - names.begin()) + 1;
  }
  if (index < 1 || index > model.nq()) field.fail(expected);
  return index;
}
std::vector<int> readLinks(const Field& field, const Model& model) {
  std::vector<int> links;
  for (const Field& item : field.items("a list of links")) links.push_back(readLink(item, model));
  return links;
}

std::vector<int> readAxes(const Field& field) {
  std::vector<int> axes;
  for (const Field& item : field.items("a list of axes x, y, z"))
    axes.push_back(item.choice<int>({{"x", 0}, {"y", 1}, {"z", 2}}));
  return axes;
}

Eigen::Matrix3d rotationFromRpy(const Eigen::Vector3d& rpy) {
  return (Eigen::AngleAxisd(rpy(2), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(rpy(1), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy(0), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

MotionWeights readWeights(const Field& f) {
  f.expectMap({"position", "orientation", "velocity", "state_limits", "posture"});
  MotionWeights w;
  if (f.has("position")) w.position = f["position"].nonNegative("");
  if (f.has("orientation")) w.orientation = f["orientation"].nonNegative("");
  if (f.has("velocity")) w.velocity = f["velocity"].nonNegative("");
  if (f.has("state_limits")) w.state_limits = f["state_limits"].nonNegative("");
  if (f.has("posture")) w.posture = f["posture"].nonNegative("");
  return w;
}

// `stiffness: mujoco_default` is MuJoCo's own rigid contact (ContactMaterial::engine_default); a
// material that names no friction_coefficient is frictionless on every engine.
ContactMaterial readMaterial(const Field& f) {
  f.expectMap({"stiffness", "damping", "friction_coefficient"});
  ContactMaterial m;
  const Field stiffness = f["stiffness"];
  if (stiffness.text("a finite number > 0 N/m, or mujoco_default") == "mujoco_default") {
    m.engine_default = true;
    if (f.has("damping")) f["damping"].fail("no damping with stiffness: mujoco_default (MuJoCo's own contact has its own)");
  } else {
    m.stiffness = stiffness.positive(" N/m, or mujoco_default");
  }
  if (f.has("damping")) m.damping = f["damping"].nonNegative(" N s/m");
  if (f.has("friction_coefficient")) m.friction_coefficient = f["friction_coefficient"].nonNegative("");
  return m;
}

ContactEstimatorPerformance readEstimator(const Field& f, ContactEstimatorPerformance performance) {
  f.expectMap({"rate", "latency", "point_rmse", "force_rmse"});
  if (f.has("rate")) performance.rate = f["rate"].positive(" Hz");
  performance.latency = f.has("latency") ? f["latency"].nonNegative(" s") : 1.0 / performance.rate;
  if (f.has("point_rmse")) performance.point_rmse = f["point_rmse"].nonNegative(" m");
  if (f.has("force_rmse")) performance.force_rmse = f["force_rmse"].nonNegative(" N");
  return performance;
}

// `control_period` [s]: the plant's, at which the observer samples.
void readProprioceptive(const Field& f, int n, double control_period, ProprioceptiveFeedbackSettings& p) {
  f.expectMap({"observer_gain", "rate", "latency", "position_noise", "velocity_noise", "torque_noise", "max_contacts",
               "particles_per_contact", "exploration_particles_per_link", "friction_coefficient", "residual_floor",
               "detection_threshold", "new_contact_gain", "removal_gain", "force_prior", "distal_link_penalty", "link_penalty",
               "point_refinement", "point_memory", "memory", "settle_time", "tare_time", "base_sensor", "base_force_noise",
               "base_moment_noise", "base_force_floor", "base_moment_floor", "base_force_offset", "base_moment_offset"});
  ContactParticleFilterSettings& l = p.localizer;
  if (f.has("observer_gain")) {
    p.observer.gain = f["observer_gain"].positive(" 1/s");
    // K_O Δ < 1 keeps the discrete residual monotone (estimation/momentum_observer.hpp).
    if (p.observer.gain * control_period >= 1.0)
      f["observer_gain"].fail("a gain < " + std::to_string(std::lround(1.0 / control_period)) +
                              " 1/s (gain × control period < 1)");
  }
  if (f.has("tare_time")) {
    p.tare_time = f["tare_time"].nonNegative(" s");
    const double shortest = p.observerSettleTime() + control_period;
    if (p.tare_time != 0.0 && p.tare_time < shortest)
      f["tare_time"].fail("0 (no tare) or >= 5/observer_gain + one control period = " + std::to_string(shortest) + " s");
  }
  if (f.has("rate")) p.rate = f["rate"].positive(" Hz");
  p.latency = f.has("latency") ? f["latency"].nonNegative(" s") : 1.0 / p.rate;
  if (f.has("position_noise")) p.position_noise = f["position_noise"].nonNegative(" rad");
  if (f.has("velocity_noise")) p.velocity_noise = f["velocity_noise"].nonNegative(" rad/s");
  if (f.has("torque_noise")) p.torque_noise = f["torque_noise"].nonNegative(" N m");
  if (f.has("base_sensor")) p.base_sensor = f["base_sensor"].boolean();
  if (f.has("base_force_noise")) p.base_force_noise = f["base_force_noise"].nonNegative(" N");
  if (f.has("base_moment_noise")) p.base_moment_noise = f["base_moment_noise"].nonNegative(" N m");
  if (f.has("base_force_floor")) p.base_force_floor = f["base_force_floor"].nonNegative(" N");
  if (f.has("base_moment_floor")) p.base_moment_floor = f["base_moment_floor"].nonNegative(" N m");
  if (f.has("base_force_offset")) p.base_force_offset = f["base_force_offset"].nonNegative(" N");
  if (f.has("base_moment_offset")) p.base_moment_offset = f["base_moment_offset"].nonNegative(" N m");
  if (f.has("max_contacts")) l.max_contacts = f["max_contacts"].integerIn(1, 7);
  if (f.has("particles_per_contact")) l.particles_per_contact = f["particles_per_contact"].integerIn(2, 100000);
  if (f.has("exploration_particles_per_link"))
    l.exploration_particles_per_link = f["exploration_particles_per_link"].integerIn(1, 100000);
  if (f.has("friction_coefficient")) l.friction_coefficient = f["friction_coefficient"].nonNegative("");
  if (f.has("residual_floor")) p.residual_floor = f["residual_floor"].nonNegative(" N m");
  if (f.has("detection_threshold")) l.detection_threshold = f["detection_threshold"].positive("");
  if (f.has("new_contact_gain")) l.new_contact_gain = f["new_contact_gain"].positive("");
  if (f.has("removal_gain")) l.removal_gain = f["removal_gain"].nonNegative("");
  if (l.removal_gain > l.new_contact_gain)
    f[f.has("removal_gain") ? "removal_gain" : "new_contact_gain"].fail("removal_gain <= new_contact_gain (else a contact just found is dropped)");
  if (f.has("force_prior")) l.force_prior = f["force_prior"].positive(" N");
  if (f.has("distal_link_penalty")) l.distal_link_penalty = f["distal_link_penalty"].nonNegative("");
  if (f.has("link_penalty")) l.link_penalty = f["link_penalty"].jointValues(n, "");
  if (f.has("point_refinement")) l.point_refinement = f["point_refinement"].nonNegative(" m");
  if (f.has("point_memory")) l.point_memory = f["point_memory"].positive(" s");
  if (f.has("memory")) l.memory = f["memory"].positive(" s");
  if (f.has("settle_time")) l.settle_time = f["settle_time"].nonNegative(" s");
}

void readController(const Field& f, const Model& model, Scenario& s) {
  f.expectMap({"horizon", "time_step", "integrator", "end_effector_frame", "solver_iterations", "environment_stiffness",
               "use_contact_feedback", "contact_model", "force_direction_time_constant", "feedback_policy", "update_mode", "warm_start",
               "running", "terminal", "control_weight", "control_reference", "position_limit_margin",
               "velocity_limit_margin", "posture_reference", "barrier", "regulation", "feedback_limits"});
  ControllerSettings& c = s.controller;
  ContactOcpSettings& o = c.ocp;
  o.horizon = f["horizon"].integerIn(1, kMaxHorizon);
  o.time_step = f["time_step"].positive(" s");
  if (f.has("integrator"))
    o.integrator = f["integrator"].choice<EulerIntegrator>(
        {{"semi_implicit", EulerIntegrator::SemiImplicit}, {"explicit", EulerIntegrator::Explicit}});
  if (f.has("end_effector_frame")) {
    o.end_effector_frame = f["end_effector_frame"].text("a frame name");
    if (!model.hasFrame(o.end_effector_frame)) f["end_effector_frame"].fail("a frame of the model '" + model.name() + "'");
  } else {
    o.end_effector_frame = model.frame(model.tipFrameIndex()).name;  // the chain's tip, e.g. its flange
  }
  c.solver.max_iterations = f["solver_iterations"].integerIn(1, kMaxSolverIterations);
  c.environment_stiffness = f["environment_stiffness"].positive(" N/m");
  if (f.has("use_contact_feedback")) c.use_contact_feedback = f["use_contact_feedback"].boolean();
  if (f.has("force_direction_time_constant"))
    c.force_direction_time_constant = f["force_direction_time_constant"].nonNegative(" s");
  if (f.has("contact_model")) {
    const Field m = f["contact_model"];
    m.expectMap({"smoothing_force", "persistence", "estimate_stiffness", "prior_force", "maximum_step_frequency",
                 "friction_coefficient", "tangential_stiffness_ratio", "maximum_stick_ratio", "sliding_speed"});
    ContactModelSettings& cm = c.contact_model;
    if (m.has("smoothing_force")) cm.smoothing_force = m["smoothing_force"].nonNegative(" N");
    if (m.has("persistence")) {
      cm.persistence = m["persistence"].nonNegative(" s");
      if (cm.persistence > 0.0 && cm.smoothing_force == 0.0)
        m["persistence"].fail("0 unless contact_model.smoothing_force > 0 (a persisting spring must be one-sided)");
    }
    if (m.has("estimate_stiffness")) cm.estimate_stiffness = m["estimate_stiffness"].boolean();
    if (m.has("prior_force")) cm.prior_force = m["prior_force"].positive(" N");
    if (m.has("maximum_step_frequency")) cm.maximum_step_frequency = m["maximum_step_frequency"].positive("");
    if (m.has("friction_coefficient")) {
      cm.friction_coefficient = m["friction_coefficient"].nonNegative("");
      if (cm.friction_coefficient > 0.0 && cm.smoothing_force == 0.0)
        m["friction_coefficient"].fail("0 unless contact_model.smoothing_force > 0 (a friction cone needs a one-sided spring)");
    }
    if (m.has("tangential_stiffness_ratio")) cm.tangential_stiffness_ratio = m["tangential_stiffness_ratio"].positive("");
    if (m.has("sliding_speed")) cm.sliding_speed = m["sliding_speed"].nonNegative(" m/s");
    if (m.has("maximum_stick_ratio")) {
      cm.maximum_stick_ratio = m["maximum_stick_ratio"].positive("");
      if (cm.maximum_stick_ratio >= 1.0) m["maximum_stick_ratio"].fail("a fraction in (0, 1)");
    }
  }
  if (f.has("feedback_policy")) s.feedback_policy = f["feedback_policy"].boolean();
  if (f.has("warm_start"))
    c.warm_start = f["warm_start"].choice<WarmStart>(
        {{"interpolated", WarmStart::Interpolated}, {"previous_solution", WarmStart::PreviousSolution}});
  if (f.has("update_mode"))
    s.update_mode = f["update_mode"].choice<UpdateMode>({{"lock_step", UpdateMode::LockStep}, {"real_time", UpdateMode::RealTime}});
  o.running = readWeights(f["running"]);
  o.terminal = readWeights(f["terminal"]);
  // q_ref of the posture term: where the scenario starts unless given.
  o.posture_reference = f.has("posture_reference") ? f["posture_reference"].vector(model.nq(), " rad") : s.initial_q;
  if (f.has("control_weight")) o.control_weight = f["control_weight"].nonNegative("");
  if (f.has("control_reference"))
    o.control_reference_is_gravity = f["control_reference"].choice<bool>({{"gravity", true}, {"zero", false}});
  if (f.has("position_limit_margin")) o.position_limit_margin = f["position_limit_margin"].nonNegative(" rad");
  if (f.has("velocity_limit_margin")) {
    o.velocity_limit_margin = f["velocity_limit_margin"].nonNegative("");
    if (o.velocity_limit_margin >= 1.0) f["velocity_limit_margin"].fail("a fraction in [0, 1)");
  }
  if (f.has("barrier")) {
    const Field b = f["barrier"];
    b.expectMap({"weight", "links", "maximum_force", "smoothing_scale", "form", "on_terminal"});
    ContactForceBarrierSettings& bs = o.barrier;
    bs.weight = b["weight"].nonNegative("");
    bs.links = readLinks(b["links"], model);
    bs.maximum_force = b["maximum_force"].positive(" N");
    if (b.has("smoothing_scale")) {
      bs.smoothing_scale = b["smoothing_scale"].number("a number in (0, 1)");
      if (!(bs.smoothing_scale > 0.0 && bs.smoothing_scale < 1.0)) b["smoothing_scale"].fail("a number in (0, 1)");
    }
    if (b.has("form"))
      bs.form = b["form"].choice<ForceBarrierForm>(
          {{"paper", ForceBarrierForm::Paper}, {"continuously_differentiable", ForceBarrierForm::ContinuouslyDifferentiable}});
    if (b.has("on_terminal")) bs.on_terminal = b["on_terminal"].boolean();
  }
  if (f.has("regulation")) {
    const Field r = f["regulation"];
    r.expectMap({"weight", "links", "selection", "desired_force", "on_terminal"});
    ContactForceRegulationSettings& rs = o.regulation;
    rs.weight = r["weight"].nonNegative("");
    rs.links = readLinks(r["links"], model);
    rs.selection = r["selection"].vector3(" (the diagonal of A_d)").asDiagonal();
    rs.desired_force = r["desired_force"].vector3(" N");
    if (r.has("on_terminal")) rs.on_terminal = r["on_terminal"].boolean();
  }
  if (f.has("feedback_limits")) {
    const Field l = f["feedback_limits"];
    l.expectMap({"minimum_force", "maximum_force", "maximum_distance_from_link"});
    if (l.has("minimum_force")) c.feedback_limits.minimum_force = l["minimum_force"].nonNegative(" N");
    if (l.has("maximum_force")) c.feedback_limits.maximum_force = l["maximum_force"].positive(" N");
    if (l.has("maximum_distance_from_link"))
      c.feedback_limits.maximum_distance_from_link = l["maximum_distance_from_link"].positive(" m");
  }
}

// Positions of the references are world coordinates, or offsets from the end effector at q₀.
void readReference(const Field& f, const Model& model, Scenario& s) {
  f.expectMap({"origin", "orientation", "segments"});
  Data data(model);
  forwardKinematics(model, data, s.initial_q);
  const Transform initial = framePlacement(model, data, model.frameIndex(s.controller.ocp.end_effector_frame));
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  if (f.has("origin") &&
      f["origin"].choice<bool>({{"world", false}, {"initial_end_effector", true}}))
    origin = initial.translation;
  Eigen::Matrix3d orientation = initial.rotation;
  if (f.has("orientation")) {
    const Field o = f["orientation"];
    o.expectMap({"rpy"});
    orientation = rotationFromRpy(o["rpy"].vector3(" rad"));
  }
  double previous_end = -std::numeric_limits<double>::infinity();
  for (const Field& seg : f["segments"].items("a list of segments")) {
    seg.expectMap({"kind", "start", "end", "position", "from", "to", "center", "radius", "axis_u", "axis_w", "phase", "laps",
                   "contact_force"});
    using Kind = PiecewiseTrajectory::Kind;
    PiecewiseTrajectory::Segment g;
    g.kind = seg["kind"].choice<Kind>({{"hold", Kind::Hold}, {"line", Kind::Line}, {"circle", Kind::Circle}});
    g.start = seg["start"].nonNegative(" s");
    g.end = seg["end"].number("a finite number >= start");
    if (g.end < g.start) seg["end"].fail("a number >= start " + std::to_string(g.start) + " s");
    if (g.start < previous_end) seg["start"].fail("a time >= the previous segment's end " + std::to_string(previous_end) + " s");
    previous_end = g.end;
    g.orientation = orientation;
    g.contact_force = seg.has("contact_force") ? Eigen::Vector3d(seg["contact_force"].vector3(" N"))
                                               : s.controller.ocp.regulation.desired_force;
    const auto forbid = [&](std::initializer_list<const char*> keys) {
      for (const char* k : keys)
        if (seg.has(k)) seg[k].fail(std::string("no '") + k + "' in a segment of this kind (remove it)");
    };
    switch (g.kind) {
      case Kind::Hold:
        forbid({"from", "to", "center", "radius", "axis_u", "axis_w", "phase", "laps"});
        g.from = origin + seg["position"].vector3(" m");
        break;
      case Kind::Line:
        forbid({"position", "center", "radius", "axis_u", "axis_w", "phase", "laps"});
        g.from = origin + seg["from"].vector3(" m");
        g.to = origin + seg["to"].vector3(" m");
        break;
      case Kind::Circle: {
        forbid({"position", "from", "to"});
        g.center = origin + seg["center"].vector3(" m");
        g.radius = seg["radius"].positive(" m");
        if (seg.has("axis_u")) g.axis_u = seg["axis_u"].vector3();
        if (seg.has("axis_w")) g.axis_w = seg["axis_w"].vector3();
        if (std::abs(g.axis_u.norm() - 1.0) > 1e-9 || std::abs(g.axis_w.norm() - 1.0) > 1e-9 ||
            std::abs(g.axis_u.dot(g.axis_w)) > 1e-9)
          seg.optional("axis_w").fail("axis_u and axis_w orthonormal");
        if (seg.has("phase")) g.phase = seg["phase"].number();
        if (seg.has("laps")) g.laps = seg["laps"].positive(" turns");
        break;
      }
    }
    s.reference.push_back(g);
  }
  if (s.reference.empty()) f["segments"].fail("at least one segment");
}

// An obstacle's `type` in a file; a box and a sphere are both Obstacle::Kind::Solid.
enum class ObstacleType { Plane, Box, Sphere };

Obstacle readObstacle(const Field& f) {
  f.expectMap({"name", "type", "center", "point", "normal", "half_extents", "rpy", "radius", "material"});
  const std::string name = f["name"].text("a name");
  const ContactMaterial material = readMaterial(f["material"]);
  switch (f["type"].choice<ObstacleType>({{"plane", ObstacleType::Plane}, {"box", ObstacleType::Box}, {"sphere", ObstacleType::Sphere}})) {
    case ObstacleType::Plane: {
      const Eigen::Vector3d normal = f["normal"].vector3();
      if (normal.norm() < 1e-9) f["normal"].fail("a non-zero direction");
      return Obstacle::plane(name, f["point"].vector3(" m"), normal, material);
    }
    case ObstacleType::Box: {
      const Eigen::Vector3d half = f["half_extents"].vector3(" m");
      if (!(half.array() > 0.0).all()) f["half_extents"].fail("3 numbers > 0 m");
      const Eigen::Matrix3d rotation = f.has("rpy") ? rotationFromRpy(f["rpy"].vector3(" rad")) : Eigen::Matrix3d::Identity();
      return Obstacle::box(name, f["center"].vector3(" m"), rotation, half, material);
    }
    case ObstacleType::Sphere:
      return Obstacle::sphere(name, f["center"].vector3(" m"), f["radius"].positive(" m"), material);
  }
  f.fail("an obstacle");
}

ScenarioHand readHand(const Field& f, const Model& model) {
  f.expectMap({"link", "radius", "material", "interpolation", "path"});
  ScenarioHand h;
  h.link = readLink(f["link"], model);
  h.radius = f["radius"].positive(" m");
  h.material = readMaterial(f["material"]);
  if (f.has("interpolation"))
    h.interpolation = f["interpolation"].choice<HandInterpolation>({{"smooth", HandInterpolation::Smooth}, {"linear", HandInterpolation::Linear}});
  double previous = -std::numeric_limits<double>::infinity();
  for (const Field& w : f["path"].items("a list of waypoints {time, position}")) {
    w.expectMap({"time", "position"});
    HandWaypoint p;
    p.time = w["time"].number();
    if (!(p.time > previous)) w["time"].fail("a time > the previous waypoint's " + std::to_string(previous) + " s");
    previous = p.time;
    p.position = w["position"].vector3(" m");
    h.path.push_back(p);
  }
  if (h.path.empty()) f["path"].fail("at least one waypoint");
  return h;
}

void readPhases(const Field& f, const Model& model, Scenario& s) {
  f.expectMap({"body_links", "phases"});
  s.body_links = readLinks(f["body_links"], model);
  if (!f.has("phases")) return;
  for (const Field& p : f["phases"].items("a list of phases")) {
    p.expectMap({"name", "start", "end", "position_axes", "force_link", "force_axes", "human_link"});
    ScenarioPhase phase;
    phase.name = p["name"].text("a name");
    for (const ScenarioPhase& other : s.phases)
      if (other.name == phase.name) p["name"].fail("a name not used by another phase");
    phase.start = p["start"].nonNegative(" s");
    phase.end = p["end"].number();
    if (!(phase.end > phase.start)) p["end"].fail("a time > start " + std::to_string(phase.start) + " s");
    if (phase.end > s.duration + 1e-9) p["end"].fail("a time <= the duration " + std::to_string(s.duration) + " s");
    if (p.has("position_axes")) phase.position_axes = readAxes(p["position_axes"]);
    if (p.has("force_link")) phase.force_link = readLink(p["force_link"], model);
    if (p.has("force_axes")) phase.force_axes = readAxes(p["force_axes"]);
    if (p.has("human_link")) phase.human_link = readLink(p["human_link"], model);
    s.phases.push_back(phase);
  }
}

// A configuration [rad], nq values within the model's joint limits.
Eigen::VectorXd readJointPositions(const Field& f, const Model& model) {
  const Eigen::VectorXd q = f.vector(model.nq(), " rad");
  for (int i = 0; i < model.nq(); ++i)
    if (q(i) < model.positionLower()(i) || q(i) > model.positionUpper()(i))
      f.fail("joint positions within the limits of the model; joint " + std::to_string(i + 1) + " is outside [" +
             std::to_string(model.positionLower()(i)) + ", " + std::to_string(model.positionUpper()(i)) + "]");
  return q;
}

// disturbance: the offset-free MPC's estimate of the torque the model does not explain
// (estimation/disturbance_estimator.hpp); present and enabled, the runner feeds it to the controller.
void readDisturbance(const Field& f, const Model& model, Scenario& s) {
  f.expectMap({"enabled", "observer_gain", "gravity_links", "payload_link", "mass_tolerance", "center_tolerance",
               "payload_mass_prior", "payload_moment_prior", "torque_noise", "memory", "remainder_time_constant",
               "tare_time", "contact_hold", "surprise", "learning_speed", "output_time_constant", "significance",
               "learn_in_contact", "learn_after_tare", "calibration", "joint_torque_feedback"});
  DisturbanceEstimatorSettings& d = s.disturbance;
  s.disturbance_estimation = f.has("enabled") ? f["enabled"].boolean() : true;
  if (f.has("observer_gain")) {
    d.observer.gain = f["observer_gain"].positive(" 1/s");
    if (d.observer.gain * s.plant.control_period >= 1.0)
      f["observer_gain"].fail("a gain < " + std::to_string(std::lround(1.0 / s.plant.control_period)) +
                              " 1/s (gain × control period < 1)");
  }
  if (f.has("gravity_links")) d.gravity.links = readLinks(f["gravity_links"], model);
  for (size_t i = 0; i < d.gravity.links.size(); ++i)
    if (std::count(d.gravity.links.begin(), d.gravity.links.end(), d.gravity.links[i]) > 1)
      f["gravity_links"].fail("links listed once each");
  if (f.has("payload_link")) {
    d.gravity.payload_link = readLink(f["payload_link"], model);
    if (std::find(d.gravity.links.begin(), d.gravity.links.end(), d.gravity.payload_link) == d.gravity.links.end())
      f["payload_link"].fail("one of gravity_links");
  }
  if (f.has("mass_tolerance")) d.gravity.mass_tolerance = f["mass_tolerance"].nonNegative("");
  if (f.has("center_tolerance")) d.gravity.center_tolerance = f["center_tolerance"].nonNegative(" m");
  if (f.has("payload_mass_prior")) d.gravity.payload_mass_prior = f["payload_mass_prior"].positive(" kg");
  if (f.has("payload_moment_prior")) d.gravity.payload_moment_prior = f["payload_moment_prior"].positive(" kg m");
  if (f.has("torque_noise")) d.gravity.torque_noise = f["torque_noise"].positive(" N m");
  if (f.has("memory")) d.gravity.memory = f["memory"].nonNegative(" s");
  if (f.has("remainder_time_constant")) d.remainder_time_constant = f["remainder_time_constant"].nonNegative(" s");
  if (f.has("tare_time")) d.tare_time = f["tare_time"].nonNegative(" s");
  if (f.has("contact_hold")) d.contact_hold = f["contact_hold"].nonNegative(" s");
  if (f.has("surprise")) d.surprise = f["surprise"].positive(" N m");
  if (f.has("learning_speed")) d.learning_speed = f["learning_speed"].positive(" rad/s");
  if (f.has("learn_in_contact")) d.learn_in_contact = f["learn_in_contact"].boolean();
  // Proprioceptive feedback may miss a contact, which would then be learned as the model's error.
  d.learn_after_tare = f.has("learn_after_tare") ? f["learn_after_tare"].boolean()
                                                 : s.plant.feedback.mode != FeedbackMode::Proprioceptive;
  if (f.has("output_time_constant")) d.output_time_constant = f["output_time_constant"].nonNegative(" s");
  if (f.has("significance")) d.significance = f["significance"].nonNegative(" standard deviations");
  d.observer.sample_period = s.plant.control_period;
  if (f.has("calibration")) {
    const Field c = f["calibration"];
    c.expectMap({"poses", "move_time", "settle_time", "average_time", "rest_speed", "maximum_hold"});
    if (d.gravity.links.empty()) c.fail("gravity_links to identify (disturbance.gravity_links is empty)");
    GravityCalibrationSettings& g = s.gravity_calibration;
    for (const Field& pose : c["poses"].items("a list of poses")) g.poses.push_back(readJointPositions(pose, model));
    if (g.poses.empty()) c["poses"].fail("at least one pose");
    if (c.has("move_time")) g.move_time = c["move_time"].positive(" s");
    if (c.has("settle_time")) g.settle_time = c["settle_time"].nonNegative(" s");
    if (c.has("average_time")) g.average_time = c["average_time"].positive(" s");
    if (c.has("rest_speed")) g.rest_speed = c["rest_speed"].positive(" rad/s");
    if (c.has("maximum_hold")) g.maximum_hold = c["maximum_hold"].positive(" s");
    if (g.maximum_hold < g.settle_time + g.average_time)
      c.fail("maximum_hold >= settle_time + average_time (" + std::to_string(g.settle_time + g.average_time) + " s)");
  }
  if (f.has("joint_torque_feedback") && s.disturbance_estimation) {
    const Field j = f["joint_torque_feedback"];
    j.expectMap({"time_constant", "limit"});
    JointTorqueFeedbackSettings t;
    if (j.has("time_constant")) t.time_constant = j["time_constant"].nonNegative(" s");
    if (j.has("limit")) t.limit = j["limit"].positive(" N m");
    t.sample_period = s.plant.control_period;
    s.joint_torque_feedback = t;
  }
  // The proprioceptive channel's tare identifies the same links: one model of the arm for both.
  if (s.disturbance_estimation) s.plant.feedback.proprioceptive.gravity = d.gravity;
}

// plant: the engine, its sub-steps, and the model errors only the plant sees (sim/model_errors.hpp).
void readPlant(const Field& p, const Model& model, Scenario& s) {
  p.expectMap({"engine", "sub_steps", "joint_damping", "armature", "friction_loss", "mass_scale", "link_mass_scale",
               "payload", "mujoco", "sensing"});
  const int n = model.nv();
  if (p.has("engine")) s.plant_engine = p["engine"].choice<PlantEngine>({{"builtin", PlantEngine::Builtin}, {"mujoco", PlantEngine::Mujoco}});
  if (p.has("sub_steps")) s.plant.sub_steps = p["sub_steps"].integerIn(1, PlantSettings::kMaximumSubSteps);
  ModelErrors& e = s.plant.model_errors;
  if (p.has("joint_damping")) e.joint_damping = p["joint_damping"].jointValues(n, " N m s/rad");
  if (p.has("armature")) e.armature = p["armature"].jointValues(n, " kg m^2");
  if (p.has("friction_loss")) e.friction_loss = p["friction_loss"].jointValues(n, " N m");
  if (p.has("mass_scale")) {
    const std::string expected = "a number in (0, " + shortNumber(ModelErrors::kMaximumMassScale) + "]";
    e.mass_scale = p["mass_scale"].number(expected);
    if (!(e.mass_scale > 0.0 && e.mass_scale <= ModelErrors::kMaximumMassScale)) p["mass_scale"].fail(expected);
  }
  if (p.has("link_mass_scale")) {
    e.link_mass_scale = p["link_mass_scale"].jointValues(n, "");
    for (int i = 0; i < n; ++i)
      if (!(e.link_mass_scale(i) > 0.0 && e.link_mass_scale(i) <= ModelErrors::kMaximumMassScale))
        p["link_mass_scale"].fail("numbers in (0, " + shortNumber(ModelErrors::kMaximumMassScale) + "] (link " +
                                  std::to_string(i + 1) + "'s is " + shortNumber(e.link_mass_scale(i)) + ")");
  }
  if (p.has("payload")) {
    const Field payload = p["payload"];
    payload.expectMap({"mass", "center", "frame"});
    e.payload_mass = payload["mass"].nonNegative(" kg");
    if (payload.has("center")) e.payload_center = payload["center"].vector3(" m");
    e.payload_frame = payload.has("frame") ? payload["frame"].text("a frame of the model") : s.controller.ocp.end_effector_frame;
    if (payload.has("frame") && !model.hasFrame(e.payload_frame)) payload["frame"].fail("a frame of the model '" + model.name() + "'");
  }
  if (p.has("mujoco")) {
    const Field m = p["mujoco"];
    m.expectMap({"impedance", "noslip_iterations"});
    if (m.has("noslip_iterations")) s.mujoco_noslip_iterations = m["noslip_iterations"].integerIn(0, 1000);
    if (m.has("impedance")) {
      const double lowest = MujocoPlantSettings::kMinimumImpedance, highest = MujocoPlantSettings::kMaximumImpedance;
      const std::string expected = "a number in [" + shortNumber(lowest) + ", " + shortNumber(highest) + "]";
      s.mujoco_impedance = m["impedance"].number(expected);
      if (!(s.mujoco_impedance >= lowest && s.mujoco_impedance <= highest)) m["impedance"].fail(expected);
    }
  }
  if (p.has("sensing")) {
    const Field sensing = p["sensing"];
    sensing.expectMap({"resolution", "noise", "velocity_cutoff", "seed"});
    s.sensed_state = true;
    if (sensing.has("resolution")) s.encoder.resolution = sensing["resolution"].nonNegative(" rad");
    if (sensing.has("noise")) s.encoder.noise = sensing["noise"].nonNegative(" rad");
    if (sensing.has("seed")) {
      const int seed = sensing["seed"].integer("an integer >= 0");
      if (seed < 0) sensing["seed"].fail("an integer >= 0");
      s.encoder.seed = static_cast<std::uint64_t>(seed);
    }
    s.velocity_filter.sample_period = s.plant.control_period;
    if (sensing.has("velocity_cutoff")) {
      const double nyquist = 0.5 / s.plant.control_period;
      const std::string expected = "a number in (0, " + shortNumber(nyquist) + "] Hz (the control rate's Nyquist frequency)";
      s.velocity_filter.cutoff_frequency = sensing["velocity_cutoff"].number(expected);
      if (!(s.velocity_filter.cutoff_frequency > 0.0 && s.velocity_filter.cutoff_frequency <= nyquist))
        sensing["velocity_cutoff"].fail(expected);
    }
  }
  // The built-in plant's joint model has viscous damping only (sim/rigid_body_plant.hpp).
  if (s.plant_engine == PlantEngine::Builtin) {
    const auto unmodelled = [&](const char* key, const Eigen::VectorXd& values) {
      if ((values.array() > 0.0).any()) p[key].fail("0 on the built-in plant, which does not model it (plant.engine: mujoco does)");
    };
    unmodelled("armature", e.armature);
    unmodelled("friction_loss", e.friction_loss);
  }
}

Scenario convert(const Field& root, const std::string& file) {
  root.expectMap({"name", "model", "duration", "initial_q", "initial_v", "controller", "disturbance", "reference", "world",
                  "feedback", "plant", "metrics", "log_every"});
  Scenario s;
  s.file = file;
  s.name = root.has("name") ? root["name"].text("a name") : stemOf(file);
  s.model_path = resolveModel(root["model"], file);
  const Model model = loadUrdf(s.model_path);
  const int n = model.nq();
  s.duration = root["duration"].positive(" s");
  if (s.duration > kMaxDuration) root["duration"].fail("a duration <= " + std::to_string(static_cast<int>(kMaxDuration)) + " s");
  s.initial_q = readJointPositions(root["initial_q"], model);
  s.initial_v = root.has("initial_v") ? root["initial_v"].vector(n, " rad/s") : Eigen::VectorXd(Eigen::VectorXd::Zero(n));
  readController(root["controller"], model, s);
  readReference(root["reference"], model, s);
  if (root.has("feedback")) {
    const Field f = root["feedback"];
    f.expectMap({"mode", "single_contact", "multiple_contacts", "proprioceptive", "seed"});
    ContactFeedbackChannelSettings& c = s.plant.feedback;
    if (f.has("mode"))
      c.mode = f["mode"].choice<FeedbackMode>({{"estimator", FeedbackMode::Estimator},
                                               {"ground_truth", FeedbackMode::GroundTruth},
                                               {"proprioceptive", FeedbackMode::Proprioceptive}});
    if (f.has("single_contact")) c.single_contact = readEstimator(f["single_contact"], c.single_contact);
    if (f.has("multiple_contacts")) c.multiple_contacts = readEstimator(f["multiple_contacts"], c.multiple_contacts);
    if (f.has("proprioceptive")) readProprioceptive(f["proprioceptive"], n, s.plant.control_period, c.proprioceptive);
    if (f.has("seed")) {
      const int seed = f["seed"].integer("an integer >= 0");
      if (seed < 0) f["seed"].fail("an integer >= 0");
      c.seed = static_cast<std::uint64_t>(seed);
    }
  }
  if (root.has("plant")) readPlant(root["plant"], model, s);
  if (root.has("disturbance")) readDisturbance(root["disturbance"], model, s);
  // After the plant: on the built-in one each material must be stable at its sub-step (the
  // simulator's check, here with the key); MuJoCo's contacts are its own (mujoco_plant_settings.hpp).
  SimulatorSettings builtin;
  builtin.plant = s.plant;
  const auto stable = [&](const Field& material, const ContactMaterial& m, const std::string& owner) {
    if (s.plant_engine != PlantEngine::Builtin) return;
    try {
      checkContactStability(m, owner, builtin.plant.subStep(), builtin);
    } catch (const std::invalid_argument& e) {
      material.fail(std::string("a material the plant's sub-step integrates (") + e.what() + ")");
    }
  };
  if (root.has("world")) {
    const Field w = root["world"];
    w.expectMap({"obstacles", "hands"});
    if (w.has("obstacles"))
      for (const Field& o : w["obstacles"].items("a list of obstacles")) {
        s.obstacles.push_back(readObstacle(o));
        stable(o["material"], s.obstacles.back().material, "obstacle '" + s.obstacles.back().name + "'");
      }
    if (w.has("hands"))
      for (const Field& h : w["hands"].items("a list of hands")) {
        s.hands.push_back(readHand(h, model));
        stable(h["material"], s.hands.back().material, "human hand " + std::to_string(s.hands.size() - 1));
      }
  }
  readPhases(root["metrics"], model, s);
  if (root.has("log_every")) {
    s.log_every = root["log_every"].integer("an integer >= 1");
    if (s.log_every < 1) root["log_every"].fail("an integer >= 1");
  }
  return s;
}

Scenario fromTree(YAML::Node root, const std::string& path, const std::vector<std::string>& overrides) {
  for (const std::string& o : overrides) applyOverride(root, path, o);
  const std::string file = overrides.empty() ? path : path + " (with --set overrides)";
  try {
    return convert(Field(root, "", file), path);
  } catch (const std::invalid_argument& e) {
    const std::string message = e.what();
    // Errors raised by the library's own constructors (obstacles, hands) do not know the file.
    if (message.rfind(file, 0) == 0) throw;
    throw std::invalid_argument(file + ": " + message);
  }
}

[[noreturn]] void notYaml(const std::string& path, const YAML::Exception& e) {
  throw std::invalid_argument(path + ": is not valid YAML (line " + std::to_string(e.mark.line + 1) + "): " + e.msg);
}

}  // namespace

Scenario loadScenario(const std::string& path, const std::vector<std::string>& overrides) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw std::invalid_argument(path + ": cannot be read, expected a readable YAML scenario file");
  } catch (const YAML::Exception& e) {
    notYaml(path, e);
  }
  return fromTree(root, path, overrides);
}

Scenario loadScenarioFromString(const std::string& yaml, const std::string& source_name,
                                const std::vector<std::string>& overrides) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    notYaml(source_name, e);
  }
  return fromTree(root, source_name, overrides);
}

const char* toString(PlantEngine engine) { return engine == PlantEngine::Builtin ? "builtin" : "mujoco"; }

const char* toString(UpdateMode mode) { return mode == UpdateMode::LockStep ? "lock_step" : "real_time"; }

const char* toString(FeedbackMode mode) {
  return mode == FeedbackMode::GroundTruth ? "ground_truth" : mode == FeedbackMode::Estimator ? "estimator" : "proprioceptive";
}

}  // namespace cfmpc
