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
  // A posture with the elbow bent, away from the joint limits and from singularities: the benchmark
  // OCP's x₀ (docs/benchmark-ocp.md) on the LWR; the same pose on the iiwa, whose axes 2, 4 and 6 turn
  // the other way (models/iiwa14.md, §1), so q2, q4, q6 negated.
  Eigen::VectorXd posture;          // 7 [rad]
  std::vector<std::string> links;  // the names of links 1..7, those contact feedback names by index

  // The model, loaded once per file and shared by the tests.
  std::shared_ptr<const Model> model() const {
    static std::map<std::string, std::shared_ptr<const Model>> loaded;
    auto& model = loaded[urdf];
    if (!model) model = std::make_shared<const Model>(loadUrdf(urdf));
    return model;
  }
  // The posture with q2, q4, q6 negated on the iiwa: another LWR posture `q` carried over to this arm.
  Eigen::VectorXd carried(const Eigen::VectorXd& q) const {
    Eigen::VectorXd out = q;
    if (name == "Iiwa14") out(1) = -q(1), out(3) = -q(3), out(5) = -q(5);
    return out;
  }
};

inline const Arm& lwr4plus() {
  static const Arm arm{"Lwr4Plus", CFMPC_MODEL_DIR "/lwr4plus.urdf", "lwr_flange",
                       (Eigen::VectorXd(7) << 0.1, 0.6, -0.1, -1.2, 0.1, 0.8, 0.0).finished(),
                       {"lwr_link_1", "lwr_link_2", "lwr_link_3", "lwr_link_4", "lwr_link_5", "lwr_link_6", "lwr_link_7"}};
  return arm;
}

inline const Arm& iiwa14() {
  static const Arm arm{"Iiwa14", CFMPC_MODEL_DIR "/iiwa14.urdf", "iiwa_flange",
                       (Eigen::VectorXd(7) << 0.1, -0.6, -0.1, 1.2, 0.1, -0.8, 0.0).finished(),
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
