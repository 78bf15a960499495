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

    // Blocks of n rows or columns are taken with n fixed (topRows<N>), so that their sums unroll. Each
    // sum with E is formed in one pass into the buffer that the product then accumulates onto (L + Eᵀ Y
    // as L + Y on the top rows, L + (Δt Y_top + Y_bottom) on the bottom ones: Eigen's own bracketing of
    // the copy-then-add it replaces), and a plain copy is passed to the product as its initial value
    // instead of being made: the same operations in the same order, fewer passes over the 14 x 14 blocks.
    A_xT = ConstMap<N, NX>(e.acceleration_dx.data(), n, nx).transpose();
    const auto V_q = V.template leftCols<N>(n), V_v = V.template rightCols<N>(n);
    VG = c * V_q + dt * V_v;
    VFx.template rightCols<N>(n) = dt * V_q + V_v;
    lazyProduct<true>(VFx.template leftCols<N>(n), V_q, VG, A_xT.transpose().template leftCols<N>(n));
    lazyProduct<true>(VFx.template rightCols<N>(n), VFx.template rightCols<N>(n), VG,
                      A_xT.transpose().template rightCols<N>(n));
    const auto VFx_q = VFx.template topRows<N>(n), VFx_v = VFx.template bottomRows<N>(n);
    GtVFx = c * VFx_q + dt * VFx_v;
    ConstMap<NX, NX> Lxx(d.Lxx.data(), nx, nx);
    Qxx.template topRows<N>(n) = Lxx.template topRows<N>(n) + VFx_q;
    Qxx.template bottomRows<N>(n) = Lxx.template bottomRows<N>(n) + (dt * VFx_q + VFx_v);
    lazyProduct<true>(Qxx, Qxx, A_xT, GtVFx);

    const auto v_q = v.template segment<N>(0, n), v_v = v.template segment<N>(n, n);
    Gtv = c * v_q + dt * v_v;
    ConstMap<NX, 1> Lx(d.Lx.data(), nx);
    Qx.template segment<N>(0, n) = Lx.template segment<N>(0, n) + v_q;
    Qx.template segment<N>(n, n) = Lx.template segment<N>(n, n) + (dt * v_q + v_v);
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
    const auto VFu_q = VFu.template topRows<N>(n), VFu_v = VFu.template bottomRows<N>(n);
    GtVFu = c * VFu_q + dt * VFu_v;
    lazyProduct<true>(Qu, ConstMap<N, 1>(d.Lu.data(), nu), A_uT, Gtv);
    ConstMap<NX, N> Lxu(d.Lxu.data(), nx, nu);
    Qxu.template topRows<N>(n) = Lxu.template topRows<N>(n) + VFu_q;
    Qxu.template bottomRows<N>(n) = Lxu.template bottomRows<N>(n) + (dt * VFu_q + VFu_v);
    lazyProduct<true>(Qxu, Qxu, A_xT, GtVFu);
    lazyProduct<true>(Quu, ConstMap<N, N>(d.Luu.data(), nu, nu), A_uT, GtVFu);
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
