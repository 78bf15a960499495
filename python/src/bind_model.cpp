#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <memory>

#include "arrays.hpp"
#include "bindings.hpp"
#include "cfmpc/model/collision_shape.hpp"
#include "cfmpc/model/effort_limits.hpp"
#include "cfmpc/model/model.hpp"
#include "cfmpc/model/urdf.hpp"
#include "properties.hpp"

namespace cfmpc_python {

using namespace cfmpc;

namespace {

std::vector<std::string> linkNames(const Model& model) {
  std::vector<std::string> names;
  for (const Link& link : model.links()) names.push_back(link.name);
  return names;
}

std::vector<std::string> jointNames(const Model& model) {
  std::vector<std::string> names;
  for (int k = 1; k < model.numLinks(); ++k) names.push_back(model.joint(k).name);
  return names;
}

std::vector<std::string> frameNames(const Model& model) {
  std::vector<std::string> names;
  for (const Frame& frame : model.frames()) names.push_back(frame.name);
  return names;
}

}  // namespace

void bindModel(py::module_& m) {
  py::class_<Transform> transform(m, "Transform", "A rigid transform (R, p): x_parent = R x_child + p.");
  transform.def(py::init<>())
      .def(py::init([](py::handle rotation, py::handle translation) {
             return Transform{toMatrix3(rotation, "rotation"), toVector3(translation, "translation")};
           }),
           py::arg("rotation"), py::arg("translation"))
      .def("act", [](const Transform& self, py::handle point) { return Eigen::Vector3d(self.act(toVector3(point, "point"))); },
           py::arg("point"), "R point + p")
      .def("inverse", &Transform::inverse)
      .def("__mul__", &Transform::operator*)
      .def("homogeneous",
           [](const Transform& self) {
             Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
             T.topLeftCorner<3, 3>() = self.rotation;
             T.topRightCorner<3, 1>() = self.translation;
             return T;
           },
           "The 4x4 homogeneous matrix.")
      .def("__repr__", [](const Transform& self) {
        return "Transform(translation=" + std::string(py::repr(py::cast(Eigen::Vector3d(self.translation)))) + ")";
      });
  defArray(transform, "rotation", &Transform::rotation);
  defArray(transform, "translation", &Transform::translation);

  py::class_<Inertia> inertia(m, "Inertia", "Mass, centre of mass (link frame) and rotational inertia about it.");
  inertia.def(py::init<>())
      .def(py::init([](double mass, py::handle com, py::handle rotational_inertia) {
             return Inertia{mass, toVector3(com, "com"), toMatrix3(rotational_inertia, "rotational_inertia")};
           }),
           py::arg("mass"), py::arg("com"), py::arg("rotational_inertia"))
      .def_readwrite("mass", &Inertia::mass)
      .def("matrix", [](const Inertia& self) { return Matrix6d(self.matrix()); }, "The 6x6 spatial inertia about the frame origin.");
  defArray(inertia, "com", &Inertia::com);
  defArray(inertia, "rotational_inertia", &Inertia::rotational_inertia);

  py::enum_<JointType>(m, "JointType").value("Revolute", JointType::Revolute).value("Prismatic", JointType::Prismatic);

  py::class_<Joint>(m, "Joint")
      .def_readonly("name", &Joint::name)
      .def_readonly("type", &Joint::type)
      .def_readonly("placement", &Joint::placement)
      .def_property_readonly("axis", [](const Joint& j) { return Eigen::Vector3d(j.axis); })
      .def_readonly("position_lower", &Joint::position_lower)
      .def_readonly("position_upper", &Joint::position_upper)
      .def_readonly("velocity_limit", &Joint::velocity_limit)
      .def_readonly("effort_limit", &Joint::effort_limit);

  py::enum_<ShapeType>(m, "ShapeType")
      .value("Sphere", ShapeType::Sphere)
      .value("Cylinder", ShapeType::Cylinder)
      .value("Box", ShapeType::Box);

  py::class_<SurfacePoint> surface_point(m, "SurfacePoint", "A point on a surface and the outward normal there.");
  surface_point.def(py::init<>());
  defArray(surface_point, "point", &SurfacePoint::point);
  defArray(surface_point, "outward_normal", &SurfacePoint::outward_normal);

  py::class_<CollisionShape> shape(m, "CollisionShape", "A sphere, cylinder (axis z) or box placed in its link's frame.");
  shape.def(py::init<>())
      .def_static("sphere", &CollisionShape::sphere, py::arg("radius"), py::arg("placement") = Transform{})
      .def_static("cylinder", &CollisionShape::cylinder, py::arg("radius"), py::arg("length"),
                  py::arg("placement") = Transform{})
      .def_static(
          "box", [](py::handle size, const Transform& placement) { return CollisionShape::box(toVector3(size, "size"), placement); },
          py::arg("size"), py::arg("placement") = Transform{}, "size: the full edge lengths [m]")
      .def_readwrite("type", &CollisionShape::type)
      .def_readwrite("placement", &CollisionShape::placement)
      .def_readwrite("radius", &CollisionShape::radius)
      .def_readwrite("length", &CollisionShape::length)
      .def("signed_distance",
           [](const CollisionShape& s, py::handle point) { return s.signedDistance(toVector3(point, "point")); },
           py::arg("point"), "[m] from a point of the parent frame to the surface; negative inside")
      .def("surface_area", &CollisionShape::surfaceArea);
  defArray(shape, "size", &CollisionShape::size);

  py::class_<Link>(m, "Link")
      .def_readonly("name", &Link::name)
      .def_readonly("joint", &Link::joint)
      .def_readonly("inertia", &Link::inertia)
      .def_readonly("collision_shapes", &Link::collision_shapes, "link frame (a list: a copy)");

  py::class_<Frame>(m, "Frame")
      .def_readonly("name", &Frame::name)
      .def_readonly("link", &Frame::link)
      .def_readonly("placement", &Frame::placement)
      .def("__repr__", [](const Frame& f) { return "Frame('" + f.name + "', link=" + std::to_string(f.link) + ")"; });

  // shared_ptr: the controller and the OCP hold the model they predict with.
  py::class_<Model, std::shared_ptr<Model>>(m, "Model",
                                            "A serial chain of rigid links; link 0 is the base, link k is moved by joint k.")
      .def_property_readonly("name", &Model::name)
      .def_property_readonly("nq", &Model::nq)
      .def_property_readonly("nv", &Model::nv)
      .def_property_readonly("num_links", &Model::numLinks, "n + 1, with the base")
      .def_property_readonly("links", &Model::links)
      .def_property_readonly("link_names", &linkNames, "n + 1 names, the base's first")
      .def_property_readonly("joint_names", &jointNames)
      .def_property_readonly("frames", &Model::frames)
      .def_property_readonly("frame_names", &frameNames)
      .def_property_readonly("gravity", [](const Model& self) { return Eigen::Vector3d(self.gravity()); })
      .def_property_readonly("position_lower", [](const Model& self) { return Eigen::VectorXd(self.positionLower()); })
      .def_property_readonly("position_upper", [](const Model& self) { return Eigen::VectorXd(self.positionUpper()); })
      .def_property_readonly("velocity_limit", [](const Model& self) { return Eigen::VectorXd(self.velocityLimit()); })
      .def_property_readonly("effort_limit", [](const Model& self) { return Eigen::VectorXd(self.effortLimit()); })
      .def_property_readonly("notes", &Model::notes)
      .def("link_index", &Model::linkIndex, py::arg("link_name"))
      .def("frame_index", &Model::frameIndex, py::arg("frame_name"))
      .def("has_frame", &Model::hasFrame, py::arg("frame_name"))
      .def("with_gravity",
           [](const Model& self, py::handle gravity) {
             return std::make_shared<Model>(self.withGravity(toVector3(gravity, "gravity")));
           },
           py::arg("gravity"))
      .def("with_link_inertia",
           [](const Model& self, int link, const Inertia& inertia) {
             return std::make_shared<Model>(self.withLinkInertia(link, inertia));
           },
           py::arg("link"), py::arg("inertia"))
      .def("clamp_to_effort_limits",
           [](const Model& self, py::handle torque) {
             Eigen::VectorXd tau = toVector(torque, "torque", self.nv());
             clampToEffortLimits(self, tau, tau);
             return tau;
           },
           py::arg("torque"))
      .def("__repr__", [](const Model& self) {
        return "Model('" + self.name() + "', nq=" + std::to_string(self.nq()) + ")";
      });

  m.def(
      "load_urdf",
      [](const std::string& path, const std::string& root_link, const std::string& tip_link) {
        return std::make_shared<Model>(loadUrdf(path, UrdfOptions{root_link, tip_link}));
      },
      py::arg("path"), py::arg("root_link") = "", py::arg("tip_link") = "",
      "Loads the serial chain of a URDF file. Raises ValueError naming the file and the defect.");
  m.def(
      "load_urdf_from_string",
      [](const std::string& xml, const std::string& root_link, const std::string& tip_link) {
        return std::make_shared<Model>(loadUrdfFromString(xml, UrdfOptions{root_link, tip_link}));
      },
      py::arg("xml"), py::arg("root_link") = "", py::arg("tip_link") = "");
}

}  // namespace cfmpc_python
