// URDF loading: the LWR's numbers arrive intact, fixed links merge, and every defect the loader must
// catch gets an exception naming the file and the problem.

#include <gtest/gtest.h>

#include <fstream>

#include "cfmpc/dynamics/kinematics.hpp"
#include "cfmpc/dynamics/rnea.hpp"
#include "cfmpc/model/urdf.hpp"

namespace cfmpc {
namespace {

const std::string kLwr = CFMPC_MODEL_DIR "/lwr4plus.urdf";

TEST(UrdfLwr, ChainLimitsAndFrames) {
  const Model model = loadUrdf(kLwr);
  ASSERT_EQ(model.nq(), 7);
  EXPECT_EQ(model.link(0).name, "world");
  EXPECT_EQ(model.link(3).name, "lwr_link_3");
  EXPECT_EQ(model.frame(model.frameIndex("lwr_flange")).link, 7);
  EXPECT_EQ(model.frame(model.frameIndex("lwr_base_link")).link, 0);
  const Eigen::VectorXd effort = (Eigen::VectorXd(7) << 176, 176, 100, 100, 100, 38, 38).finished();
  EXPECT_TRUE(model.effortLimit().isApprox(effort));
  EXPECT_NEAR(model.positionUpper()(0), 170.0 * M_PI / 180.0, 1e-8);
  EXPECT_NEAR(model.positionLower()(1), -120.0 * M_PI / 180.0, 1e-8);
  EXPECT_NEAR(model.velocityLimit()(4), 204.0 * M_PI / 180.0, 1e-6);
  for (int k = 1; k <= 7; ++k) EXPECT_FALSE(model.link(k).collision_shapes.empty()) << "link " << k;
  double mass = 0.0;
  for (int k = 1; k <= 7; ++k) mass += model.link(k).inertia.mass;
  EXPECT_NEAR(mass, 17.29, 0.005);  // lwr4plus.md §3
}

// lwr4plus.md §1: flange at (0, 0, 1.1785) for q = 0 and at (−0.868, 0, 0.3105) for q2 = +90°.
TEST(UrdfLwr, FlangePositionsFromTheReference) {
  const Model model = loadUrdf(kLwr);
  Data data(model);
  const int flange = model.frameIndex("lwr_flange");
  Eigen::VectorXd q = Eigen::VectorXd::Zero(7);
  forwardKinematics(model, data, q);
  EXPECT_TRUE(framePlacement(model, data, flange).translation.isApprox(Eigen::Vector3d(0, 0, 1.1785), 1e-12));
  q(1) = M_PI / 2;
  forwardKinematics(model, data, q);
  EXPECT_LT((framePlacement(model, data, flange).translation - Eigen::Vector3d(-0.868, 0, 0.3105)).norm(), 1e-12);
}

// lwr4plus.md §5: g2 = −47.3 N m and g4 = 13.4 N m with the arm horizontal (q2 = 90°).
TEST(UrdfLwr, GravityTorquesFromTheReference) {
  const Model model = loadUrdf(kLwr);
  Data data(model);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(7);
  q(1) = M_PI / 2;
  const Eigen::VectorXd g = gravityTorque(model, data, q);
  EXPECT_NEAR(g(1), -47.3, 0.05);
  EXPECT_NEAR(g(3), 13.4, 0.05);
}

// A root higher up the arm makes the links above it the fixed base.
TEST(UrdfLwr, RootAndTipChooseTheChain) {
  const Model model = loadUrdf(kLwr, UrdfOptions{"lwr_link_2", "lwr_flange"});
  EXPECT_EQ(model.nq(), 5);
  EXPECT_EQ(model.link(0).name, "lwr_link_2");
  EXPECT_EQ(model.link(1).name, "lwr_link_3");
}

// A fixed link carrying mass is merged into its parent by the parallel-axis theorem: the merged
// model's dynamics equal those of the same body described as one link.
TEST(UrdfMerging, FixedChildInertiaIsAddedToItsParent) {
  const std::string split = R"(<robot name="split">
    <link name="base"/>
    <joint name="j1" type="revolute"><parent link="base"/><child link="arm"/><axis xyz="0 1 0"/>
      <limit lower="-1" upper="1" effort="10" velocity="1"/></joint>
    <link name="arm"><inertial><origin xyz="0 0 0.5"/><mass value="1"/>
      <inertia ixx="0.1" iyy="0.1" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
    <joint name="weld" type="fixed"><parent link="arm"/><child link="tool"/><origin xyz="0 0 1" rpy="0 0.3 0"/></joint>
    <link name="tool"><inertial><origin xyz="0 0 0.1"/><mass value="2"/>
      <inertia ixx="0.02" iyy="0.02" izz="0.02" ixy="0" ixz="0" iyz="0"/></inertial></link>
  </robot>)";
  const Model model = loadUrdfFromString(split);
  ASSERT_EQ(model.nq(), 1);
  const Inertia& I = model.link(1).inertia;
  EXPECT_DOUBLE_EQ(I.mass, 3.0);
  const Eigen::Vector3d tool_com = Eigen::Vector3d(0, 0, 1) + Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY()) * Eigen::Vector3d(0, 0, 0.1);
  EXPECT_TRUE(I.com.isApprox((1.0 * Eigen::Vector3d(0, 0, 0.5) + 2.0 * tool_com) / 3.0, 1e-14));
  // Iyy about the joint axis: both bodies' own Iyy plus m d² (Steiner).
  const double iyy_joint = I.rotational_inertia(1, 1) + I.mass * (I.com.x() * I.com.x() + I.com.z() * I.com.z());
  EXPECT_NEAR(iyy_joint, 0.1 + 1.0 * 0.25 + 0.02 + 2.0 * tool_com.squaredNorm(), 1e-14);
  EXPECT_EQ(model.frame(model.frameIndex("tool")).link, 1);
}

