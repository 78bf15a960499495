#pragma once
// Loading a Model from URDF (urdfdom). The chain runs from `root_link` (default: the URDF's root)
// to `tip_link` (default: the end of the only serial chain). Links joined by fixed joints are
// merged into one link with their inertias summed, and their names become frames.
//
// Every defect throws std::invalid_argument whose message starts with the file and names the
// element and the problem: missing file (or not a regular file, or over 64 MiB), malformed XML,
// unknown root/tip, a link that is the child of two joints or lies on a kinematic loop, a branch
// where a chain is needed (a moving joint off the chain or past the tip, whose mass would be lost),
// a moving link with no inertial, a negative mass or a non-physical inertia (not positive definite,
// or breaking the triangle inequality), an unsupported joint type (floating, planar). urdfdom's own
// messages are captured and quoted rather than printed.

#include <string>

#include "cfmpc/model/model.hpp"

namespace cfmpc {

struct UrdfOptions {
  std::string root_link;  // empty: the URDF's root link
  std::string tip_link;   // empty: the end of the only serial chain
};

Model loadUrdf(const std::string& path, const UrdfOptions& options = {});
Model loadUrdfFromString(const std::string& xml, const UrdfOptions& options = {},
                         const std::string& source_name = "<string>");

}  // namespace cfmpc
