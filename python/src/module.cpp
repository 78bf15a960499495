// The compiled half of the `cfmpc` package; python/cfmpc/__init__.py re-exports it.
#include <pybind11/pybind11.h>

#include "bindings.hpp"

PYBIND11_MODULE(_cfmpc, m) {
  m.doc() = "cfmpc: contact-feedback MPC for torque-controlled arms (C++ core)";
  cfmpc_python::bindModel(m);
  cfmpc_python::bindDynamics(m);
  cfmpc_python::bindOcp(m);
  cfmpc_python::bindSolver(m);
  cfmpc_python::bindController(m);
  cfmpc_python::bindEstimation(m);
  cfmpc_python::bindSim(m);
  cfmpc_python::bindScenario(m);
#ifdef CFMPC_PYTHON_MUJOCO
  cfmpc_python::bindMujoco(m);
#endif
}
