#pragma once
// Problems with known answers for the solver tests (beside the random LQ problems of
// support/lqr_problems.hpp), and the independent references they are checked against: a discrete Riccati recursion in absolute coordinates, a dense KKT solve of the whole
// LQ problem, a brute-force enumeration of active sets for box-QPs, and a damped pendulum.
// None of these share code with the solver.

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <vector>

#include "cfmpc/core/action_model.hpp"
#include "cfmpc/core/lqr_action.hpp"
#include "cfmpc/core/shooting_problem.hpp"
#include "support/lqr_problems.hpp"

namespace cfmpc_test {

// An LQ node that cannot evaluate beyond |x_i| ≤ limit: cost = NaN there.
class NanBeyond : public cfmpc::ActionModel {
 public:
  NanBeyond(std::shared_ptr<const cfmpc::LqrAction> inner, double limit)
      : ActionModel(inner->nx(), inner->nu()), inner_(std::move(inner)), limit_(limit) {}
  std::unique_ptr<cfmpc::ActionData> createData() const override { return inner_->createData(); }
  void calc(cfmpc::ActionData& d, const Eigen::Ref<const Eigen::VectorXd>& x,
            const Eigen::Ref<const Eigen::VectorXd>& u) const override {
    inner_->calc(d, x, u);
    if (x.cwiseAbs().maxCoeff() > limit_) d.cost = std::numeric_limits<double>::quiet_NaN();
  }
  void calcDiff(cfmpc::ActionData& d, const Eigen::Ref<const Eigen::VectorXd>& x,
                const Eigen::Ref<const Eigen::VectorXd>& u) const override {
    inner_->calcDiff(d, x, u);
  }
  void calc(cfmpc::ActionData& d, const Eigen::Ref<const Eigen::VectorXd>& x) const override {
    inner_->calc(d, x);
    if (x.cwiseAbs().maxCoeff() > limit_) d.cost = std::numeric_limits<double>::quiet_NaN();
  }
  void calcDiff(cfmpc::ActionData& d, const Eigen::Ref<const Eigen::VectorXd>& x) const override {
    inner_->calcDiff(d, x);
  }

