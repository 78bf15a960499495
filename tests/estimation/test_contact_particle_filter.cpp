// ContactParticleFilter (estimation/contact_particle_filter.hpp) on the KUKA LWR IV+, and where it
// finds a contact inside the friction cone on the KUKA LBR iiwa 14 as well: where it
// finds a contact from exact and noisy external torques, what it can and cannot tell (among it the
// obstacle scenario's push, and a push at the tool's rim), two contacts, no contact, bad settings
// and non-finite input.
//
// What τ_ext = J(q, r)ᵀ f can tell (the tests state it rather than hide it): a point force on link
// k loads joints 1..k only, so one sample holds k equations for 2 surface coordinates of the point
// and 1 force magnitude along the inward normal (friction_coefficient 0) or 3 force components
// (inside the cone). The LWR's links are cylinders and spheres whose side normals pass through the
// link's own joint axis, which removes one more equation for a normal force (joint k feels no
// moment from a force through its axis). Hence:
//  - link 1: a normal force on it loads no joint at all (every normal passes through joint 1's
//    axis); with friction, one equation for five unknowns.
//  - links 2..5: fewer independent equations than unknowns, or as many (link 5 in the cone), so
//    the point is not determined by τ_ext; the filter returns a contact that explains τ_ext.
//  - links 6 and 7: more equations than unknowns; the point and force are determined.

#include "cfmpc/estimation/contact_particle_filter.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "cfmpc/dynamics/kinematics.hpp"
#include "cfmpc/model/urdf.hpp"
#include "support/arms.hpp"