struct BadUrdf {
  std::string name;
  std::string body;      // placed inside <robot name="bad">…</robot>, or a whole text if it starts with '!'
  std::string expected;  // a part of the message
};

std::ostream& operator<<(std::ostream& os, const BadUrdf& c) { return os << c.name; }

const std::string kInertial =
    R"(<inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>)";
std::string revolute(const std::string& name, const std::string& parent, const std::string& child) {
  return "<joint name=\"" + name + "\" type=\"revolute\"><parent link=\"" + parent + "\"/><child link=\"" + child +
         "\"/><axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" effort=\"10\" velocity=\"1\"/></joint>";
}

class UrdfErrors : public ::testing::TestWithParam<BadUrdf> {};

TEST_P(UrdfErrors, ThrowWithFileAndProblem) {
  const BadUrdf& c = GetParam();
  const std::string xml = c.body[0] == '!' ? c.body.substr(1) : "<robot name=\"bad\">" + c.body + "</robot>";
  const std::string path = ::testing::TempDir() + "cfmpc_bad_" + c.name + ".urdf";
  std::ofstream(path) << xml;
  const UrdfOptions options = c.name == "unknown_root"           ? UrdfOptions{"nowhere", ""}
                              : c.name == "unknown_tip"          ? UrdfOptions{"", "nowhere"}
                              : c.name == "tip_not_below_root"   ? UrdfOptions{"a", "base"}
                                                                 : UrdfOptions{};
  try {
    loadUrdf(path, options);
    FAIL() << "no exception for " << c.name;
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    RecordProperty("message", what);  // docs/notes/bad-input.md quotes it from --gtest_output=xml
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find(c.expected), std::string::npos) << "expected '" << c.expected << "' in: " << what;
  }
}

const std::string kTwoLinks = "<link name=\"base\"/>" + revolute("j1", "base", "a") + "<link name=\"a\">" + kInertial + "</link>";
// A joint j1 from base to a with the given <limit> (and <axis>) attributes.
std::string limitedJoint(const std::string& limit, const std::string& axis = "0 0 1") {
  return "<link name=\"base\"/><joint name=\"j1\" type=\"revolute\"><parent link=\"base\"/><child link=\"a\"/><axis xyz=\"" +
         axis + "\"/><limit " + limit + "/></joint><link name=\"a\">" + kInertial + "</link>";
}

