#pragma once
// The arms the controller's, plants' and estimator's tests run on, one row each: the KUKA LWR IV+
// (models/lwr4plus.md) and the KUKA LBR iiwa 14 R820 (models/iiwa14.md). A check that holds on any
// 7-DOF arm is a TEST_P over arms(), named by ArmName (…/Lwr4Plus, …/Iiwa14); one whose numbers are
// a single arm's (its datasheet, the paper's figures, a measured figure) stays a TEST on that arm and
// says why.
//
//   class PlantOnEachArm : public ::testing::TestWithParam<test::Arm> {};
//   TEST_P(PlantOnEachArm, ...) { const Model& model = *GetParam().model(); ... }
//   INSTANTIATE_TEST_SUITE_P(Arms, PlantOnEachArm, ::testing::ValuesIn(test::arms()), test::ArmName());

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <map>
#include <ostream>
#include <memory>
#include <string>
#include <vector>

#include "cfmpc/model/urdf.hpp"

namespace cfmpc::test {

struct Arm {
  std::string name;                // the test-name suffix: Lwr4Plus, Iiwa14
  std::string urdf;                // the model's file
  std::string end_effector_frame;  // its flange, the model's tip frame
  // The signs that carry an LWR posture over to this arm, q = s ∘ q_LWR: all +1 on the LWR; on the
  // iiwa −1 for joints 2, 4 and 6, whose axes turn the other way (models/iiwa14.md, §1).
  Eigen::VectorXd lwr_signs;       // 7
  // A posture with the elbow bent, away from the joint limits and from singularities: the benchmark
  // OCP's x₀ (docs/benchmark-ocp.md) on the LWR, carried over.
  Eigen::VectorXd posture;         // 7 [rad]
  std::vector<std::string> links;  // the names of links 1..7, those contact feedback names by index

  // The model, loaded once per file and shared by the tests.
  std::shared_ptr<const Model> model() const {
    static std::map<std::string, std::shared_ptr<const Model>> loaded;
    auto& model = loaded[urdf];
    if (!model) model = std::make_shared<const Model>(loadUrdf(urdf));
    return model;
  }
  // Another LWR posture `q` carried over to this arm: s ∘ q.
  Eigen::VectorXd carried(const Eigen::VectorXd& q) const { return lwr_signs.cwiseProduct(q); }
};

// The benchmark OCP's x₀ configuration on the LWR (tests/support/benchmark_ocp.hpp).
inline Eigen::VectorXd lwrPosture() { return (Eigen::VectorXd(7) << 0.1, 0.6, -0.1, -1.2, 0.1, 0.8, 0.0).finished(); }

inline const Arm& lwr4plus() {
  static const Arm arm{"Lwr4Plus", CFMPC_MODEL_DIR "/lwr4plus.urdf", "lwr_flange", Eigen::VectorXd::Ones(7), lwrPosture(),
                       {"lwr_link_1", "lwr_link_2", "lwr_link_3", "lwr_link_4", "lwr_link_5", "lwr_link_6", "lwr_link_7"}};
  return arm;
}

inline const Arm& iiwa14() {
  static const Eigen::VectorXd signs = (Eigen::VectorXd(7) << 1, -1, 1, -1, 1, -1, 1).finished();
  static const Arm arm{"Iiwa14", CFMPC_MODEL_DIR "/iiwa14.urdf", "iiwa_flange", signs, signs.cwiseProduct(lwrPosture()),
                       {"iiwa_link_1", "iiwa_link_2", "iiwa_link_3", "iiwa_link_4", "iiwa_link_5", "iiwa_link_6", "iiwa_link_7"}};
  return arm;
}

inline const std::vector<Arm>& arms() {
  static const std::vector<Arm> all{lwr4plus(), iiwa14()};
  return all;
}

// gtest prints a parameter with this: the arm's name, not its bytes.
inline void PrintTo(const Arm& arm, std::ostream* out) { *out << arm.name; }

struct ArmName {
  std::string operator()(const ::testing::TestParamInfo<Arm>& info) const { return info.param.name; }
};

}  // namespace cfmpc::test
