// Every cost term of cost_cases.hpp against its numdiff twin on random nodes, plus the properties
// the paper states or the costs promise (barrier exactly zero below b λ_max, the paper form's jump,
// the spring reproducing its feedback, tangential sliding, the Δt scale, argument checks).
//
// Tolerances, all relative: |A − B|max / max(1, |B|max) (support/finite_difference.hpp), 1e-5
// throughout; a wrong term is off by order one. Forward differences with h = √ε max(1, |z|) ≈ 1.5e-8
// err by ½ h |∂²f| (truncation) + 2ε |f| / h (rounding), each of relative order 1e-8 here.
// - Residual Jacobians: measured ≤ 1e-7, also for the contact forces (∂λ/∂q ≈ k_env |J| ≈ 3.5e3
//   N/rad, ∂²λ/∂q² of the same order, |λ| ≤ 30 N).
// - Gauss–Newton Hessians, 2c RᵀR from the numerical R: twice the Jacobians' error; measured ≤ 2e-7.
// - Exact Hessians against forward differences of the analytic gradient: rounding, plus truncation
//   where the gradient is not linear although the Hessian block is exact (Lu = 2c (u − g(q)) in q);
//   measured ≤ 4e-7.
// - Gradient from forward differences of the value: the truncation ½ h |∂²l/∂zᵢ²| is not small
//   beside |∇l| for the stiff contact costs (∂²l ≈ 2c k_env² |J|² ≈ 3e7 against ∇l ≈ 1e4 near λ_des),
//   so the bound is 1e-5 max(1, |∇l|max) + 2h |H|max: the analytic Hessian stands for the curvature
//   (its Gauss–Newton part dominates the curvature in the stiff cases; it is exact in the others),
//   with a margin of 4 on ½ h |∂²l|. Measured: the error reaches 1/4 of that bound for the contact
//   costs (the truncation term itself), ≤ 1/20 for the others.

#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <cmath>
#include <cstring>
#include <functional>
#include <iomanip>
#include <limits>
#include <stdexcept>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "cost_cases.hpp"
#include "cfmpc/ocp/contact_ocp.hpp"
#include "cfmpc/ocp/numdiff_cost.hpp"
#include "support/finite_difference.hpp"

