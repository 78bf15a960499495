#pragma once
// One binding function per layer of include/cfmpc/, called in layer order by module.cpp (a class
// must be registered before a later one uses it as an argument's or a member's type).

#include <pybind11/pybind11.h>

namespace cfmpc_python {

void bindModel(pybind11::module_& m);       // Transform, Inertia, CollisionShape, Model, load_urdf
void bindDynamics(pybind11::module_& m);    // Data, PointForce, the kernels and their derivatives
void bindOcp(pybind11::module_& m);         // ContactFeedback, SpringContact, ContactSet, ContactOcp
void bindSolver(pybind11::module_& m);      // BoxFddp
void bindController(pybind11::module_& m);  // references, ControllerSettings, Controller
void bindEstimation(pybind11::module_& m);  // the observers, the contact particle filter and estimator, d̂
void bindSim(pybind11::module_& m);         // TrueContact, feedback channel, obstacles, plants
void bindScenario(pybind11::module_& m);    // Scenario, load_scenario, run_scenario
#ifdef CFMPC_PYTHON_MUJOCO
void bindMujoco(pybind11::module_& m);      // MujocoPlantSettings, MujocoPlant (built with cfmpc::mujoco only)
#endif

}  // namespace cfmpc_python
