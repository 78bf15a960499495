#pragma once
// Where the arm is touched, from its joint torques and, where the arm stands on one, a force/torque
// sensor under its base: a contact particle filter with exploration particles (after Manuelli and
// Tedrake's CPF, 2016, and MCP-EP's exploration over the other links, Han and Kim, 2023). Its input
// is τ̂_ext, the external joint torque (momentum_observer.hpp), and Ŵ_ext, the external wrench about
// the base origin (base_wrench_observer.hpp); its output is the controller's ContactFeedback (paper
// §II-B): per link in contact, a point on the link's surface and the force there, world frame.
//
// The model of a contact is a point force at a surface point, pushing into the link inside a
// friction cone about the inward normal n (a 4-edge pyramid inscribed in the cone of
// friction_coefficient μ; μ = 0 is a force along n). For a set of candidate contacts the forces are
// the non-negative least-squares fit of Σ J_iᵀ f_i to τ̂_ext, and the fit's residual, in units of
// the residual's noise σ, is the candidate set's cost (a χ²), with a Gaussian prior of width σ_f
// on the forces' edge coefficients α:
//
//   cost = min_{α ≥ 0} ‖τ̂_ext − Σ J_i(q, r_i)ᵀ f_i(α)‖² / σ² + ‖α‖² / σ_f².
//
// With the base sensor the fit has six rows more (BaseWrenchRows): the whole force and its moment
// about the base, felt whatever the link, less a coupling P of the joint torques,
//   b = Ŵ_ext − P τ̂_ext,   modelled as   Σ (f_i; r_i × f_i) − P J_iᵀ f_i,
// each row weighed by its own σ. P changes nothing the rows can tell (τ̂_ext is fit beside them), but
// P = A M⁻¹ takes out of them the noise they share with τ̂_ext, which a fit with one σ per row would
// count twice: a velocity error δv shows in both observers' momenta, as M δv and A δv
// (proprioceptive_contact_estimator.hpp). The base rows fix what the joint torques leave open where
// few joints feel a push (a push on link 2 loads joints 1 and 2 only; on a planar arm every in-plane
// push with one moment about joint 2 explains τ₂): the force's size and its line of action. Where
// along that line the force acts they cannot tell either.
//
// Where the torques cannot tell explanations apart, priors decide. Joint torques never tell where
// on its line of action a force acts: every point of the line where it enters the arm explains them.
// On the LWR this is common. Its roll joints (1, 3, 5, 7) turn about their links' axes, so a force
// normal to such a link's side passes through its own joint's axis: a frictionless push on link 3
// loads joints 1 and 2 only, as some push on link 2 or through the elbow on link 4 would. A push on
// the tool along its axis passes through the wrist's centre and loads joints 1–4 only, as a push on
// the elbow sphere along the same line does. The force prior prefers the smaller force; a per-link
// penalty says what the task knows (a force-controlled tool is where its contact is); a distal-link
// penalty can prefer the last loaded links.
//
// Each tracked contact is a set of particles on its link's surface (link frame, so they move with
// the link). Each run, for one contact at a time with the others held at their best points, the
// particles walk on the surface (three step sizes, the best particle kept), are scored, and are
// resampled by their costs accumulated with a forgetting time `memory`: a point consistent over
// time wins over one that fits a single sample. Exploration particles, drawn fresh each run on every
// link without a contact, test whether one more contact, or one in place of a tracked one, would explain the residual better by more than new_contact_gain; one more
// is looked for only once the tracked contacts have settled. A contact whose removal
// would raise the cost by less than removal_gain is dropped; with the base rows, several settled
// ones are replaced by one exploration particle that alone explains at least as well.
//
// Inside a friction cone (μ > 0) the reported point is the best particle moved, within the
// surface's tangent plane there, to the least-squares point of the current sample (Gauss–Newton on
// point and force, a Gaussian prior of width point_refinement on the move), averaged on the link
// over point_memory. Particles cannot leave the surface, so where the true point lies at an edge (a
// tool pressing a wall with its rim) the noise's spread of the particles is cut on one side and the
// best particle sits inside the edge on average; the tangent plane is not cut. A contact's point
// stays put on its link while the contact lasts (the controller's model, paper §II-B), so its mean
// may be taken over longer than the particles' memory.
//
// What τ̂_ext can tell. A contact on link k moves only joints 1..k: on link 1 one equation holds
// the force and its point, on link 2 two. There the point is not determined by one sample; the
// filter returns a point and force that explain τ̂_ext (its cost is near zero), not necessarily the
// true ones. Where the equations outnumber the unknowns (two for the point, one for a force along
// n, three inside a cone) the point is determined, up to the surface's symmetries.
//
// Sized once; update() does not allocate and does not throw.

