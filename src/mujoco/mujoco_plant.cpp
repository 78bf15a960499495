// See cfmpc/mujoco/mujoco_plant.hpp.

#include "cfmpc/mujoco/mujoco_plant.hpp"

#include <mujoco/mujoco.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <unistd.h>

#include "cfmpc/dynamics/kinematics.hpp"
#include "cfmpc/model/data.hpp"
#include "cfmpc/model/effort_limits.hpp"
#include "cfmpc/sim/contact_feedback_channel.hpp"

namespace cfmpc {

MujocoContactParameters mujocoContactParameters(const ContactMaterial& material, double inverse_weight, double impedance) {
  MujocoContactParameters p;
  p.friction = material.friction_coefficient;
  if (material.engine_default) {
    p.solref = {0.02, 1.0};
    p.solimp = {0.9, 0.95, 0.001, 0.5, 2.0};
    return p;
  }
  const double scale = inverse_weight * (1.0 - impedance);
  p.solref = {-material.stiffness * scale, -material.damping * scale};
  p.solimp = {impedance, impedance, 0.001, 0.5, 2.0};
  return p;
}

namespace {

std::string readFile(const std::string& path) {
  std::ifstream file(path);
  if (!file) throw std::invalid_argument("MujocoPlant: cannot read '" + path + "'");
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};

// Compiles `xml` (MJCF or URDF) from memory under `name`; throws with MuJoCo's message.
mjModel* compile(const std::string& xml, const char* name, const std::string& what) {
  mjVFS vfs;
  mj_defaultVFS(&vfs);
  if (mj_makeEmptyFileVFS(&vfs, name, static_cast<int>(xml.size())) != 0)
    throw std::invalid_argument("MujocoPlant: cannot hold " + what + " in MuJoCo's virtual file system");
  std::copy(xml.begin(), xml.end(), static_cast<char*>(vfs.filedata[mj_findFileVFS(&vfs, name)]));
  char error[1000] = "";
  mjModel* model = mj_loadXML(name, &vfs, error, sizeof error);
  mj_deleteVFS(&vfs);
  if (!model) throw std::invalid_argument("MujocoPlant: MuJoCo cannot load " + what + ": " + error);
  return model;
}

std::string number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", value);
  return text;
}
std::string vector3(const Eigen::Vector3d& v) { return number(v.x()) + " " + number(v.y()) + " " + number(v.z()); }
std::string quaternion(const Eigen::Matrix3d& rotation) {
  const Eigen::Quaterniond q(rotation);
  return number(q.w()) + " " + number(q.x()) + " " + number(q.y()) + " " + number(q.z());
}

// The arm as MuJoCo reads the URDF. Compiler options keep MuJoCo from changing the dynamics (no
// inertia from geoms, no visual meshes) and keep every URDF link a body (no fusing), so that the
// flange is a body whose pose can be checked against cfmpc's frame.
mjModel* loadArm(const std::string& urdf_path) {
  std::string urdf = readFile(urdf_path);
  const size_t robot = urdf.find("<robot");
  if (robot == std::string::npos) throw std::invalid_argument("MujocoPlant: '" + urdf_path + "' has no <robot> element");
  urdf.insert(urdf.find('>', robot) + 1,
              R"(<mujoco><compiler inertiafromgeom="false" discardvisual="true" fusestatic="false"/></mujoco>)");
  return compile(urdf, "arm.urdf", "'" + urdf_path + "'");
}

// The arm written back as MJCF by MuJoCo itself (mj_saveLastXML, so `arm` must be the model loaded
// last): the text the world is added to.
std::string armAsMjcf(const mjModel* arm) {
  static std::atomic<int> counter{0};
  const std::filesystem::path saved = std::filesystem::temp_directory_path() /
                                      ("cfmpc-mujoco-" + std::to_string(::getpid()) + "-" + std::to_string(counter++) + ".xml");
  char error[1000] = "";
  const int saved_ok = mj_saveLastXML(saved.c_str(), arm, error, sizeof error);
  std::string mjcf = saved_ok ? readFile(saved.string()) : std::string();
  std::error_code ignored;
  std::filesystem::remove(saved, ignored);
  if (!saved_ok) throw std::invalid_argument(std::string("MujocoPlant: MuJoCo cannot write the arm back as MJCF: ") + error);
  return mjcf;
}

// MuJoCo writes MJCF numbers to 6 significant digits: the arm's geometry and inertias are copied
// into `plant` from the model compiled from the URDF, at full precision, body by body (by name).
void copyArm(const mjModel* arm, mjModel* plant) {
  const auto copy = [](const mjtNum* from, mjtNum* to, int from_index, int to_index, int size) {
    std::copy(from + size * from_index, from + size * (from_index + 1), to + size * to_index);
  };
  for (int b = 1; b < arm->nbody; ++b) {
    const int p = mj_name2id(plant, mjOBJ_BODY, mj_id2name(arm, mjOBJ_BODY, b));
    if (p < 0) throw std::invalid_argument(std::string("MujocoPlant: body '") + mj_id2name(arm, mjOBJ_BODY, b) + "' was lost");
    copy(arm->body_pos, plant->body_pos, b, p, 3);
    copy(arm->body_quat, plant->body_quat, b, p, 4);
    copy(arm->body_ipos, plant->body_ipos, b, p, 3);
    copy(arm->body_iquat, plant->body_iquat, b, p, 4);
    copy(arm->body_inertia, plant->body_inertia, b, p, 3);
    plant->body_mass[p] = arm->body_mass[b];
    if (arm->body_geomnum[b] != plant->body_geomnum[p])
      throw std::invalid_argument(std::string("MujocoPlant: body '") + mj_id2name(arm, mjOBJ_BODY, b) + "' lost geoms");
    for (int g = 0; g < arm->body_geomnum[b]; ++g) {
      const int from = arm->body_geomadr[b] + g, to = plant->body_geomadr[p] + g;
      copy(arm->geom_pos, plant->geom_pos, from, to, 3);
      copy(arm->geom_quat, plant->geom_quat, from, to, 4);
      copy(arm->geom_size, plant->geom_size, from, to, 3);
    }
  }
  for (int j = 0; j < arm->njnt; ++j) {
    const int p = mj_name2id(plant, mjOBJ_JOINT, mj_id2name(arm, mjOBJ_JOINT, j));
    if (p < 0) throw std::invalid_argument(std::string("MujocoPlant: joint '") + mj_id2name(arm, mjOBJ_JOINT, j) + "' was lost");
    copy(arm->jnt_pos, plant->jnt_pos, j, p, 3);
    copy(arm->jnt_axis, plant->jnt_axis, j, p, 3);
    copy(arm->jnt_range, plant->jnt_range, j, p, 2);
  }
}

const char* kObstaclePrefix = "cfmpc_obstacle_";
const char* kHandPrefix = "cfmpc_hand_";

std::string obstacleGeom(const Obstacle& obstacle, int index, int link) {
  std::string geom = "<geom name=\"" + std::string(kObstaclePrefix) + std::to_string(index) + "_link_" + std::to_string(link) +
                     "\" contype=\"0\" conaffinity=\"" + std::to_string(1 << link) + "\" priority=\"1\" group=\"" +
                     (link == 1 ? "0" : "4") + "\"";
  if (obstacle.kind == Obstacle::Kind::Plane) {
    const Eigen::Matrix3d rotation =
        Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), obstacle.half_space.normal).toRotationMatrix();
    // A plane collides over its whole extent; its size is what renderers draw, translucent.
    return geom + " type=\"plane\" size=\"0.5 0.5 0.1\" pos=\"" + vector3(obstacle.half_space.point) + "\" quat=\"" +
           quaternion(rotation) + "\" rgba=\"0.55 0.45 0.35 0.35\"/>";
  }
  const CollisionShape& s = obstacle.solid;
  geom += " rgba=\"0.55 0.45 0.35 1\" pos=\"" + vector3(s.placement.translation) + "\" quat=\"" +
          quaternion(s.placement.rotation) + "\"";
  switch (s.type) {
    case ShapeType::Box: return geom + " type=\"box\" size=\"" + vector3(0.5 * s.size) + "\"/>";
    case ShapeType::Sphere: return geom + " type=\"sphere\" size=\"" + number(s.radius) + "\"/>";
    case ShapeType::Cylinder:
      return geom + " type=\"cylinder\" size=\"" + number(s.radius) + " " + number(0.5 * s.length) + "\"/>";
  }
  return geom + "/>";
}

