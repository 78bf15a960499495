// See cfmpc/ocp/costs/cost_checks.hpp.

#include "cfmpc/ocp/costs/cost_checks.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace cfmpc {
namespace detail {

std::string formatNumber(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", x);
  return buffer;
}

void throwCostArgument(const std::string& cost, const std::string& what) {
  throw std::invalid_argument("cost '" + cost + "': " + what);
}

void requireFinite(const std::string& cost, const char* what, double x) {
  if (!std::isfinite(x)) throwCostArgument(cost, std::string(what) + " must be finite, got " + formatNumber(x));
}

void requireSize(const std::string& cost, const char* what, Eigen::Index actual, Eigen::Index expected) {
  if (actual != expected)
    throwCostArgument(cost, std::string(what) + ": expected size " + std::to_string(expected) + ", got " +
                                std::to_string(actual));
}

std::string endEffectorFrame(const Model& model, const std::string& frame) {
  return frame.empty() ? model.frame(model.tipFrameIndex()).name : frame;
}

int costFrameIndex(const std::string& cost, const Model& model, const std::string& frame) {
  try {
    return model.frameIndex(frame);
  } catch (const std::invalid_argument& e) {
    throwCostArgument(cost, e.what());
  }
}

}  // namespace detail
}  // namespace cfmpc
