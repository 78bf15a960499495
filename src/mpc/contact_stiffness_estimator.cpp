// See cfmpc/mpc/contact_stiffness_estimator.hpp.

#include "cfmpc/mpc/contact_stiffness_estimator.hpp"

#include <algorithm>

namespace cfmpc {

void ContactStiffnessEstimator::restart(const Eigen::Vector3d& point_in_link, const Eigen::Vector3d& normal) {
  anchor_ = point_in_link;
  normal_ = normal;
  count_ = 0;
  mean_depth_ = mean_force_ = 0.0;
  depth_force_ = force_force_ = 0.0;
}

void ContactStiffnessEstimator::add(const Eigen::Vector3d& anchor_world, const Eigen::Vector3d& force) {
  const double d = normal_.dot(anchor_world), f = normal_.dot(force);
  // Welford's update of the means and the co-moment sums.
  ++count_;
  const double dd = d - mean_depth_, df = f - mean_force_;
  mean_depth_ += dd / static_cast<double>(count_);
  mean_force_ += df / static_cast<double>(count_);
  depth_force_ += dd * (f - mean_force_);
  force_force_ += df * (f - mean_force_);
}

double ContactStiffnessEstimator::compliance(double prior_stiffness, double prior_force) const {
  const double e2 = prior_force * prior_force;
  return (e2 / prior_stiffness - depth_force_) / (e2 + force_force_);
}

double ContactStiffnessEstimator::stiffness(double prior_stiffness, double prior_force, double lowest,
                                            double highest) const {
  const double c = compliance(prior_stiffness, prior_force);
  if (!(c > 0.0)) return lowest;
  return c * highest <= 1.0 ? highest : std::clamp(1.0 / c, lowest, highest);
}

}  // namespace cfmpc