 private:
  std::shared_ptr<const cfmpc::LqrAction> inner_;
  double limit_;
};

struct Trajectory {
  std::vector<Eigen::VectorXd> xs, us;
  std::vector<Eigen::MatrixXd> K;  // feedback gains of the optimal affine policy u_t = K_t x_t + k_t
};

// Textbook Riccati recursion on V_t(x) = ½xᵀP_t x + p_tᵀx in absolute coordinates, then a forward
// simulation of the optimal policy from x0.
inline Trajectory riccati(const LqrProblem& p) {
  std::vector<Eigen::MatrixXd> K(p.T), P(p.T + 1);
  std::vector<Eigen::VectorXd> k(p.T), pv(p.T + 1);
  P[p.T] = p.terminal->Q();
  pv[p.T] = p.terminal->q();
  for (int t = p.T - 1; t >= 0; --t) {
    const cfmpc::LqrAction& m = *p.running[t];
    const Eigen::VectorXd affine = P[t + 1] * m.c() + pv[t + 1];
    const Eigen::MatrixXd huu = m.R() + m.B().transpose() * P[t + 1] * m.B();
    const Eigen::MatrixXd hux = m.N().transpose() + m.B().transpose() * P[t + 1] * m.A();
    const Eigen::VectorXd hu = m.r() + m.B().transpose() * affine;
    const Eigen::MatrixXd hxx = m.Q() + m.A().transpose() * P[t + 1] * m.A();
    const Eigen::VectorXd hx = m.q() + m.A().transpose() * affine;
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(huu);
    K[t] = -ldlt.solve(hux);
    k[t] = -ldlt.solve(hu);
    P[t] = hxx + hux.transpose() * K[t];
    P[t] = 0.5 * (P[t] + P[t].transpose()).eval();
    pv[t] = hx + hux.transpose() * k[t];
  }
  Trajectory out;
  out.K = K;
  out.xs.push_back(p.x0);
  for (int t = 0; t < p.T; ++t) {
    out.us.push_back(K[t] * out.xs[t] + k[t]);
    const cfmpc::LqrAction& m = *p.running[t];
    out.xs.push_back(m.A() * out.xs[t] + m.B() * out.us[t] + m.c());
  }
  return out;
}

// The whole problem as one equality-constrained QP in z = (x_0 … x_T, u_0 … u_T−1), solved through
// its KKT system with a full-pivoting LU.
inline Trajectory denseKkt(const LqrProblem& p) {
  const int nz = (p.T + 1) * p.nx + p.T * p.nu, nc = (p.T + 1) * p.nx;
  const auto xi = [&](int t) { return t * p.nx; };
  const auto ui = [&](int t) { return (p.T + 1) * p.nx + t * p.nu; };
  Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(nz + nc, nz + nc);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(nz + nc);
  for (int t = 0; t < p.T; ++t) {
    const cfmpc::LqrAction& m = *p.running[t];
    kkt.block(xi(t), xi(t), p.nx, p.nx) = m.Q();
    kkt.block(ui(t), ui(t), p.nu, p.nu) = m.R();
    kkt.block(xi(t), ui(t), p.nx, p.nu) = m.N();
    kkt.block(ui(t), xi(t), p.nu, p.nx) = m.N().transpose();
    rhs.segment(xi(t), p.nx) = -m.q();
    rhs.segment(ui(t), p.nu) = -m.r();
  }
  kkt.block(xi(p.T), xi(p.T), p.nx, p.nx) = p.terminal->Q();
  rhs.segment(xi(p.T), p.nx) = -p.terminal->q();
  // Constraint rows: x_0 = x̃; x_t+1 − A x_t − B u_t = c.
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(nc, nz);
  Eigen::VectorXd d(nc);
  C.block(0, xi(0), p.nx, p.nx).setIdentity();
  d.head(p.nx) = p.x0;
  for (int t = 0; t < p.T; ++t) {
    const cfmpc::LqrAction& m = *p.running[t];
    const int row = (t + 1) * p.nx;
    C.block(row, xi(t + 1), p.nx, p.nx).setIdentity();
    C.block(row, xi(t), p.nx, p.nx) = -m.A();
    C.block(row, ui(t), p.nx, p.nu) = -m.B();
    d.segment(row, p.nx) = m.c();
  }
  kkt.block(nz, 0, nc, nz) = C;
  kkt.block(0, nz, nz, nc) = C.transpose();
  rhs.tail(nc) = d;
  const Eigen::VectorXd z = kkt.fullPivLu().solve(rhs);
  Trajectory out;
  for (int t = 0; t <= p.T; ++t) out.xs.push_back(z.segment(xi(t), p.nx));
  for (int t = 0; t < p.T; ++t) out.us.push_back(z.segment(ui(t), p.nu));
  return out;
}

// Global minimizer of ½xᵀHx + gᵀx on lower ≤ x ≤ upper (H ≻ 0) by enumerating the 3ⁿ assignments
// of each variable to free / at lower / at upper: the assignment whose equality-constrained
// minimizer is primal feasible and has multipliers of the right sign is the unique KKT point.
struct BruteForceSolution {
  Eigen::VectorXd x;
  std::vector<int> state;  // per variable: 0 free, −1 at lower, +1 at upper
  double multiplier_margin = 0.0;  // smallest |∇f_i| over bound variables: how degenerate the set is
};

inline BruteForceSolution bruteForceBoxQp(const Eigen::MatrixXd& H, const Eigen::VectorXd& g,
                                          const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) {
  const int n = static_cast<int>(g.size());
  int combinations = 1;
  for (int i = 0; i < n; ++i) combinations *= 3;
  BruteForceSolution best;
  double best_value = std::numeric_limits<double>::infinity();
  std::vector<int> state(n);
  for (int code = 0; code < combinations; ++code) {
    int c = code;
    bool possible = true;
    for (int i = 0; i < n; ++i, c /= 3) {
      state[i] = c % 3 - 1;
      if ((state[i] == -1 && !std::isfinite(lower(i))) || (state[i] == 1 && !std::isfinite(upper(i)))) possible = false;
    }
    if (!possible) continue;
    Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
    std::vector<int> free;
    for (int i = 0; i < n; ++i) {
      if (state[i] == -1) x(i) = lower(i);
      if (state[i] == 1) x(i) = upper(i);
      if (state[i] == 0) free.push_back(i);
    }
    if (!free.empty()) {
      const int nf = static_cast<int>(free.size());
      Eigen::MatrixXd Hff(nf, nf);
      Eigen::VectorXd rhs(nf);
      for (int a = 0; a < nf; ++a) {
        rhs(a) = -g(free[a]);
        for (int i = 0; i < n; ++i)
          if (state[i] != 0) rhs(a) -= H(free[a], i) * x(i);
        for (int b = 0; b < nf; ++b) Hff(a, b) = H(free[a], free[b]);
      }
      const Eigen::VectorXd xf = Hff.ldlt().solve(rhs);
      for (int a = 0; a < nf; ++a) x(free[a]) = xf(a);
    }
    const double slack = 1e-12 * (1.0 + x.cwiseAbs().maxCoeff());
    const Eigen::VectorXd gradient = g + H * x;
    bool kkt = true;
    double margin = std::numeric_limits<double>::infinity();
    for (int i = 0; i < n && kkt; ++i) {
      if (state[i] == 0) kkt = x(i) >= lower(i) - slack && x(i) <= upper(i) + slack;
      if (state[i] == -1) kkt = gradient(i) >= -1e-9 * (1.0 + g.cwiseAbs().maxCoeff());
      if (state[i] == 1) kkt = gradient(i) <= 1e-9 * (1.0 + g.cwiseAbs().maxCoeff());
      if (state[i] != 0) margin = std::min(margin, std::abs(gradient(i)));
    }
    if (!kkt) continue;
    const double value = 0.5 * x.dot(H * x) + g.dot(x);
    if (value < best_value) {
      best_value = value;
      best.x = x;
      best.state = state;
      best.multiplier_margin = margin;
    }
  }
  return best;
}

// The LQ problem condensed on the controls with x_0 fixed: x = S u + s, so the cost is a QP in
// u = (u_0 … u_T−1) alone. Used with bruteForceBoxQp as the reference of the box-constrained LQR.
struct CondensedQp {
  Eigen::MatrixXd H;
  Eigen::VectorXd g;
};

inline CondensedQp condense(const LqrProblem& p) {
  const int nU = p.T * p.nu;
  std::vector<Eigen::MatrixXd> S(p.T + 1, Eigen::MatrixXd::Zero(p.nx, nU));
  std::vector<Eigen::VectorXd> s(p.T + 1);
  s[0] = p.x0;
  for (int t = 0; t < p.T; ++t) {
    const cfmpc::LqrAction& m = *p.running[t];
    S[t + 1] = m.A() * S[t];
    S[t + 1].block(0, t * p.nu, p.nx, p.nu) += m.B();
    s[t + 1] = m.A() * s[t] + m.c();
  }
  CondensedQp qp{Eigen::MatrixXd::Zero(nU, nU), Eigen::VectorXd::Zero(nU)};
  for (int t = 0; t < p.T; ++t) {
    const cfmpc::LqrAction& m = *p.running[t];
    Eigen::MatrixXd E = Eigen::MatrixXd::Zero(p.nu, nU);  // u_t = E u
    E.block(0, t * p.nu, p.nu, p.nu).setIdentity();
    qp.H += S[t].transpose() * m.Q() * S[t] + E.transpose() * m.R() * E + S[t].transpose() * m.N() * E +
            E.transpose() * m.N().transpose() * S[t];
    qp.g += S[t].transpose() * (m.Q() * s[t] + m.q()) + E.transpose() * (m.N().transpose() * s[t] + m.r());
  }
  qp.H += S[p.T].transpose() * p.terminal->Q() * S[p.T];
  qp.g += S[p.T].transpose() * (p.terminal->Q() * s[p.T] + p.terminal->q());
  qp.H = 0.5 * (qp.H + qp.H.transpose()).eval();
  return qp;
}

// Damped pendulum, explicit Euler: θ⁺ = θ + Δt ω, ω⁺ = ω + Δt (−(g/l) sin θ − b ω + u/(m l²)), with
// state x = (θ, ω) and torque u. Cost Δt·(½w_θ e(θ)² + ½w_ω ω² + ½w_u u²), e = θ − θ_ref, or with
// cosine_cost the non-convex Δt·(w_θ (1 − cos(θ − θ_ref)) + …) whose exact Hessian is indefinite
// away from the target — the case that needs regularization. Terminal cost without Δt and control.
class Pendulum : public cfmpc::ActionModel {
 public:
  struct Parameters {
    double dt = 0.05, gravity = 9.81, length = 1.0, mass = 1.0, damping = 0.1;
    double angle_weight = 1.0, velocity_weight = 0.1, control_weight = 0.01;
    double target_angle = M_PI;
    bool cosine_cost = false;
    bool terminal = false;
  };