INSTANTIATE_TEST_SUITE_P(
    Cases, UrdfErrors,
    ::testing::Values(
        BadUrdf{"malformed_xml", "!<robot name=\"x\"><link name=\"a\"></robot", "malformed"},
        BadUrdf{"not_urdf", "!<html/>", "malformed"},
        BadUrdf{"unknown_root", kTwoLinks, "unknown root link 'nowhere'"},
        BadUrdf{"unknown_tip", kTwoLinks, "unknown tip link 'nowhere'"},
        BadUrdf{"branch", kTwoLinks + revolute("j2", "a", "b") + revolute("j3", "a", "c") + "<link name=\"b\">" +
                              kInertial + "</link><link name=\"c\">" + kInertial + "</link>",
                "branch at link 'a'"},
        BadUrdf{"no_inertial", "<link name=\"base\"/>" + revolute("j1", "base", "a") + "<link name=\"a\"/>",
                "moving link 'a' has no <inertial>"},
        BadUrdf{"negative_mass",
                "<link name=\"base\"/>" + revolute("j1", "base", "a") +
                    R"(<link name="a"><inertial><mass value="-1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>)",
                "negative"},
        BadUrdf{"not_positive_definite",
                "<link name=\"base\"/>" + revolute("j1", "base", "a") +
                    R"(<link name="a"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="-0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>)",
                "not positive definite"},
        BadUrdf{"triangle_inequality",
                "<link name=\"base\"/>" + revolute("j1", "base", "a") +
                    R"(<link name="a"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.05" ixy="0" ixz="0" iyz="0"/></inertial></link>)",
                "triangle inequality"},
        BadUrdf{"floating_joint",
                R"(<link name="base"/><joint name="free" type="floating"><parent link="base"/><child link="a"/></joint><link name="a">)" +
                    kInertial + "</link>",
                "unsupported type 'floating'"},
        BadUrdf{"planar_joint",
                R"(<link name="base"/><joint name="slide" type="planar"><parent link="base"/><child link="a"/><axis xyz="0 0 1"/></joint><link name="a">)" +
                    kInertial + "</link>",
                "unsupported type 'planar'"},
        BadUrdf{"no_moving_joint", R"(<link name="base"/><joint name="w" type="fixed"><parent link="base"/><child link="a"/></joint><link name="a"/>)",
                "no moving joint"},
        BadUrdf{"empty_file", "!", "malformed"},
        BadUrdf{"no_robot_element", "!<?xml version=\"1.0\"?><model name=\"x\"><link name=\"a\"/></model>", "malformed"},
        BadUrdf{"tip_not_below_root", kTwoLinks, "tip link 'base' is not below root link 'a'"},
        BadUrdf{"zero_mass",
                "<link name=\"base\"/>" + revolute("j1", "base", "a") +
                    R"(<link name="a"><inertial><mass value="0"/><inertia ixx="0" iyy="0" izz="0" ixy="0" ixz="0" iyz="0"/></inertial></link>)",
                "moving link 'a' has zero mass"},
        BadUrdf{"inertia_without_mass",
                "<link name=\"base\"/>" + revolute("j1", "base", "a") +
                    R"(<link name="a"><inertial><mass value="0"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>)",
                "rotational inertia without mass"},
        BadUrdf{"negative_effort", limitedJoint(R"(lower="-1" upper="1" effort="-10" velocity="1")"),
                "joint 'j1' <limit>: effort -10.000000, expected a number >= 0 (0: no limit)"},
        BadUrdf{"negative_velocity", limitedJoint(R"(lower="-1" upper="1" effort="10" velocity="-1")"),
                "joint 'j1' <limit>: velocity -1.000000, expected a number >= 0 (0: no limit)"},
        BadUrdf{"lower_above_upper", limitedJoint(R"(lower="1" upper="-1" effort="10" velocity="1")"),
                "joint 'j1' <limit>: lower 1.000000 > upper -1.000000"},
        BadUrdf{"zero_axis", limitedJoint(R"(lower="-1" upper="1" effort="10" velocity="1")", "0 0 0"),
                "joint 'j1' has a zero or non-finite axis"},
        BadUrdf{"mimic_joint",
                kTwoLinks +
                    R"(<joint name="j2" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/><mimic joint="j1"/>)"
                    R"(<limit lower="-1" upper="1" effort="10" velocity="1"/></joint><link name="b">)" + kInertial + "</link>",
                "joint 'j2' mimics another joint"},
        // It once came without the file (ModelBuilder's message).
        BadUrdf{"collision_box_of_zero_size",
                "<link name=\"base\"/>" + revolute("j1", "base", "a") + "<link name=\"a\">" + kInertial +
                    R"(<collision><geometry><box size="0 0.2 0.3"/></geometry></collision></link>)",
                "link 'a' <collision>: "},
        BadUrdf{"link_with_two_parents",
                kTwoLinks + "<link name=\"b\">" + kInertial + "</link>" + revolute("j2", "a", "b") + revolute("j3", "base", "b"),
                "link 'b' is the child of two joints ('j2' and 'j3')"},
        BadUrdf{"kinematic_loop",
                kTwoLinks + "<link name=\"b\">" + kInertial + "</link><link name=\"c\">" + kInertial + "</link>" +
                    revolute("j2", "b", "c") + revolute("j3", "c", "b"),
                "link 'b' is not connected to the root link 'base' (it lies on a kinematic loop)"}),
    [](const ::testing::TestParamInfo<BadUrdf>& info) { return info.param.name; });

