// Cᵀ(q, v) v (dynamics/coriolis_transpose.hpp), the term the momentum observer's residual needs, on
// the LWR: against Ṁ v − C v by central differences of the CRBA, and its quadratic scaling in v.

#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>
#include <string>

#include "cfmpc/dynamics/coriolis_transpose.hpp"
#include "cfmpc/dynamics/crba.hpp"
#include "cfmpc/dynamics/rnea.hpp"
#include "cfmpc/model/urdf.hpp"
#include "support/finite_difference.hpp"
#include "support/random_states.hpp"

namespace cfmpc {
namespace {

const std::string kLwr = CFMPC_MODEL_DIR "/lwr4plus.urdf";

Eigen::VectorXd coriolisTransposeTimesVelocity(const Model& model, Data& data, const Eigen::VectorXd& q,
                                               const Eigen::VectorXd& v) {
  Eigen::VectorXd out(model.nv());
  cfmpc::coriolisTransposeTimesVelocity(model, data, q, v, out);
  return out;
}

// Ṁ v − C v = Cᵀ v (Ṁ = C + Cᵀ), Ṁ v by central differences of the CRBA along v. With ε = 1e-6 and
// the LWR's |M| of order one, the difference's truncation is O(ε²) ≈ 1e-12 and its rounding
// O(1e-16 / ε) ≈ 1e-10 per entry of M: 1e-6 relative (support/finite_difference.hpp) leaves three
// orders of margin (measured: 2.5e-9 at worst).
TEST(CoriolisTranspose, EqualsMassMatrixRateMinusCoriolis) {
  const Model model = loadUrdf(kLwr);
  Data data(model);
  test::RandomStates rnd(model, 11);
  const double eps = 1e-6;
  double worst = 0.0;
  for (int s = 0; s < 100; ++s) {
    const Eigen::VectorXd q = rnd.configuration(), v = rnd.vector(s < 50 ? 1.0 : 3.0);
    const Eigen::MatrixXd M_plus = crba(model, data, q + eps * v);
    const Eigen::MatrixXd M_minus = crba(model, data, q - eps * v);
    const Eigen::VectorXd Mdot_v = (M_plus - M_minus) / (2.0 * eps) * v;
    const Eigen::VectorXd C_v = nonLinearEffects(model, data, q, v) - gravityTorque(model, data, q);
    const Eigen::VectorXd expected = Mdot_v - C_v;
    const double error = test::relativeError(coriolisTransposeTimesVelocity(model, data, q, v), expected);
    worst = std::max(worst, error);
    EXPECT_LT(error, 1e-6) << "state " << s;
  }
  std::cout << "C^T v against Mdot v - C v: worst relative error " << worst << "\n";
}

// Cᵀ(q, v) v is quadratic in v, and zero at rest.
TEST(CoriolisTranspose, IsQuadraticInVelocity) {
  const Model model = loadUrdf(kLwr);
  Data data(model);
  test::RandomStates rnd(model, 12);
  for (int s = 0; s < 20; ++s) {
    const Eigen::VectorXd q = rnd.configuration(), v = rnd.vector();
    const Eigen::VectorXd once = coriolisTransposeTimesVelocity(model, data, q, v);
    EXPECT_LT((coriolisTransposeTimesVelocity(model, data, q, -2.0 * v) - 4.0 * once).norm(), 1e-12 * (1.0 + once.norm()));
    EXPECT_EQ(coriolisTransposeTimesVelocity(model, data, q, Eigen::VectorXd::Zero(model.nv())).norm(), 0.0);
  }
}

}  // namespace
}  // namespace cfmpc
