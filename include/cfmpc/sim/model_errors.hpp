#pragma once
// The errors a real arm's model has, which only the plant knows: the controller keeps predicting with
// the URDF's rigid bodies (eqs. 3–4) while the plant adds what the URDF leaves out — viscous and
// Coulomb joint friction, the motors' rotor inertia reflected through the gears (armature), link
// masses off by a few per cent, a payload at the flange. Both plants take these; the built-in one
// models the damping and the masses (the armature and friction loss need MuJoCo's joint model).

#include <Eigen/Core>
#include <string>

#include "cfmpc/model/model.hpp"
#include "cfmpc/spatial/inertia.hpp"

namespace cfmpc {

struct ModelErrors {
  // Per joint (nv), or empty for none.
  Eigen::VectorXd joint_damping;  // [N m s/rad], τ = −D q̇
  Eigen::VectorXd armature;       // [kg m²], added to M's diagonal
  Eigen::VectorXd friction_loss;  // [N m], Coulomb friction: |τ_f| ≤ F, opposing q̇
  double mass_scale = 1.0;        // [-], every moving link's mass and rotational inertia times this
  Eigen::VectorXd link_mass_scale;  // n [-], or empty: link k's own factor besides mass_scale
  double payload_mass = 0.0;      // [kg], a point mass rigidly fixed to payload_frame
  std::string payload_frame;      // a frame of the model (empty: the last link's own frame)
  Eigen::Vector3d payload_center = Eigen::Vector3d::Zero();  // [m], in payload_frame

  static constexpr double kMaximumMassScale = 10.0;

  bool hasMassErrors() const {
    return mass_scale != 1.0 || payload_mass != 0.0 || (link_mass_scale.array() != 1.0).any();
  }

  // The factor on link k's mass and rotational inertia (k = 1..n): mass_scale times link k's own.
  double massScaleOf(int link) const;
  // Link k's inertia with its factor applied (its centre of mass stays).
  Inertia scaled(Inertia inertia, int link) const;
  // The payload as a point mass in the frame of the link that carries payload_frame; `link` is set to
  // that link (1..n). After validate().
  Inertia payload(const Model& model, int& link) const;

  // Throws std::invalid_argument naming `where`, the field and the bad value: vectors of a size other
  // than 0 or nv or with negative or non-finite entries, mass_scale or a link_mass_scale entry not in
  // (0, kMaximumMassScale], a
  // negative payload mass, an unknown payload frame or one on the fixed base.
  void validate(const Model& model, const std::string& where) const;
};

// `model` with the mass errors applied: each moving link's inertia scaled by mass_scale, then the
// payload welded to the link that carries payload_frame. The plant's truth; the controller keeps
// `model`.
Model withMassErrors(const Model& model, const ModelErrors& errors);

}  // namespace cfmpc