TEST(UrdfErrorsMore, MissingFileIsNamed) {
  try {
    loadUrdf("/nonexistent/robot.urdf");
    FAIL();
  } catch (const std::invalid_argument& e) {
    RecordProperty("message", e.what());
    EXPECT_NE(std::string(e.what()).find("/nonexistent/robot.urdf: file not found"), std::string::npos) << e.what();
  }
}

TEST(UrdfErrorsMore, NotARegularFileIsNamed) {
  const std::string directory = ::testing::TempDir();
  try {
    loadUrdf(directory);
    FAIL();
  } catch (const std::invalid_argument& e) {
    RecordProperty("message", e.what());
    EXPECT_NE(std::string(e.what()).find(directory + ": not a regular file"), std::string::npos) << e.what();
  }
}

TEST(UrdfErrorsMore, BranchPastTheTipIsRefused) {
  EXPECT_THROW(loadUrdf(kLwr, UrdfOptions{"", "lwr_link_5"}).nq(), std::invalid_argument);
}

// A model built in code equals the one read from URDF.
TEST(ModelBuilder, CodeBuiltPendulumMatchesUrdf) {
  const std::string xml = R"(<robot name="pendulum"><link name="base"/>
    <joint name="j1" type="revolute"><parent link="base"/><child link="a"/><origin xyz="0 0 1"/><axis xyz="0 1 0"/>
      <limit lower="-3" upper="3" effort="10" velocity="5"/></joint>
    <link name="a"><inertial><origin xyz="0 0 -0.5"/><mass value="2"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  </robot>)";
  const Model from_urdf = loadUrdfFromString(xml);
  Joint joint;
  joint.name = "j1";
  joint.placement.translation = Eigen::Vector3d(0, 0, 1);
  joint.axis = Eigen::Vector3d::UnitY();
  joint.position_lower = -3;
  joint.position_upper = 3;
  joint.effort_limit = 10;
  joint.velocity_limit = 5;
  const Model in_code = ModelBuilder("pendulum", "base")
                            .addLink("a", joint, Inertia{2.0, Eigen::Vector3d(0, 0, -0.5), 0.01 * Eigen::Matrix3d::Identity()})
                            .build();
  Data d1(from_urdf), d2(in_code);
  const Eigen::VectorXd q = Eigen::VectorXd::Constant(1, 0.4), v = Eigen::VectorXd::Constant(1, -0.3),
                        a = Eigen::VectorXd::Constant(1, 1.1);
  EXPECT_NEAR(rnea(from_urdf, d1, q, v, a)(0), rnea(in_code, d2, q, v, a)(0), 1e-14);
}

TEST(ModelBuilder, RejectsBadParts) {
  Joint joint;
  joint.name = "j";
  joint.axis = Eigen::Vector3d(0, 0, 2);
  const Inertia good{1.0, Eigen::Vector3d::Zero(), 0.01 * Eigen::Matrix3d::Identity()};
  EXPECT_THROW(ModelBuilder("m").addLink("a", joint, good), std::invalid_argument);
  joint.axis = Eigen::Vector3d::UnitZ();
  EXPECT_THROW(ModelBuilder("m").addLink("a", joint, Inertia{}), std::invalid_argument);
  joint.position_lower = 1.0;
  joint.position_upper = -1.0;
  EXPECT_THROW(ModelBuilder("m").addLink("a", joint, good), std::invalid_argument);
  EXPECT_THROW(ModelBuilder("m").build(), std::invalid_argument);
}

}  // namespace
}  // namespace cfmpc