#include <Eigen/Core>
#include <cstdint>
#include <random>
#include <vector>

#include "cfmpc/estimation/link_surface.hpp"
#include "cfmpc/estimation/nonnegative_least_squares.hpp"
#include "cfmpc/messages/contact_feedback.hpp"
#include "cfmpc/model/data.hpp"
#include "cfmpc/model/model.hpp"
#include "cfmpc/span.hpp"

namespace cfmpc {

struct ContactParticleFilterSettings {
  int max_contacts = 2;                     // at most this many links in contact at once
  int particles_per_contact = 48;
  int exploration_particles_per_link = 8;   // drawn fresh each run on each link without a contact
  int surface_samples_per_link = 2000;      // where exploration particles and reseeds are drawn from
  double friction_coefficient = 0.3;        // μ [-] of the cone about the inward normal
  double residual_noise = 0.3;              // σ [N m], the error of τ̂_ext on each joint (unless given per joint)
  double detection_threshold = 30.0;        // [χ²], residual cost above which a new contact is looked for
  double new_contact_gain = 30.0;           // [χ²], a contact is added when it lowers the cost by more
  double removal_gain = 10.0;               // [χ²], a contact is dropped when it lowers the cost by less
  double force_prior = 20.0;                // [N], σ of a Gaussian prior on each force coefficient
  double distal_link_penalty = 0.0;         // [χ²], for a new contact, per link beyond the one after the last loaded joint
  // [χ²] per moving link (nv, or empty for none), for a contact on it (new, kept or replacing
  // another): what the task knows of where contacts are (a force-controlled tool: every link but the
  // last one pays).
  Eigen::VectorXd link_penalty;
  // [m], σ of a Gaussian prior on how far the reported point may leave the best particle within
  // the surface's tangent plane (0: the best particle itself).
  double point_refinement = 0.02;
  double point_memory = 0.1;                // [s], forgetting time of the reported point's mean on its link
  double memory = 0.02;                     // [s], forgetting time of a particle's accumulated cost
  double settle_time = 0.02;                // [s], a new contact's time to converge before another is looked for
  Eigen::Vector3d walk_steps{0.0005, 0.003, 0.015};  // [m], σ of the particles' random walks
  double reseed_fraction = 0.1;             // [-], of a contact's particles drawn anew on its link each run
  std::uint64_t seed = 1;
};

// The base sensor's rows of one run.
struct BaseWrenchRows {
  Vector6d wrench = Vector6d::Zero();  // Ŵ_ext: force [N]; moment [N m] about the base origin, world frame
  Vector6d sigma = Vector6d::Ones();   // σ of each row of b = Ŵ_ext − P τ̂_ext [N; N m]
  Eigen::Matrix<double, 6, Eigen::Dynamic> joint_coupling;  // P, 6 x nv [1; m] (zero: the wrench alone)
};

class ContactParticleFilter {
 public:
  // Throws std::invalid_argument naming a bad setting, or a link without collision shapes when
  // none has any.
  explicit ContactParticleFilter(const Model& model, const ContactParticleFilterSettings& settings = {});

  // Forgets every contact and reseeds the random draws.
  void reset();
  // One run on the measured q (nq) and τ̂_ext (nv) [N m]; `elapsed` [s] is the time since the previous
  // run (for the particles' memory). Non-finite input is ignored (the estimate is kept). No
  // allocation, no throw.
  void update(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& external_torque,
              double elapsed) noexcept;
  // The same with σ per joint [N m] (nv, > 0) in place of settings().residual_noise: the residual's
  // noise differs by an order of magnitude between a shoulder and a wrist joint.
  void update(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& external_torque,
              double elapsed, const Eigen::Ref<const Eigen::VectorXd>& residual_sigma) noexcept;
  // The same with the base sensor's rows (see above; joint_coupling 6 x nv, sigma > 0). Rows of
  // other sizes or not finite: nothing is done.
  void update(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& external_torque,
              double elapsed, const Eigen::Ref<const Eigen::VectorXd>& residual_sigma, const BaseWrenchRows& base) noexcept;

  // The contacts found at the latest run, one per link.
  Span<ContactFeedback> contacts() const { return Span<ContactFeedback>(output_.data(), static_cast<size_t>(output_count_)); }
  double freeCost() const { return free_cost_; }          // [χ²], ‖τ̂_ext‖²/σ² (and ‖Ŵ_ext‖²/σ²): no contact
  double residualCost() const { return residual_cost_; }  // [χ²], left by the contacts found
  const ContactParticleFilterSettings& settings() const { return settings_; }
  const LinkSurface& surface(int link) const { return surfaces_.at(static_cast<size_t>(link)); }

