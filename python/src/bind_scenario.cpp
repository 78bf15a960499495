// Scenario files and the closed-loop runner. run_scenario runs without the GIL and, besides the
// summary, records every `record_every`-th control period into arrays (the runner's observer), so
// that a script can plot a run without parsing log.csv.

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <iostream>
#include <memory>
#include <vector>

#include "arrays.hpp"
#include "bindings.hpp"
#include "cfmpc/model/urdf.hpp"
#include "cfmpc/scenario/scenario.hpp"
#include "cfmpc/scenario/scenario_plant.hpp"
#include "cfmpc/scenario/scenario_runner.hpp"
#include "cfmpc/scenario/scenario_summary.hpp"
#include "properties.hpp"

namespace cfmpc_python {

using namespace cfmpc;

namespace {

// The recorded periods, filled by the observer (C++ only: it runs without the GIL).
struct Recording {
  int links = 0;  // n + 1
  std::vector<double> time, solve_time;
  std::vector<int> status, updated;
  std::vector<Eigen::Vector3d> end_effector, reference_position, reference_force;
  std::vector<Eigen::VectorXd> q, torque;
  std::vector<double> contact_force, feedback_force;  // per period (n + 1) x 3, row-major

  void record(const PeriodRecord& r) {
    time.push_back(r.time);
    status.push_back(r.command ? static_cast<int>(r.command->status) : -1);
    updated.push_back(r.updated ? 1 : 0);
    solve_time.push_back(r.command && r.updated ? r.command->solve_time : std::numeric_limits<double>::quiet_NaN());
    end_effector.push_back(r.end_effector ? *r.end_effector : Eigen::Vector3d::Constant(std::nan("")));
    reference_position.push_back(r.reference ? r.reference->position : Eigen::Vector3d::Constant(std::nan("")));
    reference_force.push_back(r.reference ? r.reference->contact_force : Eigen::Vector3d::Constant(std::nan("")));
    q.push_back(r.measured_state ? Eigen::VectorXd(r.measured_state->head(r.measured_state->size() / 2)) : Eigen::VectorXd());
    torque.push_back(r.applied_torque ? *r.applied_torque : Eigen::VectorXd());
    const size_t base = contact_force.size();
    contact_force.resize(base + static_cast<size_t>(3 * links), 0.0);
    feedback_force.resize(base + static_cast<size_t>(3 * links), 0.0);
    if (r.step)
      for (const TrueContact& c : r.step->contacts)
        if (c.link >= 0 && c.link < links)
          for (int a = 0; a < 3; ++a) contact_force[base + static_cast<size_t>(3 * c.link + a)] = c.force(a);
    for (const ContactFeedback& f : r.feedback)
      if (f.link >= 0 && f.link < links)
        for (int a = 0; a < 3; ++a) feedback_force[base + static_cast<size_t>(3 * f.link + a)] = f.force(a);
  }
};

template <class T>
py::array_t<T> vectorArray(const std::vector<T>& values) {
  py::array_t<T> out(static_cast<py::ssize_t>(values.size()));
  std::copy(values.begin(), values.end(), out.mutable_data());
  return out;
}

py::array_t<double> rows3(const std::vector<Eigen::Vector3d>& values) {
  py::array_t<double> out({static_cast<py::ssize_t>(values.size()), py::ssize_t{3}});
  auto view = out.mutable_unchecked<2>();
  for (size_t i = 0; i < values.size(); ++i)
    for (int a = 0; a < 3; ++a) view(static_cast<py::ssize_t>(i), a) = values[i](a);
  return out;
}

py::array_t<double> perLink(const std::vector<double>& values, int links) {
  const auto periods = static_cast<py::ssize_t>(values.size() / static_cast<size_t>(3 * links));
  py::array_t<double> out({periods, static_cast<py::ssize_t>(links), py::ssize_t{3}});
  std::copy(values.begin(), values.end(), out.mutable_data());
  return out;
}

py::dict recordingDict(const Recording& r) {
  py::dict out;
  out["time"] = vectorArray(r.time);
  out["status"] = vectorArray(r.status);
  out["updated"] = vectorArray(r.updated);
  out["solve_time"] = vectorArray(r.solve_time);
  out["end_effector"] = rows3(r.end_effector);
  out["reference_position"] = rows3(r.reference_position);
  out["reference_force"] = rows3(r.reference_force);
  out["q"] = stackRows(r.q);
  out["torque"] = stackRows(r.torque);
  out["contact_force"] = perLink(r.contact_force, r.links);
  out["feedback_force"] = perLink(r.feedback_force, r.links);
  return out;
}

struct ScenarioRun {
  ScenarioSummary summary;
  py::dict record;
};

ScenarioRun run(const Scenario& scenario, Plant* plant, const std::string& output_directory, bool plots,
                int record_every, bool progress) {
  if (record_every < 0) throw py::value_error("record_every: expected 0 (record nothing) or a positive period count");
  Recording recording;
  RunOptions options;
  options.output_directory = output_directory;
  options.plots = plots;
  options.progress = progress ? &std::cerr : nullptr;
  ScenarioSummary summary;
  {
    py::gil_scoped_release release;
    // The model is loaded here for the recording's sizes; runScenario loads its own.
    const Model model = plant ? plant->model() : loadUrdf(scenario.model_path);
    recording.links = model.numLinks();
    if (record_every > 0)
      options.observer = [&recording, record_every](const PeriodRecord& r) {
        if (r.tick % record_every == 0) recording.record(r);
      };
    summary = plant ? runScenario(scenario, *plant, options) : runScenario(scenario, options);
  }
  return ScenarioRun{std::move(summary), recordingDict(recording)};
}

}  // namespace

void bindScenario(py::module_& m) {
  py::enum_<UpdateMode>(m, "UpdateMode").value("LockStep", UpdateMode::LockStep).value("RealTime", UpdateMode::RealTime);
  py::enum_<PlantEngine>(m, "PlantEngine").value("Builtin", PlantEngine::Builtin).value("Mujoco", PlantEngine::Mujoco);

  py::class_<ScenarioPhase>(m, "ScenarioPhase")
      .def_readonly("name", &ScenarioPhase::name)
      .def_readonly("start", &ScenarioPhase::start)
      .def_readonly("end", &ScenarioPhase::end);

  py::class_<Scenario> scenario(m, "Scenario", "One closed-loop experiment as a scenario file states it.");
  scenario.def_readonly("name", &Scenario::name)
      .def_readonly("file", &Scenario::file)
      .def_readonly("model_path", &Scenario::model_path)
      .def_readwrite("duration", &Scenario::duration)
      .def_readwrite("controller", &Scenario::controller)
      .def_readwrite("feedback_policy", &Scenario::feedback_policy)
      .def_readwrite("update_mode", &Scenario::update_mode)
      .def_readwrite("reference", &Scenario::reference)
      .def_readwrite("obstacles", &Scenario::obstacles)
      .def_readonly("plant_engine", &Scenario::plant_engine)
      .def_readwrite("plant", &Scenario::plant)
      .def_readwrite("disturbance_estimation", &Scenario::disturbance_estimation)
      .def_readwrite("disturbance", &Scenario::disturbance)
      .def_readwrite("joint_torque_feedback", &Scenario::joint_torque_feedback, "JointTorqueFeedbackSettings or None")
      .def_readonly("body_links", &Scenario::body_links)
      .def_readonly("phases", &Scenario::phases)
      .def_readwrite("log_every", &Scenario::log_every)
      .def_property_readonly("references", [](const Scenario& s) { return std::make_shared<PiecewiseTrajectory>(s.reference); },
                             "The reference segments as a trajectory.")
      .def("__repr__", [](const Scenario& s) { return "Scenario('" + s.name + "', duration=" + std::to_string(s.duration) + ")"; });
  scenario.def_property(
      "initial_q", [](const Scenario& s) { return s.initial_q; },
      [](Scenario& s, py::handle v) { s.initial_q = toVector(v, "initial_q", s.initial_q.size()); });
  scenario.def_property(
      "initial_v", [](const Scenario& s) { return s.initial_v; },
      [](Scenario& s, py::handle v) { s.initial_v = toVector(v, "initial_v", s.initial_v.size()); });

  m.def("load_scenario", &loadScenario, py::arg("path"), py::arg("overrides") = std::vector<std::string>{},
        "Reads a scenario file; overrides are 'KEY=VALUE' as cfmpc_scenario --set takes them. "
        "Raises ValueError naming the file, the dotted key and what was expected.");
  m.def("load_scenario_from_string", &loadScenarioFromString, py::arg("yaml"), py::arg("source_name"),
        py::arg("overrides") = std::vector<std::string>{});

  py::class_<PhaseSummary>(m, "PhaseSummary")
      .def_readonly("name", &PhaseSummary::name)
      .def_readonly("samples", &PhaseSummary::samples)
      .def_readonly("position_rmse_cm", &PhaseSummary::position_rmse_cm)
      .def_readonly("force_rmse_N", &PhaseSummary::force_rmse_N)
      .def_readonly("max_human_force_N", &PhaseSummary::max_human_force_N);

  // The figures most scripts read as attributes; every figure through to_json (summary.json's text).
  py::class_<ScenarioSummary>(m, "ScenarioSummary")
      .def_readonly("name", &ScenarioSummary::name)
      .def_readonly("duration", &ScenarioSummary::duration)
      .def_readonly("max_contact_force_N", &ScenarioSummary::max_contact_force_N)
      .def_readonly("max_contact_force_link", &ScenarioSummary::max_contact_force_link)
      .def_readonly("first_contact_time_s", &ScenarioSummary::first_contact_time_s)
      .def_readonly("phases", &ScenarioSummary::phases)
      .def_readonly("updates", &ScenarioSummary::updates)
      .def_readonly("solve_time_median_ms", &ScenarioSummary::solve_time_median_ms)
      .def_readonly("solve_time_max_ms", &ScenarioSummary::solve_time_max_ms)
      .def_readonly("iterations_mean", &ScenarioSummary::iterations_mean)
      .def_readonly("plant_failed", &ScenarioSummary::plant_failed)
      .def_property_readonly("status_counts",
                             [](const ScenarioSummary& s) {
                               py::dict out;
                               for (const auto& [name, count] : s.status_counts) out[py::str(name)] = count;
                               return out;
                             })
      .def("to_json", [](const ScenarioSummary& s) { return toJson(s); })
      .def("to_text", [](const ScenarioSummary& s) { return toText(s); });

  py::class_<ScenarioRun>(m, "ScenarioRun", "A run's summary and its recorded control periods.")
      .def_readonly("summary", &ScenarioRun::summary)
      .def_readonly("record", &ScenarioRun::record,
                    "dict of arrays over the recorded periods: time, end_effector, reference_position, "
                    "reference_force (N, 3), contact_force and feedback_force (N, n+1, 3, per link), q, torque, "
                    "status (ControllerStatus value), updated, solve_time [s]");

  m.def(
      "run_scenario",
      [](const Scenario& s, const std::string& output_directory, bool plots, int record_every, bool progress) {
        return run(s, nullptr, output_directory, plots, record_every, progress);
      },
      py::arg("scenario"), py::arg("output_directory") = "", py::arg("plots") = false, py::arg("record_every") = 1,
      py::arg("progress") = false,
      "Runs the scenario on its own plant (calibrating first where the file asks). output_directory: where "
      "log.csv, summary.json (and, with plots, gnuplot's PNGs) go; empty: nowhere.");
  m.def(
      "run_scenario_on",
      [](const Scenario& s, Plant& plant, const std::string& output_directory, bool plots, int record_every,
         bool progress) { return run(s, &plant, output_directory, plots, record_every, progress); },
      py::arg("scenario"), py::arg("plant"), py::arg("output_directory") = "", py::arg("plots") = false,
      py::arg("record_every") = 1, py::arg("progress") = false, "The same on a given plant (reset first).");

  m.def("make_plant", &makePlant, py::arg("scenario"), py::arg("model"),
        "The scenario's plant (built-in or MuJoCo) of `model`, not yet reset.");
  m.def("calibrate_scenario", &calibrateScenario, py::arg("scenario"), py::arg("model"));
  m.def("mujoco_plant_available", &mujocoPlantAvailable);
}

}  // namespace cfmpc_python
