#pragma once
// The backward pass's node products (BoxFddp::expandEuler and the value update) with the arm's sizes
// fixed at compile time. A detail of src/solver/box_fddp.cpp, in a header so that
// tests/solver/test_box_fddp_euler_structure.cpp can check them against the dense products.

#include <Eigen/Core>

#include "cfmpc/core/action_model.hpp"
#include "cfmpc/solver/detail/lazy_product.hpp"

namespace cfmpc {

namespace detail {
// The products of one node of the backward pass with n = N and nu = N (full actuation) fixed at compile
// time, or Dynamic. At these sizes (14 x 7 times 7 x 14) Eigen's blocked GEMM spends more on packing than
// on flops; fixed sizes give unrolled kernels, and left factors are kept column-major (A_xᵀ is stored)
// so that every product runs on contiguous columns (the instruction counts of the speed pass are in
// benchmarks/README.md).
template <int N>
struct NodeKernels {
  static constexpr int NX = N == Eigen::Dynamic ? Eigen::Dynamic : 2 * N;
  template <int R, int C>
  using Map = Eigen::Map<Eigen::Matrix<double, R, C>>;
  template <int R, int C>
  using ConstMap = Eigen::Map<const Eigen::Matrix<double, R, C>>;

  struct EulerBuffers {
    Eigen::MatrixXd &VG, &VFx, &GtVFx, &A_xT, &A_uT;
    Eigen::VectorXd& Gtv;
  };
  struct NodeModel {
    Eigen::MatrixXd &Qxx, &Qxu, &Quu, &VFu, &GtVFu;
    Eigen::VectorXd &Qx, &Qu;
  };

  // See BoxFddp::expandEuler (src/solver/box_fddp.cpp).
  static void expandEuler(const ActionData& d, const Eigen::MatrixXd& V_next, const Eigen::VectorXd& v_next,
                          const EulerBuffers& b, const NodeModel& q) {
    const EulerStepStructure& e = d.euler;
    const Eigen::Index n = b.Gtv.size(), nx = 2 * n, nu = q.Qu.size();
    const double dt = e.time_step, c = e.position_gain;
    ConstMap<NX, NX> V(V_next.data(), nx, nx);
    ConstMap<NX, 1> v(v_next.data(), nx);
    Map<NX, N> VG(b.VG.data(), nx, n);
    Map<NX, NX> VFx(b.VFx.data(), nx, nx);
    Map<N, NX> GtVFx(b.GtVFx.data(), n, nx);
    Map<NX, N> A_xT(b.A_xT.data(), nx, n);
    Map<N, 1> Gtv(b.Gtv.data(), n);
    Map<NX, NX> Qxx(q.Qxx.data(), nx, nx);
    Map<NX, 1> Qx(q.Qx.data(), nx);

    A_xT = ConstMap<N, NX>(e.acceleration_dx.data(), n, nx).transpose();
    VG = c * V.leftCols(n) + dt * V.rightCols(n);
    VFx.leftCols(n) = V.leftCols(n);
    VFx.rightCols(n) = dt * V.leftCols(n) + V.rightCols(n);
    lazyProduct<true>(VFx, VFx, VG, A_xT.transpose());
    GtVFx = c * VFx.topRows(n) + dt * VFx.bottomRows(n);
    Qxx = ConstMap<NX, NX>(d.Lxx.data(), nx, nx);
    Qxx.topRows(n) += VFx.topRows(n);
    Qxx.bottomRows(n) += dt * VFx.topRows(n) + VFx.bottomRows(n);
    lazyProduct<true>(Qxx, Qxx, A_xT, GtVFx);

    Gtv = c * v.head(n) + dt * v.tail(n);
    Qx = ConstMap<NX, 1>(d.Lx.data(), nx);
    Qx.head(n) += v.head(n);
    Qx.tail(n) += dt * v.head(n) + v.tail(n);
    lazyProduct<true>(Qx, Qx, A_xT, Gtv);
    if (nu == 0) return;

    ConstMap<N, N> A_u(e.acceleration_du.data(), n, nu);
    Map<N, N> A_uT(b.A_uT.data(), nu, n);
    Map<NX, N> VFu(q.VFu.data(), nx, nu);
    Map<N, N> GtVFu(q.GtVFu.data(), n, nu);
    Map<NX, N> Qxu(q.Qxu.data(), nx, nu);
    Map<N, 1> Qu(q.Qu.data(), nu);
    Map<N, N> Quu(q.Quu.data(), nu, nu);
    A_uT = A_u.transpose();
    lazyProduct<false>(VFu, VFu, VG, A_u);
    GtVFu = c * VFu.topRows(n) + dt * VFu.bottomRows(n);
    Qu = ConstMap<N, 1>(d.Lu.data(), nu);
    lazyProduct<true>(Qu, Qu, A_uT, Gtv);
    Qxu = ConstMap<NX, N>(d.Lxu.data(), nx, nu);
    Qxu.topRows(n) += VFu.topRows(n);
    Qxu.bottomRows(n) += dt * VFu.topRows(n) + VFu.bottomRows(n);
    lazyProduct<true>(Qxu, Qxu, A_xT, GtVFu);
    Quu = ConstMap<N, N>(d.Luu.data(), nu, nu);
    lazyProduct<true>(Quu, Quu, A_uT, GtVFu);
  }

  // V_x = Q_x + Q_xu k, V_xx = Q_xx + Q_xu K.
  static void updateValue(const Eigen::VectorXd& Qx_buffer, const Eigen::MatrixXd& Qxx_buffer,
                          const Eigen::MatrixXd& Qxu_buffer, const Eigen::VectorXd& k_buffer,
                          const Eigen::MatrixXd& K_buffer, Eigen::VectorXd& Vx_buffer, Eigen::MatrixXd& Vxx_buffer) {
    const Eigen::Index nx = Qxu_buffer.rows(), nu = Qxu_buffer.cols();
    ConstMap<NX, N> Qxu(Qxu_buffer.data(), nx, nu);
    Map<NX, NX> Vxx(Vxx_buffer.data(), nx, nx);
    Map<NX, 1> Vx(Vx_buffer.data(), nx);
    lazyProduct<true>(Vx, ConstMap<NX, 1>(Qx_buffer.data(), nx), Qxu, ConstMap<N, 1>(k_buffer.data(), nu));
    lazyProduct<true>(Vxx, ConstMap<NX, NX>(Qxx_buffer.data(), nx, nx), Qxu, ConstMap<N, NX>(K_buffer.data(), nu, nx));
  }
};

// Calls f(NodeKernels<N>{}) with N fixed for the arms we ship (n = nu = 7, and 6), Dynamic otherwise.
template <class F>
void withNodeKernels(Eigen::Index nx, Eigen::Index nu, F&& f) {
  if (nx == 14 && (nu == 7 || nu == 0)) f(NodeKernels<7>{});
  else if (nx == 12 && (nu == 6 || nu == 0)) f(NodeKernels<6>{});
  else f(NodeKernels<Eigen::Dynamic>{});
}
}  // namespace detail

}  // namespace cfmpc
