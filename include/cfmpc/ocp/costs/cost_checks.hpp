#pragma once
// Argument checks shared by the cost terms' constructors and setters, each throwing
// std::invalid_argument whose message starts with the cost's name and names the bad value.
// Configuration time only; nothing here runs in calc/calcDiff.

#include <Eigen/Core>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "cfmpc/model/model.hpp"

namespace cfmpc {

namespace detail {

// The end-effector frame of eq. (14) by name: `frame`, or the model's tip frame if it is empty
// (Model::tipFrameIndex: lwr_flange on the LWR, iiwa_flange on the iiwa).
std::string endEffectorFrame(const Model& model, const std::string& frame);

// x with all 17 significant digits, so that a message shows the value that failed.
std::string formatNumber(double x);

[[noreturn]] void throwCostArgument(const std::string& cost, const std::string& what);

void requireFinite(const std::string& cost, const char* what, double x);

template <class Derived>
inline void requireFinite(const std::string& cost, const char* what, const Eigen::MatrixBase<Derived>& m) {
  for (Eigen::Index j = 0; j < m.cols(); ++j)
    for (Eigen::Index i = 0; i < m.rows(); ++i)
      if (!std::isfinite(m(i, j)))
        throwCostArgument(cost, std::string(what) + " must be finite, got " + formatNumber(m(i, j)) + " at (" +
                                    std::to_string(i) + ", " + std::to_string(j) + ")");
}

void requireSize(const std::string& cost, const char* what, Eigen::Index actual, Eigen::Index expected);

// The model's index of a frame, with the cost named in the error (the model's message lists the
// frames it has).
int costFrameIndex(const std::string& cost, const Model& model, const std::string& frame);

}  // namespace detail

}  // namespace cfmpc
