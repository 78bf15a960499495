#pragma once
// An Orocos KDL chain built straight from a URDF with urdfdom, as an independent reference for the
// cfmpc dynamics (tests/dynamics/test_against_kdl.cpp). It shares no code with cfmpc's loader.
//
// One KDL segment per URDF joint on the path from the root link to the tip link, named after the
// joint's child link, so fixed joints stay as segments with a KDL::Joint::None joint (cfmpc merges
// them). Segment i's frame is the URDF frame of its child link, KDL's inertia of segment i is that
// link's inertial in that frame, and the chain's base frame is the root link's frame. The root
// link's own inertial is left out, as it is fixed.

#include <kdl/chain.hpp>
#include <string>

namespace cfmpc {
namespace reference {

// Throws std::runtime_error naming the file and the link or joint if the URDF does not parse, a
// link is unknown, the root is not an ancestor of the tip, or a joint is floating or planar.
KDL::Chain kdlChainFromUrdfFile(const std::string& path, const std::string& root_link,
                                const std::string& tip_link);
KDL::Chain kdlChainFromUrdfString(const std::string& xml, const std::string& root_link,
                                  const std::string& tip_link);

// The same chain on a six-joint mount at the root link's origin: massless segments on TransX,
// TransY, TransZ, RotX, RotY and RotZ of the root frame, then the root link's own inertial on a
// fixed segment, then the chain. At zero position, velocity and acceleration of the six, KDL's
// inverse dynamics gives them, in that order, the wrench the mount exerts on the robot (base link
// included): the force along the root frame's axes and the moment about them through its origin
// (each massless segment passes on the whole wrench).
KDL::Chain kdlMountedChainFromUrdfFile(const std::string& path, const std::string& root_link,
                                       const std::string& tip_link);
KDL::Chain kdlMountedChainFromUrdfString(const std::string& xml, const std::string& root_link,
                                         const std::string& tip_link);

}  // namespace reference
}  // namespace cfmpc
