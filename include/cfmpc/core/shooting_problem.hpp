#pragma once
// The multiple-shooting optimal control problem of paper eq. (10): an initial state x̃, T running
// nodes (x_t, u_t) ↦ (F(x_t, u_t), L(x_t, u_t)) and a terminal node x_T ↦ L_f(x_T). The problem
// owns one ActionData per node, created once here; the models are shared and read-only.
//
// Trajectories are std::vector<Eigen::VectorXd>: xs has T+1 states of size nx, us has T controls of
// size nu(t). calc/calcDiff/rollout neither allocate nor throw when the sizes are right; sizes are
// the caller's contract (checked by Eigen's assertions in debug builds only).

#include <Eigen/Core>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "cfmpc/core/action_model.hpp"

namespace cfmpc {

class ShootingProblem {
 public:
  // Throws std::invalid_argument on a null model, a state size that differs between nodes or from
  // the initial state's, naming the node.
  ShootingProblem(const Eigen::VectorXd& initial_state,
                  std::vector<std::shared_ptr<const ActionModel>> running_models,
                  std::shared_ptr<const ActionModel> terminal_model);

  int horizon() const { return static_cast<int>(running_models_.size()); }  // T
  int nx() const { return nx_; }
  int nu(int t) const { return running_models_[static_cast<size_t>(t)]->nu(); }

  const Eigen::VectorXd& initialState() const { return initial_state_; }  // nx, x̃
  // The real-time update between MPC solves: a copy into preallocated storage. Throws
  // std::invalid_argument only on a size mismatch (a configuration error).
  void setInitialState(const Eigen::Ref<const Eigen::VectorXd>& initial_state);

  const ActionModel& runningModel(int t) const { return *running_models_[static_cast<size_t>(t)]; }
  const ActionModel& terminalModel() const { return *terminal_model_; }
  ActionData& runningData(int t) { return *running_data_[static_cast<size_t>(t)]; }
  const ActionData& runningData(int t) const { return *running_data_[static_cast<size_t>(t)]; }
  ActionData& terminalData() { return *terminal_data_; }
  const ActionData& terminalData() const { return *terminal_data_; }

  // Exchanges node t's data with one created by the same model's createData() (t = T is the
  // terminal node). The solver evaluates trial steps into its own data and swaps them in on
  // acceptance, so that an accepted step is never evaluated twice and a rejected one never touches
  // the problem's data. No allocation: only the owning pointers move.
  void swapData(int t, std::unique_ptr<ActionData>& data);

  // Σ_t L(x_t, u_t) + L_f(x_T), evaluating every node into the problem's data.
  double calc(const std::vector<Eigen::VectorXd>& xs, const std::vector<Eigen::VectorXd>& us);
  // Derivatives of every node; assumes calc() ran on the same (xs, us).
  void calcDiff(const std::vector<Eigen::VectorXd>& xs, const std::vector<Eigen::VectorXd>& us);
  // Single shooting from x̃: xs_0 = x̃, xs_{t+1} = F(xs_t, us_t). Writes xs (sized T+1 by the caller)
  // and the problem's data; returns the total cost.
  double rollout(const std::vector<Eigen::VectorXd>& us, std::vector<Eigen::VectorXd>& xs);

  // Trajectories of the right sizes, filled with x̃ and zero controls (a cold start).
  std::vector<Eigen::VectorXd> initialStates() const;
  std::vector<Eigen::VectorXd> zeroControls() const;

 private:
  int nx_;
  Eigen::VectorXd initial_state_;                                   // nx, x̃
  std::vector<std::shared_ptr<const ActionModel>> running_models_;  // T
  std::shared_ptr<const ActionModel> terminal_model_;
  std::vector<std::unique_ptr<ActionData>> running_data_;           // T
  std::unique_ptr<ActionData> terminal_data_;
};

}  // namespace cfmpc