// The MJCF of the arm with the world added: obstacles (one copy per link), hands as mocap bodies
// parked out of reach until placed.
std::string worldAsMjcf(std::string mjcf, const Environment& environment, const std::vector<HumanHand>& hands, int n) {
  // A light and a floor for renderers; the floor touches nothing (contype and conaffinity 0).
  std::string world = "\n<light name=\"cfmpc_light\" pos=\"0 0 3\" dir=\"0 0 -1\" directional=\"true\"/>\n"
                      "<geom name=\"cfmpc_floor\" type=\"plane\" size=\"2 2 0.1\" contype=\"0\" conaffinity=\"0\" "
                      "rgba=\"0.75 0.75 0.72 1\"/>\n";
  for (int i = 0; i < environment.size(); ++i)
    for (int link = 1; link <= n; ++link) world += obstacleGeom(environment.obstacles()[static_cast<size_t>(i)], i, link) + "\n";
  for (size_t h = 0; h < hands.size(); ++h)
    world += "<body name=\"" + std::string(kHandPrefix) + std::to_string(h) + "\" mocap=\"true\" pos=\"0 0 100\"><geom name=\"" +
             kHandPrefix + std::to_string(h) + "\" type=\"sphere\" size=\"" + number(hands[h].radius()) +
             "\" contype=\"0\" conaffinity=\"" + std::to_string(1 << hands[h].link()) +
             "\" priority=\"1\" rgba=\"0.85 0.65 0.55 0.7\"/></body>\n";
  const size_t worldbody = mjcf.find("<worldbody>");
  if (worldbody == std::string::npos) throw std::invalid_argument("MujocoPlant: MuJoCo's MJCF of the arm has no <worldbody>");
  mjcf.insert(worldbody + std::string("<worldbody>").size(), world);
  return mjcf;
}

