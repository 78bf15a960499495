// See cfmpc/sim/human_hand.hpp.

#include "cfmpc/sim/human_hand.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace cfmpc {

HumanHand::HumanHand(const Model& model, int link, double radius, const ContactMaterial& material,
                     std::vector<HandWaypoint> path, HandInterpolation interpolation)
    : link_(link), radius_(radius), material_(material), path_(std::move(path)), interpolation_(interpolation) {
  const std::string where = "human hand";
  const int links = model.numLinks() - 1;
  if (link < 1 || link > links)
    throw std::invalid_argument(where + ": link = " + std::to_string(link) + ", expected 1.." + std::to_string(links));
  if (!(std::isfinite(radius) && radius > 0.0))
    throw std::invalid_argument(where + ": radius = " + std::to_string(radius) + ", expected finite and > 0 m");
  material_.validate(where);
  if (path_.empty()) throw std::invalid_argument(where + ": path has no waypoint, expected at least one");
  for (size_t i = 0; i < path_.size(); ++i) {
    if (!std::isfinite(path_[i].time) || !path_[i].position.allFinite())
      throw std::invalid_argument(where + ": waypoint " + std::to_string(i) + " is not finite");
    if (i > 0 && !(path_[i].time > path_[i - 1].time))
      throw std::invalid_argument(where + ": waypoint " + std::to_string(i) + " time = " + std::to_string(path_[i].time) +
                                  ", expected > the previous waypoint's " + std::to_string(path_[i - 1].time) + " s");
  }
}

void HumanHand::setRelativeToLink(const Eigen::Vector3d& point_in_link, double anchor_time) {
  if (!point_in_link.allFinite()) throw std::invalid_argument("human hand: anchor point on the link is not finite");
  if (std::isinf(anchor_time)) throw std::invalid_argument("human hand: anchor time is infinite");
  relative_ = true;
  anchored_ = false;
  point_in_link_ = point_in_link;
  anchor_time_ = std::isnan(anchor_time) ? path_.front().time : anchor_time;
}

void HumanHand::anchor(const Transform& link_placement) {
  anchor_rotation_ = link_placement.rotation;
  anchor_point_ = link_placement.act(point_in_link_);
  anchored_ = true;
}

Eigen::Vector3d HumanHand::position(double time) const {
  double s, unused;
  const size_t i = segment(time, s, unused);
  const Eigen::Vector3d p = i + 1 >= path_.size() ? path_[i].position
                                                  : Eigen::Vector3d(path_[i].position + s * (path_[i + 1].position - path_[i].position));
  return relative_ ? Eigen::Vector3d(anchor_point_ + anchor_rotation_ * p) : p;
}

Eigen::Vector3d HumanHand::velocity(double time) const {
  double s, ds_dt;
  const size_t i = segment(time, s, ds_dt);
  if (i + 1 >= path_.size()) return Eigen::Vector3d::Zero();
  const Eigen::Vector3d v = ds_dt * (path_[i + 1].position - path_[i].position);
  return relative_ ? Eigen::Vector3d(anchor_rotation_ * v) : v;
}

size_t HumanHand::segment(double time, double& s, double& ds_dt) const {
  s = 0.0;
  ds_dt = 0.0;
  if (time <= path_.front().time) return 0;
  if (time >= path_.back().time) return path_.size() - 1;
  const auto after = std::upper_bound(path_.begin(), path_.end(), time,
                                      [](double t, const HandWaypoint& w) { return t < w.time; });
  const size_t i = static_cast<size_t>(after - path_.begin()) - 1;
  const double duration = path_[i + 1].time - path_[i].time;
  const double u = (time - path_[i].time) / duration;
  if (interpolation_ == HandInterpolation::Linear) {
    s = u;
    ds_dt = 1.0 / duration;
  } else {
    s = u * u * (3.0 - 2.0 * u);
    ds_dt = 6.0 * u * (1.0 - u) / duration;
  }
  return i;
}

}  // namespace cfmpc
