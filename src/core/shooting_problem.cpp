// See cfmpc/core/shooting_problem.hpp.

#include "cfmpc/core/shooting_problem.hpp"

#include <stdexcept>
#include <string>
#include <utility>

namespace cfmpc {

ShootingProblem::ShootingProblem(const Eigen::VectorXd& initial_state,
                                 std::vector<std::shared_ptr<const ActionModel>> running_models,
                                 std::shared_ptr<const ActionModel> terminal_model)
    : nx_(static_cast<int>(initial_state.size())),
      initial_state_(initial_state),
      running_models_(std::move(running_models)),
      terminal_model_(std::move(terminal_model)) {
  if (!terminal_model_) throw std::invalid_argument("ShootingProblem: the terminal model is null");
  if (terminal_model_->nx() != nx_)
    throw std::invalid_argument("ShootingProblem: terminal model has nx = " + std::to_string(terminal_model_->nx()) +
                                ", expected " + std::to_string(nx_) + " (the initial state's size)");
  running_data_.reserve(running_models_.size());
  for (size_t t = 0; t < running_models_.size(); ++t) {
    if (!running_models_[t])
      throw std::invalid_argument("ShootingProblem: running model " + std::to_string(t) + " is null");
    if (running_models_[t]->nx() != nx_)
      throw std::invalid_argument("ShootingProblem: running model " + std::to_string(t) + " has nx = " +
                                  std::to_string(running_models_[t]->nx()) + ", expected " + std::to_string(nx_) +
                                  " (the initial state's size)");
    running_data_.push_back(running_models_[t]->createData());
  }
  terminal_data_ = terminal_model_->createData();
}

void ShootingProblem::setInitialState(const Eigen::Ref<const Eigen::VectorXd>& initial_state) {
  if (initial_state.size() != nx_)
    throw std::invalid_argument("ShootingProblem::setInitialState: expected size " + std::to_string(nx_) + ", got " +
                                std::to_string(initial_state.size()));
  initial_state_ = initial_state;
}

void ShootingProblem::swapData(int t, std::unique_ptr<ActionData>& data) {
  if (t == horizon())
    terminal_data_.swap(data);
  else
    running_data_[static_cast<size_t>(t)].swap(data);
}

double ShootingProblem::calc(const std::vector<Eigen::VectorXd>& xs, const std::vector<Eigen::VectorXd>& us) {
  double cost = 0.0;
  for (size_t t = 0; t < running_models_.size(); ++t) {
    running_models_[t]->calc(*running_data_[t], xs[t], us[t]);
    cost += running_data_[t]->cost;
  }
  terminal_model_->calc(*terminal_data_, xs.back());
  return cost + terminal_data_->cost;
}

void ShootingProblem::calcDiff(const std::vector<Eigen::VectorXd>& xs, const std::vector<Eigen::VectorXd>& us) {
  for (size_t t = 0; t < running_models_.size(); ++t) running_models_[t]->calcDiff(*running_data_[t], xs[t], us[t]);
  terminal_model_->calcDiff(*terminal_data_, xs.back());
}

double ShootingProblem::rollout(const std::vector<Eigen::VectorXd>& us, std::vector<Eigen::VectorXd>& xs) {
  double cost = 0.0;
  xs[0] = initial_state_;
  for (size_t t = 0; t < running_models_.size(); ++t) {
    running_models_[t]->calc(*running_data_[t], xs[t], us[t]);
    cost += running_data_[t]->cost;
    xs[t + 1] = running_data_[t]->xnext;
  }
  terminal_model_->calc(*terminal_data_, xs.back());
  return cost + terminal_data_->cost;
}

std::vector<Eigen::VectorXd> ShootingProblem::initialStates() const {
  return std::vector<Eigen::VectorXd>(running_models_.size() + 1, initial_state_);
}

std::vector<Eigen::VectorXd> ShootingProblem::zeroControls() const {
  std::vector<Eigen::VectorXd> us;
  us.reserve(running_models_.size());
  for (const auto& model : running_models_) us.push_back(Eigen::VectorXd::Zero(model->nu()));
  return us;
}

}  // namespace cfmpc
