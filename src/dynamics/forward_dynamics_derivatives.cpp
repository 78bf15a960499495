// See cfmpc/dynamics/forward_dynamics_derivatives.hpp.

#include "cfmpc/dynamics/forward_dynamics_derivatives.hpp"

#include "cfmpc/dynamics/cholesky.hpp"
#include "cfmpc/dynamics/detail/recursions.hpp"
#include "cfmpc/dynamics/detail/rnea_derivatives_backward.hpp"

namespace cfmpc {
namespace {

// out ← −A B for square n × n matrices, columns outermost so the innermost loop runs down contiguous
// columns (which the compiler vectorizes; Eigen's dynamic lazy product does not): each entry is
// (0 − a_i0 b_0j) − a_i1 b_1j − …, in order of k. With N fixed the column is summed in a local array,
// which the compiler keeps in registers and vectorizes (stores into out it must assume alias A and B);
// the arithmetic is the same for every N.
template <int N>
void multiplyNegated(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, Eigen::MatrixXd& out) {
  if constexpr (N == Eigen::Dynamic) {
    const Eigen::Index n = A.rows();
    for (Eigen::Index j = 0; j < n; ++j) {
      double* o = out.col(j).data();
      for (Eigen::Index i = 0; i < n; ++i) o[i] = 0.0;
      for (Eigen::Index k = 0; k < n; ++k) {
        const double b = B(k, j);
        const double* a = A.col(k).data();
        for (Eigen::Index i = 0; i < n; ++i) o[i] -= a[i] * b;
      }
    }
  } else {
    const double* a = A.data();
    const double* b = B.data();
    double* o = out.data();
    for (int j = 0; j < N; ++j) {
      double column[N];
      for (int i = 0; i < N; ++i) column[i] = 0.0;
      for (int k = 0; k < N; ++k) {
        const double bkj = b[k + j * N];
        for (int i = 0; i < N; ++i) column[i] -= a[i + k * N] * bkj;
      }
      for (int i = 0; i < N; ++i) o[i + j * N] = column[i];
    }
  }
}

void multiplyNegated(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, Eigen::MatrixXd& out) {
  if (A.rows() == 7) multiplyNegated<7>(A, B, out);
  else multiplyNegated<Eigen::Dynamic>(A, B, out);
}

}  // namespace

void forwardDynamicsDerivatives(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                                const Eigen::Ref<const Eigen::VectorXd>& v, PointForces forces) {
  assertArgumentSizes("forwardDynamicsDerivatives",
                      {{"data", data.n, model.nq()}, {"q", q.size(), model.nq()}, {"v", v.size(), model.nv()}});
  detail::rneaAccelerationPass(data, v, data.ddq);
  detail::subtractPointForces(data, forces);
  detail::rneaDerivativesBackward(data, forces, true);
  choleskyInverse(data.mass_matrix_factor, data.inverse_factor, data.Minv);
  multiplyNegated(data.Minv, data.dtau_dq, data.ddq_dq);
  multiplyNegated(data.Minv, data.dtau_dv, data.ddq_dv);
}

}  // namespace cfmpc