// Link `k`'s inertia in its body's frame, from MuJoCo's principal form.
void setBodyInertia(mjModel* m, int body, const Inertia& inertia) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(inertia.rotational_inertia);
  Eigen::Matrix3d axes = eigen.eigenvectors();
  if (axes.determinant() < 0.0) axes.col(2) = -axes.col(2);
  const Eigen::Quaterniond q(axes);
  m->body_mass[body] = inertia.mass;
  for (int i = 0; i < 3; ++i) {
    m->body_ipos[3 * body + i] = inertia.com(i);
    m->body_inertia[3 * body + i] = eigen.eigenvalues()(i);
  }
  m->body_iquat[4 * body + 0] = q.w();
  m->body_iquat[4 * body + 1] = q.x();
  m->body_iquat[4 * body + 2] = q.y();
  m->body_iquat[4 * body + 3] = q.z();
}

Inertia bodyInertia(const mjModel* m, int body) {
  const Eigen::Quaterniond q(m->body_iquat[4 * body], m->body_iquat[4 * body + 1], m->body_iquat[4 * body + 2],
                             m->body_iquat[4 * body + 3]);
  const Eigen::Matrix3d R = q.normalized().toRotationMatrix();
  const Eigen::Vector3d principal(m->body_inertia[3 * body], m->body_inertia[3 * body + 1], m->body_inertia[3 * body + 2]);
  return Inertia{m->body_mass[body], Eigen::Vector3d(m->body_ipos[3 * body], m->body_ipos[3 * body + 1], m->body_ipos[3 * body + 2]),
                 R * principal.asDiagonal() * R.transpose()};
}

std::mutex& loadMutex() {
  static std::mutex mutex;
  return mutex;
}

}  // namespace

struct MujocoPlant::State {
  State(const Model& m, Environment e, std::vector<HumanHand> h, const MujocoPlantSettings& s)
      : model(m), settings(s), environment(std::move(e)), hands(std::move(h)), kinematics(model),
        channel(model, s.plant.channelSettings()) {}

  Model model;
  MujocoPlantSettings settings;
  Environment environment;
  std::vector<HumanHand> hands;
  Data kinematics;  // cfmpc's forward kinematics, to place hands relative to a link
  ContactFeedbackChannel channel;
  std::unique_ptr<mjModel, ModelDeleter> m;
  std::unique_ptr<mjData, DataDeleter> d;

  std::vector<int> qpos_address, dof_address;  // per joint (nv)
  std::vector<int> body_of_link;               // n+1
  int root_body = 0;                           // the robot's body under the world: its subtree is the whole robot
  std::vector<int> link_of_body;               // nbody: the link a body is welded to, 0 for the base and world
  std::vector<int> source_of_geom;             // ngeom: obstacle index, −1 − h for hand h, kNoSource otherwise
  std::vector<int> hand_mocap;                 // per hand, its mocap index
  static constexpr int kNoSource = 1 << 30;

  PlantStep result;
  PlantReport report;
  std::vector<TrueContact> contacts;  // n slots, the first `active` in use
  std::vector<int> contact_of_link;   // n+1, the link's slot or −1, while the contacts are read
  std::vector<double> weight;         // n slots, Σ normal force (the weights of the mean point)
  std::vector<char> source_seen;      // (n+1) × sources, pressing sources per link
  int sources = 0;
  Eigen::VectorXd saved_qpos, saved_qvel;  // the period's start, restored if a step fails
  Eigen::VectorXd joint_q;                 // nq, scratch: MuJoCo's qpos in cfmpc's joint order
  Eigen::VectorXd step_qvel;               // MuJoCo's nv, the sub-step's start velocity (addBaseWrench)
  double saved_time = 0.0;

  void placeHands(double t);
  void applyModelErrors();
  void applyContactParameters();
  void readContacts();
  void publish();
  bool stateIsFinite() const;
  void addJointTorque(double weight);
  void addBaseWrench(double weight);
  // MuJoCo's qpos in cfmpc's joint order.
  void readJointPositions(Eigen::VectorXd& q) const {
    for (int i = 0; i < model.nq(); ++i) q(i) = d->qpos[qpos_address[static_cast<size_t>(i)]];
  }
  Eigen::Vector3d bodyOrigin(int body) const { return {d->xpos[3 * body], d->xpos[3 * body + 1], d->xpos[3 * body + 2]}; }
  // MuJoCo's count of the warnings after which its step is wrong: a bad state or acceleration (it
  // then resets its data), or a full contact or constraint list (contacts dropped).
  int badWarnings() const {
    return d->warning[mjWARN_BADQACC].number + d->warning[mjWARN_BADQVEL].number + d->warning[mjWARN_BADQPOS].number +
           d->warning[mjWARN_CONTACTFULL].number + d->warning[mjWARN_CNSTRFULL].number;
  }
};

