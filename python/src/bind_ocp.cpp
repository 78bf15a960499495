// The contact OCP (paper eq. 10) and what feeds it: contact feedback, the spring contacts built from
// it, the OCP's settings. Settings are plain values with nested settings as attributes:
// `settings.barrier.weight = 5` changes the settings object itself; a list attribute
// (`barrier.links`) is a copy, to be assigned as a whole.

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <memory>

#include "arrays.hpp"
#include "bindings.hpp"
#include "cfmpc/messages/contact_feedback.hpp"
#include "cfmpc/ocp/contact_feedback_check.hpp"
#include "cfmpc/ocp/contact_ocp.hpp"
#include "cfmpc/ocp/contact_set.hpp"
#include "cfmpc/ocp/spring_contact.hpp"
#include "properties.hpp"

namespace cfmpc_python {

using namespace cfmpc;

namespace {

int nodeArgument(const ContactOcp& ocp, int t) {
  if (t < 0 || t > ocp.horizon())
    throw py::value_error("t: node " + std::to_string(t) + " is not one of 0.." + std::to_string(ocp.horizon()));
  return t;
}

}  // namespace

void bindOcp(py::module_& m) {
  py::class_<ContactFeedback> feedback(m, "ContactFeedback",
                                       "Contact feedback for one link: a point and the force on the robot, world frame.");
  feedback.def(py::init<>())
      .def(py::init([](int link, py::handle point, py::handle force) {
             return ContactFeedback{link, toVector3(point, "point"), toVector3(force, "force")};
           }),
           py::arg("link"), py::arg("point"), py::arg("force"))
      .def_readwrite("link", &ContactFeedback::link)
      .def("__repr__", [](const ContactFeedback& f) {
        return "ContactFeedback(link=" + std::to_string(f.link) + ", |force|=" + std::to_string(f.force.norm()) + ")";
      });
  defArray(feedback, "point", &ContactFeedback::point);
  defArray(feedback, "force", &ContactFeedback::force);

  py::enum_<ContactFeedbackStatus>(m, "ContactFeedbackStatus")
      .value("Accepted", ContactFeedbackStatus::Accepted)
      .value("BelowForceThreshold", ContactFeedbackStatus::BelowForceThreshold)
      .value("UnknownLink", ContactFeedbackStatus::UnknownLink)
      .value("NonFinite", ContactFeedbackStatus::NonFinite)
      .value("FarFromLink", ContactFeedbackStatus::FarFromLink)
      .value("ExcessiveForce", ContactFeedbackStatus::ExcessiveForce)
      .value("DuplicateLink", ContactFeedbackStatus::DuplicateLink);

  py::class_<ContactFeedbackLimits>(m, "ContactFeedbackLimits")
      .def(py::init<>())
      .def_readwrite("minimum_force", &ContactFeedbackLimits::minimum_force)
      .def_readwrite("maximum_force", &ContactFeedbackLimits::maximum_force)
      .def_readwrite("maximum_distance_from_link", &ContactFeedbackLimits::maximum_distance_from_link);

  py::class_<SpringContact> spring(m, "SpringContact", "The spring contact lambda = K (r_env - r_c(q)) of paper eqs. 5-9.");
  spring.def(py::init<>())
      .def_static("from_feedback", &SpringContact::fromFeedback, py::arg("feedback"), py::arg("link_placement"),
                  py::arg("environment_stiffness"), py::arg("smoothing_force") = 0.0,
                  "Builds the spring from accepted feedback and the link's world placement at feedback time.")
      .def_readwrite("link", &SpringContact::link)
      .def_readwrite("environment_stiffness", &SpringContact::environment_stiffness)
      .def_readwrite("smoothing_depth", &SpringContact::smoothing_depth)
      .def_readwrite("tangential_stiffness", &SpringContact::tangential_stiffness)
      .def_readwrite("friction_coefficient", &SpringContact::friction_coefficient)
      .def_readwrite("slides", &SpringContact::slides)
      .def_property_readonly("one_sided", &SpringContact::oneSided)
      .def_property_readonly("normal", [](const SpringContact& s) { return Eigen::Vector3d(s.normal()); })
      .def("force", [](const SpringContact& s, py::handle p) { return Eigen::Vector3d(s.force(toVector3(p, "contact_point_world"))); },
           py::arg("contact_point_world"))
      .def("depth", [](const SpringContact& s, py::handle p) { return s.depth(toVector3(p, "contact_point_world")); },
           py::arg("contact_point_world"))
      .def("force_gradient",
           [](const SpringContact& s, py::handle p) { return Eigen::Matrix3d(s.forceGradient(toVector3(p, "contact_point_world"))); },
           py::arg("contact_point_world"));
  defArray(spring, "point_in_link", &SpringContact::point_in_link);
  defArray(spring, "frame_rotation", &SpringContact::frame_rotation);
  defArray(spring, "stiffness", &SpringContact::stiffness);
  defArray(spring, "environment_point", &SpringContact::environment_point);
  defArray(spring, "sliding_friction", &SpringContact::sliding_friction);

  py::class_<ContactSet>(m, "ContactSet", "At most one spring contact per link, shared by every node of the OCP.")
      .def_property_readonly("num_links", &ContactSet::numLinks)
      .def("__len__", &ContactSet::size)
      .def("set", &ContactSet::set, py::arg("contact"), "False, and no change, on a link outside 1..n.")
      .def("clear", py::overload_cast<int>(&ContactSet::clear), py::arg("link"))
      .def("clear", py::overload_cast<>(&ContactSet::clear))
      .def("is_active", &ContactSet::isActive, py::arg("link"))
      .def("on_link", &ContactSet::onLink, py::arg("link"))
      .def_property_readonly("active", [](const ContactSet& s) {
        return std::vector<SpringContact>(s.active().begin(), s.active().end());
      });

  py::enum_<EulerIntegrator>(m, "EulerIntegrator")
      .value("SemiImplicit", EulerIntegrator::SemiImplicit)
      .value("Explicit", EulerIntegrator::Explicit);
  py::enum_<ForceBarrierForm>(m, "ForceBarrierForm")
      .value("Paper", ForceBarrierForm::Paper)
      .value("ContinuouslyDifferentiable", ForceBarrierForm::ContinuouslyDifferentiable);

  py::class_<MotionWeights>(m, "MotionWeights", "Weights c of l = c |r|^2 (paper eqs. 12-16); 0 leaves a term out.")
      .def(py::init<>())
      .def(py::init([](double position, double orientation, double velocity, double state_limits, double posture) {
             return MotionWeights{position, orientation, velocity, state_limits, posture};
           }),
           py::arg("position") = 0.0, py::arg("orientation") = 0.0, py::arg("velocity") = 0.0,
           py::arg("state_limits") = 0.0, py::arg("posture") = 0.0)
      .def_readwrite("position", &MotionWeights::position)
      .def_readwrite("orientation", &MotionWeights::orientation)
      .def_readwrite("velocity", &MotionWeights::velocity)
      .def_readwrite("state_limits", &MotionWeights::state_limits)
      .def_readwrite("posture", &MotionWeights::posture);

  py::class_<ContactForceBarrierSettings>(m, "ContactForceBarrierSettings")
      .def(py::init<>())
      .def_readwrite("weight", &ContactForceBarrierSettings::weight)
      .def_readwrite("links", &ContactForceBarrierSettings::links)
      .def_readwrite("maximum_force", &ContactForceBarrierSettings::maximum_force)
      .def_readwrite("smoothing_scale", &ContactForceBarrierSettings::smoothing_scale)
      .def_readwrite("form", &ContactForceBarrierSettings::form)
      .def_readwrite("on_terminal", &ContactForceBarrierSettings::on_terminal);

  py::class_<ContactForceRegulationSettings> regulation(m, "ContactForceRegulationSettings");
  regulation.def(py::init<>())
      .def_readwrite("weight", &ContactForceRegulationSettings::weight)
      .def_readwrite("links", &ContactForceRegulationSettings::links)
      .def_readwrite("on_terminal", &ContactForceRegulationSettings::on_terminal);
  defArray(regulation, "selection", &ContactForceRegulationSettings::selection);
  defArray(regulation, "desired_force", &ContactForceRegulationSettings::desired_force);

  py::class_<ContactOcpSettings> settings(m, "ContactOcpSettings");
  settings.def(py::init<>())
      .def_readwrite("horizon", &ContactOcpSettings::horizon)
      .def_readwrite("time_step", &ContactOcpSettings::time_step)
      .def_readwrite("integrator", &ContactOcpSettings::integrator)
      .def_readwrite("end_effector_frame", &ContactOcpSettings::end_effector_frame)
      .def_readwrite("running", &ContactOcpSettings::running)
      .def_readwrite("terminal", &ContactOcpSettings::terminal)
      .def_readwrite("control_weight", &ContactOcpSettings::control_weight)
      .def_readwrite("control_reference_is_gravity", &ContactOcpSettings::control_reference_is_gravity)
      .def_readwrite("position_limit_margin", &ContactOcpSettings::position_limit_margin)
      .def_readwrite("velocity_limit_margin", &ContactOcpSettings::velocity_limit_margin)
      .def_readwrite("barrier", &ContactOcpSettings::barrier)
      .def_readwrite("regulation", &ContactOcpSettings::regulation);
  // Any length here; the OCP checks it against nq when it is weighted.
  settings.def_property(
      "posture_reference", [](const ContactOcpSettings& s) { return s.posture_reference; },
      [](ContactOcpSettings& s, py::handle v) {
        s.posture_reference = v.is_none() ? Eigen::VectorXd() : toVector(v, "posture_reference", -1);
      });

  py::class_<ContactOcp>(m, "ContactOcp", "T running nodes and a terminal node of the contact Euler action model.")
      .def(py::init([](std::shared_ptr<Model> model, const ContactOcpSettings& s) {
             if (!model) throw py::value_error("model: expected a Model, got None");
             return std::make_unique<ContactOcp>(model, s);
           }),
           py::arg("model"), py::arg("settings"))
      .def_property_readonly("horizon", &ContactOcp::horizon)
      .def_property_readonly("nx", [](ContactOcp& o) { return o.problem().nx(); })
      .def_property_readonly("nu", [](ContactOcp& o) { return o.problem().nu(0); })
      .def_property_readonly("settings", &ContactOcp::settings)
      .def_property_readonly("contacts", py::overload_cast<>(&ContactOcp::contacts), py::return_value_policy::reference_internal)
      .def("set_initial_state",
           [](ContactOcp& o, py::handle x) {
             Eigen::VectorXd state = toVector(x, "x", o.problem().nx());
             o.problem().setInitialState(state);
           },
           py::arg("x"))
      .def_property_readonly("initial_state", [](ContactOcp& o) { return Eigen::VectorXd(o.problem().initialState()); })
      .def("set_position_reference",
           [](ContactOcp& o, int t, py::handle p) { o.setPositionReference(nodeArgument(o, t), toVector3(p, "position")); },
           py::arg("t"), py::arg("position"))
      .def("set_orientation_reference",
           [](ContactOcp& o, int t, py::handle r) { o.setOrientationReference(nodeArgument(o, t), toMatrix3(r, "rotation")); },
           py::arg("t"), py::arg("rotation"))
      .def("set_desired_contact_force",
           [](ContactOcp& o, int t, py::handle f) { o.setDesiredContactForce(nodeArgument(o, t), toVector3(f, "force")); },
           py::arg("t"), py::arg("force"))
      .def("set_known_joint_torque",
           [](ContactOcp& o, py::handle tau) {
             const Eigen::VectorXd torque = toVector(tau, "torque", o.model().nv());
             if (!o.knownJointTorque().set(torque)) throw py::value_error("torque: contains NaN or infinity");
           },
           py::arg("torque"), "d: a joint torque added to the command over the whole horizon (offset-free MPC).")
      .def("clear_known_joint_torque", [](ContactOcp& o) { o.knownJointTorque().clear(); })
      .def("initial_states", [](ContactOcp& o) { return stackRows(o.problem().initialStates()); },
           "(T+1, nx): the initial state at every node, a guess.")
      .def("zero_controls", [](ContactOcp& o) { return stackRows(o.problem().zeroControls()); }, "(T, nu) zeros.")
      .def("rollout",
           [](ContactOcp& o, py::handle us) {
             const int T = o.horizon();
             const auto controls = toRows(us, "us", T, o.problem().nu(0));
             std::vector<Eigen::VectorXd> xs = o.problem().initialStates();
             const double cost = o.problem().rollout(controls, xs);
             return py::make_tuple(stackRows(xs), cost);
           },
           py::arg("us"), "(xs, cost) of the controls from the initial state.");
}

}  // namespace cfmpc_python
