#pragma once
// How a solve ended, and where its time went. Plain values: returned beside the solution by the
// real-time path, which neither throws nor allocates.

namespace cfmpc {

enum class SolverStatus {
  Converged,            // feasible (measured gap ≤ tolerance) and stopping criterion ≤ tolerance
  MaxIterations,        // iteration limit reached; the iterate is the last accepted one
  TimeBudget,           // the next iteration would not have fit in the wall-time budget
  LineSearchFailed,     // no step length was accepted with the regularization at its maximum
  RegularizationLimit,  // the backward pass kept failing (Quu not positive definite) up to the maximum
  NonFinite,            // the guess (or its derivatives) evaluates to NaN/∞: nothing to descend from
  InvalidInitialGuess,  // the guess has the wrong number of nodes or wrong vector sizes
};

const char* toString(SolverStatus status);

// Wall time per phase of one solve, in seconds.
struct SolverTimings {
  double calc_diff = 0.0;      // nominal calc (start of the solve) and calcDiff of every node
  double backward_pass = 0.0;  // Riccati sweep with the box-QPs, including retries
  double forward_pass = 0.0;   // trial rollouts of the line search (node calc included)
  double total = 0.0;
};

}  // namespace cfmpc