// What a link-side joint torque sensor reads over the step just taken (mj_step leaves that step's
// forces and acceleration): the applied torque, the passive forces (damping), the joints' own
// constraint forces (friction loss, limits), less the rotor's share A q̈ of the armature, which sits
// on the motor side. Contacts are not in it. Added to report.joint_torque with `weight`.
void MujocoPlant::State::addJointTorque(double weight) {
  const int n = model.nv();
  for (int i = 0; i < n; ++i) {
    const int dof = dof_address[static_cast<size_t>(i)];
    report.joint_torque(i) += weight * (d->qfrc_applied[dof] + d->qfrc_passive[dof] - m->dof_armature[dof] * d->qacc[dof]);
  }
  const bool sparse = mj_isSparse(m.get()) != 0;
  for (int row = 0; row < d->nefc; ++row) {
    const int type = d->efc_type[row];
    if (type != mjCNSTR_FRICTION_DOF && type != mjCNSTR_LIMIT_JOINT) continue;
    const int entries = sparse ? d->efc_J_rownnz[row] : m->nv;
    for (int k = 0; k < entries; ++k) {
      const int address = sparse ? d->efc_J_rowadr[row] + k : row * m->nv + k;
      const int dof = sparse ? d->efc_J_colind[address] : k;
      const double coefficient = d->efc_J[address];
      if (coefficient == 0.0) continue;
      for (int i = 0; i < n; ++i)
        if (dof_address[static_cast<size_t>(i)] == dof) report.joint_torque(i) += weight * coefficient * d->efc_force[row];
    }
  }
}

// What a force/torque sensor between the mount and the base reads over the step just taken. mj_step
// leaves that step's kinematics, contacts, constraint forces and qacc, but qvel already advanced;
// mj_rnePostConstraint reads qvel (for the velocity-product accelerations), so it runs on the step's
// start velocity, and the new one is put back. The root body's cfrc_int is then the wrench the world
// exerts on the robot, as (torque; force) about that root's subtree centre of mass in world axes;
// the sensor reads its opposite, moved to the world origin (cfmpc's link 0 frame: MuJoCo places the
// URDF's root link there). Added to report.base_wrench with `weight`.
void MujocoPlant::State::addBaseWrench(double weight) {
  Eigen::Map<Eigen::VectorXd> qvel(d->qvel, m->nv);
  qvel.swap(step_qvel);
  mj_rnePostConstraint(m.get(), d.get());
  qvel.swap(step_qvel);
  const mjtNum* on_robot = d->cfrc_int + 6 * root_body;
  const Eigen::Vector3d torque(on_robot[0], on_robot[1], on_robot[2]), force(on_robot[3], on_robot[4], on_robot[5]);
  const Eigen::Vector3d center(d->subtree_com[3 * root_body], d->subtree_com[3 * root_body + 1],
                               d->subtree_com[3 * root_body + 2]);
  report.base_wrench.head<3>() -= weight * force;
  report.base_wrench.tail<3>() -= weight * (torque + center.cross(force));
}

void MujocoPlant::State::placeHands(double t) {
  for (size_t h = 0; h < hands.size(); ++h) {
    HumanHand& hand = hands[h];
    if (hand.needsAnchor(t)) {
      readJointPositions(joint_q);
      forwardKinematics(model, kinematics, joint_q);
      hand.anchor(kinematics.link_placement[static_cast<size_t>(hand.link())]);
    }
    double* position = d->mocap_pos + 3 * hand_mocap[h];
    if (hand.placed()) {
      const Eigen::Vector3d p = hand.position(t);
      for (int i = 0; i < 3; ++i) position[i] = p(i);
    } else {
      position[0] = 0.0, position[1] = 0.0, position[2] = 100.0;  // away: touches nothing
    }
  }
}

