// The MuJoCo plant (include/cfmpc/mujoco/), compiled only where cfmpc::mujoco is built: a Plant like
// the built-in Simulator (reset, step, last from bind_sim.cpp), on MuJoCo's physics. Its human hands
// are the scenario layer's (make_plant); from Python it takes the arm and its obstacles.

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <memory>
#include <string>
#include <vector>

#include "arrays.hpp"
#include "bindings.hpp"
#include "cfmpc/mujoco/mujoco_plant.hpp"
#include "cfmpc/mujoco/mujoco_plant_settings.hpp"
#include "cfmpc/sim/environment.hpp"
#include "cfmpc/sim/obstacle.hpp"

namespace cfmpc_python {

using namespace cfmpc;

void bindMujoco(py::module_& m) {
  py::class_<MujocoPlantSettings>(m, "MujocoPlantSettings")
      .def(py::init<>())
      .def_readwrite("plant", &MujocoPlantSettings::plant, "PlantSettings: MuJoCo's timestep is control_period / sub_steps")
      .def_readwrite("impedance", &MujocoPlantSettings::impedance, "d of MuJoCo's constraint impedance, in [0.01, 0.99]")
      .def_readwrite("noslip_iterations", &MujocoPlantSettings::noslip_iterations, "0: MuJoCo's soft friction as it is")
      .def_readonly_static("minimum_impedance", &MujocoPlantSettings::kMinimumImpedance)
      .def_readonly_static("maximum_impedance", &MujocoPlantSettings::kMaximumImpedance);

  py::class_<MujocoContactParameters>(m, "MujocoContactParameters")
      .def_readonly("solref", &MujocoContactParameters::solref)
      .def_readonly("solimp", &MujocoContactParameters::solimp)
      .def_readonly("friction", &MujocoContactParameters::friction);
  m.def("mujoco_contact_parameters", &mujocoContactParameters, py::arg("material"), py::arg("inverse_weight"),
        py::arg("impedance"), "A material's k, d as MuJoCo's direct solref with a constant impedance.");

  py::class_<MujocoPlant, Plant>(m, "MujocoPlant",
                                 "The arm on MuJoCo's physics, read from the URDF by MuJoCo's own parser; the same "
                                 "reset / step / last as Simulator.")
      .def(py::init([](const Model& model, const std::string& urdf_path, std::vector<Obstacle> obstacles,
                       const MujocoPlantSettings& settings) {
             // Construction is serialized inside (MuJoCo's last loaded model is global); it does not
             // touch Python objects.
             py::gil_scoped_release release;
             return std::make_unique<MujocoPlant>(model, urdf_path, Environment(std::move(obstacles)),
                                                  std::vector<HumanHand>{}, settings);
           }),
           py::arg("model"), py::arg("urdf_path"), py::arg("obstacles") = std::vector<Obstacle>{},
           py::arg("settings") = MujocoPlantSettings{},
           "model: cfmpc's model of the same URDF (its joint order is the command's). Raises ValueError with "
           "the C++ message on a file MuJoCo cannot load or a bad setting.")
      .def_property_readonly("settings", &MujocoPlant::settings, py::return_value_policy::copy)
      .def_property_readonly("time", [](const MujocoPlant& p) { return p.last().time; })
      .def("body_of_link", [](const MujocoPlant& p, int k) {
             if (k < 0 || k >= p.model().numLinks())
               throw py::value_error("link: " + std::to_string(k) + " is not one of 0.." +
                                     std::to_string(p.model().numLinks() - 1));
             return p.bodyOfLink(k);
           },
           py::arg("link"), "MuJoCo's body id of link k (0..n).");
}

}  // namespace cfmpc_python
