// See cfmpc/mpc/reference_trajectory.hpp.

#include "cfmpc/mpc/reference_trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace cfmpc {

PiecewiseTrajectory::PiecewiseTrajectory(std::vector<Segment> segments) : segments_(std::move(segments)) {
  if (segments_.empty()) throw std::invalid_argument("trajectory: no segment");
  for (size_t i = 0; i < segments_.size(); ++i) {
    const Segment& s = segments_[i];
    const std::string where = "trajectory segment " + std::to_string(i);
    if (!(s.end >= s.start) || !std::isfinite(s.start) || !std::isfinite(s.end))
      throw std::invalid_argument(where + ": needs finite start ≤ end, got [" + std::to_string(s.start) + ", " +
                                  std::to_string(s.end) + "]");
    if (i > 0 && s.start < segments_[i - 1].end - 1e-12)
      throw std::invalid_argument(where + ": starts at " + std::to_string(s.start) + " before the previous one ends at " +
                                  std::to_string(segments_[i - 1].end));
    if (!s.from.allFinite() || !s.to.allFinite() || !s.center.allFinite() || !s.contact_force.allFinite() ||
        !std::isfinite(s.radius) || !std::isfinite(s.laps) || !std::isfinite(s.phase))
      throw std::invalid_argument(where + ": non-finite value");
    if (!isRotation(s.orientation))
      throw std::invalid_argument(where + ": orientation is not a rotation matrix");
  }
}

Reference PiecewiseTrajectory::at(double t) const {
  const Segment* s = &segments_.front();
  for (const Segment& candidate : segments_)
    if (t >= candidate.start) s = &candidate;
  Reference r;
  r.orientation = s->orientation;
  r.contact_force = s->contact_force;
  const double duration = s->end - s->start;
  const double tau = duration > 0.0 ? std::clamp((t - s->start) / duration, 0.0, 1.0) : 1.0;
  switch (s->kind) {
    case Kind::Hold: r.position = s->from; break;
    case Kind::Line: r.position = s->from + tau * (s->to - s->from); break;
    case Kind::Circle: {
      const double phi = s->phase + 2.0 * M_PI * s->laps * tau;
      r.position = s->center + s->radius * (std::cos(phi) * s->axis_u + std::sin(phi) * s->axis_w);
      break;
    }
  }
  return r;
}

}  // namespace cfmpc