void MujocoPlant::State::applyModelErrors() {
  const ModelErrors& e = settings.plant.model_errors;
  for (int i = 0; i < model.nv(); ++i) {
    const int dof = dof_address[static_cast<size_t>(i)];
    m->dof_damping[dof] = e.joint_damping.size() ? e.joint_damping(i) : 0.0;
    m->dof_armature[dof] = e.armature.size() ? e.armature(i) : 0.0;
    m->dof_frictionloss[dof] = e.friction_loss.size() ? e.friction_loss(i) : 0.0;
  }
  // As withMassErrors does to cfmpc's links, on MuJoCo's bodies: the scale on every body welded to a
  // moving link, the payload into the body of its link.
  for (int b = 1; b < m->nbody; ++b) {
    const int link = link_of_body[static_cast<size_t>(b)];
    if (link >= 1 && m->body_mass[b] > 0.0 && e.massScaleOf(link) != 1.0)
      setBodyInertia(m.get(), b, e.scaled(bodyInertia(m.get(), b), link));
  }
  if (e.payload_mass > 0.0) {
    int link = 0;
    const Inertia payload = e.payload(model, link);
    const int body = body_of_link[static_cast<size_t>(link)];
    setBodyInertia(m.get(), body, bodyInertia(m.get(), body) + payload);
  }
  for (int b = 0; b < m->nbody; ++b) m->body_subtreemass[b] = m->body_mass[b];
  for (int b = m->nbody - 1; b > 0; --b) m->body_subtreemass[m->body_parentid[b]] += m->body_subtreemass[b];
  mj_setConst(m.get(), d.get());  // body_invweight0 and the other constants at qpos0, with the errors
}

void MujocoPlant::State::applyContactParameters() {
  for (int g = 0; g < m->ngeom; ++g) {
    const int source = source_of_geom[static_cast<size_t>(g)];
    if (source == kNoSource) continue;
    const ContactMaterial& material = source >= 0 ? environment.obstacles()[static_cast<size_t>(source)].material
                                                  : hands[static_cast<size_t>(-1 - source)].material();
    // The link this copy collides with: its one conaffinity bit.
    int link = 0;
    while ((m->geom_conaffinity[g] >> link) != 1) ++link;
    const double inverse_weight = m->body_invweight0[2 * body_of_link[static_cast<size_t>(link)]];
    const MujocoContactParameters p = mujocoContactParameters(material, inverse_weight, settings.impedance);
    for (int i = 0; i < 2; ++i) m->geom_solref[mjNREF * g + i] = p.solref[static_cast<size_t>(i)];
    for (int i = 0; i < 5; ++i) m->geom_solimp[mjNIMP * g + i] = p.solimp[static_cast<size_t>(i)];
    m->geom_friction[3 * g] = p.friction;
    m->geom_condim[g] = p.friction > 0.0 ? 3 : 1;
  }
}

void MujocoPlant::State::readContacts() {
  std::fill(contact_of_link.begin(), contact_of_link.end(), -1);
  std::fill(source_seen.begin(), source_seen.end(), 0);
  int active = 0;
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    const int body1 = m->geom_bodyid[c.geom1], body2 = m->geom_bodyid[c.geom2];
    const bool robot_first = link_of_body[static_cast<size_t>(body1)] >= 1;
    const int link = link_of_body[static_cast<size_t>(robot_first ? body1 : body2)];
    const int source = source_of_geom[static_cast<size_t>(robot_first ? c.geom2 : c.geom1)];
    if (link < 1 || source == kNoSource) continue;
    mjtNum local[6];
    mj_contactForce(m.get(), d.get(), i, local);
    if (!(local[0] > 0.0)) continue;  // not pressing
    // The contact frame's rows are the normal (from geom1 to geom2) and the tangents; the force
    // is geom1's on geom2.
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> frame(c.frame);
    const Eigen::Vector3d normal12 = frame.row(0).transpose();
    const Eigen::Vector3d force12 = frame.transpose() * Eigen::Vector3d(local[0], local[1], local[2]);
    const Eigen::Vector3d force = robot_first ? Eigen::Vector3d(-force12) : force12;
    const Eigen::Vector3d outward = robot_first ? Eigen::Vector3d(-normal12) : normal12;  // from the source to the link
    const Eigen::Vector3d middle(c.pos[0], c.pos[1], c.pos[2]);
    const Eigen::Vector3d point = middle + (0.5 * c.dist) * outward;  // dist < 0: the link's surface, inside the source
    const double depth = -c.dist;

    int& slot = contact_of_link[static_cast<size_t>(link)];
    if (slot < 0) {
      slot = active++;
      TrueContact& t = contacts[static_cast<size_t>(slot)];
      t = TrueContact{};
      t.link = link;
      t.point.setZero();
      t.depth = -std::numeric_limits<double>::infinity();
      weight[static_cast<size_t>(slot)] = 0.0;
    }
    TrueContact& t = contacts[static_cast<size_t>(slot)];
    t.force += force;
    t.point += local[0] * point;
    weight[static_cast<size_t>(slot)] += local[0];
    const size_t seen = static_cast<size_t>(link * sources + (source >= 0 ? source : environment.size() - 1 - source));
    if (!source_seen[seen]) {
      source_seen[seen] = 1;
      ++t.pressing_sources;
    }
    if (depth > t.depth) {
      t.depth = depth;
      t.normal = outward;
      t.source = source;
      // δ̇: how fast the link's point moves into the source, relative to it.
      const int body = body_of_link[static_cast<size_t>(link)];
      mjtNum velocity[6];
      mj_objectVelocity(m.get(), d.get(), mjOBJ_BODY, body, velocity, 0);
      const Eigen::Vector3d angular(velocity[0], velocity[1], velocity[2]), linear(velocity[3], velocity[4], velocity[5]);
      Eigen::Vector3d relative = linear + angular.cross(point - bodyOrigin(body));
      if (source < 0) relative -= hands[static_cast<size_t>(-1 - source)].velocity(d->time);
      t.depth_rate = -relative.dot(outward);
    }
  }
  for (int s = 0; s < active; ++s) {
    TrueContact& t = contacts[static_cast<size_t>(s)];
    t.point /= weight[static_cast<size_t>(s)];
    const int body = body_of_link[static_cast<size_t>(t.link)];
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> rotation(d->xmat + 9 * body);
    t.point_in_link = rotation.transpose() * (t.point - bodyOrigin(body));
  }
  // One contact per link, in link order, as the built-in plant lists them.
  std::sort(contacts.begin(), contacts.begin() + active,
            [](const TrueContact& a, const TrueContact& b) { return a.link < b.link; });
  result.contacts = Span<TrueContact>(contacts.data(), static_cast<size_t>(active));
}