namespace cfmpc {
namespace {

constexpr double kElapsed = 1e-3;  // [s], a 1 kHz estimator

const Model& lwr() {
  static const Model model = loadUrdf(CFMPC_MODEL_DIR "/lwr4plus.urdf");
  return model;
}

// A generic configuration: no joint at 0 or a limit, no two axes aligned.
Eigen::VectorXd genericQ() { return (Eigen::VectorXd(7) << 0.3, 0.6, -0.4, -1.2, 0.5, 0.8, 0.2).finished(); }

// τ = J(q, r)ᵀ f for a point given in the link frame.
Eigen::VectorXd torqueOf(const Data& data, int link, const Eigen::Vector3d& point_in_link, const Eigen::Vector3d& force) {
  Eigen::Matrix<double, 3, Eigen::Dynamic> J(3, data.n);
  pointJacobian(data, link, point_in_link, J);
  return J.transpose() * force;
}

Eigen::Vector3d toLink(const Data& data, int link, const Eigen::Vector3d& world_point) {
  const Transform& X = data.link_placement[static_cast<size_t>(link)];
  return X.rotation.transpose() * (world_point - X.translation);
}

// Σ J(q, r̂_i)ᵀ f̂_i − τ_ext over the reported contacts, computed here from ContactFeedback (world
// point converted to the link frame), independently of the filter's own fit.
Eigen::VectorXd unexplained(const Data& data, Span<ContactFeedback> contacts, const Eigen::VectorXd& tau) {
  Eigen::VectorXd sum = -tau;
  for (const ContactFeedback& c : contacts) sum += torqueOf(data, c.link, toLink(data, c.link, c.point), c.force);
  return sum;
}

// The distance of a world point from link `link`'s union surface: 0 on the surface.
double surfaceDistance(const ContactParticleFilter& filter, const Data& data, int link, const Eigen::Vector3d& world_point) {
  const Eigen::Vector3d p = toLink(data, link, world_point);
  return (filter.surface(link).project(p).point - p).norm();
}

// A contact to find: a point of a link's surface (link frame), the force there (world) and its τ.
struct TrueContact {
  int link = 0;
  int sample = 0;
  Eigen::Vector3d point_in_link, point, force;
  Eigen::VectorXd tau;
};

// A force of 10 N into the link: along the inward normal, or (tangential > 0) tilted by
// `tangential` times 10 N in a direction fixed by `tangent_angle`. A tilt of 0.15 lies inside the
// 4-edge pyramid of μ = 0.3 whatever the pyramid's orientation about n (its inscribed cone has
// half-angle tan⁻¹(μ/√2) = 0.21).
TrueContact contactAt(const Data& data, const SurfacePoint& s, int link, double tangential, double tangent_angle) {
  TrueContact c;
  c.link = link;
  c.point_in_link = s.point;
  c.point = pointPosition(data, link, s.point);
  const Eigen::Vector3d n = -(data.link_placement[static_cast<size_t>(link)].rotation * s.outward_normal);
  const Eigen::Vector3d t1 = n.unitOrthogonal(), t2 = n.cross(t1);
  c.force = 10.0 * (n + tangential * (std::cos(tangent_angle) * t1 + std::sin(tangent_angle) * t2));
  c.tau = torqueOf(data, link, s.point, c.force);
  return c;
}

// `count` contacts on a link, taken deterministically from the filter's own samples (every 137th),
// skipping those whose ‖τ_ext‖ < `least` N m (too little for the fit to be a test). May return
// fewer (link 1 with a normal force: τ_ext = 0 exactly).
std::vector<TrueContact> contactsOnLink(const ContactParticleFilter& filter, const Data& data, int link, int count,
                                        double tangential, double least) {
  std::vector<TrueContact> out;
  const auto& samples = filter.surface(link).samples();
  for (size_t i = 0; i < samples.size() && static_cast<int>(out.size()) < count; i += 137) {
    TrueContact c = contactAt(data, samples[i], link, tangential, 0.9 * static_cast<double>(i));
    c.sample = static_cast<int>(i);
    if (c.tau.norm() >= least) out.push_back(c);
  }
  return out;
}

// The last joint that τ carries a torque on (|τ_k| > 1e-9 N m): a contact on a link before it
// cannot make τ.
int lastLoadedJoint(const Eigen::VectorXd& tau) {
  int last = 0;
  for (int k = 1; k <= tau.size(); ++k)
    if (std::abs(tau(k - 1)) > 1e-9) last = k;
  return last;
}

// Link 6 of the LWR is a sphere of radius 0.07 m about the wrist centre c (where the axes of joints
// 5, 6 and 7 meet), and link 5 ends in a sphere of radius 0.065 m about the same c. A force along
// the inward normal of either passes through c: it loads joints 1..4 only, as J_cᵀ f, and the
// same f at the point c − 0.065 f̂ on link 5 makes the same τ as at c − 0.07 f̂ on link 6 (5 mm
// apart). So for a normal force on link 6 the force and its line of action are determined but the
// link is not (5 or 6). The point to compare with when link 5 is reported is that image.
Eigen::Vector3d wristCentre(const Data& data) { return data.link_placement[6].translation; }

Eigen::Vector3d imageOnLink(const Data& data, const TrueContact& truth, int reported_link) {
  if (truth.link != 6 || reported_link != 5) return truth.point;
  const Eigen::Vector3d c = wristCentre(data);
  return c + (0.065 / 0.07) * (truth.point - c);
}

struct Outcome {
  size_t contacts = 0;
  int link = 0;
  double point_error = std::numeric_limits<double>::infinity();   // [m]
  double force_error = std::numeric_limits<double>::infinity();   // [N]
  double unexplained = std::numeric_limits<double>::infinity();   // [N m], ‖Σ Jᵀf̂ − τ‖
  double off_surface = std::numeric_limits<double>::infinity();   // [m]
};

// The first reported contact against `truth`; `image`: compare a link-5 report of a link-6 normal
// contact with its concentric image (see wristCentre).
Outcome outcomeOf(const ContactParticleFilter& filter, const Data& data, const TrueContact& truth, bool image) {
  Outcome o;
  const auto contacts = filter.contacts();
  o.contacts = contacts.size();
  if (contacts.size() == 0) return o;
  const ContactFeedback& c = contacts[0];
  o.link = c.link;
  o.point_error = (c.point - (image ? imageOnLink(data, truth, c.link) : truth.point)).norm();
  o.force_error = (c.force - truth.force).norm();
  o.unexplained = unexplained(data, contacts, truth.tau).norm();
  o.off_surface = surfaceDistance(filter, data, c.link, c.point);
  return o;
}

ContactParticleFilterSettings exactSettings(double mu) {
  ContactParticleFilterSettings s;
  s.friction_coefficient = mu;
  s.residual_noise = 1e-3;  // [N m]: exact τ_ext, so any fit error shows as a large χ²
  return s;
}

// The radius of the model's thinnest cylinder or sphere on links 1..n (the LWR's: link 7's 4 cm).
double thinnestRadius(const Model& model) {
  double r = std::numeric_limits<double>::infinity();
  for (int k = 1; k <= model.nq(); ++k)
    for (const CollisionShape& shape : model.link(k).collision_shapes)
      if (shape.radius > 0.0) r = std::min(r, shape.radius);
  return r;
}

// (a) Exact τ_ext, each link of an arm at q, 300 runs of a fresh filter per contact. With mu = 0 the
// analysis is the LWR's (the header's: link 1's normals through joint 1's axis, the wrist's
// concentric spheres).
void exactContactsOnEveryLink(const Model& model, const Eigen::VectorXd& q, double mu, double tangential) {
  Data data(model);
  forwardKinematics(model, data, q);
  std::printf("mu = %.1f, force tilt %.2f: link sample | contacts, found link, point error [mm], force error [N], "
              "unexplained [N m], residual chi2\n", mu, tangential);
  int tested = 0;
  for (int link = 1; link <= 7; ++link) {
    ContactParticleFilter probe(model, exactSettings(mu));
    // ‖τ_ext‖ ≥ 0.05 N m: a lever of 5 mm for the 10 N normal force, or of ~3 cm for the 1.5 N
    // tangential part on link 1 (its only torque).
    const std::vector<TrueContact> truths = contactsOnLink(probe, data, link, 3, tangential, 0.05);
    if (mu == 0.0 && link == 1) {
      // Every normal of link 1 passes through joint 1's axis: a normal force there makes no torque
      // at all (checked on 3 samples below), and there is nothing to find.
      for (size_t i = 0; i < 3 * 137; i += 137)
        EXPECT_LT(contactAt(data, probe.surface(1).samples()[i], 1, 0.0, 0.0).tau.norm(), 1e-12);
      EXPECT_TRUE(truths.empty()) << "a normal force on link 1 made a torque";
      continue;
    }
    EXPECT_EQ(truths.size(), 3u) << "link " << link;
    for (const TrueContact& truth : truths) {
      ContactParticleFilter filter(model, exactSettings(mu));
      for (int run = 0; run < 300; ++run) filter.update(q, truth.tau, kElapsed);
      const Outcome o = outcomeOf(filter, data, truth, mu == 0.0);
      ++tested;
      std::printf("  %d %4d | %zu, link %d, %8.3f mm, %7.4f N, %.2e N m, %.3g\n", link, truth.sample, o.contacts, o.link,
                  1e3 * o.point_error, o.force_error, o.unexplained, filter.residualCost());
      const std::string where = "link " + std::to_string(link) + " sample " + std::to_string(truth.sample);
      ASSERT_GE(o.contacts, 1u) << where;
      // The reported point is on the reported link's surface (the particles live there); 1e-9 m is
      // rounding through the link placement. Inside a cone it is the best particle moved within
      // the surface's tangent plane and averaged over time (refinePoints): off the surface by the
      // plane's sag, which a move of one prior width (point_refinement) makes on the arm's thinnest
      // shape (the LWR's r = 4 cm) σ_r²/2r = 5 mm. Measured ≤ 0.33 mm where the point is determined (links 6
      // and 7), ≤ 1.4 mm where the torques leave it free (link 4's push named on link 5's sphere;
      // GCC and Clang builds differ there).
      const double sigma_r = ContactParticleFilterSettings{}.point_refinement;
      EXPECT_LT(o.off_surface, mu == 0.0 ? 1e-9 : sigma_r * sigma_r / (2.0 * thinnestRadius(model))) << where;
      // It explains τ_ext: ‖Σ Jᵀf̂ − τ‖ ≤ 0.01 N m, 10 σ of the filter's residual_noise (1e-3);
      // measured ≤ 3.1e-3 N m (link 5 in the cone, 5 equations for 5 unknowns), see the printout.
      EXPECT_LT(o.unexplained, 1e-2) << where;
      // No contact on a link before the last loaded joint: it could not load that joint.
      for (const ContactFeedback& c : filter.contacts()) EXPECT_GE(c.link, lastLoadedJoint(truth.tau)) << where;
      if (link >= 6) {
        // Identifiable: one contact, the force to 0.1 N (1 % of 10 N) and the point to 1 mm, on
        // the found link; measured ≤ 0.05 mm and ≤ 0.004 N. On link 6 with a normal force, link 5
        // is as good an answer (see wristCentre), and its point is compared with the image.
        EXPECT_EQ(o.contacts, 1u) << where;
        if (link == 6 && mu == 0.0) {
          EXPECT_TRUE(o.link == 5 || o.link == 6) << where << ": link " << o.link;
        } else {
          EXPECT_EQ(o.link, link) << where;
        }
        EXPECT_LT(o.point_error, 1e-3) << where;
        EXPECT_LT(o.force_error, 0.1) << where;
      }
    }
  }
  EXPECT_GE(tested, mu == 0.0 ? 18 : 21);
}

// LWR-only: which links a normal force leaves undetermined is the LWR's shapes' (the header's analysis).
TEST(ContactParticleFilter, ExactNormalForceOnEveryLink) { exactContactsOnEveryLink(lwr(), genericQ(), 0.0, 0.0); }

// Inside the cone the counting argument holds on any 7-DOF arm: links 6 and 7 are determined.
class ContactParticleFilterOnEachArm : public ::testing::TestWithParam<test::Arm> {};

TEST_P(ContactParticleFilterOnEachArm, ExactForceInsideTheConeOnEveryLink) {
  exactContactsOnEveryLink(*GetParam().model(), GetParam().carried(genericQ()), 0.3, 0.15);
}

INSTANTIATE_TEST_SUITE_P(Arms, ContactParticleFilterOnEachArm, ::testing::ValuesIn(test::arms()), test::ArmName());

// The linearised least-squares spread of one sample's estimate: parameters θ = (s1, s2, f_n), the
// point moved by s along two tangents and projected back on the link's surface, the force f_n
// along the inward normal there. H = ∂τ/∂θ (7 x 3, central differences), Cov θ = σ² (HᵀH)⁻¹,
// mapped to the world point and force by their own differences G: the rms errors
// √tr(G_p Cov Gₚᵀ) and √tr(G_f Cov G_fᵀ) of an efficient estimator from one sample.
struct Spread {
  double point = 0.0, force = 0.0;  // [m], [N] per 1 N m of σ
};

Spread linearisedSpread(const ContactParticleFilter& filter, const Data& data, const TrueContact& truth) {
  const LinkSurface& surface = filter.surface(truth.link);
  const SurfacePoint at = surface.project(truth.point_in_link);
  const Eigen::Vector3d t1 = at.outward_normal.unitOrthogonal(), t2 = at.outward_normal.cross(t1);
  const double fn = truth.force.norm();
  const auto evaluate = [&](const Eigen::Vector3d& theta, Eigen::VectorXd& tau, Eigen::Matrix<double, 6, 1>& pf) {
    const SurfacePoint s = surface.project(at.point + theta(0) * t1 + theta(1) * t2);
    const Eigen::Vector3d f = -(fn + theta(2)) * (data.link_placement[static_cast<size_t>(truth.link)].rotation * s.outward_normal);
    tau = torqueOf(data, truth.link, s.point, f);
    pf << pointPosition(data, truth.link, s.point), f;
  };
  Eigen::MatrixXd H(7, 3), G(6, 3);
  const double h[3] = {1e-6, 1e-6, 1e-5};
  for (int j = 0; j < 3; ++j) {
    Eigen::VectorXd tp, tm;
    Eigen::Matrix<double, 6, 1> gp, gm;
    evaluate(h[j] * Eigen::Vector3d::Unit(j), tp, gp);
    evaluate(-h[j] * Eigen::Vector3d::Unit(j), tm, gm);
    H.col(j) = (tp - tm) / (2.0 * h[j]);
    G.col(j) = (gp - gm) / (2.0 * h[j]);
  }
  const Eigen::Matrix3d cov = (H.transpose() * H).inverse();  // per σ² = 1 N² m²
  const Eigen::Matrix<double, 6, 6> cov_pf = G * cov * G.transpose();
  return {std::sqrt(cov_pf.topLeftCorner<3, 3>().trace()), std::sqrt(cov_pf.bottomRightCorner<3, 3>().trace())};
}

// (b) Noisy τ_ext on links 6 and 7 (normal force, μ = 0): σ = 0.01, 0.05, 0.2 N m of Gaussian
// noise on every joint each run, residual_noise = σ. The errors averaged over runs 100..299 grow
// with σ, and stay within 1.5 times the single-sample rms spread of the linearised fit. Why that
// bound: an efficient estimator from one sample has E‖δ‖ ≤ √E‖δ‖² = the rms (Jensen); the filter's
// memory (0.02 s, ~20 runs) averages its point over several samples, which can only lower it; the
// factor 1.5 is margin for the particle search's finite steps and the linearisation at σ = 0.2.
// Measured (mean / linearised rms): link 6 0.26/0.30, 1.04/1.49, 4.04/5.97 mm and 0.049/0.055,
// 0.20/0.27, 0.76/1.10 N; link 7 0.98/1.22, 3.83/6.11, 13.5/24.4 mm and 0.017/0.022, 0.071/0.111,
// 0.31/0.45 N (ratio ≤ 0.89), for σ = 0.01, 0.05, 0.2 N m.
TEST(ContactParticleFilter, NoisyTorqueErrorsGrowWithNoiseWithinTheLinearisedSpread) {
  const Model& model = lwr();
  Data data(model);
  const Eigen::VectorXd q = genericQ();
  forwardKinematics(model, data, q);
  const double sigmas[3] = {0.01, 0.05, 0.2};
  for (int link = 6; link <= 7; ++link) {
    ContactParticleFilter probe(model, exactSettings(0.0));
    const TrueContact truth = contactsOnLink(probe, data, link, 1, 0.0, 0.3).at(0);
    const Spread spread = linearisedSpread(probe, data, truth);
    double point_mean[3], force_mean[3];
    for (int i = 0; i < 3; ++i) {
      ContactParticleFilterSettings settings = exactSettings(0.0);
      settings.residual_noise = sigmas[i];
      ContactParticleFilter filter(model, settings);
      std::mt19937_64 random(100 + static_cast<std::uint64_t>(10 * link + i));
      std::normal_distribution<double> noise(0.0, sigmas[i]);
      double point_sum = 0.0, force_sum = 0.0;
      int found = 0, missing = 0;
      for (int run = 0; run < 300; ++run) {
        Eigen::VectorXd tau = truth.tau;
        for (int j = 0; j < 7; ++j) tau(j) += noise(random);
        filter.update(q, tau, kElapsed);
        if (run < 100) continue;
        const Outcome o = outcomeOf(filter, data, truth, true);
        if (o.contacts == 0) {
          ++missing;
          continue;
        }
        ++found;
        point_sum += o.point_error;
        force_sum += o.force_error;
      }
      point_mean[i] = found > 0 ? point_sum / found : std::numeric_limits<double>::infinity();
      force_mean[i] = found > 0 ? force_sum / found : std::numeric_limits<double>::infinity();
      std::printf("link %d sigma %.2f: mean point error %.3f mm (linearised rms %.3f mm), force %.4f N (rms %.4f N), "
                  "%d runs without a contact\n", link, sigmas[i], 1e3 * point_mean[i], 1e3 * spread.point * sigmas[i],
                  force_mean[i], spread.force * sigmas[i], missing);
      EXPECT_EQ(missing, 0) << "link " << link << " sigma " << sigmas[i];
      EXPECT_LT(point_mean[i], 1.5 * spread.point * sigmas[i]) << "link " << link << " sigma " << sigmas[i];
      EXPECT_LT(force_mean[i], 1.5 * spread.force * sigmas[i]) << "link " << link << " sigma " << sigmas[i];
    }
    EXPECT_LT(point_mean[0], point_mean[1]) << "link " << link;
    EXPECT_LT(point_mean[1], point_mean[2]) << "link " << link;
    EXPECT_LT(force_mean[0], force_mean[1]) << "link " << link;
    EXPECT_LT(force_mean[1], force_mean[2]) << "link " << link;
  }
}

// (c) Two contacts at once — the hybrid scenario's case: a 10 N normal push on link 7 and one on
// link 3, with noise σ = 0.05 N m on each joint (residual_noise σ). Joints 4..7 see only the link-7
// contact, so it is determined (about as in (b)); the link-3 one loads joints 1 and 2 only, through
// a force whose normal passes through axis 3: two equations for three unknowns, which a push on
// link 2 explains as well. So the second contact must be on link 2 or 3, and the torque explained. Not required, and false today: with exact
// τ_ext (residual_noise 1e-3) and contacts on links 7 and 4 the search settles on links 6 and 7 or
// 7 and 2 with χ² ~ 500–1e5 left; with every new contact scored against its tracked partner's points
// again by the joints past the new link, it still does (docs/notes/proprioceptive-feedback.md).
TEST(ContactParticleFilter, TwoSimultaneousContactsWithNoise) {
  const Model& model = lwr();
  Data data(model);
  const Eigen::VectorXd q = genericQ();
  forwardKinematics(model, data, q);
  constexpr double kSigma = 0.05;  // [N m]
  ContactParticleFilterSettings settings;
  settings.friction_coefficient = 0.0;
  settings.residual_noise = kSigma;
  ContactParticleFilter filter(model, settings);
  const TrueContact distal = contactsOnLink(filter, data, 7, 1, 0.0, 0.3).at(0);
  const TrueContact proximal = contactsOnLink(filter, data, 3, 1, 0.0, 0.3).at(0);
  const Eigen::VectorXd tau = distal.tau + proximal.tau;
  std::mt19937 random(5);
  std::normal_distribution<double> noise(0.0, kSigma);
  double point_error_sum = 0.0, force_error_sum = 0.0, unexplained_sum = 0.0;
  int both = 0, counted = 0;
  for (int run = 0; run < 600; ++run) {
    Eigen::VectorXd measured = tau;
    for (int i = 0; i < 7; ++i) measured(i) += noise(random);
    filter.update(q, measured, kElapsed);
    if (run < 400) continue;
    ++counted;
    const ContactFeedback *on7 = nullptr, *on3 = nullptr;
    for (const ContactFeedback& c : filter.contacts()) {
      if (c.link == 7) on7 = &c;
      if (c.link == 2 || c.link == 3) on3 = &c;
    }
    if (!on7 || !on3) continue;
    ++both;
    point_error_sum += (on7->point - distal.point).norm();
    force_error_sum += (on7->force - distal.force).norm();
    unexplained_sum += unexplained(data, filter.contacts(), tau).norm();
  }
  std::printf("two contacts: links 7 and 2 or 3 in %d of %d runs; link 7 mean point error %.2f mm, force %.3f N; "
              "mean unexplained torque %.3f N m\n", both, counted, 1e3 * point_error_sum / std::max(both, 1),
              force_error_sum / std::max(both, 1), unexplained_sum / std::max(both, 1));
  for (const ContactFeedback& c : filter.contacts())
    std::printf("  at the end: link %d, %.2f N\n", c.link, c.force.norm());
  std::printf("  truth: link 7 %.2f N (|tau| %.2f N m), link 3 %.2f N (|tau| %.2f N m)\n", distal.force.norm(),
              distal.tau.norm(), proximal.force.norm(), proximal.tau.norm());
  EXPECT_EQ(both, counted);
  // 1 cm / 1 N: ten times (b)'s mean errors on link 7 at this σ (3.5 mm / 0.07 N), which leaves room
  // for the second contact's share of the noise and its wrong point; ‖τ − Σ Jᵀ f̂‖ within 3σ√7.
  EXPECT_LT(point_error_sum / std::max(both, 1), 0.01);
  EXPECT_LT(force_error_sum / std::max(both, 1), 1.0);
  EXPECT_LT(unexplained_sum / std::max(both, 1), 3.0 * kSigma * std::sqrt(7.0));
}

// (d) No contact: τ_ext pure noise of σ = 0.3 N m (the default residual_noise) on each joint.
// ‖τ‖²/σ² is χ² with 7 degrees of freedom, above the detection threshold 30 with probability
// 9e-5, and a contact must then lower it by new_contact_gain = 30 more: false contacts are rare.
// (e) The obstacle scenario's push (examples/scenarios/obstacle.yaml, at 8 s): the arm in the x–z
// plane (joints 1, 3, 5, 7 at 0) and the box pushing link 3 in that plane, 15 N along the side's
// inward normal. Joint 1's axis and joint 3's lie in the plane, so an in-plane force at an in-plane
// point has no moment about them: of τ_ext only τ_2 is not zero. One number, and every in-plane push
// on link 2 or 3 with the same moment about joint 2 makes it: the force's size is not in the
// torques. Pushes along the side normal alone span 12–45 N here, so no estimator can hold the
// obstacle's 15 N from these torques; which of them the filter names sets the figure README.md
// reports for proprioceptive feedback.
TEST(ContactParticleFilter, TheObstaclesPushOnThePlanarArmIsOneTorqueForManyForces) {
  const Model& model = lwr();
  Data data(model);
  const Eigen::VectorXd q = (Eigen::VectorXd(7) << 0.0, -0.568, 0.0, 1.109, 0.0, -0.021, 0.0).finished();
  forwardKinematics(model, data, q);
  ContactParticleFilter filter(model, exactSettings(0.3));
  // The point of link `link`'s surface nearest a world point of the plane y = 0, and the unit inward
  // normal there (world).
  auto surfacePointNear = [&](int link, const Eigen::Vector3d& world, Eigen::Vector3d& point_in_link, Eigen::Vector3d& inward) {
    const SurfacePoint s = filter.surface(link).project(toLink(data, link, world));
    point_in_link = s.point;
    inward = -(data.link_placement[static_cast<size_t>(link)].rotation * s.outward_normal);
  };
  const Eigen::Vector3d box_edge(0.2263, 0.0, 0.5442);  // where the box meets link 3 in the scenario
  Eigen::Vector3d truth_point, truth_normal;
  surfacePointNear(3, box_edge, truth_point, truth_normal);
  const Eigen::VectorXd tau = torqueOf(data, 3, truth_point, 15.0 * truth_normal);
  ASSERT_GT(tau(1), 1.0);
  for (int k = 0; k < 7; ++k)
    if (k != 1) EXPECT_LE(std::abs(tau(k)), 1e-12) << "joint " << k + 1;

  // The same τ from a push along the side normal elsewhere on link 3 (along its axis) or on link 2.
  const Eigen::Vector3d axis = data.link_placement[3].rotation.col(2);
  struct Alternative { int link; Eigen::Vector3d near; };
  const std::vector<Alternative> alternatives = {
      {3, box_edge - 0.10 * axis}, {3, box_edge + 0.05 * axis}, {3, box_edge + 0.10 * axis},
      {2, data.link_placement[2].translation + Eigen::Vector3d(0.12, 0.0, 0.05)},
      {2, data.link_placement[2].translation + Eigen::Vector3d(0.12, 0.0, 0.10)}};
  double least = std::numeric_limits<double>::infinity(), most = 0.0;
  for (const Alternative& a : alternatives) {
    Eigen::Vector3d point, normal;
    surfacePointNear(a.link, a.near, point, normal);
    const double size = tau(1) / torqueOf(data, a.link, point, normal)(1);
    ASSERT_GT(size, 0.0) << "a push into link " << a.link;
    const Eigen::VectorXd other = torqueOf(data, a.link, point, size * normal);
    EXPECT_LE((other - tau).norm(), 1e-12) << "link " << a.link << ", " << size << " N";
    least = std::min(least, size);
    most = std::max(most, size);
  }
  EXPECT_LT(least, 13.0);
  EXPECT_GT(most, 30.0);
  std::printf("[ obstacle ] 15 N on link 3 makes the torques of %.1f to %.1f N pushes on links 2 and 3\n", least, most);

  // The filter names one of them: it explains τ, at whatever size.
  for (int run = 0; run < 300; ++run) filter.update(q, tau, kElapsed);
  const auto contacts = filter.contacts();
  ASSERT_EQ(contacts.size(), 1u);
  EXPECT_LE(unexplained(data, contacts, tau).norm(), 1e-2);
  std::printf("[ obstacle ] the filter names link %d, %.1f N\n", contacts[0].link, contacts[0].force.norm());
}

// The same push with the base sensor's rows: the force and its moment about the base are read
// whole, so the size the torques leave open is found (exact data; 15 N, 5 % allowed), with the rows
// as they are (P = 0) and less a coupling of the joint torques (P arbitrary: it changes nothing the
// rows can tell).
TEST(ContactParticleFilter, TheBaseSensorFindsTheObstaclesPushOnThePlanarArm) {
  const Model& model = lwr();
  Data data(model);
  const Eigen::VectorXd q = (Eigen::VectorXd(7) << 0.0, -0.568, 0.0, 1.109, 0.0, -0.021, 0.0).finished();
  forwardKinematics(model, data, q);
  std::mt19937 random(7);
  std::uniform_real_distribution<double> uniform(-3.0, 3.0);
  Eigen::Matrix<double, 6, Eigen::Dynamic> coupling(6, 7);
  for (Eigen::Index i = 0; i < coupling.size(); ++i) coupling(i) = uniform(random);
  for (const double mu : {0.0, 0.3, -1.0}) {  // −1: μ = 0.3 with the coupling
    const bool coupled = mu < 0.0;
    const double friction = coupled ? 0.3 : mu;
    ContactParticleFilter filter(model, exactSettings(friction));
    const Eigen::Vector3d box_edge(0.2263, 0.0, 0.5442);
    const SurfacePoint s = filter.surface(3).project(toLink(data, 3, box_edge));
    const Eigen::Vector3d point = data.link_placement[3].act(s.point);
    const Eigen::Vector3d force = -15.0 * (data.link_placement[3].rotation * s.outward_normal);
    const Eigen::VectorXd tau = torqueOf(data, 3, s.point, force);
    BaseWrenchRows base;
    base.wrench << force, point.cross(force);
    base.sigma = Vector6d::Constant(1e-3);
    base.joint_coupling = coupled ? coupling : Eigen::Matrix<double, 6, Eigen::Dynamic>::Zero(6, 7);
    const Eigen::VectorXd sigma = Eigen::VectorXd::Constant(7, 1e-3);
    for (int run = 0; run < 300; ++run) filter.update(q, tau, kElapsed, sigma, base);
    const auto contacts = filter.contacts();
    ASSERT_EQ(contacts.size(), 1u) << "mu " << mu;
    const double size = contacts[0].force.norm();
    EXPECT_NEAR(size, 15.0, 0.05 * 15.0) << "mu " << mu;
    // The line of action is read too: the reported force is the true one, and so is its moment.
    EXPECT_LE((contacts[0].force - force).norm(), 0.05 * 15.0) << "mu " << mu;
    EXPECT_LE((contacts[0].point.cross(contacts[0].force) - point.cross(force)).norm(), 0.05) << "mu " << mu;
    EXPECT_LE(unexplained(data, contacts, tau).norm(), 1e-2);
    std::printf("[ obstacle, base sensor, mu %.1f%s ] link %d, %.2f N (15 N), point %.1f mm off\n", friction,
                coupled ? ", coupled" : "", contacts[0].link, size, 1e3 * (contacts[0].point - point).norm());
  }
}

// (f) The hybrid scenario's constant pose (examples/scenarios/hybrid.yaml, at 36 s) on the built-in
// plant: the flange, a little tilted, presses the wall with its rim (link 7's cylinder, radius
// 0.04 m), 19.8 N along the tool's axis, with the channel's residual noise (σ per joint as it
// computes them, correlated over 10 ms like the observer's). The particles alone put the point
// inside the rim: every point beyond it is off the surface, so the noise's spread is cut on one
// side; 5 mm inside the rim the same noise leaves them unbiased. Before the reported point was
// refined in the tangent plane, this offset made the hybrid's constant-pose force error (0.2 N on
// the built-in plant, docs/notes/proprioceptive-feedback.md). The refined point is unbiased at the
// rim too.
TEST(ContactParticleFilter, ANoisyPushAtARimIsPlacedAtIt) {
  const Model& model = lwr();
  Data data(model);
  const Eigen::VectorXd q =
      (Eigen::VectorXd(7) << -0.0076, -0.3735, 0.0091, 1.5016, -0.0026, 0.2801, 0.0158).finished();
  forwardKinematics(model, data, q);
  const Eigen::VectorXd sigma = (Eigen::VectorXd(7) << 0.23, 0.20, 0.05, 0.08, 0.02, 0.02, 0.012).finished();
  const Eigen::VectorXd weights = (sigma.array().square() + 0.1 * 0.1).sqrt();  // the channel's 0.1 N m floor
  const Eigen::Vector3d force(-19.8, 0.0, 0.0);
  auto meanRadialError = [&](double radius, double point_refinement) {
    // Link 7's frame: on the face (z = 0.078 m), `radius` from the axis toward the wall's contact.
    const Eigen::Vector3d radial = Eigen::Vector3d(-0.0399, -0.0020, 0.0).normalized();
    const Eigen::Vector3d point = radius * radial + Eigen::Vector3d(0.0, 0.0, 0.078);
    const Eigen::VectorXd tau = torqueOf(data, 7, point, force);
    ContactParticleFilterSettings settings;
    settings.link_penalty = Eigen::VectorXd::Constant(7, 10.0);  // as hybrid.yaml: the tool's contact
    settings.link_penalty(6) = 0.0;
    settings.point_refinement = point_refinement;
    ContactParticleFilter filter(model, settings);
    std::mt19937 random(3);
    std::normal_distribution<double> normal;
    Eigen::VectorXd noise = Eigen::VectorXd::Zero(7);
    double sum = 0.0;
    int count = 0;
    for (int run = 0; run < 4000; ++run) {
      for (int k = 0; k < 7; ++k) noise(k) = 0.9 * noise(k) + std::sqrt(1.0 - 0.81) * sigma(k) * normal(random);
      filter.update(q, tau + noise, kElapsed, weights);
      if (run < 500) continue;
      for (const ContactFeedback& c : filter.contacts())
        if (c.link == 7) {
          sum += (toLink(data, 7, c.point) - point).dot(radial);
          ++count;
        }
    }
    EXPECT_GT(count, 3000) << "the tool's contact, radius " << radius;
    return sum / std::max(count, 1);
  };
  const double refined = ContactParticleFilterSettings{}.point_refinement;
  const double particle_at_rim = meanRadialError(0.04, 0.0), particle_inside = meanRadialError(0.035, 0.0);
  const double at_rim = meanRadialError(0.04, refined), inside = meanRadialError(0.035, refined);
  std::printf("[ rim ] mean radial error of the point: best particle %.2f mm at the rim, %.2f mm 5 mm inside it; "
              "refined %.2f mm and %.2f mm\n", 1e3 * particle_at_rim, 1e3 * particle_inside, 1e3 * at_rim, 1e3 * inside);
  EXPECT_LT(particle_at_rim, -0.5e-3);
  EXPECT_LT(std::abs(particle_inside), 0.3e-3);
  EXPECT_LT(std::abs(at_rim), 0.3e-3);
  EXPECT_LT(std::abs(inside), 0.3e-3);
}

TEST(ContactParticleFilter, NoContactIsReportedFromNoise) {
  const Model& model = lwr();
  const Eigen::VectorXd q = genericQ();
  ContactParticleFilter filter(model);
  const double sigma = filter.settings().residual_noise;
  std::mt19937_64 random(77);
  std::normal_distribution<double> noise(0.0, sigma);
  int with_contact = 0;
  for (int run = 0; run < 2000; ++run) {
    Eigen::VectorXd tau(7);
    for (int j = 0; j < 7; ++j) tau(j) = noise(random);
    filter.update(q, tau, kElapsed);
    with_contact += filter.contacts().size() > 0 ? 1 : 0;
  }
  std::printf("no contact: %d of 2000 runs reported a contact\n", with_contact);
  EXPECT_LE(with_contact, 20);  // ≥ 99 % of the runs without
}

// (e) Each bad setting throws std::invalid_argument naming it.
TEST(ContactParticleFilter, BadSettingsThrowNamingTheSetting) {
  const Model& model = lwr();
  struct Case {
    const char* name;
    void (*spoil)(ContactParticleFilterSettings&);
  };
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  static double s_nan, s_inf;
  s_nan = nan;
  s_inf = inf;
  const Case cases[] = {
      {"max_contacts", [](ContactParticleFilterSettings& s) { s.max_contacts = 0; }},
      {"max_contacts", [](ContactParticleFilterSettings& s) { s.max_contacts = 8; }},  // > nv = 7
      {"particles_per_contact", [](ContactParticleFilterSettings& s) { s.particles_per_contact = 1; }},
      {"exploration_particles_per_link", [](ContactParticleFilterSettings& s) { s.exploration_particles_per_link = 0; }},
      {"surface_samples_per_link", [](ContactParticleFilterSettings& s) { s.surface_samples_per_link = 0; }},
      {"friction_coefficient", [](ContactParticleFilterSettings& s) { s.friction_coefficient = -0.1; }},
      {"friction_coefficient", [](ContactParticleFilterSettings& s) { s.friction_coefficient = s_nan; }},
      {"residual_noise", [](ContactParticleFilterSettings& s) { s.residual_noise = 0.0; }},
      {"residual_noise", [](ContactParticleFilterSettings& s) { s.residual_noise = s_inf; }},
      {"detection_threshold", [](ContactParticleFilterSettings& s) { s.detection_threshold = 0.0; }},
      {"new_contact_gain", [](ContactParticleFilterSettings& s) { s.new_contact_gain = -1.0; }},
      {"removal_gain", [](ContactParticleFilterSettings& s) { s.removal_gain = -1.0; }},
      {"removal_gain", [](ContactParticleFilterSettings& s) { s.removal_gain = s.new_contact_gain + 1.0; }},
      {"force_prior", [](ContactParticleFilterSettings& s) { s.force_prior = 0.0; }},
      {"force_prior", [](ContactParticleFilterSettings& s) { s.force_prior = s_nan; }},
      {"distal_link_penalty", [](ContactParticleFilterSettings& s) { s.distal_link_penalty = -1.0; }},
      {"memory", [](ContactParticleFilterSettings& s) { s.memory = 0.0; }},
      {"point_refinement", [](ContactParticleFilterSettings& s) { s.point_refinement = -1e-3; }},
      {"point_refinement", [](ContactParticleFilterSettings& s) { s.point_refinement = s_inf; }},
      {"point_memory", [](ContactParticleFilterSettings& s) { s.point_memory = 0.0; }},
      {"point_memory", [](ContactParticleFilterSettings& s) { s.point_memory = s_nan; }},
      {"settle_time", [](ContactParticleFilterSettings& s) { s.settle_time = -1e-3; }},
      {"walk_steps", [](ContactParticleFilterSettings& s) { s.walk_steps(1) = 0.0; }},
      {"walk_steps", [](ContactParticleFilterSettings& s) { s.walk_steps(2) = s_nan; }},
      {"reseed_fraction", [](ContactParticleFilterSettings& s) { s.reseed_fraction = 1.0; }},
      {"reseed_fraction", [](ContactParticleFilterSettings& s) { s.reseed_fraction = -0.1; }},
  };
  for (const Case& c : cases) {
    ContactParticleFilterSettings settings;
    c.spoil(settings);
    try {
      ContactParticleFilter filter(model, settings);
      ADD_FAILURE() << c.name << ": no throw";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(c.name), std::string::npos) << c.name << ": " << e.what();
    }
  }
  EXPECT_NO_THROW(ContactParticleFilter(model, ContactParticleFilterSettings{}));  // the defaults are good

