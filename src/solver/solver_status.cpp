// See cfmpc/solver/solver_status.hpp.

#include "cfmpc/solver/solver_status.hpp"

namespace cfmpc {

const char* toString(SolverStatus status) {
  switch (status) {
    case SolverStatus::Converged: return "converged";
    case SolverStatus::MaxIterations: return "max iterations";
    case SolverStatus::TimeBudget: return "time budget";
    case SolverStatus::LineSearchFailed: return "line search failed";
    case SolverStatus::RegularizationLimit: return "regularization limit";
    case SolverStatus::NonFinite: return "non-finite";
    case SolverStatus::InvalidInitialGuess: return "invalid initial guess";
  }
  return "unknown";
}

}  // namespace cfmpc