bool MujocoPlant::State::stateIsFinite() const {
  for (int i = 0; i < m->nq; ++i)
    if (!std::isfinite(d->qpos[i])) return false;
  for (int i = 0; i < m->nv; ++i)
    if (!std::isfinite(d->qvel[i])) return false;
  return true;
}

// The state reached, through the feedback channel with the joint torque of the period, into result.
void MujocoPlant::State::publish() {
  result.time = d->time;
  readJointPositions(result.q);
  for (int i = 0; i < model.nv(); ++i) result.v(i) = d->qvel[dof_address[static_cast<size_t>(i)]];
  channel.update(d->time, result.contacts, JointSensing{result.q, result.v, report.joint_torque, &report.base_wrench});
  result.feedback = channel.feedback();
  result.report = &report;
}

MujocoPlant::MujocoPlant(const Model& model, const std::string& urdf_path, Environment environment,
                         std::vector<HumanHand> hands, const MujocoPlantSettings& settings)
    : state_(std::make_unique<State>(model, std::move(environment), std::move(hands), settings)) {
  State& s = *state_;
  const int n = model.nq();
  const MujocoPlantSettings& c = s.settings;
  c.plant.validate(model, "MujocoPlantSettings.plant");
  if (c.noslip_iterations < 0)
    throw std::invalid_argument("MujocoPlantSettings: noslip_iterations = " + std::to_string(c.noslip_iterations) +
                                ", expected >= 0");
  if (!(c.impedance >= MujocoPlantSettings::kMinimumImpedance && c.impedance <= MujocoPlantSettings::kMaximumImpedance))
    throw std::invalid_argument("MujocoPlantSettings: impedance = " + number(c.impedance) + ", expected in [" +
                                number(MujocoPlantSettings::kMinimumImpedance) + ", " +
                                number(MujocoPlantSettings::kMaximumImpedance) + "]");
  if (n > 30) throw std::invalid_argument("MujocoPlant: " + std::to_string(n) + " links, at most 30 (one contact bit each)");
  for (const Obstacle& o : s.environment.obstacles()) o.material.validate("obstacle '" + o.name + "'");
  for (size_t h = 0; h < s.hands.size(); ++h) {
    if (s.hands[h].link() > n)
      throw std::invalid_argument("human hand " + std::to_string(h) + ": link = " + std::to_string(s.hands[h].link()) +
                                  ", expected 1.." + std::to_string(n));
    s.hands[h].material().validate("human hand " + std::to_string(h));
  }

  {
    std::lock_guard<std::mutex> lock(loadMutex());
    const std::unique_ptr<mjModel, ModelDeleter> arm(loadArm(urdf_path));
    const std::string mjcf = worldAsMjcf(armAsMjcf(arm.get()), s.environment, s.hands, n);
    s.m.reset(compile(mjcf, "cfmpc_plant.xml", "the arm of '" + urdf_path + "' with the scenario's world"));
    copyArm(arm.get(), s.m.get());
  }
  mjModel* m = s.m.get();
  s.d.reset(mj_makeData(m));
  if (!s.d) throw std::invalid_argument("MujocoPlant: MuJoCo cannot allocate its data");

  // Joints and links by name.
  for (int k = 1; k <= n; ++k) {
    const std::string& name = model.joint(k).name;
    const int j = mj_name2id(m, mjOBJ_JOINT, name.c_str());
    if (j < 0 || m->jnt_type[j] != mjJNT_HINGE)
      throw std::invalid_argument("MujocoPlant: MuJoCo's model of '" + urdf_path + "' has no hinge joint '" + name + "'");
    s.qpos_address.push_back(m->jnt_qposadr[j]);
    s.dof_address.push_back(m->jnt_dofadr[j]);
  }
  if (m->nq != n || m->nv != n)
    throw std::invalid_argument("MujocoPlant: MuJoCo's model has nq = " + std::to_string(m->nq) + ", nv = " + std::to_string(m->nv) +
                                ", cfmpc's " + std::to_string(n) + " (a joint MuJoCo reads and cfmpc does not, or the reverse)");
  s.body_of_link.assign(static_cast<size_t>(n + 1), 0);
  for (int k = 1; k <= n; ++k) {
    const int b = mj_name2id(m, mjOBJ_BODY, model.link(k).name.c_str());
    if (b < 0) throw std::invalid_argument("MujocoPlant: MuJoCo's model has no body '" + model.link(k).name + "'");
    s.body_of_link[static_cast<size_t>(k)] = b;
  }
  s.root_body = m->body_rootid[s.body_of_link[1]];
  s.link_of_body.assign(static_cast<size_t>(m->nbody), 0);
  for (int b = 1; b < m->nbody; ++b)
    for (int a = b; a > 0; a = m->body_parentid[a]) {
      const auto found = std::find(s.body_of_link.begin() + 1, s.body_of_link.end(), a);
      if (found != s.body_of_link.end()) {
        s.link_of_body[static_cast<size_t>(b)] = static_cast<int>(found - s.body_of_link.begin());
        break;
      }
    }

  // Who collides with whom: robot geoms of link k carry bit k and collide with the world's copies for k.
  s.source_of_geom.assign(static_cast<size_t>(m->ngeom), State::kNoSource);
  for (int g = 0; g < m->ngeom; ++g) {
    const char* name = mj_id2name(m, mjOBJ_GEOM, g);
    const std::string geom = name ? name : "";
    if (geom.rfind(kObstaclePrefix, 0) == 0) {
      s.source_of_geom[static_cast<size_t>(g)] = std::stoi(geom.substr(std::string(kObstaclePrefix).size()));
    } else if (geom.rfind(kHandPrefix, 0) == 0) {
      s.source_of_geom[static_cast<size_t>(g)] = -1 - std::stoi(geom.substr(std::string(kHandPrefix).size()));
    } else {
      const int link = s.link_of_body[static_cast<size_t>(m->geom_bodyid[g])];
      m->geom_contype[g] = link >= 1 ? (1 << link) : 0;
      m->geom_conaffinity[g] = 0;
      m->geom_priority[g] = 0;
    }
  }
  for (size_t h = 0; h < s.hands.size(); ++h) {
    const int b = mj_name2id(m, mjOBJ_BODY, (kHandPrefix + std::to_string(h)).c_str());
    s.hand_mocap.push_back(m->body_mocapid[b]);
  }

  // The options: cfmpc's gravity and step; elliptic cones, so that a contact's normal row is the
  // one whose stiffness mujocoContactParameters sets (a pyramid spreads it over its edges).
  m->opt.timestep = c.plant.subStep();
  m->opt.cone = mjCONE_ELLIPTIC;
  m->opt.integrator = mjINT_EULER;
  m->opt.noslip_iterations = c.noslip_iterations;
  for (int i = 0; i < 3; ++i) m->opt.gravity[i] = model.gravity()(i);
  m->vis.global.offwidth = std::max(m->vis.global.offwidth, 1920);
  m->vis.global.offheight = std::max(m->vis.global.offheight, 1080);
  s.applyModelErrors();
  s.applyContactParameters();

  s.sources = s.environment.size() + static_cast<int>(s.hands.size());
  s.contacts.assign(static_cast<size_t>(n), TrueContact{});
  s.contact_of_link.assign(static_cast<size_t>(n + 1), -1);
  s.weight.assign(static_cast<size_t>(n), 0.0);
  s.source_seen.assign(static_cast<size_t>((n + 1) * std::max(1, s.sources)), 0);
  s.saved_qpos = Eigen::VectorXd::Zero(m->nq);
  s.saved_qvel = Eigen::VectorXd::Zero(m->nv);
  s.joint_q = Eigen::VectorXd::Zero(n);
  s.step_qvel = Eigen::VectorXd::Zero(m->nv);
  s.result.q = Eigen::VectorXd::Zero(n);
  s.result.v = Eigen::VectorXd::Zero(n);
  s.report.applied_torque = Eigen::VectorXd::Zero(n);
  s.report.joint_torque = Eigen::VectorXd::Zero(n);
  s.report.torque_clamped = Eigen::Array<bool, Eigen::Dynamic, 1>::Constant(n, false);
  s.report.beyond_limit = Eigen::Array<bool, Eigen::Dynamic, 1>::Constant(n, false);
  reset(s.result.q, s.result.v, 0.0);
}