  Pendulum(const Parameters& parameters, double torque_limit)
      : ActionModel(2, parameters.terminal ? 0 : 1), p_(parameters) {
    if (!p_.terminal && std::isfinite(torque_limit))
      setControlLimits(Eigen::VectorXd::Constant(1, -torque_limit), Eigen::VectorXd::Constant(1, torque_limit));
  }

  void calc(cfmpc::ActionData& d, const Eigen::Ref<const Eigen::VectorXd>& x,
            const Eigen::Ref<const Eigen::VectorXd>& u) const override {
    const double acceleration = -p_.gravity / p_.length * std::sin(x(0)) - p_.damping * x(1) +
                                u(0) / (p_.mass * p_.length * p_.length);
    d.xnext(0) = x(0) + p_.dt * x(1);
    d.xnext(1) = x(1) + p_.dt * acceleration;
    d.cost = p_.dt * (stateCost(x) + 0.5 * p_.control_weight * u(0) * u(0));
  }
  void calcDiff(cfmpc::ActionData& d, const Eigen::Ref<const Eigen::VectorXd>& x,
                const Eigen::Ref<const Eigen::VectorXd>& u) const override {
    d.Fx << 1.0, p_.dt, -p_.dt * p_.gravity / p_.length * std::cos(x(0)), 1.0 - p_.dt * p_.damping;
    d.Fu << 0.0, p_.dt / (p_.mass * p_.length * p_.length);
    stateDerivatives(d, x, p_.dt);
    d.Lu(0) = p_.dt * p_.control_weight * u(0);
    d.Luu(0, 0) = p_.dt * p_.control_weight;
    d.Lxu.setZero();
  }
  void calc(cfmpc::ActionData& d, const Eigen::Ref<const Eigen::VectorXd>& x) const override { d.cost = stateCost(x); }
  void calcDiff(cfmpc::ActionData& d, const Eigen::Ref<const Eigen::VectorXd>& x) const override {
    stateDerivatives(d, x, 1.0);
  }

