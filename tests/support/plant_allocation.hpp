#pragma once
// What the plants' allocation tests share: a world with an obstacle of every kind (a box as a table,
// a sphere, a floor plane), an arm that sags onto it under 0.8 g(q) from saggingStart(), and the
// count of heap allocations in step() alone (tests/support/count_allocations), through the Plant
// interface either plant implements.

#include <Eigen/Core>
#include <algorithm>
#include <cstddef>

#include "cfmpc/dynamics/rnea.hpp"
#include "cfmpc/model/data.hpp"
#include "cfmpc/sim/environment.hpp"
#include "cfmpc/sim/plant.hpp"
#include "support/count_allocations.hpp"

namespace cfmpc::test {

inline Environment obstaclesOfEveryKind(const ContactMaterial& material) {
  Environment environment;
  environment.add(Obstacle::box("table", Eigen::Vector3d(-0.6, 0.0, 0.25), Eigen::Matrix3d::Identity(),
                                Eigen::Vector3d(0.3, 0.4, 0.25), material));
  environment.add(Obstacle::sphere("ball", Eigen::Vector3d(-0.45, 0.25, 0.6), 0.1, material));
  environment.add(Obstacle::plane("floor", Eigen::Vector3d(0, 0, -0.5), Eigen::Vector3d::UnitZ(), material));
  return environment;
}

// The LWR leaning back over the table, against the ball.
inline Eigen::VectorXd saggingStart() {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(7);
  q(1) = 0.9;
  q(3) = -0.3;
  return q;
}

struct StepAllocations {
  long allocations = 0;      // in step() alone, over all steps
  size_t most_contacts = 0;  // the most true contacts of one step
  size_t feedback = 0;       // feedback entries seen, summed over the steps
  bool all_ok = true;        // every step's status was Ok
};

// Resets `plant` to saggingStart() at rest and steps it `steps` control periods under 0.8 g(q).
inline StepAllocations countStepAllocations(Plant& plant, int steps) {
  const Model& model = plant.model();
  Data data(model);
  plant.reset(saggingStart(), Eigen::VectorXd::Zero(model.nv()));
  Eigen::VectorXd command(model.nv());
  StepAllocations result;
  for (int i = 0; i < steps; ++i) {
    command = 0.8 * gravityTorque(model, data, plant.last().q);
    const PlantStep* s;
    {
      CountAllocations counter;
      s = &plant.step(command);
      result.allocations += counter.count();
    }
    result.all_ok = result.all_ok && s->status == PlantStatus::Ok;
    result.most_contacts = std::max(result.most_contacts, s->contacts.size());
    result.feedback += s->feedback.size();
  }
  return result;
}

}  // namespace cfmpc::test
