// The contact-involved Euler action model (paper eqs. 3–5, 10b, 11) against its numdiff twin, with
// 0, 1, 2 and 7 spring contacts and both integrators, with and without a known joint torque d̂
// (ocp/known_joint_torque.hpp), on random states of the LWR.

#include <gtest/gtest.h>

#include "cfmpc/dynamics/forward_dynamics.hpp"
#include "cfmpc/model/urdf.hpp"
#include "cfmpc/ocp/contact_dynamics_action.hpp"
#include "cfmpc/ocp/contact_ocp.hpp"
#include "cfmpc/core/numdiff_action.hpp"
#include "support/finite_difference.hpp"
#include "support/random_states.hpp"

namespace cfmpc {
namespace {

struct ActionCase {
  std::string name;
  int contacts;
  EulerIntegrator integrator;
  double smoothing_force = 0.0;  // > 0: one-sided springs (spring_contact.hpp)
  // On Fx. One-sided, the ramp's third derivative (≈ 1/s² with s = 20 N / k_env = 5.7 mm) makes the
  // central difference's truncation (h |J|)² φ'''/6 ≈ (5e-5 m)² · 3e4 m⁻² / 6 ≈ 1e-5 of φ' ≈ ½; a
  // missing φ' (−K J instead of −φ' K J) moves Fx by ≥ 1e-2 of its scale. The ramp's slope itself
  // is checked to 1e-6 in tests/ocp/test_spring_contact.cpp, the costs on it in test_costs.cpp.
  double tolerance = 1e-6;
  bool known_torque = false;  // a known joint torque d̂ of up to 5 N m on every joint
  double friction_coefficient = 0.0;  // > 0: the friction form (spring_contact.hpp), one-sided
  // The dynamics' central-difference step. The friction form's saturation bends over c/k_t ≥ 1.3 mm
  // (placeContacts), so at h = 1e-4 rad (r_c moves ≈ 1e-4 m) its truncation reaches ≈ (1e-4 / 1.3e-3)²
  // ≈ 6e-3 of Fx; at 1e-5 it is ≈ 6e-5 at worst (measured: 1.3e-4 at 3e-5 in one build, 6e-5 in
  // another), and rounding ≈ 1e-6.
  double step = 1e-4;
};
std::ostream& operator<<(std::ostream& os, const ActionCase& c) { return os << c.name; }

std::shared_ptr<const Model> lwr() {
  static const auto model = std::make_shared<const Model>(loadUrdf(CFMPC_MODEL_DIR "/lwr4plus.urdf"));
  return model;
}

// Contacts on `count` links, as built from feedback at the configuration q: a point near the link's
// first collision shape and a force of 5–25 N in a random direction. One-sided with a smoothing force
// of 20 N, those forces span the ramp: its tail (|λ̃| < 10 N, δ < 0), its middle and its linear part.
// With friction μ the normal is up to 55° off the force, so that some contacts are stuck and some
// at 0.9 of their cone (where the force lies beyond it); k_t = 0.3 k_env, so that the cone's bend,
// over c/k_t ≥ 1.4 N / 1050 N/m ≈ 1.3 mm, is wide against the differences' steps: the node checks the
// chain ∂λ/∂r_c J through the dynamics and the costs, and test_spring_contact.cpp checks ∂λ/∂r_c
// itself where it bends hardest.
void placeContacts(const Model& model, const Eigen::VectorXd& q, int count, test::RandomStates& rnd, ContactSet& set,
                   double smoothing_force = 0.0, double friction_coefficient = 0.0) {
  Data data(model);
  forwardKinematics(model, data, q);
  set.clear();
  const int links[] = {3, 7, 5, 1, 2, 4, 6};
  for (int i = 0; i < count; ++i) {
    const int link = links[i];
    const Eigen::Vector3d local = model.link(link).collision_shapes.front().placement.translation + rnd.vector3(0.05);
    const Eigen::Vector3d direction = rnd.vector3().normalized();
    ContactFeedback feedback{link, pointPosition(data, link, local), (15.0 + 10.0 * rnd.vector3()(0)) * direction};
    const Transform& placement = data.link_placement[static_cast<size_t>(link)];
    if (friction_coefficient == 0.0) {
      set.set(SpringContact::fromFeedback(feedback, placement, 3500.0, smoothing_force));
      continue;
    }
    const Eigen::Vector3d tilt = rnd.vector3().cross(direction);
    const Eigen::Vector3d normal = Eigen::AngleAxisd(0.96 * std::abs(rnd.vector3()(1)), tilt.normalized()) * direction;
    set.set(SpringContact::withFriction(feedback, placement, normal, 3500.0, smoothing_force, 0.3 * 3500.0,
                                        friction_coefficient, 0.9));
  }
}

class ContactDynamicsActionTest : public ::testing::TestWithParam<ActionCase> {};

// Central differences with h = 1e-4: the LWR's κ(M) ≈ 1e4 amplifies rounding in q̈ (see
// tests/dynamics/test_derivatives.cpp), so at h = 1e-5 rounding alone reaches 1e-6 of the entries'
// scale; at 1e-4 truncation and rounding both stay near 1e-7. Dropping the −M⁻¹ Jᵀ K J term, or the
// Jᵀ-change term, moves Fx by ≥ 1e-2 of its scale.
TEST_P(ContactDynamicsActionTest, DynamicsDerivativesMatchNumDiff) {
  const auto model = lwr();
  const int n = model->nv();
  auto contacts = std::make_shared<ContactSet>(model->nq());
  auto known = std::make_shared<KnownJointTorque>(model->nv());
  auto action = std::make_shared<ContactDynamicsAction>(model, contacts, 0.025, NodeKind::Running, GetParam().integrator, known);
  NumDiffActionModel numdiff(action, NumDiffSettings{true, GetParam().step, false, 0.0});
  auto data = action->createData();
  auto nd_data = numdiff.createData();
  test::RandomStates rnd(*model, 21);
  if (GetParam().known_torque) ASSERT_TRUE(known->set(rnd.vector(5.0)));
  Data scratch(*model);
  for (int s = 0; s < 10; ++s) {
    const Eigen::VectorXd q = rnd.configuration();
    placeContacts(*model, q, GetParam().contacts, rnd, *contacts, GetParam().smoothing_force,
                  GetParam().friction_coefficient);
    ASSERT_EQ(contacts->size(), GetParam().contacts);
    Eigen::VectorXd x(2 * n);
    x << q, rnd.vector();
    const Eigen::VectorXd u = gravityTorque(*model, scratch, q) + rnd.vector(2.0);
    action->calc(*data, x, u);
    action->calcDiff(*data, x, u);
    numdiff.calc(*nd_data, x, u);
    numdiff.calcDiff(*nd_data, x, u);
    EXPECT_TRUE(data->xnext.isApprox(nd_data->xnext, 1e-15));
    EXPECT_LT(test::relativeError(data->Fx, nd_data->Fx), GetParam().tolerance) << "state " << s << "\n" << data->Fx - nd_data->Fx;
    EXPECT_LT(test::relativeError(data->Fu, nd_data->Fu), 1e-6) << "state " << s;
  }
}

// With the contacts' forces at their feedback value, the predicted contact torque is Σ Jᵀ λ̃ and the
// node's acceleration equals forward dynamics with those forces applied as external point forces.
TEST_P(ContactDynamicsActionTest, AccelerationUsesThePredictedContactForces) {
  const auto model = lwr();
  const int n = model->nv();
  auto contacts = std::make_shared<ContactSet>(model->nq());
  auto known = std::make_shared<KnownJointTorque>(model->nv());
  ContactDynamicsAction action(model, contacts, 0.025, NodeKind::Running, EulerIntegrator::Explicit, known);
  auto data = action.createData();
  test::RandomStates rnd(*model, 5);
  const Eigen::VectorXd q = rnd.configuration(), v = rnd.vector(), u = rnd.vector(10.0);
  const Eigen::VectorXd d = GetParam().known_torque ? rnd.vector(5.0) : Eigen::VectorXd::Zero(n);
  if (GetParam().known_torque) ASSERT_TRUE(known->set(d));
  placeContacts(*model, q, GetParam().contacts, rnd, *contacts, GetParam().smoothing_force,
                  GetParam().friction_coefficient);
  Eigen::VectorXd x(2 * n);
  x << q, v;
  action.calc(*data, x, u);
  std::vector<PointForce> forces;
  Data kin(*model);
  forwardKinematics(*model, kin, q);
  for (const SpringContact& c : contacts->active()) {
    const Eigen::Vector3d r = pointPosition(kin, c.link, c.point_in_link);
    forces.push_back(PointForce{c.link, c.point_in_link, c.force(r)});
  }
  Data reference(*model);
  ASSERT_TRUE(forwardDynamics(*model, reference, q, v, u + d, forces));
  EXPECT_TRUE(((data->xnext.tail(n) - v) / 0.025).isApprox(reference.ddq, 1e-12));
}

INSTANTIATE_TEST_SUITE_P(Contacts, ContactDynamicsActionTest,
                         ::testing::Values(ActionCase{"none_semi_implicit", 0, EulerIntegrator::SemiImplicit},
                                           ActionCase{"one_semi_implicit", 1, EulerIntegrator::SemiImplicit},
                                           ActionCase{"two_semi_implicit", 2, EulerIntegrator::SemiImplicit},
                                           ActionCase{"seven_semi_implicit", 7, EulerIntegrator::SemiImplicit},
                                           ActionCase{"none_explicit", 0, EulerIntegrator::Explicit},
                                           ActionCase{"two_explicit", 2, EulerIntegrator::Explicit},
                                           ActionCase{"seven_explicit", 7, EulerIntegrator::Explicit},
                                           ActionCase{"two_one_sided_explicit", 2, EulerIntegrator::Explicit, 20.0, 1e-4},
                                           ActionCase{"seven_one_sided_semi_implicit", 7, EulerIntegrator::SemiImplicit, 20.0, 1e-4},
                                           ActionCase{"none_known_torque_explicit", 0, EulerIntegrator::Explicit, 0.0, 1e-6, true},
                                           ActionCase{"two_known_torque_semi_implicit", 2, EulerIntegrator::SemiImplicit, 0.0, 1e-6, true},
                                           ActionCase{"two_friction_explicit", 2, EulerIntegrator::Explicit, 20.0, 1e-4, false, 0.5, 1e-5},
                                           ActionCase{"seven_friction_semi_implicit", 7, EulerIntegrator::SemiImplicit, 20.0, 1e-4, false, 0.5, 1e-5}),
                         [](const ::testing::TestParamInfo<ActionCase>& info) { return info.param.name; });

// The whole node, dynamics and every cost of the paper, against its numdiff twin: Fx, Fu, Lx, Lu.
// Two steps: the dynamics as above (h = 1e-4), the costs with h = 1e-6, since the contact costs'
// third derivative is large (k_env² through λ = K (r_env − r_c(q)): ∂³l ≈ 1e8), which at h = 1e-4
// makes the central difference's truncation h² ∂³l / 6 ≈ 1e-3; at 1e-6 it is 1e-7, and rounding,
// ε |l| / h with |l| ≤ 1e3, stays below 1e-6.
TEST_P(ContactDynamicsActionTest, NodeWithAllCostsMatchesNumDiff) {
  const auto model = lwr();
  const int n = model->nv();
  test::RandomStates rnd(*model, 33);
  ContactOcpSettings settings;
  settings.integrator = GetParam().integrator;
  settings.running = MotionWeights{500.0, 50.0, 0.5, 50.0};
  settings.terminal = MotionWeights{500.0, 50.0, 0.5, 50.0};
  settings.control_weight = 5e-4;
  settings.barrier = ContactForceBarrierSettings{5.0, {1, 2, 3, 4, 5, 6}, 15.0, 0.5, ForceBarrierForm::ContinuouslyDifferentiable, true};
  settings.regulation = ContactForceRegulationSettings{2.0, {7}, Eigen::Vector3d(1, 0, 0).asDiagonal(), Eigen::Vector3d(20, 0, 0), true};
  ContactOcp ocp(model, settings);
  if (GetParam().known_torque) ASSERT_TRUE(ocp.knownJointTorque().set(rnd.vector(5.0)));
  for (int t = 0; t <= ocp.horizon(); ++t) {
    ocp.setPositionReference(t, Eigen::Vector3d(0.4, 0.1, 0.6));
    ocp.setOrientationReference(t, Eigen::AngleAxisd(2.0, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix());
  }
  const ActionModel& running = ocp.problem().runningModel(0);
  const ActionModel& terminal = ocp.problem().terminalModel();
  auto non_owning = [](const ActionModel& m) { return std::shared_ptr<const ActionModel>(&m, [](const ActionModel*) {}); };
  NumDiffActionModel numdiff_running(non_owning(running), NumDiffSettings{true, GetParam().step, false, 0.0});
  NumDiffActionModel numdiff_costs(non_owning(running), NumDiffSettings{true, 1e-6, false, 0.0});
  NumDiffActionModel numdiff_terminal(non_owning(terminal), NumDiffSettings{true, 1e-6, false, 0.0});
  auto d = running.createData(), nd = numdiff_running.createData(), ndc = numdiff_costs.createData();
  auto dt = terminal.createData(), ndt = numdiff_terminal.createData();
  Data scratch(*model);
  for (int s = 0; s < 10; ++s) {
    const Eigen::VectorXd q = rnd.configuration();
    // The friction form with its costs; the other cases as the paper's springs (one-sided ones are
    // checked with the costs in test_costs.cpp).
    const double mu = GetParam().friction_coefficient;
    placeContacts(*model, q, GetParam().contacts, rnd, ocp.contacts(), mu > 0.0 ? GetParam().smoothing_force : 0.0, mu);
    Eigen::VectorXd x(2 * n);
    x << q, rnd.vector(2.0);
    const Eigen::VectorXd u = gravityTorque(*model, scratch, q) + rnd.vector(2.0);
    running.calc(*d, x, u);
    running.calcDiff(*d, x, u);
    numdiff_running.calc(*nd, x, u);
    numdiff_running.calcDiff(*nd, x, u);
    numdiff_costs.calc(*ndc, x, u);
    numdiff_costs.calcDiff(*ndc, x, u);
    ASSERT_TRUE(std::isfinite(d->cost));
    EXPECT_DOUBLE_EQ(d->cost, nd->cost);
    const double dynamics_tolerance = mu > 0.0 ? GetParam().tolerance : 1e-6;
    EXPECT_LT(test::relativeError(d->Fx, nd->Fx), dynamics_tolerance) << "state " << s;
    EXPECT_LT(test::relativeError(d->Fu, nd->Fu), dynamics_tolerance) << "state " << s;
    const double gradient_scale = std::max(1.0, d->Lx.cwiseAbs().maxCoeff());
    EXPECT_LT((d->Lx - ndc->Lx).cwiseAbs().maxCoeff(), 1e-6 * gradient_scale) << "state " << s << "\n" << (d->Lx - ndc->Lx).transpose();
    EXPECT_LT((d->Lu - ndc->Lu).cwiseAbs().maxCoeff(), 1e-6 * std::max(1.0, d->Lu.cwiseAbs().maxCoeff())) << "state " << s;
    terminal.calc(*dt, x);
    terminal.calcDiff(*dt, x);
    numdiff_terminal.calc(*ndt, x);
    numdiff_terminal.calcDiff(*ndt, x);
    EXPECT_LT((dt->Lx - ndt->Lx).cwiseAbs().maxCoeff(), 1e-6 * std::max(1.0, dt->Lx.cwiseAbs().maxCoeff())) << "state " << s;
  }
}

// An arm of another size than the LWR's 7 takes the dynamic-size kernels (contact_dynamics_action.cpp,
// forward_dynamics_derivatives.cpp, cholesky.cpp): the same derivatives, against the numdiff twin.
TEST(ContactDynamicsAction, AnotherArmSizeMatchesNumDiff) {
  const auto model = std::make_shared<const Model>(loadUrdf(CFMPC_TEST_MODEL_DIR "/test_chain.urdf"));
  const int n = model->nv();
  ASSERT_NE(n, 7);
  for (const EulerIntegrator integrator : {EulerIntegrator::SemiImplicit, EulerIntegrator::Explicit}) {
    auto contacts = std::make_shared<ContactSet>(model->nq());
    auto action = std::make_shared<ContactDynamicsAction>(model, contacts, 0.025, NodeKind::Running, integrator);
    NumDiffActionModel numdiff(action, NumDiffSettings{true, 1e-4, false, 0.0});
    auto data = action->createData();
    auto nd_data = numdiff.createData();
    test::RandomStates rnd(*model, 23);
    Data scratch(*model);
    for (int s = 0; s < 5; ++s) {
      const Eigen::VectorXd q = rnd.configuration();
      forwardKinematics(*model, scratch, q);
      const int link = n;
      const Eigen::Vector3d local = model->link(link).collision_shapes.front().placement.translation;
      const ContactFeedback feedback{link, pointPosition(scratch, link, local), 15.0 * rnd.vector3().normalized()};
      contacts->clear();
      contacts->set(SpringContact::fromFeedback(feedback, scratch.link_placement[static_cast<size_t>(link)], 3500.0));
      Eigen::VectorXd x(2 * n);
      x << q, rnd.vector();
      const Eigen::VectorXd u = gravityTorque(*model, scratch, q) + rnd.vector(2.0);
      action->calc(*data, x, u);
      action->calcDiff(*data, x, u);
      numdiff.calc(*nd_data, x, u);
      numdiff.calcDiff(*nd_data, x, u);
      EXPECT_LT(test::relativeError(data->Fx, nd_data->Fx), 1e-6) << "state " << s;
      EXPECT_LT(test::relativeError(data->Fu, nd_data->Fu), 1e-6) << "state " << s;
      // The v rows of F_x are (Δt A_q, I + Δt A_v).
      Eigen::MatrixXd a_x = data->Fx.bottomRows(n);
      a_x.rightCols(n).diagonal().array() -= 1.0;
      EXPECT_LT(test::relativeError(data->euler.acceleration_dx, a_x / 0.025), 1e-12) << "state " << s;
    }
  }
}

TEST(ContactDynamicsAction, NonFiniteStateGivesNaNCostNotGarbage) {
  const auto model = lwr();
  auto contacts = std::make_shared<ContactSet>(model->nq());
  ContactDynamicsAction action(model, contacts, 0.025);
  auto data = action.createData();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(14), u = Eigen::VectorXd::Zero(7);
  x(3) = std::numeric_limits<double>::quiet_NaN();
  action.calc(*data, x, u);
  EXPECT_TRUE(std::isnan(data->cost));
}

// The known joint torque acts as a torque the plant adds to the command: the node with d̂ and u predicts
// what the node without it predicts with u + d̂, and its control cost's gravity reference is g(q) − d̂
// (so that u = g(q) − d̂, the torque that holds the arm, costs nothing). Exact: the same arithmetic.
TEST(ContactDynamicsAction, KnownJointTorqueIsATorqueAddedToTheCommand) {
  const auto model = lwr();
  const int n = model->nv();
  ContactOcpSettings settings;
  settings.control_weight = 5e-4;
  ContactOcp with(model, settings), without(model, settings);
  test::RandomStates rnd(*model, 8);
  const Eigen::VectorXd d = rnd.vector(5.0);
  ASSERT_TRUE(with.knownJointTorque().set(d));
  EXPECT_TRUE(with.knownJointTorque().active());
  Data scratch(*model);
  const Eigen::VectorXd q = rnd.configuration(), v = rnd.vector();
  Eigen::VectorXd x(2 * n);
  x << q, v;
  const Eigen::VectorXd hold = gravityTorque(*model, scratch, q) - d;
  auto dw = with.problem().runningModel(0).createData(), dwo = without.problem().runningModel(0).createData();
  with.problem().runningModel(0).calc(*dw, x, hold);
  without.problem().runningModel(0).calc(*dwo, x, Eigen::VectorXd(hold + d));
  EXPECT_TRUE(dw->xnext.isApprox(dwo->xnext, 1e-14));
  EXPECT_NEAR(dw->cost, 0.0, 1e-15);  // the control cost of u = g − d̂ is zero; no other cost here
  // A torque of the wrong size or not finite is refused and changes nothing.
  EXPECT_FALSE(with.knownJointTorque().set(Eigen::VectorXd::Zero(3)));
  Eigen::VectorXd bad = d;
  bad(2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(with.knownJointTorque().set(bad));
  EXPECT_EQ(with.knownJointTorque().torque(), d);
  with.knownJointTorque().clear();
  EXPECT_FALSE(with.knownJointTorque().active());
  EXPECT_EQ(with.knownJointTorque().ifActive(), nullptr);
}

TEST(ContactDynamicsAction, RejectsBadConfiguration) {
  const auto model = lwr();
  auto contacts = std::make_shared<ContactSet>(model->nq());
  EXPECT_THROW(ContactDynamicsAction(model, contacts, 0.0), std::invalid_argument);
  EXPECT_THROW(ContactDynamicsAction(model, contacts, -0.01), std::invalid_argument);
  EXPECT_THROW(ContactDynamicsAction(model, std::make_shared<ContactSet>(3), 0.025), std::invalid_argument);
  EXPECT_THROW(ContactDynamicsAction(nullptr, contacts, 0.025), std::invalid_argument);
  EXPECT_THROW(ContactDynamicsAction(model, contacts, 0.025, NodeKind::Running, EulerIntegrator::Explicit,
                                     std::make_shared<KnownJointTorque>(3)),
               std::invalid_argument);
}

}  // namespace
}  // namespace cfmpc
