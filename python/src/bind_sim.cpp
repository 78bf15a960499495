// The robot's side: true contacts, the contact-feedback channel that turns them into what a contact
// estimator would report, the world's obstacles, and the plants (the built-in simulator; any plant
// that make_plant builds from a scenario).

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <memory>
#include <vector>

#include "arrays.hpp"
#include "bindings.hpp"
#include "cfmpc/sim/contact_feedback_channel.hpp"
#include "cfmpc/sim/contact_material.hpp"
#include "cfmpc/sim/joint_encoder.hpp"
#include "cfmpc/sim/environment.hpp"
#include "cfmpc/sim/obstacle.hpp"
#include "cfmpc/sim/plant.hpp"
#include "cfmpc/sim/plant_settings.hpp"
#include "cfmpc/sim/simulator.hpp"
#include "plant_step.hpp"
#include "properties.hpp"

namespace cfmpc_python {

using namespace cfmpc;

namespace {

void resetPlant(Plant& plant, py::handle q, py::handle v, double time) {
  const Model& model = plant.model();
  const Eigen::VectorXd qv = toVector(q, "q", model.nq());
  const Eigen::VectorXd vv = v.is_none() ? Eigen::VectorXd::Zero(model.nv()) : toVector(v, "v", model.nv());
  requireFinite(qv, "q");
  requireFinite(vv, "v");
  plant.reset(qv, vv, time);
}

}  // namespace

void bindSim(py::module_& m) {
  py::class_<JointEncoderSettings>(m, "JointEncoderSettings")
      .def(py::init<>())
      .def_readwrite("resolution", &JointEncoderSettings::resolution)
      .def_readwrite("noise", &JointEncoderSettings::noise)
      .def_readwrite("seed", &JointEncoderSettings::seed);
  py::class_<JointEncoder>(m, "JointEncoder", "Joint encoders: readings on the resolution's grid, then white noise.")
      .def(py::init<int, const JointEncoderSettings&>(), py::arg("nq"), py::arg("settings") = JointEncoderSettings{})
      .def("reset", &JointEncoder::reset)
      .def(
          "read", [](JointEncoder& e, py::handle q) { return Eigen::VectorXd(e.read(toVector(q, "q", e.last().size()))); },
          py::arg("q"), "The readings of the true angles q [rad].")
      .def_property_readonly("settings", &JointEncoder::settings, py::return_value_policy::copy);

  py::class_<TrueContact> truth(m, "TrueContact", "The contact the world really makes on one link.");
  truth.def(py::init<>())
      .def_readwrite("link", &TrueContact::link)
      .def_readwrite("depth", &TrueContact::depth)
      .def_readwrite("depth_rate", &TrueContact::depth_rate)
      .def_readwrite("source", &TrueContact::source)
      .def_readwrite("pressing_sources", &TrueContact::pressing_sources);
  defArray(truth, "point", &TrueContact::point);
  defArray(truth, "point_in_link", &TrueContact::point_in_link);
  defArray(truth, "force", &TrueContact::force);
  defArray(truth, "normal", &TrueContact::normal);

  py::enum_<FeedbackMode>(m, "FeedbackMode")
      .value("GroundTruth", FeedbackMode::GroundTruth)
      .value("Estimator", FeedbackMode::Estimator)
      .value("Proprioceptive", FeedbackMode::Proprioceptive);

  py::class_<ContactEstimatorPerformance>(m, "ContactEstimatorPerformance")
      .def(py::init<>())
      .def_readwrite("rate", &ContactEstimatorPerformance::rate)
      .def_readwrite("latency", &ContactEstimatorPerformance::latency)
      .def_readwrite("point_rmse", &ContactEstimatorPerformance::point_rmse)
      .def_readwrite("force_rmse", &ContactEstimatorPerformance::force_rmse);

  // The estimator's settings (bind_estimation.cpp) and how the channel runs it.
  py::class_<ProprioceptiveFeedbackSettings, ProprioceptiveContactEstimatorSettings>(m, "ProprioceptiveFeedbackSettings")
      .def(py::init<>())
      .def_readwrite("rate", &ProprioceptiveFeedbackSettings::rate, "[Hz], localizer runs per second")
      .def_readwrite("latency", &ProprioceptiveFeedbackSettings::latency, "[s]")
      .def_readwrite("base_force_offset", &ProprioceptiveFeedbackSettings::base_force_offset, "sigma [N]")
      .def_readwrite("base_moment_offset", &ProprioceptiveFeedbackSettings::base_moment_offset, "sigma [N m]");

  py::class_<ContactFeedbackChannelSettings>(m, "ContactFeedbackChannelSettings")
      .def(py::init<>())
      .def_readwrite("mode", &ContactFeedbackChannelSettings::mode)
      .def_readwrite("proprioceptive", &ContactFeedbackChannelSettings::proprioceptive)
      .def_readwrite("single_contact", &ContactFeedbackChannelSettings::single_contact)
      .def_readwrite("multiple_contacts", &ContactFeedbackChannelSettings::multiple_contacts)
      .def_readwrite("update_period", &ContactFeedbackChannelSettings::update_period)
      .def_readwrite("seed", &ContactFeedbackChannelSettings::seed);

  // The imitated estimator (modes GroundTruth and Estimator); the proprioceptive mode needs joint
  // sensing and is reached through the plants.
  py::class_<ContactFeedbackChannel>(m, "ContactFeedbackChannel",
                                     "True contacts as a contact estimator with MCP-EP's rates, latency and noise reports them.")
      .def(py::init([](const Model& model, const ContactFeedbackChannelSettings& settings) {
             if (settings.mode == FeedbackMode::Proprioceptive)
               throw py::value_error("settings.mode: Proprioceptive needs the joint sensors of a plant; use a Simulator");
             return std::make_unique<ContactFeedbackChannel>(model, settings);
           }),
           py::arg("model"), py::arg("settings") = ContactFeedbackChannelSettings{})
      .def("reset", &ContactFeedbackChannel::reset, py::arg("time"))
      .def(
          "update",
          [](ContactFeedbackChannel& c, double time, const std::vector<TrueContact>& truth) { c.update(time, truth); },
          py::arg("time"), py::arg("truth"), "Advances the channel to `time` with the true contacts now.")
      .def_property_readonly("feedback",
                             [](const ContactFeedbackChannel& c) {
                               return std::vector<ContactFeedback>(c.feedback().begin(), c.feedback().end());
                             })
      .def("in_contact", &ContactFeedbackChannel::inContact, py::arg("link"))
      .def_property_readonly("measured_at", &ContactFeedbackChannel::measuredAt)
      .def_property_readonly("deliveries", &ContactFeedbackChannel::deliveries);

  py::class_<ContactMaterial>(m, "ContactMaterial")
      .def(py::init<>())
      .def(py::init([](double stiffness, double damping, double friction_coefficient) {
             return ContactMaterial{stiffness, damping, friction_coefficient, false};
           }),
           py::arg("stiffness"), py::arg("damping") = 50.0, py::arg("friction_coefficient") = 0.0)
      .def_readwrite("stiffness", &ContactMaterial::stiffness)
      .def_readwrite("damping", &ContactMaterial::damping)
      .def_readwrite("friction_coefficient", &ContactMaterial::friction_coefficient);

  py::class_<Obstacle>(m, "Obstacle")
      .def_readonly("name", &Obstacle::name)
      .def_readonly("material", &Obstacle::material)
      .def_static(
          "plane",
          [](const std::string& name, py::handle point, py::handle normal, const ContactMaterial& material) {
            return Obstacle::plane(name, toVector3(point, "point"), toVector3(normal, "normal"), material);
          },
          py::arg("name"), py::arg("point"), py::arg("normal"), py::arg("material") = ContactMaterial{})
      .def_static(
          "box",
          [](const std::string& name, py::handle center, py::handle rotation, py::handle half_extents,
             const ContactMaterial& material) {
            const Eigen::Matrix3d R = rotation.is_none() ? Eigen::Matrix3d::Identity() : toMatrix3(rotation, "rotation");
            return Obstacle::box(name, toVector3(center, "center"), R, toVector3(half_extents, "half_extents"), material);
          },
          py::arg("name"), py::arg("center"), py::arg("rotation") = py::none(), py::arg("half_extents"),
          py::arg("material") = ContactMaterial{})
      .def_static(
          "sphere",
          [](const std::string& name, py::handle center, double radius, const ContactMaterial& material) {
            return Obstacle::sphere(name, toVector3(center, "center"), radius, material);
          },
          py::arg("name"), py::arg("center"), py::arg("radius"), py::arg("material") = ContactMaterial{});

  py::class_<PlantSettings>(m, "PlantSettings")
      .def(py::init<>())
      .def_readwrite("control_period", &PlantSettings::control_period)
      .def_readwrite("sub_steps", &PlantSettings::sub_steps)
      .def_readwrite("feedback", &PlantSettings::feedback);

  py::class_<SimulatorSettings>(m, "SimulatorSettings")
      .def(py::init<>())
      .def_readwrite("plant", &SimulatorSettings::plant)
      .def_readwrite("smallest_effective_mass", &SimulatorSettings::smallest_effective_mass)
      .def_readwrite("stability_margin", &SimulatorSettings::stability_margin);

  py::enum_<PlantStatus>(m, "PlantStatus")
      .value("Ok", PlantStatus::Ok)
      .value("InvalidCommand", PlantStatus::InvalidCommand)
      .value("DynamicsFailed", PlantStatus::DynamicsFailed);

  py::class_<StepCopy>(m, "PlantStep", "What one control period produced (a copy).")
      .def_readonly("time", &StepCopy::time)
      .def_readonly("status", &StepCopy::status)
      .def_readonly("q", &StepCopy::q)
      .def_readonly("v", &StepCopy::v)
      .def_readonly("contacts", &StepCopy::contacts)
      .def_readonly("feedback", &StepCopy::feedback)
      .def_readonly("applied_torque", &StepCopy::applied_torque)
      .def_readonly("joint_torque", &StepCopy::joint_torque)
      .def_readonly("base_wrench", &StepCopy::base_wrench)
      .def_readonly("any_torque_clamped", &StepCopy::any_torque_clamped)
      .def_property_readonly("x", [](const StepCopy& s) {
        Eigen::VectorXd x(s.q.size() + s.v.size());
        x << s.q, s.v;
        return x;
      }, "(q, v) stacked, the controller's measured_state");

  py::class_<Plant>(m, "Plant", "Takes a joint-torque command and holds it for one control period.")
      .def_property_readonly("model", [](const Plant& p) { return std::make_shared<Model>(p.model()); },
                             "A copy of the plant's model.")
      .def_property_readonly("control_period", &Plant::controlPeriod)
      .def("reset", &resetPlant, py::arg("q"), py::arg("v") = py::none(), py::arg("time") = 0.0)
      .def(
          "step",
          [](Plant& p, py::handle command) {
            const Eigen::VectorXd u = toVector(command, "command", p.model().nv());
            const PlantStep* step = nullptr;
            {
              py::gil_scoped_release release;
              step = &p.step(u);
            }
            return copyStep(*step);
          },
          py::arg("command"), "One control period under the command [N m]; a NaN command gives status InvalidCommand.")
      .def_property_readonly("last", [](const Plant& p) { return copyStep(p.last()); });

  py::class_<Simulator, Plant>(m, "Simulator", "The built-in simulator: the arm, obstacles and a feedback channel.")
      .def(py::init([](const Model& model, std::vector<Obstacle> obstacles, const SimulatorSettings& settings) {
             return std::make_unique<Simulator>(model, Environment(std::move(obstacles)), std::vector<HumanHand>{}, settings);
           }),
           py::arg("model"), py::arg("obstacles") = std::vector<Obstacle>{}, py::arg("settings") = SimulatorSettings{})
      .def_property_readonly("time", &Simulator::time);
}

}  // namespace cfmpc_python