 private:
  struct Particle {
    SurfacePoint surface;       // link frame
    double accumulated = 0.0;   // [χ²], cost summed with forgetting
  };
  struct Track {
    bool active = false;
    int link = 0;
    std::vector<Particle> particles, resampled;  // particles_per_contact
    int best = 0;
    double age = 0.0;  // [s], since the contact was found
    Eigen::Vector3d reported = Eigen::Vector3d::Zero();  // link frame, the refined point's running mean
    bool reported_valid = false;
  };
  // A contact candidate in the world: where, which way is in.
  struct Candidate {
    int link = 0;
    Eigen::Vector3d point = Eigen::Vector3d::Zero();
    Eigen::Vector3d inward = Eigen::Vector3d::UnitZ();
  };

  Candidate candidateOf(int link, const SurfacePoint& s) const;
  Candidate bestOf(const Track& t) const { return candidateOf(t.link, t.particles[static_cast<size_t>(t.best)].surface); }
  // The cost of `count` candidates (fit forces in fitted_forces_), on joints first_joint..n only.
  double fit(const Candidate* candidates, int count, int first_joint = 1);
  void updateTrack(int index, double forgetting);
  void startTrack(int index, int link, const SurfacePoint& seed);
  void resample(Track& t);
  // One run; base null: the joint torques alone.
  void run(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& external_torque,
           double elapsed, const Eigen::Ref<const Eigen::VectorXd>& residual_sigma, const BaseWrenchRows* base) noexcept;
  // Moves each of the `count` contacts in others_ within its tangent plane to the least-squares
  // point of the current sample (fitted forces and residual_ updated).
  void refinePoints(int count);
  // Replaces each refined point with its running mean on the link (forgetting factor `forgetting`),
  // restarted where the point moved by more than the particles' largest walk step; forces and
  // residual_ fit again.
  void smoothPoints(int count, double forgetting);
  bool linkTracked(int link, int except = -1) const;
  double linkPenalty(int link) const;  // [χ²], settings().link_penalty's, 0 without
  // Fresh exploration particles on every link with a surface, into exploration_; their count.
  int drawExploration();
  int activeCount() const;
  // Candidates of the active tracks except `except`, in track order, into others_; their count.
  int gatherOthers(int except);

  ContactParticleFilterSettings settings_;
  Model model_;
  Data data_;
  std::vector<LinkSurface> surfaces_;  // n+1, by link (0 unused)
  int edges_ = 4;                      // columns per contact
  std::vector<Track> tracks_;          // max_contacts
  std::vector<double> cumulative_weight_;  // particles_per_contact, for resampling
  std::vector<Candidate> others_;      // max_contacts
  std::vector<Candidate> exploration_; // exploration_particles_per_link * n
  std::vector<SurfacePoint> exploration_surface_;
  Eigen::VectorXd torque_;             // nv, b = τ̂_ext / σ
  Eigen::VectorXd sigma_;              // nv, settings().residual_noise on every joint [N m]
  Eigen::VectorXd inverse_sigma_;      // nv, 1/σ of the current run
  Eigen::MatrixXd columns_;            // nv x (edges·max_contacts), A
  Eigen::MatrixXd gram_;               // AᵀA
  Eigen::VectorXd correlation_;        // Aᵀb
  Eigen::VectorXd residual_;           // nv
  // The base sensor's rows, in use in this run (coupling_ not null): b/σ, A, the residual, 1/σ, P.
  const Eigen::Matrix<double, 6, Eigen::Dynamic>* coupling_ = nullptr;
  Vector6d wrench_ = Vector6d::Zero(), base_residual_ = Vector6d::Zero(), inverse_wrench_sigma_ = Vector6d::Ones();
  Eigen::Matrix<double, 6, Eigen::Dynamic> base_columns_;  // 6 x (edges·max_contacts)
  Eigen::VectorXd joint_column_;                           // nv, Jᵀd of one column, unweighed
  Eigen::Matrix<double, Eigen::Dynamic, 5> joint_rows_;    // nv x 5, refinePoints' joint rows, unweighed
  std::vector<Eigen::Vector3d> edge_directions_;  // edges·max_contacts, world
  std::vector<Eigen::Vector3d> fitted_forces_;    // max_contacts [N]
  NonnegativeLeastSquares nnls_;
  std::vector<ContactFeedback> output_;  // max_contacts
  int output_count_ = 0;
  double free_cost_ = 0.0, residual_cost_ = 0.0;
  std::mt19937_64 random_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

}  // namespace cfmpc
