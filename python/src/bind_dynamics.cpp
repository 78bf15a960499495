// The dynamics kernels as functions of (model, q, ...) that return NumPy arrays. Each takes an
// optional `data` (a Data of that model) to reuse its workspace and read what the kernel left in it;
// without one it makes its own. The C++ kernels only assert sizes (the real-time path neither throws
// nor checks twice), so every argument is checked here, before any kernel runs.

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <memory>
#include <optional>
#include <vector>

#include "arrays.hpp"
#include "bindings.hpp"
#include "cfmpc/dynamics/crba.hpp"
#include "cfmpc/dynamics/forward_dynamics.hpp"
#include "cfmpc/dynamics/forward_dynamics_derivatives.hpp"
#include "cfmpc/dynamics/kinematics.hpp"
#include "cfmpc/dynamics/rnea.hpp"
#include "cfmpc/dynamics/rnea_derivatives.hpp"
#include "properties.hpp"

namespace cfmpc_python {

using namespace cfmpc;

namespace {

using DataPtr = std::shared_ptr<Data>;

DataPtr workspace(const Model& model, const DataPtr& data) {
  if (!data) return std::make_shared<Data>(model);
  if (data->n != model.nq())
    throw py::value_error("data: built for a model with " + std::to_string(data->n) + " joints, this one has " +
                          std::to_string(model.nq()));
  return data;
}

Eigen::VectorXd joints(const Model& model, py::handle value, const char* name) {
  Eigen::VectorXd v = toVector(value, name, model.nv());
  requireFinite(v, name);
  return v;
}

std::vector<PointForce> pointForces(const Model& model, const std::optional<std::vector<PointForce>>& forces) {
  if (!forces) return {};
  for (size_t i = 0; i < forces->size(); ++i) {
    const PointForce& f = (*forces)[i];
    const std::string name = "forces[" + std::to_string(i) + "]";
    if (f.link < 1 || f.link > model.nq())
      throw py::value_error(name + ": link " + std::to_string(f.link) + " is not one of 1.." + std::to_string(model.nq()));
    if (!f.point.allFinite() || !f.force.allFinite()) throw py::value_error(name + ": contains NaN or infinity");
  }
  return *forces;
}

int frameArgument(const Model& model, py::handle frame) {
  if (py::isinstance<py::str>(frame)) return model.frameIndex(frame.cast<std::string>());
  const int index = frame.cast<int>();
  if (index < 0 || index >= static_cast<int>(model.frames().size()))
    throw py::value_error("frame: index " + std::to_string(index) + " is not one of 0.." +
                          std::to_string(model.frames().size() - 1));
  return index;
}

int linkArgument(const Model& model, int link) {
  if (link < 0 || link > model.nq())
    throw py::value_error("link: " + std::to_string(link) + " is not one of 0.." + std::to_string(model.nq()));
  return link;
}

// forwardDynamics returns false where M is not positive definite; with finite arguments that is a
// model the loader should have refused, hence a RuntimeError rather than a ValueError.
void runForwardDynamics(const Model& model, Data& data, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                        const Eigen::VectorXd& tau, const std::vector<PointForce>& forces) {
  if (!forwardDynamics(model, data, q, v, tau, forces))
    throw std::runtime_error("forward_dynamics: the mass matrix is not numerically positive definite");
}

}  // namespace

void bindDynamics(py::module_& m) {
  py::class_<PointForce>(m, "PointForce", "A force (world frame) at a point fixed on a link (link frame).")
      .def(py::init([](int link, py::handle point, py::handle force) {
             return PointForce{link, toVector3(point, "point"), toVector3(force, "force")};
           }),
           py::arg("link"), py::arg("point"), py::arg("force"))
      .def_readwrite("link", &PointForce::link)
      .def_property("point", [](const PointForce& f) { return Eigen::Vector3d(f.point); },
                    [](PointForce& f, py::handle v) { f.point = toVector3(v, "point"); })
      .def_property("force", [](const PointForce& f) { return Eigen::Vector3d(f.force); },
                    [](PointForce& f, py::handle v) { f.force = toVector3(v, "force"); });

  // The workspace; its arrays are read as copies, after a kernel wrote them.
  py::class_<Data, DataPtr>(m, "Data", "Workspace of the dynamics kernels for one model.")
      .def(py::init<const Model&>(), py::arg("model"))
      .def_readonly("n", &Data::n)
      .def_property_readonly("tau", [](const Data& d) { return d.tau; })
      .def_property_readonly("nonlinear_effects", [](const Data& d) { return d.nonlinear_effects; })
      .def_property_readonly("gravity_torque", [](const Data& d) { return d.gravity_torque; })
      .def_property_readonly("ddq", [](const Data& d) { return d.ddq; })
      .def_property_readonly("M", [](const Data& d) { return d.M; })
      .def_property_readonly("Minv", [](const Data& d) { return d.Minv; })
      .def_property_readonly("dtau_dq", [](const Data& d) { return d.dtau_dq; })
      .def_property_readonly("dtau_dv", [](const Data& d) { return d.dtau_dv; })
      .def_property_readonly("ddq_dq", [](const Data& d) { return d.ddq_dq; })
      .def_property_readonly("ddq_dv", [](const Data& d) { return d.ddq_dv; })
      .def_property_readonly("link_placements", [](const Data& d) { return d.link_placement; },
                             "n + 1 world placements of the link frames (after forward_kinematics)");

  m.def(
      "forward_kinematics",
      [](const Model& model, py::handle q, py::handle v, DataPtr data) {
        data = workspace(model, data);
        const Eigen::VectorXd qv = joints(model, q, "q");
        if (v.is_none()) {
          forwardKinematics(model, *data, qv);
        } else {
          forwardKinematics(model, *data, qv, joints(model, v, "v"));
        }
        return data;
      },
      py::arg("model"), py::arg("q"), py::arg("v") = py::none(), py::arg("data") = nullptr,
      "Placements (and, with v, twists) of every link; returns the Data that holds them.");

  m.def(
      "frame_placement",
      [](const Model& model, py::handle q, py::handle frame, DataPtr data) {
        data = workspace(model, data);
        const int index = frameArgument(model, frame);
        forwardKinematics(model, *data, joints(model, q, "q"));
        return framePlacement(model, *data, index);
      },
      py::arg("model"), py::arg("q"), py::arg("frame"), py::arg("data") = nullptr,
      "World placement of a frame (name or index) at q, as a Transform.");

  m.def(
      "frame_jacobian",
      [](const Model& model, py::handle q, py::handle frame, DataPtr data) {
        data = workspace(model, data);
        const int index = frameArgument(model, frame);
        forwardKinematics(model, *data, joints(model, q, "q"));
        Eigen::MatrixXd J(6, model.nv());
        frameJacobian(model, *data, index, J);
        return J;
      },
      py::arg("model"), py::arg("q"), py::arg("frame"), py::arg("data") = nullptr,
      "6 x nv world-aligned Jacobian of a frame: rows 0-2 linear velocity of its origin, 3-5 angular.");

  m.def(
      "point_jacobian",
      [](const Model& model, py::handle q, int link, py::handle point, DataPtr data) {
        data = workspace(model, data);
        linkArgument(model, link);
        const Eigen::Vector3d p = toVector3(point, "point");
        forwardKinematics(model, *data, joints(model, q, "q"));
        Eigen::MatrixXd J(3, model.nv());
        pointJacobian(*data, link, p, J);
        return J;
      },
      py::arg("model"), py::arg("q"), py::arg("link"), py::arg("point"), py::arg("data") = nullptr,
      "3 x nv Jacobian of a point fixed on a link (link frame), world frame.");

  m.def(
      "rnea",
      [](const Model& model, py::handle q, py::handle v, py::handle a, std::optional<std::vector<PointForce>> forces,
         DataPtr data) {
        data = workspace(model, data);
        const auto f = pointForces(model, forces);
        return Eigen::VectorXd(rnea(model, *data, joints(model, q, "q"), joints(model, v, "v"), joints(model, a, "a"), f));
      },
      py::arg("model"), py::arg("q"), py::arg("v"), py::arg("a"), py::arg("forces") = py::none(),
      py::arg("data") = nullptr, "Inverse dynamics: tau = M a + C v + g - sum J^T lambda.");

  m.def(
      "nonlinear_effects",
      [](const Model& model, py::handle q, py::handle v, std::optional<std::vector<PointForce>> forces, DataPtr data) {
        data = workspace(model, data);
        const auto f = pointForces(model, forces);
        return Eigen::VectorXd(nonLinearEffects(model, *data, joints(model, q, "q"), joints(model, v, "v"), f));
      },
      py::arg("model"), py::arg("q"), py::arg("v"), py::arg("forces") = py::none(), py::arg("data") = nullptr);

  m.def(
      "gravity_torque",
      [](const Model& model, py::handle q, DataPtr data) {
        data = workspace(model, data);
        return Eigen::VectorXd(gravityTorque(model, *data, joints(model, q, "q")));
      },
      py::arg("model"), py::arg("q"), py::arg("data") = nullptr);

  m.def(
      "crba",
      [](const Model& model, py::handle q, DataPtr data) {
        data = workspace(model, data);
        return Eigen::MatrixXd(crba(model, *data, joints(model, q, "q")));
      },
      py::arg("model"), py::arg("q"), py::arg("data") = nullptr, "The joint-space mass matrix M(q), nv x nv.");

  m.def(
      "forward_dynamics",
      [](const Model& model, py::handle q, py::handle v, py::handle tau, std::optional<std::vector<PointForce>> forces,
         DataPtr data) {
        data = workspace(model, data);
        const auto f = pointForces(model, forces);
        runForwardDynamics(model, *data, joints(model, q, "q"), joints(model, v, "v"), joints(model, tau, "tau"), f);
        return data->ddq;
      },
      py::arg("model"), py::arg("q"), py::arg("v"), py::arg("tau"), py::arg("forces") = py::none(),
      py::arg("data") = nullptr, "ddq = M^-1 (tau - C v - g + sum J^T lambda).");

  m.def(
      "forward_dynamics_derivatives",
      [](const Model& model, py::handle q, py::handle v, py::handle tau, std::optional<std::vector<PointForce>> forces,
         DataPtr data) {
        data = workspace(model, data);
        const auto f = pointForces(model, forces);
        const Eigen::VectorXd qv = joints(model, q, "q"), vv = joints(model, v, "v");
        runForwardDynamics(model, *data, qv, vv, joints(model, tau, "tau"), f);
        forwardDynamicsDerivatives(model, *data, qv, vv, f);
        return py::make_tuple(data->ddq, data->ddq_dq, data->ddq_dv, data->Minv);
      },
      py::arg("model"), py::arg("q"), py::arg("v"), py::arg("tau"), py::arg("forces") = py::none(),
      py::arg("data") = nullptr, "(ddq, d ddq/dq, d ddq/dv, d ddq/dtau = M^-1).");

  m.def(
      "rnea_derivatives",
      [](const Model& model, py::handle q, py::handle v, py::handle a, std::optional<std::vector<PointForce>> forces,
         DataPtr data) {
        data = workspace(model, data);
        const auto f = pointForces(model, forces);
        rneaDerivatives(model, *data, joints(model, q, "q"), joints(model, v, "v"), joints(model, a, "a"), f);
        return py::make_tuple(data->tau, data->dtau_dq, data->dtau_dv, data->M);
      },
      py::arg("model"), py::arg("q"), py::arg("v"), py::arg("a"), py::arg("forces") = py::none(),
      py::arg("data") = nullptr, "(tau, d tau/dq, d tau/dv, M), point forces held fixed in the world.");

  m.def(
      "gravity_torque_derivatives",
      [](const Model& model, py::handle q, DataPtr data) {
        data = workspace(model, data);
        gravityTorqueDerivatives(model, *data, joints(model, q, "q"));
        return py::make_tuple(data->gravity_torque, data->dtau_dq);
      },
      py::arg("model"), py::arg("q"), py::arg("data") = nullptr, "(g(q), dg/dq).");
}

}  // namespace cfmpc_python
