// The contact-feedback MPC: its references, settings, commands, and the controller itself.
// update() runs without the GIL (it neither allocates nor touches Python objects); its arguments
// are converted and checked before, and its command copied out after.

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <memory>
#include <optional>
#include <vector>

#include "arrays.hpp"
#include "bindings.hpp"
#include "cfmpc/mpc/controller.hpp"
#include "cfmpc/mpc/reference_trajectory.hpp"
#include "properties.hpp"

namespace cfmpc_python {

using namespace cfmpc;

namespace {

using Segment = PiecewiseTrajectory::Segment;

}  // namespace

void bindController(py::module_& m) {
  py::class_<Reference> reference(m, "Reference", "End-effector position, orientation and desired contact force at one time.");
  reference.def(py::init<>());
  defArray(reference, "position", &Reference::position);
  defArray(reference, "orientation", &Reference::orientation);
  defArray(reference, "contact_force", &Reference::contact_force);

  py::class_<ReferenceTrajectory, std::shared_ptr<ReferenceTrajectory>>(m, "ReferenceTrajectory")
      .def("at", &ReferenceTrajectory::at, py::arg("t"));

  py::class_<PiecewiseTrajectory, ReferenceTrajectory, std::shared_ptr<PiecewiseTrajectory>> piecewise(
      m, "PiecewiseTrajectory", "Hold, line and circle segments over [start, end); past the last, its end value holds.");
  py::enum_<PiecewiseTrajectory::Kind>(piecewise, "Kind")
      .value("Hold", PiecewiseTrajectory::Kind::Hold)
      .value("Line", PiecewiseTrajectory::Kind::Line)
      .value("Circle", PiecewiseTrajectory::Kind::Circle);
  py::class_<Segment> segment(piecewise, "Segment");
  segment.def(py::init<>())
      .def_readwrite("kind", &Segment::kind)
      .def_readwrite("start", &Segment::start)
      .def_readwrite("end", &Segment::end)
      .def_readwrite("radius", &Segment::radius)
      .def_readwrite("phase", &Segment::phase)
      .def_readwrite("laps", &Segment::laps);
  defArray(segment, "from_", &Segment::from);  // `from` is a Python keyword
  defArray(segment, "to", &Segment::to);
  defArray(segment, "center", &Segment::center);
  defArray(segment, "axis_u", &Segment::axis_u);
  defArray(segment, "axis_w", &Segment::axis_w);
  defArray(segment, "orientation", &Segment::orientation);
  defArray(segment, "contact_force", &Segment::contact_force);
  piecewise.def(py::init<std::vector<Segment>>(), py::arg("segments"))
      .def_property_readonly("segments", &PiecewiseTrajectory::segments);

  py::class_<ContactModelSettings>(m, "ContactModelSettings")
      .def(py::init<>())
      .def_readwrite("smoothing_force", &ContactModelSettings::smoothing_force)
      .def_readwrite("persistence", &ContactModelSettings::persistence)
      .def_readwrite("estimate_stiffness", &ContactModelSettings::estimate_stiffness)
      .def_readwrite("prior_force", &ContactModelSettings::prior_force)
      .def_readwrite("maximum_step_frequency", &ContactModelSettings::maximum_step_frequency)
      .def_readwrite("friction_coefficient", &ContactModelSettings::friction_coefficient)
      .def_readwrite("tangential_stiffness_ratio", &ContactModelSettings::tangential_stiffness_ratio)
      .def_readwrite("maximum_stick_ratio", &ContactModelSettings::maximum_stick_ratio)
      .def_readwrite("sliding_speed", &ContactModelSettings::sliding_speed);

  py::enum_<WarmStart>(m, "WarmStart")
      .value("Interpolated", WarmStart::Interpolated)
      .value("PreviousSolution", WarmStart::PreviousSolution);

  py::class_<ControllerSettings>(m, "ControllerSettings")
      .def(py::init<>())
      .def_readwrite("ocp", &ControllerSettings::ocp)
      .def_readwrite("solver", &ControllerSettings::solver)
      .def_readwrite("environment_stiffness", &ControllerSettings::environment_stiffness)
      .def_readwrite("contact_model", &ControllerSettings::contact_model)
      .def_readwrite("feedback_limits", &ControllerSettings::feedback_limits)
      .def_readwrite("use_contact_feedback", &ControllerSettings::use_contact_feedback)
      .def_readwrite("warm_start", &ControllerSettings::warm_start)
      .def_readwrite("force_direction_time_constant", &ControllerSettings::force_direction_time_constant)
      .def_readwrite("position_margin", &ControllerSettings::position_margin)
      .def_readwrite("velocity_factor", &ControllerSettings::velocity_factor);

  py::enum_<ControllerStatus>(m, "ControllerStatus")
      .value("Ok", ControllerStatus::Ok)
      .value("FeedbackRejected", ControllerStatus::FeedbackRejected)
      .value("NonFiniteState", ControllerStatus::NonFiniteState)
      .value("StateOutOfRange", ControllerStatus::StateOutOfRange)
      .value("InvalidReference", ControllerStatus::InvalidReference)
      .value("SolverFailed", ControllerStatus::SolverFailed);

  py::class_<Command>(m, "Command", "One MPC update's result: u0, its gain K0 and state x0, and how it went.")
      .def_readonly("torque", &Command::torque)
      .def_readonly("feedback_gain", &Command::feedback_gain)
      .def_readonly("state", &Command::state)
      .def_readonly("status", &Command::status)
      .def_readonly("solver_status", &Command::solver_status)
      .def_readonly("iterations", &Command::iterations)
      .def_readonly("cost", &Command::cost)
      .def_readonly("solve_time", &Command::solve_time, "[s] wall time of the C++ update()")
      .def_readonly("active_contacts", &Command::active_contacts)
      .def_readonly("rejected_feedback", &Command::rejected_feedback)
      .def_readonly("feedback_status", &Command::feedback_status)
      .def("__repr__", [](const Command& c) {
        return std::string("Command(status=") + toString(c.status) + ", iterations=" + std::to_string(c.iterations) +
               ", active_contacts=" + std::to_string(c.active_contacts) + ")";
      });

  py::class_<Controller>(m, "Controller", "The contact-feedback MPC (paper Fig. 5).")
      .def(py::init([](std::shared_ptr<Model> model, const ControllerSettings& settings,
                       std::shared_ptr<ReferenceTrajectory> references) {
             if (!model) throw py::value_error("model: expected a Model, got None");
             if (!references) throw py::value_error("references: expected a ReferenceTrajectory, got None");
             return std::make_unique<Controller>(model, settings, references);
           }),
           py::arg("model"), py::arg("settings"), py::arg("references"))
      .def(
          "update",
          [](Controller& c, double t, py::handle measured_state, std::optional<std::vector<ContactFeedback>> feedback,
             py::handle known_torque) {
            const int nv = c.model().nv();
            // NaN passes: the controller's NonFiniteState and its safe command are the behaviour to see.
            const Eigen::VectorXd x = toVector(measured_state, "measured_state", c.model().nq() + nv);
            const std::vector<ContactFeedback> contacts = feedback ? std::move(*feedback) : std::vector<ContactFeedback>{};
            if (known_torque.is_none()) {
              py::gil_scoped_release release;
              return c.update(t, x, contacts);
            }
            const Eigen::VectorXd d = toVector(known_torque, "known_torque", nv);
            py::gil_scoped_release release;
            return c.update(t, x, contacts, d);
          },
          py::arg("t"), py::arg("measured_state"), py::arg("feedback") = py::none(), py::arg("known_torque") = py::none(),
          py::return_value_policy::copy,
          "One MPC update at t [s] from x = (q, v) and a list of ContactFeedback (at most one per link). "
          "known_torque: d [N m] for the offset-free MPC.")
      .def(
          "compute_policy_torque",
          [](const Controller& c, const Command& command, py::handle state) {
            Eigen::VectorXd torque;
            c.computePolicyTorque(command, toVector(state, "state", c.model().nq() + c.model().nv()), torque);
            return torque;
          },
          py::arg("command"), py::arg("state"), "u0 + K0 (x - x0), clamped to the torque limits.")
      .def("set_link_inertia", &Controller::setLinkInertia, py::arg("link"), py::arg("inertia"))
      .def_property_readonly("last_command", &Controller::lastCommand, py::return_value_policy::copy)
      .def_property_readonly("settings", &Controller::settings, py::return_value_policy::copy)
      .def_property_readonly("nx", [](const Controller& c) { return c.model().nq() + c.model().nv(); });

  m.def("controller_status_name", [](ControllerStatus s) { return std::string(toString(s)); });
}

}  // namespace cfmpc_python