MujocoPlant::~MujocoPlant() = default;

void MujocoPlant::reset(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v, double time) {
  State& s = *state_;
  const int n = s.model.nq();
  if (q.size() != n || v.size() != n)
    throw std::invalid_argument("MujocoPlant::reset: q has size " + std::to_string(q.size()) + " and v " +
                                std::to_string(v.size()) + ", expected " + std::to_string(n) + " and " + std::to_string(n));
  if (!q.allFinite() || !v.allFinite() || !std::isfinite(time))
    throw std::invalid_argument("MujocoPlant::reset: the state is not finite");
  mj_resetData(s.m.get(), s.d.get());
  for (int i = 0; i < n; ++i) {
    s.d->qpos[s.qpos_address[static_cast<size_t>(i)]] = q(i);
    s.d->qvel[s.dof_address[static_cast<size_t>(i)]] = v(i);
  }
  s.d->time = time;
  for (HumanHand& hand : s.hands) hand.clearAnchor();
  s.placeHands(time);
  mj_forward(s.m.get(), s.d.get());
  s.readContacts();
  s.report.status = PlantStatus::Ok;
  s.report.applied_torque.setZero();
  s.report.joint_torque.setZero();
  s.report.base_wrench.setZero();
  s.channel.reset(time);
  s.report.torque_clamped.setConstant(false);
  s.report.beyond_limit.setConstant(false);
  s.report.any_torque_clamped = s.report.any_beyond_limit = false;
  s.result.status = PlantStatus::Ok;
  s.publish();
}

