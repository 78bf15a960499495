// Box-FDDP on a ContactOcp. The solver keeps a reference to the OCP's shooting problem, so the
// Python solver keeps its OCP alive. A solve returns a result object that holds copies of the
// iterate (xs, us) and gains beside the C++ result's figures, since the next solve overwrites them.

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "arrays.hpp"
#include "bindings.hpp"
#include "cfmpc/ocp/contact_ocp.hpp"
#include "cfmpc/solver/box_fddp.hpp"
#include "cfmpc/solver/solver_status.hpp"

namespace cfmpc_python {

using namespace cfmpc;

namespace {

// The Python `BoxFddpResult`: the C++ result and the iterate it belongs to.
struct Solution {
  BoxFddpResult result;
  py::array_t<double> xs, us;
  std::vector<Eigen::MatrixXd> feedback_gains;
};

Solution solution(const BoxFddp& solver) {
  return Solution{solver.result(), stackRows(solver.xs()), stackRows(solver.us()), solver.feedbackGains()};
}

}  // namespace

void bindSolver(py::module_& m) {
  py::enum_<SolverStatus>(m, "SolverStatus")
      .value("Converged", SolverStatus::Converged)
      .value("MaxIterations", SolverStatus::MaxIterations)
      .value("TimeBudget", SolverStatus::TimeBudget)
      .value("LineSearchFailed", SolverStatus::LineSearchFailed)
      .value("RegularizationLimit", SolverStatus::RegularizationLimit)
      .value("NonFinite", SolverStatus::NonFinite)
      .value("InvalidInitialGuess", SolverStatus::InvalidInitialGuess);

  py::class_<SolverTimings>(m, "SolverTimings")
      .def_readonly("calc_diff", &SolverTimings::calc_diff)
      .def_readonly("backward_pass", &SolverTimings::backward_pass)
      .def_readonly("forward_pass", &SolverTimings::forward_pass)
      .def_readonly("total", &SolverTimings::total);

  py::class_<BoxQpSettings>(m, "BoxQpSettings").def(py::init<>());

  py::class_<BoxFddpSettings>(m, "BoxFddpSettings")
      .def(py::init<>())
      .def_readwrite("max_iterations", &BoxFddpSettings::max_iterations)
      .def_readwrite("stopping_tolerance", &BoxFddpSettings::stopping_tolerance)
      .def_readwrite("feasibility_tolerance", &BoxFddpSettings::feasibility_tolerance)
      .def_readwrite("regularization_initial", &BoxFddpSettings::regularization_initial)
      .def_readwrite("regularization_min", &BoxFddpSettings::regularization_min)
      .def_readwrite("regularization_max", &BoxFddpSettings::regularization_max)
      .def_readwrite("regularization_factor", &BoxFddpSettings::regularization_factor)
      .def_readwrite("reset_regularization", &BoxFddpSettings::reset_regularization)
      .def_readwrite("line_search_steps", &BoxFddpSettings::line_search_steps)
      .def_readwrite("line_search_factor", &BoxFddpSettings::line_search_factor)
      .def_readwrite("box_qp_while_infeasible", &BoxFddpSettings::box_qp_while_infeasible)
      .def_readwrite("use_euler_structure", &BoxFddpSettings::use_euler_structure)
      .def_readwrite("time_budget", &BoxFddpSettings::time_budget);

  py::class_<Solution>(m, "BoxFddpResult", "How a solve ended, with the iterate it returned.")
      .def_readonly("xs", &Solution::xs, "(T+1, nx) states")
      .def_readonly("us", &Solution::us, "(T, nu) controls")
      .def_readonly("feedback_gains", &Solution::feedback_gains, "T gains K_t (nu x nx) of the last backward pass")
      .def_property_readonly("status", [](const Solution& s) { return s.result.status; })
      .def_property_readonly("iterations", [](const Solution& s) { return s.result.iterations; })
      .def_property_readonly("cost", [](const Solution& s) { return s.result.cost; })
      .def_property_readonly("stopping_criterion", [](const Solution& s) { return s.result.stopping_criterion; })
      .def_property_readonly("feasibility_gap_norm", [](const Solution& s) { return s.result.feasibility_gap_norm; })
      .def_property_readonly("feasible", [](const Solution& s) { return s.result.feasible; })
      .def_property_readonly("step_length", [](const Solution& s) { return s.result.step_length; })
      .def_property_readonly("regularization", [](const Solution& s) { return s.result.regularization; })
      .def_property_readonly("timings", [](const Solution& s) { return s.result.timings; })
      .def("__repr__", [](const Solution& s) {
        return std::string("BoxFddpResult(status=") + toString(s.result.status) +
               ", iterations=" + std::to_string(s.result.iterations) + ", cost=" + std::to_string(s.result.cost) + ")";
      });

  py::class_<BoxFddp>(m, "BoxFddp", "Feasibility-driven DDP with a box on the controls.")
      .def(py::init([](ContactOcp& ocp, const BoxFddpSettings& settings) {
             return std::make_unique<BoxFddp>(ocp.problem(), settings);
           }),
           py::arg("ocp"), py::arg("settings") = BoxFddpSettings{}, py::keep_alive<1, 2>())
      .def(
          "solve",
          [](BoxFddp& solver, py::handle xs, py::handle us) {
            if (xs.is_none() != us.is_none()) throw py::value_error("solve: give both xs and us, or neither");
            if (xs.is_none()) {
              py::gil_scoped_release release;
              solver.solve();
            } else {
              const int T = static_cast<int>(solver.us().size());
              const Eigen::Index nx = solver.xs().front().size(), nu = solver.us().front().size();
              const auto xs_init = toRows(xs, "xs", T + 1, nx);
              const auto us_init = toRows(us, "us", T, nu);
              py::gil_scoped_release release;
              solver.solve(xs_init, us_init);
            }
            return solution(solver);
          },
          py::arg("xs") = py::none(), py::arg("us") = py::none(),
          "Solves from the guess (xs: (T+1, nx), us: (T, nu)), or without one from the current iterate "
          "(the last solution; at first the initial state and zero controls).")
      .def("shift_solution", &BoxFddp::shiftSolution)
      .def_property_readonly("result", [](const BoxFddp& s) { return solution(s); })
      .def_property_readonly("xs", [](const BoxFddp& s) { return stackRows(s.xs()); })
      .def_property_readonly("us", [](const BoxFddp& s) { return stackRows(s.us()); })
      .def_property("settings", &BoxFddp::settings, &BoxFddp::setSettings)
      .def_property_readonly("regularization", &BoxFddp::regularization);
}

}  // namespace cfmpc_python