namespace cfmpc {
namespace {

using test::relativeError;

constexpr double kJacobianTolerance = 1e-5;
constexpr double kHessianTolerance = 1e-5;
constexpr double kGradientTolerance = 1e-5;
constexpr int kStates = 12;

std::string scientific(double x) {
  std::ostringstream os;
  os << std::scientific << std::setprecision(2) << x;
  return os.str();
}

// The analytic (scale 1) derivatives of a cost at a node, stacked over z = (q, v, u).
struct Derivatives {
  Derivatives(const Model& model, int nu) : action(2 * model.nv(), nu) {}
  ActionData action;
  Eigen::VectorXd gradient(bool terminal) const {
    Eigen::VectorXd g(action.Lx.size() + (terminal ? 0 : action.Lu.size()));
    g.head(action.Lx.size()) = action.Lx;
    if (!terminal) g.tail(action.Lu.size()) = action.Lu;
    return g;
  }
  Eigen::MatrixXd hessian(bool terminal) const {
    const Eigen::Index nx = action.Lx.size(), nu = terminal ? 0 : action.Lu.size();
    Eigen::MatrixXd H(nx + nu, nx + nu);
    H.topLeftCorner(nx, nx) = action.Lxx;
    if (nu > 0) {
      H.topRightCorner(nx, nu) = action.Lxu;
      H.bottomLeftCorner(nu, nx) = action.Lxu.transpose();
      H.bottomRightCorner(nu, nu) = action.Luu;
    }
    return H;
  }
};

class CostAgainstNumDiff : public ::testing::TestWithParam<test::CostCase> {};

TEST_P(CostAgainstNumDiff, DerivativesMatchTheNumDiffTwin) {
  const test::CostCase& c = GetParam();
  const Model& model = test::lwr();
  const int n = model.nv(), nu = model.nv();
  const std::unique_ptr<Cost> cost = c.make(model);
  test::CaseNode sample(model, *cost, 17);
  const NumDiffCost twin(*cost, model, sample.contacts);
  const std::unique_ptr<CostData> data = cost->createData(model, nu);
  const std::unique_ptr<CostData> twin_cost_data = twin.createData(model, nu);
  auto& twin_data = static_cast<NumDiffCostData&>(*twin_cost_data);
  double worst_jacobian = 0.0, worst_hessian = 0.0, worst_exact = 0.0, worst_gradient = 0.0;

  for (int s = 0; s < kStates; ++s) {
    sample.draw(c, *cost);
    const bool terminal = !cost->usesControl() && s % 2 == 1;
    const NodeState node = sample.node(terminal);
    const Eigen::Index nz = terminal ? 2 * n : 2 * n + nu;
    SCOPED_TRACE("state " + std::to_string(s) + (terminal ? " (terminal)" : " (running)"));

    Derivatives analytic(model, nu), numeric(model, nu);
    const double value = cost->calc(*data, node);
    cost->calcDiff(*data, node, 1.0, analytic.action);
    ASSERT_TRUE(std::isfinite(value));
    EXPECT_NEAR(value, cost->weight() * data->residual.squaredNorm(), 1e-12 * std::max(1.0, value))
        << "the value is not c ‖r‖²";

    EXPECT_EQ(twin.calc(twin_data, node), value);
    twin.calcDiff(twin_data, node, 1.0, numeric.action);

    const double jacobian = std::max({relativeError(data->residual_dq, twin_data.residual_dq),
                                      relativeError(data->residual_dv, twin_data.residual_dv),
                                      terminal ? 0.0 : relativeError(data->residual_du, twin_data.residual_du)});
    EXPECT_LT(jacobian, kJacobianTolerance) << "residual Jacobians\n∂r/∂q analytic\n" << data->residual_dq
                                            << "\nnumeric\n" << twin_data.residual_dq << "\n∂r/∂v analytic\n"
                                            << data->residual_dv << "\nnumeric\n" << twin_data.residual_dv
                                            << "\n∂r/∂u analytic\n" << data->residual_du << "\nnumeric\n"
                                            << twin_data.residual_du;

    const Eigen::VectorXd g = analytic.gradient(terminal), g_numeric = numeric.gradient(terminal);
    const Eigen::MatrixXd H = analytic.hessian(terminal);
    double largest_z = std::max(node.q.cwiseAbs().maxCoeff(), node.v.cwiseAbs().maxCoeff());
    if (!terminal) largest_z = std::max(largest_z, node.u->cwiseAbs().maxCoeff());
    const double h = NumDiffCost::step(largest_z);
    const double gradient_bound =
        kGradientTolerance * std::max(1.0, g.cwiseAbs().maxCoeff()) + 2.0 * h * H.cwiseAbs().maxCoeff();
    const double gradient_error = (g - g_numeric).cwiseAbs().maxCoeff();
    EXPECT_LT(gradient_error, gradient_bound) << "gradient\nanalytic " << g.transpose() << "\nnumeric  " << g_numeric.transpose();

    const double hessian = relativeError(H, numeric.hessian(terminal));
    EXPECT_LT(hessian, kHessianTolerance) << "Gauss–Newton Hessian\nanalytic\n" << H << "\nfrom the numerical residual Jacobian\n"
                                          << numeric.hessian(terminal);

    twin.differentiateGradient(twin_data, node);
    EXPECT_LT(relativeError(twin_data.base_gradient.head(nz), g), 1e-15) << "differentiateGradient's base gradient";
    const Eigen::MatrixXd H_fd = twin_data.gradient_dz.topLeftCorner(nz, nz);
    double exact = 0.0;
    if (c.exact_in_x) exact = std::max(exact, relativeError(H.topLeftCorner(2 * n, 2 * n), H_fd.topLeftCorner(2 * n, 2 * n)));
    if (c.exact_in_u && !terminal) {
      exact = std::max(exact, relativeError(H.rightCols(nu), H_fd.rightCols(nu)));
      exact = std::max(exact, relativeError(H.bottomRows(nu), H_fd.bottomRows(nu)));
    }
    EXPECT_LT(exact, kHessianTolerance) << "exact Hessian\nanalytic\n" << H << "\ndifferences of the analytic gradient\n" << H_fd;

    worst_jacobian = std::max(worst_jacobian, jacobian);
    worst_hessian = std::max(worst_hessian, hessian);
    worst_exact = std::max(worst_exact, exact);
    worst_gradient = std::max(worst_gradient, gradient_error / gradient_bound);
  }
  RecordProperty("worst_jacobian_relative_error", scientific(worst_jacobian));
  RecordProperty("worst_gauss_newton_hessian_relative_error", scientific(worst_hessian));
  RecordProperty("worst_exact_hessian_relative_error", scientific(worst_exact));
  RecordProperty("worst_gradient_error_over_bound", scientific(worst_gradient));
}

// Running nodes add Δt × the derivatives (L = Δt l in the sum of eq. 10a), on top of what is there.
TEST_P(CostAgainstNumDiff, CalcDiffAddsScaledDerivatives) {
  const test::CostCase& c = GetParam();
  const Model& model = test::lwr();
  const int nu = model.nv();
  const std::unique_ptr<Cost> cost = c.make(model);
  test::CaseNode sample(model, *cost, 23);
  const std::unique_ptr<CostData> data = cost->createData(model, nu);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  const auto fill = [&](Eigen::MatrixXd& M) { M = M.unaryExpr([&](double) { return uniform(rng); }); };
  const double dt = 0.025;
  for (int s = 0; s < 4; ++s) {
    sample.draw(c, *cost);
    const NodeState node = sample.node(false);
    ActionData unit(2 * model.nv(), nu), scaled(2 * model.nv(), nu);
    Eigen::MatrixXd Lx(unit.Lx), Lu(unit.Lu), Lxx(unit.Lxx), Lxu(unit.Lxu), Luu(unit.Luu);
    fill(Lx), fill(Lu), fill(Lxx), fill(Lxu), fill(Luu);
    scaled.Lx = Lx, scaled.Lu = Lu, scaled.Lxx = Lxx, scaled.Lxu = Lxu, scaled.Luu = Luu;
    cost->calc(*data, node);
    cost->calcDiff(*data, node, 1.0, unit);
    cost->calc(*data, node);
    cost->calcDiff(*data, node, dt, scaled);
    EXPECT_LT(relativeError(scaled.Lx - Lx, dt * unit.Lx), 1e-12);
    EXPECT_LT(relativeError(scaled.Lu - Lu, dt * unit.Lu), 1e-12);
    EXPECT_LT(relativeError(scaled.Lxx - Lxx, dt * unit.Lxx), 1e-12);
    EXPECT_LT(relativeError(scaled.Lxu - Lxu, dt * unit.Lxu), 1e-12);
    EXPECT_LT(relativeError(scaled.Luu - Luu, dt * unit.Luu), 1e-12);
  }
}

INSTANTIATE_TEST_SUITE_P(AllCosts, CostAgainstNumDiff, ::testing::ValuesIn(test::costCases()),
                         [](const ::testing::TestParamInfo<test::CostCase>& info) { return info.param.name; });

// A node assembled by hand, for properties that need exact force values: contacts with a chosen λ
// and a random ∂λ/∂q, at q = 0.
class ManualNode {
 public:
  explicit ManualNode(const Model& model)
      : model_(model), kinematics(model), q(Eigen::VectorXd::Zero(model.nq())), v(Eigen::VectorXd::Zero(model.nv())),
        u(Eigen::VectorXd::Zero(model.nv())), rng_(3) {
    forwardKinematics(model, kinematics, q);
    springs_.reserve(static_cast<size_t>(model.nq()));  // stable addresses for ContactState::contact
  }
  void addContact(int link, const Eigen::Vector3d& force) {
    SpringContact spring;
    spring.link = link;
    springs_.push_back(spring);
    ContactState state(model_.nv());
    state.contact = &springs_.back();
    state.force = force;
    std::uniform_real_distribution<double> uniform(-1000.0, 1000.0);
    state.force_dq = state.force_dq.unaryExpr([&](double) { return uniform(rng_); });
    states_.push_back(state);
  }
  NodeState node() const {
    return NodeState{model_, kinematics, q, v, &u, Span<ContactState>(states_), true, nullptr, nullptr, nullptr};
  }