const PlantStep& MujocoPlant::step(const Eigen::Ref<const Eigen::VectorXd>& command) noexcept {
  State& s = *state_;
  mjModel* m = s.m.get();
  mjData* d = s.d.get();
  const int n = s.model.nv();
  if (command.size() != n || !command.allFinite()) {
    s.report.status = s.result.status = PlantStatus::InvalidCommand;
    return s.result;
  }
  clampToEffortLimits(s.model, command, s.report.applied_torque);
  s.report.torque_clamped = s.report.applied_torque.array() != command.array();
  s.report.any_torque_clamped = s.report.torque_clamped.any();
  s.report.beyond_limit.setConstant(false);
  for (int i = 0; i < m->nq; ++i) s.saved_qpos(i) = d->qpos[i];
  for (int i = 0; i < m->nv; ++i) s.saved_qvel(i) = d->qvel[i];
  s.saved_time = d->time;
  const int bad_before = s.badWarnings();

  bool failed = false;
  s.report.joint_torque.setZero();
  s.report.base_wrench.setZero();
  for (int k = 0; k < s.settings.plant.sub_steps && !failed; ++k) {
    s.placeHands(d->time);
    for (int i = 0; i < n; ++i) d->qfrc_applied[s.dof_address[static_cast<size_t>(i)]] = s.report.applied_torque(i);
    for (int i = 0; i < m->nv; ++i) s.step_qvel(i) = d->qvel[i];
    mj_step(m, d);
    s.addJointTorque(1.0 / s.settings.plant.sub_steps);
    s.addBaseWrench(1.0 / s.settings.plant.sub_steps);
    failed = !s.stateIsFinite() || s.badWarnings() != bad_before;
    for (int i = 0; i < n; ++i) {
      const double qi = d->qpos[s.qpos_address[static_cast<size_t>(i)]];
      if (qi < s.model.positionLower()(i) || qi > s.model.positionUpper()(i)) s.report.beyond_limit(i) = true;
    }
  }
  if (failed) {
    // MuJoCo resets its data on a bad acceleration; the state stays where the period began.
    for (int i = 0; i < m->nq; ++i) d->qpos[i] = s.saved_qpos(i);
    for (int i = 0; i < m->nv; ++i) d->qvel[i] = s.saved_qvel(i);
    d->time = s.saved_time;
    s.placeHands(d->time);
    s.report.status = s.result.status = PlantStatus::DynamicsFailed;
  } else {
    s.report.status = s.result.status = PlantStatus::Ok;
    d->time = s.saved_time + s.settings.plant.control_period;  // not the sum of the sub-steps, which rounds
  }
  s.report.any_beyond_limit = s.report.beyond_limit.any();
  // mj_step leaves the contacts of the step's start: the forces of the state reached (or restored)
  // need a forward pass.
  mj_forward(m, d);
  s.readContacts();
  s.publish();
  return s.result;
}

const PlantStep& MujocoPlant::last() const { return state_->result; }
const Model& MujocoPlant::model() const { return state_->model; }
double MujocoPlant::controlPeriod() const { return state_->settings.plant.control_period; }
const MujocoPlantSettings& MujocoPlant::settings() const { return state_->settings; }
const Environment& MujocoPlant::environment() const { return state_->environment; }
const std::vector<HumanHand>& MujocoPlant::hands() const { return state_->hands; }
const mjModel_* MujocoPlant::mujocoModel() const { return state_->m.get(); }
const mjData_* MujocoPlant::mujocoData() const { return state_->d.get(); }
int MujocoPlant::bodyOfLink(int k) const { return state_->body_of_link.at(static_cast<size_t>(k)); }

}  // namespace cfmpc
