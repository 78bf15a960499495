#pragma once
// The surface of one link, as the contact localizer needs it: where a contact can be, and which
// way is in. The surface is that of the union of the link's collision shapes (link frame): a
// point of one shape inside another shape of the same link is not on it.
//
// Samples are spread over the surface by area (a deterministic seed), so that a uniform draw from
// them is a uniform draw over the surface; projection puts any point of the link frame on the
// surface, which is how a particle that moved stays on the link.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "cfmpc/model/collision_shape.hpp"

namespace cfmpc {

class LinkSurface {
 public:
  // `shapes`: the link's collision shapes, link frame (may be empty: the link has no surface and
  // no contact can be placed on it). `samples`: how many surface samples to draw (≥ 1 when there
  // are shapes); `seed` makes them repeatable. Throws std::invalid_argument on a shape of no area.
  LinkSurface(std::vector<CollisionShape> shapes, int samples, std::uint64_t seed);

  bool empty() const { return shapes_.empty(); }
  const std::vector<CollisionShape>& shapes() const { return shapes_; }
  const std::vector<SurfacePoint>& samples() const { return samples_; }
  double area() const { return area_; }  // [m²], the shapes' areas summed (overlaps counted twice)

  // The surface point nearest to `point` (link frame) among the shapes' surface points that are not
  // inside another shape of the link; if every candidate is inside another shape, the nearest
  // candidate. No allocation. Requires !empty().
  SurfacePoint project(const Eigen::Vector3d& point) const;

 private:
  std::vector<CollisionShape> shapes_;
  std::vector<SurfacePoint> samples_;
  double area_ = 0.0;
};

}  // namespace cfmpc