 private:
  const Model& model_;

 public:
  Data kinematics;
  Eigen::VectorXd q, v, u;

 private:
  std::mt19937 rng_;
  std::vector<SpringContact> springs_;
  std::vector<ContactState> states_;
};

// FramePositionCost::calcDiff at n = 7 forms w Jᵀr and w JᵀJ with its own loops: bit for bit Eigen's
// products, which the figures were computed with. At q = 0 (where J has exact zeros, so that the sign of
// a zero sum shows) and at random q, onto random L_x, L_xx.
TEST(FramePosition, GaussNewtonTermsRoundAsEigensProductsBitForBit) {
  const Model& model = test::lwr();
  ASSERT_EQ(model.nv(), 7);
  ManualNode sample(model);
  FramePositionCost cost(model, 2.0);
  const std::unique_ptr<CostData> data = cost.createData(model, model.nv());
  std::mt19937 rng(41);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  const auto fill = [&](Eigen::MatrixXd& M) { M = M.unaryExpr([&](double) { return uniform(rng); }); };
  const auto bitwiseEqual = [](const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<size_t>(a.size())) == 0;
  };
  for (int trial = 0; trial < 50; ++trial) {
    if (trial > 0) {
      sample.q = sample.q.unaryExpr([&](double) { return 2.0 * uniform(rng); });
      forwardKinematics(model, sample.kinematics, sample.q);
    }
    cost.setReference(Eigen::Vector3d(uniform(rng), uniform(rng), uniform(rng)));
    const NodeState node = sample.node();
    ActionData actual(2 * model.nv(), model.nv());
    Eigen::MatrixXd Lx(actual.Lx), Lxx(actual.Lxx);
    fill(Lx), fill(Lxx);
    if (trial % 2 == 1) Lx.setZero(), Lxx.setZero();
    actual.Lx = Lx, actual.Lxx = Lxx;
    const double scale = trial % 3 == 0 ? 1.0 : 0.025;
    cost.calc(*data, node);
    cost.calcDiff(*data, node, scale, actual);

    Eigen::VectorXd expected_Lx = Lx;
    Eigen::MatrixXd expected_Lxx = Lxx;
    const double w = 2.0 * cost.weight() * scale;
    expected_Lx.head(7).noalias() += w * data->residual_dq.transpose() * data->residual;
    expected_Lxx.topLeftCorner(7, 7).noalias() += w * data->residual_dq.transpose() * data->residual_dq;
    EXPECT_TRUE(bitwiseEqual(actual.Lx, expected_Lx)) << "trial " << trial;
    EXPECT_TRUE(bitwiseEqual(actual.Lxx, expected_Lxx)) << "trial " << trial;
  }
}

void expectAllZero(const ActionData& a) {
  EXPECT_TRUE((a.Lx.array() == 0.0).all() && (a.Lu.array() == 0.0).all() && (a.Lxx.array() == 0.0).all() &&
              (a.Lxu.array() == 0.0).all() && (a.Luu.array() == 0.0).all());
}

// Eq. (16) and its C¹ form are zero, with zero derivatives, for every ‖λ‖ ≤ b λ_max: not small,
// exactly zero, so that a barrier far from its limit leaves the problem untouched.
TEST(ContactForceBarrier, ExactlyZeroAtAndBelowActivation) {
  const Model& model = test::lwr();
  for (const ForceBarrierForm form : {ForceBarrierForm::Paper, ForceBarrierForm::ContinuouslyDifferentiable}) {
    const ContactForceBarrierCost cost(model, 1.2, {1, 2, 3, 4, 5, 6, 7}, test::kMaximumForce, test::kBarrierScale, form);
    const double activation = cost.activationForce();
    ManualNode manual(model);
    std::mt19937 rng(9);
    manual.addContact(1, Eigen::Vector3d(0.0, 0.0, activation));  // ‖λ‖ = b λ_max exactly
    manual.addContact(2, Eigen::Vector3d(0.0, 0.0, std::nextafter(activation, 0.0)));
    manual.addContact(3, (activation - 1e-9) * test::randomUnit(rng));
    manual.addContact(4, 5.0 * test::randomUnit(rng));
    manual.addContact(5, Eigen::Vector3d::Zero());
    manual.addContact(6, 1e-3 * test::randomUnit(rng));
    manual.addContact(7, 13.0 * test::randomUnit(rng));
    const auto data = cost.createData(model, model.nv());
    ActionData out(2 * model.nv(), model.nv());
    EXPECT_EQ(cost.calc(*data, manual.node()), 0.0);
    cost.calcDiff(*data, manual.node(), 1.0, out);
    EXPECT_TRUE((data->residual.array() == 0.0).all()) << data->residual.transpose();
    EXPECT_TRUE((data->residual_dq.array() == 0.0).all());
    expectAllZero(out);
  }
}

// Just above b λ_max the paper's form is already c ((1 − b) λ_max)², and inside (b λ_max, λ_max) its
// gradient raises ‖λ‖; the C¹ form starts at zero and lowers ‖λ‖ wherever it acts.
TEST(ContactForceBarrier, PaperFormJumpsAtActivationAndPullsTheForceUpInsideTheBand) {
  const Model& model = test::lwr();
  const double c = 1.2, lambda_max = test::kMaximumForce, b = test::kBarrierScale;
  const ContactForceBarrierCost paper(model, c, {7}, lambda_max, b, ForceBarrierForm::Paper);
  const ContactForceBarrierCost smooth(model, c, {7}, lambda_max, b, ForceBarrierForm::ContinuouslyDifferentiable);
  const auto value_at = [&](const ContactForceBarrierCost& cost, double norm) {
    ManualNode manual(model);
    manual.addContact(7, Eigen::Vector3d(0.0, 0.0, norm));
    const auto data = cost.createData(model, model.nv());
    return cost.calc(*data, manual.node());
  };
  const double activation = paper.activationForce();
  const double just_above = std::nextafter(activation, 1e9);
  EXPECT_EQ(value_at(paper, activation), 0.0);
  EXPECT_NEAR(value_at(paper, just_above), c * std::pow((1.0 - b) * lambda_max, 2), 1e-12);
  EXPECT_EQ(value_at(smooth, activation), 0.0);
  EXPECT_LT(value_at(smooth, just_above), 1e-25);

  // One gradient step dq = −α ∇_q l moves ‖λ‖ by −α (λ̂ᵀ ∂λ/∂q) ∇_q l.
  const auto force_change = [&](const ContactForceBarrierCost& cost, double norm) {
    ManualNode manual(model);
    std::mt19937 rng(4);
    const Eigen::Vector3d force = norm * test::randomUnit(rng);
    manual.addContact(7, force);
    const auto data = cost.createData(model, model.nv());
    ActionData out(2 * model.nv(), model.nv());
    cost.calc(*data, manual.node());
    cost.calcDiff(*data, manual.node(), 1.0, out);
    const Eigen::VectorXd dq = -1e-9 * out.Lx.head(model.nv());
    const ContactState& state = manual.node().contacts[0];
    return (force + state.force_dq * dq).norm() - norm;
  };
  EXPECT_GT(force_change(paper, 14.0), 0.0) << "inside (b λ_max, λ_max) eq. (16) raises ‖λ‖";
  EXPECT_LT(force_change(paper, 16.0), 0.0);
  EXPECT_LT(force_change(smooth, 14.0), 0.0);
  EXPECT_LT(force_change(smooth, 16.0), 0.0);
}

// Eq. (9): with r_c = r̃, the spring gives back the feedback force, λ(q̃) = λ̃, and puts r_c at r̃.
TEST(SpringContact, ReproducesTheFeedbackAtTheFeedbackConfiguration) {
  const Model& model = test::lwr();
  test::RandomStates states(model, 31);
  std::mt19937 rng(32);
  Data kinematics(model);
  NodeStateEvaluator workspace(model, false);
  for (int s = 0; s < 20; ++s) {
    const Eigen::VectorXd q = states.configuration();
    forwardKinematics(model, kinematics, q);
    ContactSet contacts(model.nq());
    std::vector<ContactFeedback> feedback;
    for (int link = 1; link <= model.nq(); ++link) {
      if (std::uniform_int_distribution<int>(0, 1)(rng) == 0) continue;
      ContactFeedback f;
      f.link = link;
      f.point = kinematics.link_placement[static_cast<size_t>(link)].act(states.vector3(0.08));
      f.force = std::uniform_real_distribution<double>(0.5, 60.0)(rng) * test::randomUnit(rng);
      feedback.push_back(f);
      contacts.set(SpringContact::fromFeedback(f, kinematics.link_placement[static_cast<size_t>(link)], test::kEnvironmentStiffness));
    }
    workspace.evaluate(model, contacts, q, true);
    ASSERT_EQ(workspace.contacts().size(), feedback.size());
    for (size_t i = 0; i < feedback.size(); ++i) {
      const ContactState& state = workspace.contacts()[i];
      EXPECT_EQ(state.contact->link, feedback[i].link);
      EXPECT_LT((state.point_world - feedback[i].point).norm(), 1e-14);
      EXPECT_LT((state.force - feedback[i].force).norm(), 1e-12 * feedback[i].force.norm());
    }
  }
}

// Eq. (6): ^C K = diag(0, 0, k_env), so sliding r_c in the contact plane leaves λ unchanged and a
// motion along the normal changes it by −k_env d n; in joint space, any dq with nᵀ J dq = 0 moves
// the contact point tangentially and leaves λ unchanged to first order (∂λ/∂q dq = 0).
TEST(SpringContact, TangentialDisplacementLeavesTheForceUnchanged) {
  const Model& model = test::lwr();
  test::RandomStates states(model, 41);
  std::mt19937 rng(42);
  Data kinematics(model);
  NodeStateEvaluator workspace(model, false);
  for (int s = 0; s < 20; ++s) {
    const Eigen::VectorXd q = states.configuration();
    forwardKinematics(model, kinematics, q);
    ContactFeedback f;
    f.link = states.link();
    f.point = kinematics.link_placement[static_cast<size_t>(f.link)].act(states.vector3(0.08));
    f.force = 20.0 * test::randomUnit(rng);
    const SpringContact spring = SpringContact::fromFeedback(f, kinematics.link_placement[static_cast<size_t>(f.link)],
                                                             test::kEnvironmentStiffness);
    const Eigen::Vector3d normal = f.force.normalized();
    const Eigen::Vector3d random = test::randomUnit(rng);
    const Eigen::Vector3d tangent = 0.05 * (random - random.dot(normal) * normal);
    EXPECT_LT((spring.force(f.point + tangent) - f.force).norm(), 1e-12 * f.force.norm());
    EXPECT_LT((spring.force(f.point + 1e-3 * normal) - (f.force - test::kEnvironmentStiffness * 1e-3 * normal)).norm(), 1e-11);

    ContactSet contacts(model.nq());
    contacts.set(spring);
    workspace.evaluate(model, contacts, q, true);
    const ContactState& state = workspace.contacts()[0];
    const Eigen::RowVectorXd normal_jacobian = normal.transpose() * state.jacobian;  // 1 x n
    const Eigen::VectorXd dq_random = states.vector();
    const Eigen::VectorXd dq = dq_random - normal_jacobian.transpose() * (normal_jacobian * dq_random) / normal_jacobian.squaredNorm();
    EXPECT_LT((state.force_dq * dq).norm(), 1e-10 * state.force_dq.norm() * dq.norm());
  }
}

// Eq. (15) with A_d = diag(1, 0, 0) and γ_set = {7}: only link 7's slot (rows 18..20) is used, and
// of it only the x row.
TEST(ContactForceRegulation, SelectsDirectionsAndLinkSlots) {
  const Model& model = test::lwr();
  const Eigen::Matrix3d x_only = Eigen::Vector3d(1.0, 0.0, 0.0).asDiagonal();
  const ContactForceRegulationCost cost(model, 0.5, {7}, x_only, Eigen::Vector3d(20.0, 0.0, 0.0));
  ManualNode manual(model);
  manual.addContact(3, Eigen::Vector3d(4.0, 5.0, 6.0));
  manual.addContact(7, Eigen::Vector3d(23.0, -8.0, 9.0));
  const auto data = cost.createData(model, model.nv());
  ActionData out(2 * model.nv(), model.nv());
  ASSERT_EQ(data->residual.size(), 21);
  EXPECT_DOUBLE_EQ(cost.calc(*data, manual.node()), 0.5 * 9.0);
  cost.calcDiff(*data, manual.node(), 1.0, out);
  Eigen::VectorXd expected = Eigen::VectorXd::Zero(21);
  expected(18) = 3.0;
  EXPECT_EQ(data->residual, expected);
  EXPECT_TRUE((data->residual_dq.topRows(18).array() == 0.0).all());
  EXPECT_TRUE((data->residual_dq.bottomRows(2).array() == 0.0).all());
  EXPECT_EQ(data->residual_dq.row(18), manual.node().contacts[1].force_dq.row(0));
}

// Without a frame name the end-effector terms and the OCP take the model's tip frame, the last frame on
// link n: each arm's flange, and the test chain's tool tip (two fixed links past its last joint).
TEST(FrameCosts, WithoutAFrameNameTheyTakeTheModelsTipFrame) {
  const std::pair<std::string, std::string> cases[] = {{CFMPC_MODEL_DIR "/lwr4plus.urdf", "lwr_flange"},
                                                       {CFMPC_MODEL_DIR "/iiwa14.urdf", "iiwa_flange"},
                                                       {CFMPC_TEST_MODEL_DIR "/test_chain.urdf", "tool_tip"}};
  for (const auto& [urdf, tip] : cases) {
    const auto model = std::make_shared<const Model>(loadUrdf(urdf));
    EXPECT_EQ(model->frame(model->tipFrameIndex()).name, tip);
    EXPECT_EQ(FramePositionCost(*model, 1.0).name(), "frame_position(" + tip + ")");
    EXPECT_EQ(FrameOrientationCost(*model, 1.0).name(), "frame_orientation(" + tip + ")");
    ContactOcpSettings settings;
    settings.running.position = settings.terminal.position = 1.0;
    const ContactOcp ocp(model, settings);
    EXPECT_EQ(ocp.settings().end_effector_frame, tip);
  }
}

// Eq. (13): r = log(R_fᵀ R_des), so R_des = R_f exp(θ a) gives r = θ a, not −θ a.
TEST(FrameOrientation, ResidualIsLogOfFrameTransposeTimesTarget) {
  const Model& model = test::lwr();
  FrameOrientationCost cost(model, 1.0);
  test::RandomStates states(model, 51);
  Data kinematics(model);
  NodeStateEvaluator workspace(model, false);
  const ContactSet contacts(model.nq());
  const auto data = cost.createData(model, model.nv());
  const Eigen::Vector3d w(0.3, -1.1, 0.7);
  for (int s = 0; s < 5; ++s) {
    const Eigen::VectorXd q = states.configuration(), v = states.vector();
    workspace.evaluate(model, contacts, q, false);
    const Eigen::Matrix3d R = framePlacement(model, workspace.kinematics, model.frameIndex("lwr_flange")).rotation;
    const Eigen::Matrix3d target = R * so3::exp(w);
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(target, Eigen::ComputeFullU | Eigen::ComputeFullV);
    cost.setReference(svd.matrixU() * svd.matrixV().transpose());
    cost.calc(*data, workspace.state(model, q, v, nullptr));
    EXPECT_LT((data->residual - w).norm(), 1e-14) << data->residual.transpose();
  }
}

TEST(ControlCost, IsNaNWithoutControlOrWithoutGravityTorque) {
  const Model& model = test::lwr();
  const ControlCost constant = ControlCost::withConstantReference(1.0, Eigen::VectorXd::Zero(7));
  const ControlCost gravity = ControlCost::withGravityReference(model, 1.0);
  EXPECT_TRUE(gravity.needsGravityTorque());
  EXPECT_FALSE(constant.needsGravityTorque());
  EXPECT_TRUE(constant.usesControl() && gravity.usesControl());
  NodeStateEvaluator workspace(model, false);
  const ContactSet contacts(model.nq());
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(7), v = q, u = q;
  workspace.evaluate(model, contacts, q, false);
  const auto data = constant.createData(model, 7);
  EXPECT_TRUE(std::isnan(constant.calc(*data, workspace.state(model, q, v, nullptr))));
  EXPECT_EQ(constant.calc(*data, workspace.state(model, q, v, &u)), 0.0);
  EXPECT_TRUE(std::isnan(gravity.calc(*data, workspace.state(model, q, v, &u))));
}

// The test chain's continuous joints (2 and 6) keep infinite position limits, and never activate.
TEST(StateLimits, FromModelLimitsKeepsInfiniteLimits) {
  const Model model = loadUrdf(CFMPC_TEST_MODEL_DIR "/test_chain.urdf");
  const StateLimitCost cost = StateLimitCost::fromModelLimits(model, 10.0, 0.05, 0.1);
  const int n = model.nv();
  for (int i : {1, 5}) {
    EXPECT_EQ(cost.lower()(i), -std::numeric_limits<double>::infinity());
    EXPECT_EQ(cost.upper()(i), std::numeric_limits<double>::infinity());
  }
  EXPECT_DOUBLE_EQ(cost.upper()(0), 2.8 - 0.05);
  EXPECT_DOUBLE_EQ(cost.lower()(n + 1), -0.9 * 2.5);
  NodeStateEvaluator workspace(model, false);
  const ContactSet contacts(model.nq());
  Eigen::VectorXd q = Eigen::VectorXd::Zero(n), v = Eigen::VectorXd::Zero(n);
  q(1) = 1e6;
  q(5) = -1e6;
  q(0) = 2.8;  // 0.05 past the shrunk limit
  v(3) = -3.0;  // 0.3 past −0.9 × 3.0
  workspace.evaluate(model, contacts, q, false);
  const auto data = cost.createData(model, 0);
  EXPECT_NEAR(cost.calc(*data, workspace.state(model, q, v, nullptr)), 10.0 * (0.05 * 0.05 + 0.3 * 0.3), 1e-12);
  EXPECT_EQ(data->residual(1), 0.0);
  EXPECT_EQ(data->residual(5), 0.0);
}

// Each constructor and setter names the cost and the bad value.
void expectInvalidArgument(const std::function<void()>& make, const std::vector<std::string>& words) {
  try {
    make();
    ADD_FAILURE() << "no exception; expected one mentioning '" << words.front() << "'";
  } catch (const std::invalid_argument& e) {
    for (const std::string& word : words) EXPECT_NE(std::string(e.what()).find(word), std::string::npos) << e.what();
  }
}

TEST(CostArguments, AreCheckedWithMessagesNamingTheValue) {
  const Model& model = test::lwr();
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  const std::vector<int> all = {1, 2, 3, 4, 5, 6, 7};
  const auto F = ForceBarrierForm::Paper;
  expectInvalidArgument([&] { JointVelocityCost(model, -1.0); }, {"joint_velocity", "-1"});
  expectInvalidArgument([&] { JointPostureCost(model, 1.0, Eigen::VectorXd::Zero(6)); },
                        {"joint_posture", "reference posture q_ref", "expected size 7, got 6"});
  expectInvalidArgument([&] { JointPostureCost(model, 1.0, Eigen::VectorXd::Constant(7, nan)); },
                        {"joint_posture", "q_ref must be finite", "nan"});
  expectInvalidArgument([&] { JointPostureCost(model, -0.5, Eigen::VectorXd::Zero(7)); }, {"joint_posture", "-0.5"});
  expectInvalidArgument([&] { FramePositionCost(model, 1.0, "no_such_frame"); }, {"frame_position(no_such_frame)", "no_such_frame", "lwr_flange"});
  expectInvalidArgument([&] { FrameOrientationCost(model, 1.0, "tool0"); }, {"frame_orientation(tool0)", "tool0"});
  expectInvalidArgument([&] { FrameOrientationCost(model, 1.0, "lwr_flange", 2.0 * Eigen::Matrix3d::Identity()); },
                        {"frame_orientation", "not a rotation"});
  expectInvalidArgument([&] { FrameOrientationCost(model, 1.0, "lwr_flange", -Eigen::Matrix3d::Identity()); },
                        {"frame_orientation", "det R = -1"});
  expectInvalidArgument([&] { FramePositionCost(model, 1.0).setReference(Eigen::Vector3d(0.0, nan, 0.0)); },
                        {"frame_position", "reference position", "nan"});
  expectInvalidArgument([&] { ControlCost::withConstantReference(1.0, Eigen::VectorXd::Zero(3)).createData(model, 7); },
                        {"control", "expected size 3, got 7"});
  expectInvalidArgument([&] { ControlCost::withConstantReference(1.0, Eigen::VectorXd::Constant(7, inf)); }, {"control", "inf"});
  expectInvalidArgument([&] { ControlCost::withGravityReference(model, 1.0).setReference(Eigen::VectorXd::Zero(7)); },
                        {"control(u0 = g(q))", "gravity"});
  expectInvalidArgument([&] { ControlCost::withGravityReference(model, nan); }, {"control", "nan"});
  Eigen::VectorXd lower = Eigen::VectorXd::Constant(14, -1.0), upper = Eigen::VectorXd::Constant(14, 1.0);
  lower(2) = 1.5;
  expectInvalidArgument([&] { StateLimitCost(model, 1.0, lower, upper); }, {"state_limits", "lwr_joint_3", "position", "1.5"});
  lower(2) = -1.0;
  upper(9) = nan;
  expectInvalidArgument([&] { StateLimitCost(model, 1.0, lower, upper); }, {"state_limits", "lwr_joint_3", "velocity", "nan"});
  expectInvalidArgument([&] { StateLimitCost(model, 1.0, lower.head(7), upper.head(7)); }, {"state_limits", "expected size 14, got 7"});
  expectInvalidArgument([&] { StateLimitCost::fromModelLimits(model, 1.0, -0.1, 0.1); }, {"state_limits", "position margin", "-0.1"});
  expectInvalidArgument([&] { StateLimitCost::fromModelLimits(model, 1.0, 0.1, 1.0); }, {"state_limits", "velocity margin", "1"});
  expectInvalidArgument([&] { StateLimitCost::fromModelLimits(model, 1.0, 2.5, 0.1); }, {"state_limits", "lwr_joint_2", "position"});
  expectInvalidArgument([&] { ContactForceRegulationCost(model, 1.0, {7, 8}); }, {"contact_force_regulation", "link 8", "1..7"});
  expectInvalidArgument([&] { ContactForceRegulationCost(model, 1.0, {0}); }, {"contact_force_regulation", "link 0"});
  expectInvalidArgument([&] { ContactForceRegulationCost(model, 1.0, all, Eigen::Matrix3d::Constant(nan)); },
                        {"contact_force_regulation", "A_d", "nan"});
  expectInvalidArgument([&] { ContactForceRegulationCost(model, 1.0, all, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Constant(inf)); },
                        {"contact_force_regulation", "λ_des", "inf"});
  expectInvalidArgument([&] { ContactForceRegulationCost(model, 1.0, all).setLinks({-2}); }, {"contact_force_regulation", "link -2"});
  expectInvalidArgument([&] { ContactForceBarrierCost(model, -2.0, all, 15.0, 0.9, F); }, {"contact_force_barrier", "-2"});
  expectInvalidArgument([&] { ContactForceBarrierCost(model, 1.0, all, 0.0, 0.9, F); }, {"contact_force_barrier", "λ_max", "0"});
  expectInvalidArgument([&] { ContactForceBarrierCost(model, 1.0, all, -15.0, 0.9, F); }, {"contact_force_barrier", "λ_max", "-15"});
  expectInvalidArgument([&] { ContactForceBarrierCost(model, 1.0, all, nan, 0.9, F); }, {"contact_force_barrier", "λ_max", "nan"});
  expectInvalidArgument([&] { ContactForceBarrierCost(model, 1.0, all, 15.0, 0.0, F); }, {"contact_force_barrier", "b must lie in (0, 1)", "0"});
  expectInvalidArgument([&] { ContactForceBarrierCost(model, 1.0, all, 15.0, 1.0, F); }, {"contact_force_barrier", "b must", "1"});
  expectInvalidArgument([&] { ContactForceBarrierCost(model, 1.0, {9}, 15.0, 0.9, F); }, {"contact_force_barrier", "link 9"});
}

}  // namespace
}  // namespace cfmpc