 private:
  double stateCost(const Eigen::Ref<const Eigen::VectorXd>& x) const {
    const double e = x(0) - p_.target_angle;
    const double angle = p_.cosine_cost ? p_.angle_weight * (1.0 - std::cos(e)) : 0.5 * p_.angle_weight * e * e;
    return angle + 0.5 * p_.velocity_weight * x(1) * x(1);
  }
  void stateDerivatives(cfmpc::ActionData& d, const Eigen::Ref<const Eigen::VectorXd>& x, double scale) const {
    const double e = x(0) - p_.target_angle;
    d.Lx(0) = scale * p_.angle_weight * (p_.cosine_cost ? std::sin(e) : e);
    d.Lx(1) = scale * p_.velocity_weight * x(1);
    d.Lxx << scale * p_.angle_weight * (p_.cosine_cost ? std::cos(e) : 1.0), 0.0, 0.0, scale * p_.velocity_weight;
  }
  Parameters p_;
};

struct PendulumProblem {
  std::vector<std::shared_ptr<const cfmpc::ActionModel>> running;
  std::shared_ptr<const cfmpc::ActionModel> terminal;
  std::unique_ptr<cfmpc::ShootingProblem> problem;
};

inline PendulumProblem pendulumProblem(int T, double torque_limit, const Eigen::Vector2d& x0,
                                       Pendulum::Parameters parameters = {}, double terminal_weight = 100.0) {
  PendulumProblem out;
  parameters.terminal = false;
  auto node = std::make_shared<Pendulum>(parameters, torque_limit);
  out.running.assign(static_cast<size_t>(T), node);
  Pendulum::Parameters terminal = parameters;
  terminal.terminal = true;
  terminal.angle_weight *= terminal_weight;
  terminal.velocity_weight *= terminal_weight;
  out.terminal = std::make_shared<Pendulum>(terminal, torque_limit);
  out.problem = std::make_unique<cfmpc::ShootingProblem>(x0, out.running, out.terminal);
  return out;
}

inline double maxDifference(const std::vector<Eigen::VectorXd>& a, const std::vector<Eigen::VectorXd>& b) {
  double d = 0.0;
  for (size_t t = 0; t < a.size(); ++t) d = std::max(d, (a[t] - b[t]).cwiseAbs().maxCoeff());
  return d;
}

}  // namespace cfmpc_test
