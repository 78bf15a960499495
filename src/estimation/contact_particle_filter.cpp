// See cfmpc/estimation/contact_particle_filter.hpp.

#include "cfmpc/estimation/contact_particle_filter.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "cfmpc/dynamics/kinematics.hpp"

namespace cfmpc {
namespace {

void require(bool ok, const char* setting, double value, const char* expected) {
  if (!ok)
    throw std::invalid_argument(std::string("ContactParticleFilterSettings.") + setting + " = " + std::to_string(value) +
                                ", expected " + expected);
}

// Two unit vectors completing the unit n to an orthonormal basis.
void tangentsOf(const Eigen::Vector3d& n, Eigen::Vector3d& t1, Eigen::Vector3d& t2) {
  t1 = (std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY()).cross(n).normalized();
  t2 = n.cross(t1);
}

}  // namespace

ContactParticleFilter::ContactParticleFilter(const Model& model, const ContactParticleFilterSettings& settings)
    : settings_(settings), model_(model), data_(model), nnls_(1), random_(settings.seed) {
  const ContactParticleFilterSettings& s = settings_;
  require(s.max_contacts >= 1 && s.max_contacts <= model.nv(), "max_contacts", s.max_contacts, "1..nv");
  require(s.particles_per_contact >= 2, "particles_per_contact", s.particles_per_contact, ">= 2");
  require(s.exploration_particles_per_link >= 1, "exploration_particles_per_link", s.exploration_particles_per_link, ">= 1");
  require(s.surface_samples_per_link >= 1, "surface_samples_per_link", s.surface_samples_per_link, ">= 1");
  require(std::isfinite(s.friction_coefficient) && s.friction_coefficient >= 0.0, "friction_coefficient",
          s.friction_coefficient, "finite and >= 0");
  require(std::isfinite(s.residual_noise) && s.residual_noise > 0.0, "residual_noise", s.residual_noise, "finite and > 0 N m");
  require(std::isfinite(s.detection_threshold) && s.detection_threshold > 0.0, "detection_threshold", s.detection_threshold,
          "finite and > 0");
  require(std::isfinite(s.new_contact_gain) && s.new_contact_gain > 0.0, "new_contact_gain", s.new_contact_gain, "finite and > 0");
  require(std::isfinite(s.removal_gain) && s.removal_gain >= 0.0 && s.removal_gain <= s.new_contact_gain, "removal_gain",
          s.removal_gain, "finite, >= 0 and <= new_contact_gain (else a contact just added is dropped)");
  require(std::isfinite(s.memory) && s.memory > 0.0, "memory", s.memory, "finite and > 0 s");
  require(std::isfinite(s.force_prior) && s.force_prior > 0.0, "force_prior", s.force_prior, "finite and > 0 N");
  require(std::isfinite(s.distal_link_penalty) && s.distal_link_penalty >= 0.0, "distal_link_penalty", s.distal_link_penalty,
          "finite and >= 0");
  require(std::isfinite(s.point_refinement) && s.point_refinement >= 0.0, "point_refinement", s.point_refinement,
          "finite and >= 0 m");
  require(std::isfinite(s.point_memory) && s.point_memory > 0.0, "point_memory", s.point_memory, "finite and > 0 s");
  require(std::isfinite(s.settle_time) && s.settle_time >= 0.0, "settle_time", s.settle_time, "finite and >= 0 s");
  for (int i = 0; i < 3; ++i)
    require(std::isfinite(s.walk_steps(i)) && s.walk_steps(i) > 0.0, "walk_steps", s.walk_steps(i), "finite and > 0 m");
  require(std::isfinite(s.reseed_fraction) && s.reseed_fraction >= 0.0 && s.reseed_fraction < 1.0, "reseed_fraction",
          s.reseed_fraction, "in [0, 1)");

  const int n = model.nv();
  if (s.link_penalty.size() != 0 && s.link_penalty.size() != n)
    throw std::invalid_argument("ContactParticleFilterSettings.link_penalty has " + std::to_string(s.link_penalty.size()) +
                                " entries, expected none or " + std::to_string(n) + " (one per moving link)");
  for (Eigen::Index k = 0; k < s.link_penalty.size(); ++k)
    require(std::isfinite(s.link_penalty(k)) && s.link_penalty(k) >= 0.0, "link_penalty", s.link_penalty(k), "finite and >= 0");
  surfaces_.emplace_back(std::vector<CollisionShape>{}, 1, 0);
  bool any = false;
  for (int k = 1; k <= n; ++k) {
    surfaces_.emplace_back(model.link(k).collision_shapes, s.surface_samples_per_link, s.seed + static_cast<std::uint64_t>(k));
    any = any || !surfaces_.back().empty();
  }
  if (!any) throw std::invalid_argument("ContactParticleFilter: model '" + model.name() + "' has no collision shapes on any moving link");

  edges_ = s.friction_coefficient > 0.0 ? 4 : 1;
  const int columns = edges_ * s.max_contacts;
  tracks_.resize(static_cast<size_t>(s.max_contacts));
  cumulative_weight_.assign(static_cast<size_t>(s.particles_per_contact), 0.0);
  for (Track& t : tracks_) {
    t.particles.resize(static_cast<size_t>(s.particles_per_contact));
    t.resampled.resize(static_cast<size_t>(s.particles_per_contact));
  }
  others_.resize(static_cast<size_t>(s.max_contacts));
  exploration_.resize(static_cast<size_t>(s.exploration_particles_per_link * n));
  exploration_surface_.resize(exploration_.size());
  torque_ = Eigen::VectorXd::Zero(n);
  sigma_ = Eigen::VectorXd::Constant(n, s.residual_noise);
  inverse_sigma_ = sigma_.cwiseInverse();
  columns_ = Eigen::MatrixXd::Zero(n, columns);
  base_columns_ = Eigen::Matrix<double, 6, Eigen::Dynamic>::Zero(6, columns);
  joint_column_ = Eigen::VectorXd::Zero(n);
  joint_rows_ = Eigen::Matrix<double, Eigen::Dynamic, 5>::Zero(n, 5);
  gram_ = Eigen::MatrixXd::Zero(columns, columns);
  correlation_ = Eigen::VectorXd::Zero(columns);
  residual_ = Eigen::VectorXd::Zero(n);
  edge_directions_.assign(static_cast<size_t>(columns), Eigen::Vector3d::Zero());
  fitted_forces_.assign(static_cast<size_t>(s.max_contacts), Eigen::Vector3d::Zero());
  nnls_ = NonnegativeLeastSquares(columns);
  output_.assign(static_cast<size_t>(s.max_contacts), ContactFeedback{});
  reset();
}

void ContactParticleFilter::reset() {
  for (Track& t : tracks_) t.active = false;
  output_count_ = 0;
  free_cost_ = residual_cost_ = 0.0;
  random_.seed(settings_.seed);
  normal_.reset();
}

ContactParticleFilter::Candidate ContactParticleFilter::candidateOf(int link, const SurfacePoint& s) const {
  const Transform& placement = data_.link_placement[static_cast<size_t>(link)];
  return {link, placement.act(s.point), -(placement.rotation * s.outward_normal)};
}

double ContactParticleFilter::fit(const Candidate* candidates, int count, int first_joint) {
  const int n = data_.n, m = count * edges_;
  const double mu = settings_.friction_coefficient, scale = 1.0 / std::sqrt(1.0 + mu * mu);
  for (int i = 0; i < count; ++i) {
    const Candidate& c = candidates[i];
    Eigen::Vector3d t1, t2;
    tangentsOf(c.inward, t1, t2);
    for (int e = 0; e < edges_; ++e) {
      Eigen::Vector3d d = c.inward;
      if (edges_ == 4) d = scale * (c.inward + mu * (e < 2 ? (e == 0 ? t1 : Eigen::Vector3d(-t1)) : (e == 2 ? t2 : Eigen::Vector3d(-t2))));
      const int column = i * edges_ + e;
      edge_directions_[static_cast<size_t>(column)] = d;
      const Eigen::Vector3d moment = c.point.cross(d);
      // Jᵀd: joint k (≤ the link) feels the point force through S_k = (p × ω; ω).
      for (int k = 1; k <= n; ++k) {
        const Vector6d& S = data_.motion_subspace[static_cast<size_t>(k)];
        joint_column_(k - 1) = k <= c.link ? S.head<3>().dot(d) + S.tail<3>().dot(moment) : 0.0;
        columns_(k - 1, column) = k >= first_joint ? joint_column_(k - 1) * inverse_sigma_(k - 1) : 0.0;
      }
      if (coupling_ != nullptr) {
        base_columns_.col(column).head<3>() = d;
        base_columns_.col(column).tail<3>() = moment;
        base_columns_.col(column).noalias() -= *coupling_ * joint_column_;
        base_columns_.col(column).array() *= inverse_wrench_sigma_.array();
      }
    }
  }
  // The base feels every contact: a fit on the outer joints alone leaves its rows out.
  const bool base = coupling_ != nullptr && first_joint == 1;
  const double prior = 1.0 / (settings_.force_prior * settings_.force_prior);
  for (int a = 0; a < m; ++a) {
    correlation_(a) = columns_.col(a).dot(torque_);
    for (int b = a; b < m; ++b) gram_(a, b) = gram_(b, a) = columns_.col(a).dot(columns_.col(b));
    gram_(a, a) += prior;
  }
  if (base)
    for (int a = 0; a < m; ++a) {
      correlation_(a) += base_columns_.col(a).dot(wrench_);
      for (int b = a; b < m; ++b) gram_(b, a) = gram_(a, b) += base_columns_.col(a).dot(base_columns_.col(b));
    }
  const Eigen::VectorXd& x = nnls_.solve(gram_, correlation_, m);
  residual_ = torque_;
  residual_.head(first_joint - 1).setZero();
  double force_cost = 0.0;
  for (int a = 0; a < m; ++a) {
    residual_ -= x(a) * columns_.col(a);
    force_cost += prior * x(a) * x(a);
  }
  base_residual_.setZero();
  if (base) {
    base_residual_ = wrench_;
    for (int a = 0; a < m; ++a) base_residual_ -= x(a) * base_columns_.col(a);
  }
  for (int i = 0; i < count; ++i) {
    Eigen::Vector3d& f = fitted_forces_[static_cast<size_t>(i)];
    f.setZero();
    for (int e = 0; e < edges_; ++e) f += x(i * edges_ + e) * edge_directions_[static_cast<size_t>(i * edges_ + e)];
  }
  return residual_.squaredNorm() + (base ? base_residual_.squaredNorm() : 0.0) + force_cost;
}

void ContactParticleFilter::refinePoints(int count) {
  // For contact i with the others' forces held: unknowns x = (δ, Δf), δ the point's move along the
  // tangents t1, t2 at its particle, Δf along n, t1, t2 (a force inside a cone). Joint k ≤ link
  // feels fᵀ(v_k + ω_k × r) / σ_k (S_k = (v_k; ω_k)), so ∂/∂δ = (f × ω_k)ᵀ[t1 t2] / σ_k and
  // ∂/∂f = (v_k + ω_k × r)ᵀ / σ_k. One Gauss–Newton step on ‖residual‖² + ‖f + Δf‖²/σ_f² + ‖δ‖²/σ_r²
  // moves the point; the forces are then fit again (inside their cones) and the step is kept only
  // if the cost did not rise.
  const double point_prior = 1.0 / (settings_.point_refinement * settings_.point_refinement);
  const double force_prior = 1.0 / (settings_.force_prior * settings_.force_prior);
  for (int i = 0; i < count; ++i) {
    Candidate& c = others_[static_cast<size_t>(i)];
    const Eigen::Vector3d f = fitted_forces_[static_cast<size_t>(i)];
    Eigen::Vector3d t1, t2;
    tangentsOf(c.inward, t1, t2);
    Eigen::Matrix<double, 5, 5> normal = Eigen::Matrix<double, 5, 5>::Zero();
    Eigen::Matrix<double, 5, 1> gradient = Eigen::Matrix<double, 5, 1>::Zero();
    for (int k = 1; k <= c.link; ++k) {
      const Vector6d& S = data_.motion_subspace[static_cast<size_t>(k)];
      const Eigen::Vector3d omega = S.tail<3>(), lever = f.cross(omega), arm = S.head<3>() + omega.cross(c.point);
      joint_rows_.row(k - 1) << lever.dot(t1), lever.dot(t2), arm.dot(c.inward), arm.dot(t1), arm.dot(t2);
      const Eigen::Matrix<double, 5, 1> row = joint_rows_.row(k - 1).transpose() * inverse_sigma_(k - 1);
      normal.noalias() += row * row.transpose();
      gradient.noalias() += row * residual_(k - 1);
    }
    if (coupling_ != nullptr) {
      // The base reads f and r × f, less P Jᵀf: ∂/∂δ = (0; t × f) − P ∂τ/∂δ, ∂/∂Δf = (d; r × d) − P ∂τ/∂Δf.
      joint_rows_.bottomRows(data_.n - c.link).setZero();  // the rows up to the link are the joints' above
      Eigen::Matrix<double, 6, 5> rows;
      rows.col(0) << Eigen::Vector3d::Zero(), t1.cross(f);
      rows.col(1) << Eigen::Vector3d::Zero(), t2.cross(f);
      rows.col(2) << c.inward, c.point.cross(c.inward);
      rows.col(3) << t1, c.point.cross(t1);
      rows.col(4) << t2, c.point.cross(t2);
      rows.noalias() -= *coupling_ * joint_rows_;
      for (int a = 0; a < 6; ++a) {
        const Eigen::Matrix<double, 5, 1> row = rows.row(a).transpose() * inverse_wrench_sigma_(a);
        normal.noalias() += row * row.transpose();
        gradient.noalias() += row * base_residual_(a);
      }
    }
    normal.diagonal().head<2>().array() += point_prior;
    normal.diagonal().tail<3>().array() += force_prior;
    gradient.tail<3>() -= force_prior * Eigen::Vector3d(f.dot(c.inward), f.dot(t1), f.dot(t2));
    const Eigen::Matrix<double, 5, 1> step = normal.ldlt().solve(gradient);
    if (!step.allFinite()) continue;
    const Eigen::Vector3d before = c.point;
    const double cost = residual_cost_;
    c.point += step(0) * t1 + step(1) * t2;
    residual_cost_ = fit(others_.data(), count);
    if (residual_cost_ > cost) {
      c.point = before;
      residual_cost_ = fit(others_.data(), count);
    }
  }
}

void ContactParticleFilter::smoothPoints(int count, double forgetting) {
  int i = 0;  // others_ holds the active tracks' candidates in track order (gatherOthers)
  for (Track& t : tracks_) {
    if (!t.active) continue;
    Candidate& c = others_[static_cast<size_t>(i++)];
    const Transform& placement = data_.link_placement[static_cast<size_t>(c.link)];
    const Eigen::Vector3d local = placement.inverse().act(c.point);
    if (t.reported_valid && (local - t.reported).norm() < settings_.walk_steps(2))
      t.reported = forgetting * t.reported + (1.0 - forgetting) * local;
    else
      t.reported = local;
    t.reported_valid = true;
    c.point = placement.act(t.reported);
  }
  residual_cost_ = fit(others_.data(), count);
}

int ContactParticleFilter::drawExploration() {
  int drawn = 0;
  for (int link = 1; link <= data_.n; ++link) {
    const LinkSurface& surface = surfaces_[static_cast<size_t>(link)];
    if (surface.empty()) continue;
    std::uniform_int_distribution<size_t> pick(0, surface.samples().size() - 1);
    for (int e = 0; e < settings_.exploration_particles_per_link; ++e) {
      const SurfacePoint& sample = surface.samples()[pick(random_)];
      exploration_surface_[static_cast<size_t>(drawn)] = sample;
      exploration_[static_cast<size_t>(drawn)] = candidateOf(link, sample);
      ++drawn;
    }
  }
  return drawn;
}

double ContactParticleFilter::linkPenalty(int link) const {
  return settings_.link_penalty.size() != 0 ? settings_.link_penalty(link - 1) : 0.0;
}

bool ContactParticleFilter::linkTracked(int link, int except) const {
  for (size_t i = 0; i < tracks_.size(); ++i)
    if (static_cast<int>(i) != except && tracks_[i].active && tracks_[i].link == link) return true;
  return false;
}

int ContactParticleFilter::activeCount() const {
  int count = 0;
  for (const Track& t : tracks_) count += t.active ? 1 : 0;
  return count;
}

int ContactParticleFilter::gatherOthers(int except) {
  int count = 0;
  for (size_t i = 0; i < tracks_.size(); ++i)
    if (static_cast<int>(i) != except && tracks_[i].active) others_[static_cast<size_t>(count++)] = bestOf(tracks_[i]);
  return count;
}

void ContactParticleFilter::startTrack(int index, int link, const SurfacePoint& seed) {
  Track& t = tracks_[static_cast<size_t>(index)];
  const LinkSurface& surface = surfaces_[static_cast<size_t>(link)];
  const auto& samples = surface.samples();
  std::uniform_int_distribution<size_t> pick(0, samples.size() - 1);
  t.active = true;
  t.link = link;
  t.best = 0;
  t.age = 0.0;
  t.reported_valid = false;
  const size_t count = t.particles.size();
  for (size_t j = 0; j < count; ++j) {
    Particle& p = t.particles[j];
    p.accumulated = 0.0;
    if (j == 0) {
      p.surface = seed;
    } else if (j % 2 == 1) {  // half about the seed, half anywhere on the link
      const double step = settings_.walk_steps(2);
      p.surface = surface.project(seed.point + step * Eigen::Vector3d(normal_(random_), normal_(random_), normal_(random_)));
    } else {
      p.surface = samples[pick(random_)];
    }
  }
}

void ContactParticleFilter::updateTrack(int index, double forgetting) {
  Track& t = tracks_[static_cast<size_t>(index)];
  const LinkSurface& surface = surfaces_[static_cast<size_t>(t.link)];
  const int others = gatherOthers(index);
  double lowest = std::numeric_limits<double>::infinity();
  for (size_t j = 0; j < t.particles.size(); ++j) {
    Particle& p = t.particles[j];
    if (j > 0) {  // the best of the last run stays where it is; the others walk
      const double step = settings_.walk_steps(static_cast<int>(j % 3));
      p.surface = surface.project(p.surface.point + step * Eigen::Vector3d(normal_(random_), normal_(random_), normal_(random_)));
    }
    others_[static_cast<size_t>(others)] = candidateOf(t.link, p.surface);
    p.accumulated = forgetting * p.accumulated + fit(others_.data(), others + 1);
    if (p.accumulated < lowest) {
      lowest = p.accumulated;
      t.best = static_cast<int>(j);
    }
  }
}

void ContactParticleFilter::resample(Track& t) {
  // Systematic resampling on exp(−½ accumulated), the best first and unmoved; a fraction reseeded
  // anywhere on the link keeps the filter from settling for a local fit.
  const size_t count = t.particles.size();
  const double lowest = t.particles[static_cast<size_t>(t.best)].accumulated;
  double total = 0.0;
  for (size_t j = 0; j < count; ++j) {
    total += std::exp(-0.5 * (t.particles[j].accumulated - lowest));
    cumulative_weight_[j] = total;
  }
  const size_t reseeded = static_cast<size_t>(settings_.reseed_fraction * static_cast<double>(count));
  const size_t drawn = std::max<size_t>(count - reseeded, 1);
  t.resampled[0] = t.particles[static_cast<size_t>(t.best)];
  if (drawn > 1) {
    const double stride = total / static_cast<double>(drawn - 1);
    double target = std::uniform_real_distribution<double>(0.0, stride)(random_);
    size_t source = 0;
    for (size_t j = 1; j < drawn; ++j, target += stride) {
      while (source + 1 < count && cumulative_weight_[source] < target) ++source;
      t.resampled[j] = t.particles[source];
    }
  }
  const auto& samples = surfaces_[static_cast<size_t>(t.link)].samples();
  std::uniform_int_distribution<size_t> pick(0, samples.size() - 1);
  for (size_t j = drawn; j < count; ++j) t.resampled[j] = {samples[pick(random_)], lowest};
  t.particles.swap(t.resampled);
  t.best = 0;
}

void ContactParticleFilter::update(const Eigen::Ref<const Eigen::VectorXd>& q,
                                   const Eigen::Ref<const Eigen::VectorXd>& external_torque, double elapsed) noexcept {
  update(q, external_torque, elapsed, sigma_);
}

void ContactParticleFilter::update(const Eigen::Ref<const Eigen::VectorXd>& q,
                                   const Eigen::Ref<const Eigen::VectorXd>& external_torque, double elapsed,
                                   const Eigen::Ref<const Eigen::VectorXd>& residual_sigma) noexcept {
  run(q, external_torque, elapsed, residual_sigma, nullptr);
}

void ContactParticleFilter::update(const Eigen::Ref<const Eigen::VectorXd>& q,
                                   const Eigen::Ref<const Eigen::VectorXd>& external_torque, double elapsed,
                                   const Eigen::Ref<const Eigen::VectorXd>& residual_sigma,
                                   const BaseWrenchRows& base) noexcept {
  run(q, external_torque, elapsed, residual_sigma, &base);
}

void ContactParticleFilter::run(const Eigen::Ref<const Eigen::VectorXd>& q,
                                const Eigen::Ref<const Eigen::VectorXd>& external_torque, double elapsed,
                                const Eigen::Ref<const Eigen::VectorXd>& residual_sigma,
                                const BaseWrenchRows* base) noexcept {
  if (!q.allFinite() || !external_torque.allFinite() || !std::isfinite(elapsed) || !residual_sigma.allFinite() ||
      !(residual_sigma.array() > 0.0).all())
    return;
  if (base != nullptr && (base->joint_coupling.cols() != external_torque.size() || !base->wrench.allFinite() ||
                         !base->joint_coupling.allFinite() || !base->sigma.allFinite() || !(base->sigma.array() > 0.0).all()))
    return;
  forwardKinematics(model_, data_, q);
  inverse_sigma_ = residual_sigma.cwiseInverse();
  torque_ = external_torque.cwiseProduct(inverse_sigma_);
  free_cost_ = torque_.squaredNorm();
  coupling_ = base != nullptr ? &base->joint_coupling : nullptr;
  if (base != nullptr) {
    inverse_wrench_sigma_ = base->sigma.cwiseInverse();
    wrench_.noalias() = base->wrench - base->joint_coupling * external_torque;
    wrench_.array() *= inverse_wrench_sigma_.array();
    free_cost_ += wrench_.squaredNorm();
  }
  const double forgetting = std::exp(-std::max(elapsed, 0.0) / settings_.memory);

  for (size_t i = 0; i < tracks_.size(); ++i)
    if (tracks_[i].active) {
      updateTrack(static_cast<int>(i), forgetting);
      tracks_[i].age += std::max(elapsed, 0.0);
    }
  int count = gatherOthers(-1);
  double cost = count > 0 ? fit(others_.data(), count) : free_cost_;

  // Drop the contact that explains least, while one explains less than removal_gain. A set's cost
  // counts its links' penalties (what the task knows of where contacts are, as for a new one): of
  // two contacts on one line of action (the tool's axial push and the wrist it passes through) the
  // one the task does not expect goes.
  while (count > 0) {
    int weakest = -1;
    double weakest_cost = 0.0, weakest_prior = 0.0;
    for (size_t i = 0; i < tracks_.size(); ++i) {
      if (!tracks_[i].active) continue;
      const int rest = gatherOthers(static_cast<int>(i));
      const double without = rest > 0 ? fit(others_.data(), rest) : free_cost_;
      const double penalty = linkPenalty(tracks_[i].link), prior = without - penalty;
      if (without - cost - penalty < settings_.removal_gain && (weakest < 0 || prior < weakest_prior)) {
        weakest = static_cast<int>(i);
        weakest_cost = without;
        weakest_prior = prior;
      }
    }
    if (weakest < 0) break;
    tracks_[static_cast<size_t>(weakest)].active = false;
    count = gatherOthers(-1);
    cost = weakest_cost;
  }

  // With the base rows, one contact in place of all the tracked ones, where it explains at least
  // as well (penalties counted): contacts that each explain part of one push (a push first seen on
  // a link beside its own, the rest of it made up by a contact elsewhere), which dropping one at a
  // time never undoes. Within removal_gain would be the removal's rule, but it merges two true
  // contacts that one explains nearly as well, and the detection then splits them again. Without
  // the base rows two true contacts are often no better than one (a push on link 3 loads joints 1
  // and 2 only, which one on link 7 takes up): merging there dropped true contacts.
  bool settled_all = true;
  for (const Track& t : tracks_) settled_all = settled_all && (!t.active || t.age >= settings_.settle_time);
  if (coupling_ != nullptr && count >= 2 && settled_all) {
    const int drawn = drawExploration();
    double tracked_penalty = 0.0;
    for (const Track& t : tracks_) tracked_penalty += t.active ? linkPenalty(t.link) : 0.0;
    double best = cost;
    int chosen = -1;
    for (int e = 0; e < drawn; ++e) {
      const double trial = fit(&exploration_[static_cast<size_t>(e)], 1) + linkPenalty(exploration_[static_cast<size_t>(e)].link) -
                           tracked_penalty;
      if (trial < best) {
        best = trial;
        chosen = e;
      }
    }
    if (chosen >= 0) {
      for (Track& t : tracks_) t.active = false;
      startTrack(0, exploration_[static_cast<size_t>(chosen)].link, exploration_surface_[static_cast<size_t>(chosen)]);
      count = gatherOthers(-1);
      cost = fit(others_.data(), count);
    }
  }

  // Look for a contact the tracked ones do not explain: one more, or one in place of a tracked one.
  if (cost > settings_.detection_threshold) {
    // A contact on link k moves joints 1..k only, so a link before the last joint whose torque
    // stands out of the noise (3σ) cannot make that torque. The next link can, by a force through
    // its own joint's axis (a roll joint's link pushed normal to its side); a link further out only
    // by a force through two or more axes, which is rare: it pays distal_link_penalty per link.
    // The new contact must make the torque the other contacts of its hypothesis leave (below).
    const int n = data_.n;
    const int drawn = drawExploration();
    // Hypotheses: the tracked contacts with one more (when there is room and every tracked contact
    // has settled: a contact still converging would otherwise call up a second to make up its
    // error), or with tracked contact `replaced` swapped for another.
    double best_cost = cost - settings_.new_contact_gain;
    int best_particle = -1, best_slot = -1, moved_track = -1, moved_to = -1;
    bool settled = true;
    for (const Track& t : tracks_) settled = settled && (!t.active || t.age >= settings_.settle_time);
    const bool may_add = count < settings_.max_contacts && settled;
    for (int replaced = may_add ? -1 : 0; replaced < static_cast<int>(tracks_.size()); ++replaced) {
      if (replaced >= 0 && !tracks_[static_cast<size_t>(replaced)].active) continue;
      const int rest = gatherOthers(replaced);
      if (rest > 0) fit(others_.data(), rest);
      const Eigen::VectorXd& left = rest > 0 ? residual_ : torque_;
      int last = 1;
      for (int k = 1; k <= n; ++k)
        if (std::abs(left(k - 1)) > 3.0) last = k;
      int other = -1;  // the one other contact of the hypothesis, if there is exactly one
      for (size_t o = 0; o < tracks_.size(); ++o)
        if (static_cast<int>(o) != replaced && tracks_[o].active) other = static_cast<int>(o);
      for (int link = 1; link <= n; ++link) {
        // Alone, a contact before the last loaded joint cannot make its torque.
        if (linkTracked(link, replaced) || (rest == 0 && link < last) || surfaces_[static_cast<size_t>(link)].empty()) continue;
        // Beside a contact on a link further out, that contact alone makes the torques of the joints
        // past `link`: its point is chosen again among its particles by those joints only (it was
        // fit without the new contact and made up for it).
        int moved = -1;
        gatherOthers(replaced);
        if (rest == 1 && tracks_[static_cast<size_t>(other)].link > link) {
          const Track& t = tracks_[static_cast<size_t>(other)];
          double lowest = std::numeric_limits<double>::infinity();
          for (size_t j = 0; j < t.particles.size(); ++j) {
            others_[0] = candidateOf(t.link, t.particles[j].surface);
            const double partial = fit(others_.data(), 1, link + 1);
            if (partial < lowest) {
              lowest = partial;
              moved = static_cast<int>(j);
            }
          }
          others_[0] = candidateOf(t.link, t.particles[static_cast<size_t>(moved)].surface);
        }
        // The replaced contact's penalty is the hypothesis's no more.
        const double penalty = settings_.distal_link_penalty * std::max(0, link - last - 1) + linkPenalty(link) -
                               (replaced >= 0 ? linkPenalty(tracks_[static_cast<size_t>(replaced)].link) : 0.0);
        for (int e = 0; e < drawn; ++e) {
          const Candidate& c = exploration_[static_cast<size_t>(e)];
          if (c.link != link) continue;
          others_[static_cast<size_t>(rest)] = c;
          const double trial = fit(others_.data(), rest + 1) + penalty;
          if (trial < best_cost) {
            best_cost = trial;
            best_particle = e;
            best_slot = replaced;
            moved_track = moved >= 0 ? other : -1;
            moved_to = moved;
          }
        }
      }
    }
    if (best_particle >= 0) {
      int slot = best_slot;
      if (slot < 0)
        for (size_t i = 0; i < tracks_.size() && slot < 0; ++i)
          if (!tracks_[i].active) slot = static_cast<int>(i);
      if (moved_track >= 0) {  // the other contact's new best; its particles start their memory afresh
        Track& t = tracks_[static_cast<size_t>(moved_track)];
        t.best = moved_to;
        for (Particle& p : t.particles) p.accumulated = 0.0;
      }
      startTrack(slot, exploration_[static_cast<size_t>(best_particle)].link,
                 exploration_surface_[static_cast<size_t>(best_particle)]);
      count = activeCount();
    }
  }

  // The estimate: each contact's best point and the forces of their joint fit.
  residual_cost_ = cost;
  output_count_ = 0;
  if (count > 0) {
    count = gatherOthers(-1);
    residual_cost_ = fit(others_.data(), count);
    // A frictionless force turns with the normal as its point moves on a curved surface, which a
    // move in the tangent plane under a fixed direction does not model: there the best particle,
    // whose normal is the surface's, is the better point.
    if (settings_.point_refinement > 0.0 && edges_ > 1) {
      refinePoints(count);
      smoothPoints(count, std::exp(-std::max(elapsed, 0.0) / settings_.point_memory));
    }
    for (int i = 0; i < count; ++i) {
      ContactFeedback& f = output_[static_cast<size_t>(output_count_++)];
      f.link = others_[static_cast<size_t>(i)].link;
      f.point = others_[static_cast<size_t>(i)].point;
      f.force = fitted_forces_[static_cast<size_t>(i)];
    }
  }
  for (Track& t : tracks_)
    if (t.active) resample(t);
  coupling_ = nullptr;  // the caller's rows live only as long as this run
}

}  // namespace cfmpc
