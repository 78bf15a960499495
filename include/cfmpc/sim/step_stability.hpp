#pragma once
// When is the plant's semi-implicit Euler step stable on a contact spring?
//
// A contact of stiffness k and damping d on a body of effective mass m (for a link, the mass the
// contact direction n sees: m = 1 / (nᵀ J M⁻¹ Jᵀ n)) integrated by v⁺ = v + h (−k x − d v)/m,
// x⁺ = x + h v⁺ has the step matrix [[1 − a, h(1 − b)], [−h k/m, 1 − b]] with a = (ωh)², b = 2ζωh,
// ω = √(k/m), ζ = d / (2√(k m)): trace 2 − a − b, determinant 1 − b. Jury's conditions
// (|det| < 1, |trace| < 1 + det) give b < 2 and a + 2b < 4, i.e.
//     ωh < 2 (√(1 + ζ²) − ζ),
// which is ωh < 2 undamped and tends to h < 2m/d (the explicit damper's own limit) as ζ grows.
// It is the bound for a contact that stays closed. One that opens and closes (an impact) can gain
// energy at a large ωh well inside it: one reason the simulator keeps a margin, and the default
// step keeps ωh ≈ 0.1 on the stiffest intended contact.

namespace cfmpc {

// The largest stable step h [s] for stiffness k [N/m] (or N m/rad), damping d and mass m [kg]
// (or kg m²); infinite when neither spring nor damper acts.
double semiImplicitEulerStepBound(double stiffness, double damping, double mass);

}  // namespace cfmpc
