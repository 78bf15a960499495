#pragma once
// Cholesky factorization M = L Lᵀ of the joint-space inertia, its solves and M⁻¹ = L⁻ᵀ L⁻¹, as plain
// loops: at n ≈ 7 they take a fraction of what Eigen's blocked dynamic-size kernels spend on
// dispatch and packing, and they never allocate. forwardDynamics leaves the factor of M(q) in
// Data::mass_matrix_factor.

#include <Eigen/Core>

namespace cfmpc {

// Lower triangle of L into L (n x n like M; the strict upper triangle is left untouched). False if
// M is not numerically positive definite, or not finite.
bool choleskyFactor(const Eigen::MatrixXd& M, Eigen::MatrixXd& L);

// b ← L⁻¹ b (forward substitution); bᵀ M⁻¹ b is then ‖b‖².
void choleskyForwardSolveInPlace(const Eigen::MatrixXd& L, Eigen::VectorXd& b);

// b ← M⁻¹ b.
void choleskySolveInPlace(const Eigen::MatrixXd& L, Eigen::VectorXd& b);

// Minv ← M⁻¹ = L⁻ᵀ L⁻¹ (full, symmetric); Linv (n x n) is scratch for the lower triangle of L⁻¹.
void choleskyInverse(const Eigen::MatrixXd& L, Eigen::MatrixXd& Linv, Eigen::MatrixXd& Minv);

}  // namespace cfmpc