  // A model with no collision shape on any moving link: nothing to place a contact on.
  const Model bare = loadUrdfFromString(R"(<robot name="bare">
    <link name="base"/>
    <link name="a"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
    <joint name="j" type="revolute"><parent link="base"/><child link="a"/><axis xyz="0 0 1"/>
      <limit lower="-1" upper="1" effort="10" velocity="1"/></joint>
  </robot>)");
  ContactParticleFilterSettings one;
  one.max_contacts = 1;  // the bare model has nv = 1
  try {
    ContactParticleFilter filter(bare, one);
    ADD_FAILURE() << "no throw for a model without collision shapes";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("collision"), std::string::npos) << e.what();
  }
}

// (f) Non-finite q, τ_ext or elapsed is ignored: the estimate is unchanged, and so is the filter's
// state (it goes on exactly as a twin that never saw the bad input).
TEST(ContactParticleFilter, NonFiniteInputIsIgnored) {
  const Model& model = lwr();
  Data data(model);
  const Eigen::VectorXd q = genericQ();
  forwardKinematics(model, data, q);
  ContactParticleFilter filter(model, exactSettings(0.0)), twin(model, exactSettings(0.0));
  const TrueContact truth = contactsOnLink(filter, data, 7, 1, 0.0, 0.3).at(0);
  for (int run = 0; run < 100; ++run) {
    filter.update(q, truth.tau, kElapsed);
    twin.update(q, truth.tau, kElapsed);
  }
  ASSERT_EQ(filter.contacts().size(), 1u);
  const ContactFeedback before = filter.contacts()[0];
  const double free_before = filter.freeCost(), residual_before = filter.residualCost();
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  Eigen::VectorXd bad_q = q, bad_tau = truth.tau;
  bad_q(3) = nan;
  bad_tau(5) = inf;
  filter.update(bad_q, truth.tau, kElapsed);
  filter.update(q, bad_tau, kElapsed);
  filter.update(q, truth.tau, nan);
  filter.update(q, Eigen::VectorXd::Constant(7, nan), inf);
  ASSERT_EQ(filter.contacts().size(), 1u);
  EXPECT_EQ(filter.contacts()[0].link, before.link);
  EXPECT_EQ(filter.contacts()[0].point, before.point);  // bit for bit
  EXPECT_EQ(filter.contacts()[0].force, before.force);
  EXPECT_EQ(filter.freeCost(), free_before);
  EXPECT_EQ(filter.residualCost(), residual_before);
  for (int run = 0; run < 20; ++run) {
    filter.update(q, truth.tau, kElapsed);
    twin.update(q, truth.tau, kElapsed);
  }
  ASSERT_EQ(filter.contacts().size(), twin.contacts().size());
  EXPECT_EQ(filter.contacts()[0].point, twin.contacts()[0].point);
  EXPECT_EQ(filter.contacts()[0].force, twin.contacts()[0].force);
}

// reset() forgets the contacts and reseeds: the same inputs then give the same estimates again.
TEST(ContactParticleFilter, ResetRepeatsTheEstimate) {
  const Model& model = lwr();
  Data data(model);
  const Eigen::VectorXd q = genericQ();
  forwardKinematics(model, data, q);
  ContactParticleFilter filter(model, exactSettings(0.0));
  const TrueContact truth = contactsOnLink(filter, data, 7, 1, 0.0, 0.3).at(0);
  for (int run = 0; run < 50; ++run) filter.update(q, truth.tau, kElapsed);
  ASSERT_EQ(filter.contacts().size(), 1u);
  const ContactFeedback first = filter.contacts()[0];
  filter.reset();
  EXPECT_EQ(filter.contacts().size(), 0u);
  for (int run = 0; run < 50; ++run) filter.update(q, truth.tau, kElapsed);
  ASSERT_EQ(filter.contacts().size(), 1u);
  EXPECT_EQ(filter.contacts()[0].point, first.point);
  EXPECT_EQ(filter.contacts()[0].force, first.force);
}

}  // namespace
}  // namespace cfmpc
