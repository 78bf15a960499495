#include "reference/kdl_chain.hpp"

#include <algorithm>
#include <stdexcept>
#include <urdf_parser/urdf_parser.h>
#include <utility>
#include <vector>

namespace cfmpc {
namespace reference {
namespace {

KDL::Frame toKdl(const urdf::Pose& pose) {
  const urdf::Rotation& r = pose.rotation;
  return KDL::Frame(KDL::Rotation::Quaternion(r.x, r.y, r.z, r.w),
                    KDL::Vector(pose.position.x, pose.position.y, pose.position.z));
}

// KDL::Joint(origin, axis) takes both in the frame the segment hangs from (the parent link's) and
// rotates or slides about that axis through that origin; the URDF axis is given in the joint frame,
// so it is rotated by the joint origin's rpy first.
KDL::Joint toKdl(const urdf::Joint& joint, const KDL::Frame& origin, const std::string& where) {
  const KDL::Vector axis = origin.M * KDL::Vector(joint.axis.x, joint.axis.y, joint.axis.z);
  switch (joint.type) {
    case urdf::Joint::REVOLUTE:
    case urdf::Joint::CONTINUOUS:
      return KDL::Joint(joint.name, origin.p, axis, KDL::Joint::RotAxis);
    case urdf::Joint::PRISMATIC:
      return KDL::Joint(joint.name, origin.p, axis, KDL::Joint::TransAxis);
    case urdf::Joint::FIXED:
      return KDL::Joint(joint.name, KDL::Joint::None);
    default:
      throw std::runtime_error(where + ": joint '" + joint.name +
                               "' is neither revolute, continuous, prismatic nor fixed");
  }
}

// URDF gives the inertia about the COM in the inertial frame (rotated by the inertial origin's rpy);
// KDL::RigidBodyInertia(m, c, I_c) wants it about the COM in the segment (link) frame:
// I_c = R I_inertial Rᵀ.
KDL::RigidBodyInertia toKdl(const urdf::InertialSharedPtr& inertial) {
  if (!inertial) return KDL::RigidBodyInertia::Zero();
  const KDL::Frame origin = toKdl(inertial->origin);
  const double I[3][3] = {{inertial->ixx, inertial->ixy, inertial->ixz},
                          {inertial->ixy, inertial->iyy, inertial->iyz},
                          {inertial->ixz, inertial->iyz, inertial->izz}};
  double rotated[3][3] = {};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k)
        for (int l = 0; l < 3; ++l) rotated[i][j] += origin.M(i, k) * I[k][l] * origin.M(j, l);
  // KDL's argument order: Ixx, Iyy, Izz, Ixy, Ixz, Iyz.
  const KDL::RotationalInertia about_com(rotated[0][0], rotated[1][1], rotated[2][2], rotated[0][1],
                                         rotated[0][2], rotated[1][2]);
  return KDL::RigidBodyInertia(inertial->mass, origin.p, about_com);
}

KDL::Chain buildChain(const urdf::ModelInterfaceSharedPtr& model, const std::string& where,
                      const std::string& root_link, const std::string& tip_link) {
  if (!model) throw std::runtime_error(where + ": urdfdom could not parse the URDF");
  for (const std::string& name : {root_link, tip_link})
    if (!model->getLink(name)) throw std::runtime_error(where + ": no link named '" + name + "'");

  std::vector<urdf::LinkConstSharedPtr> path;  // tip first
  for (urdf::LinkConstSharedPtr link = model->getLink(tip_link); link->name != root_link;) {
    path.push_back(link);
    link = link->getParent();
    if (!link)
      throw std::runtime_error(where + ": link '" + root_link + "' is not an ancestor of '" + tip_link + "'");
  }
  std::reverse(path.begin(), path.end());

  KDL::Chain chain;
  for (const urdf::LinkConstSharedPtr& link : path) {
    const urdf::Joint& joint = *link->parent_joint;
    // KDL::Segment's f_tip is the tip frame relative to the segment's root at q = 0 (KDL stores it
    // relative to the moved joint frame internally): here the URDF joint origin.
    const KDL::Frame origin = toKdl(joint.parent_to_joint_origin_transform);
    chain.addSegment(KDL::Segment(link->name, toKdl(joint, origin, where), origin, toKdl(link->inertial)));
  }
  return chain;
}

KDL::Chain mountedChain(const urdf::ModelInterfaceSharedPtr& model, const std::string& where,
                        const std::string& root_link, const std::string& tip_link) {
  const KDL::Chain arm = buildChain(model, where, root_link, tip_link);
  KDL::Chain chain;
  const std::pair<const char*, KDL::Joint::JointType> mount[] = {
      {"mount_x", KDL::Joint::TransX}, {"mount_y", KDL::Joint::TransY}, {"mount_z", KDL::Joint::TransZ},
      {"mount_rx", KDL::Joint::RotX},  {"mount_ry", KDL::Joint::RotY},  {"mount_rz", KDL::Joint::RotZ}};
  for (const auto& [name, type] : mount) chain.addSegment(KDL::Segment(name, KDL::Joint(name, type)));
  chain.addSegment(KDL::Segment(root_link + "_inertial", KDL::Joint(KDL::Joint::None), KDL::Frame::Identity(),
                                toKdl(model->getLink(root_link)->inertial)));
  chain.addChain(arm);
  return chain;
}

}  // namespace

KDL::Chain kdlChainFromUrdfFile(const std::string& path, const std::string& root_link,
                                const std::string& tip_link) {
  return buildChain(urdf::parseURDFFile(path), path, root_link, tip_link);
}

KDL::Chain kdlChainFromUrdfString(const std::string& xml, const std::string& root_link,
                                  const std::string& tip_link) {
  return buildChain(urdf::parseURDF(xml), "<string>", root_link, tip_link);
}

KDL::Chain kdlMountedChainFromUrdfFile(const std::string& path, const std::string& root_link,
                                       const std::string& tip_link) {
  return mountedChain(urdf::parseURDFFile(path), path, root_link, tip_link);
}

KDL::Chain kdlMountedChainFromUrdfString(const std::string& xml, const std::string& root_link,
                                         const std::string& tip_link) {
  return mountedChain(urdf::parseURDF(xml), "<string>", root_link, tip_link);
}

}  // namespace reference
}  // namespace cfmpc
