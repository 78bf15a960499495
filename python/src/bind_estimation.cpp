// Contact estimation from the arm's own sensors (include/cfmpc/estimation/): the momentum observers,
// the link surfaces and the contact particle filter, the proprioceptive contact estimator that a robot
// runs in its loop, and the offset-free MPC's disturbance estimate with the gravity identification and
// the joint torque feedback beside it. Settings are plain values (as in bind_ocp.cpp); the
// estimators' update calls run without the GIL, their arguments checked before (a wrong shape is a
// ValueError naming the argument; a NaN passes, and the C++ refusal, ok() false, is what to see).

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <memory>
#include <optional>
#include <vector>

#include "arrays.hpp"
#include "bindings.hpp"
#include "cfmpc/estimation/base_wrench_observer.hpp"
#include "cfmpc/estimation/contact_particle_filter.hpp"
#include "cfmpc/estimation/disturbance_estimator.hpp"
#include "cfmpc/estimation/gravity_parameter_estimator.hpp"
#include "cfmpc/estimation/joint_torque_feedback.hpp"
#include "cfmpc/estimation/joint_velocity_filter.hpp"
#include "cfmpc/estimation/link_surface.hpp"
#include "cfmpc/estimation/momentum_observer.hpp"
#include "cfmpc/estimation/proprioceptive_contact_estimator.hpp"
#include "properties.hpp"

namespace cfmpc_python {

using namespace cfmpc;

namespace {

// The two classes that do not say which model they were built for, with its sizes beside them, so
// that an argument's shape can be checked before it reaches a C++ assert.
struct SizedBaseWrenchObserver : BaseWrenchObserver {
  SizedBaseWrenchObserver(const Model& model, const MomentumObserverSettings& settings)
      : BaseWrenchObserver(model, settings), nq(model.nq()), nv(model.nv()) {}
  int nq, nv;
};

struct SizedContactParticleFilter : ContactParticleFilter {
  SizedContactParticleFilter(const Model& model, const ContactParticleFilterSettings& settings)
      : ContactParticleFilter(model, settings), nq(model.nq()), nv(model.nv()) {}
  int nq, nv;
};

std::vector<ContactFeedback> listOf(Span<ContactFeedback> contacts) { return {contacts.begin(), contacts.end()}; }

py::array_t<double> pointRows(const std::vector<SurfacePoint>& samples, bool normals) {
  py::array_t<double> out({static_cast<py::ssize_t>(samples.size()), py::ssize_t{3}});
  auto view = out.mutable_unchecked<2>();
  for (size_t i = 0; i < samples.size(); ++i)
    for (int a = 0; a < 3; ++a)
      view(static_cast<py::ssize_t>(i), a) = normals ? samples[i].outward_normal(a) : samples[i].point(a);
  return out;
}

// The sensor readings of one sample, converted and shape-checked (not checked for NaN: the
// estimator's refusal is the behaviour to see).
struct Readings {
  Eigen::VectorXd q, v, joint_torque;
  std::optional<Vector6d> base_wrench;

  Readings(const Model& model, py::handle q_in, py::handle v_in, py::handle torque_in, py::handle wrench_in)
      : q(toVector(q_in, "q", model.nq())),
        v(toVector(v_in, "v", model.nv())),
        joint_torque(toVector(torque_in, "joint_torque", model.nv())) {
    if (!wrench_in.is_none()) base_wrench = Vector6d(toVector(wrench_in, "base_wrench", 6));
  }
  ArmSensorReadings at(double time) const {
    return ArmSensorReadings{time, q, v, joint_torque, base_wrench ? &*base_wrench : nullptr};
  }
};

void bindObservers(py::module_& m) {
  py::class_<MomentumObserverSettings>(m, "MomentumObserverSettings")
      .def(py::init<>())
      .def(py::init([](double gain, double sample_period) { return MomentumObserverSettings{gain, sample_period}; }),
           py::arg("gain"), py::arg("sample_period") = 1e-3)
      .def_readwrite("gain", &MomentumObserverSettings::gain, "K_O [1/s], the residual's bandwidth")
      .def_readwrite("sample_period", &MomentumObserverSettings::sample_period, "[s] between update() calls");

  py::class_<MomentumObserver>(m, "MomentumObserver",
                               "The external joint torque r = tau_ext through a first-order lag of bandwidth K_O "
                               "(generalized-momentum observer).")
      .def(py::init<const Model&, const MomentumObserverSettings&>(), py::arg("model"),
           py::arg("settings") = MomentumObserverSettings{})
      .def(
          "reset",
          [](MomentumObserver& o, py::handle q, py::handle v) {
            o.reset(toVector(q, "q", o.model().nq()), toVector(v, "v", o.model().nv()));
          },
          py::arg("q"), py::arg("v"), "r = 0, p0 = M(q) v. Raises ValueError on a non-finite state.")
      .def(
          "update",
          [](MomentumObserver& o, py::handle q, py::handle v, py::handle tau) {
            const Eigen::VectorXd qv = toVector(q, "q", o.model().nq()), vv = toVector(v, "v", o.model().nv()),
                                  tv = toVector(tau, "tau", o.model().nv());
            return Eigen::VectorXd(o.update(qv, vv, tv));
          },
          py::arg("q"), py::arg("v"), py::arg("tau"),
          "One sample: q, v now and the joint torque [N m] held over the period that just ended; returns r "
          "(a non-finite input changes nothing and sets ok False).")
      .def_property_readonly("residual", [](const MomentumObserver& o) { return Eigen::VectorXd(o.residual()); })
      .def_property_readonly("inertia", [](const MomentumObserver& o) { return Eigen::MatrixXd(o.inertia()); },
                             "M(q) at the latest accepted sample")
      .def_property_readonly("ok", &MomentumObserver::ok)
      .def_property_readonly("settings", &MomentumObserver::settings, py::return_value_policy::copy);

  py::class_<SizedBaseWrenchObserver>(m, "BaseWrenchObserver",
                                      "The external wrench about the base origin from the arm's total momentum and "
                                      "a force/torque sensor under its base.")
      .def(py::init<const Model&, const MomentumObserverSettings&>(), py::arg("model"),
           py::arg("settings") = MomentumObserverSettings{})
      .def(
          "reset",
          [](SizedBaseWrenchObserver& o, py::handle q, py::handle v) {
            o.reset(toVector(q, "q", o.nq), toVector(v, "v", o.nv));
          },
          py::arg("q"), py::arg("v"))
      .def(
          "update",
          [](SizedBaseWrenchObserver& o, py::handle q, py::handle v, py::handle sensor_wrench) {
            const Eigen::VectorXd qv = toVector(q, "q", o.nq), vv = toVector(v, "v", o.nv);
            const Vector6d w = toVector(sensor_wrench, "sensor_wrench", 6);
            return Vector6d(o.update(qv, vv, w));
          },
          py::arg("q"), py::arg("v"), py::arg("sensor_wrench"),
          "One sample: q, v now and the sensor's mean reading over the period (force [N]; moment [N m] about "
          "the base origin); returns the external wrench (6,).")
      .def_property_readonly("residual", [](const SizedBaseWrenchObserver& o) { return Vector6d(o.residual()); })
      .def_property_readonly("momentum_matrix",
                             [](const SizedBaseWrenchObserver& o) { return Eigen::MatrixXd(o.momentumMatrix()); },
                             "A(q), 6 x nv: h = A v")
      .def_property_readonly("weight", [](const SizedBaseWrenchObserver& o) { return Vector6d(o.weight()); },
                             "W_g(q), every link's weight (base included) [N; N m]")
      .def_property_readonly("ok", &SizedBaseWrenchObserver::ok)
      .def_property_readonly("settings", &SizedBaseWrenchObserver::settings, py::return_value_policy::copy);
}

void bindLocalizer(py::module_& m) {
  py::class_<LinkSurface>(m, "LinkSurface", "The surface of a link's collision shapes (link frame), sampled by area.")
      .def(py::init<std::vector<CollisionShape>, int, std::uint64_t>(), py::arg("shapes"), py::arg("samples"),
           py::arg("seed") = 1)
      .def_property_readonly("empty", &LinkSurface::empty)
      .def_property_readonly("shapes", &LinkSurface::shapes)
      .def_property_readonly("area", &LinkSurface::area, "[m^2], the shapes' areas summed")
      .def_property_readonly("sample_points", [](const LinkSurface& s) { return pointRows(s.samples(), false); },
                             "(samples, 3), link frame")
      .def_property_readonly("sample_normals", [](const LinkSurface& s) { return pointRows(s.samples(), true); },
                             "(samples, 3), outward unit normals")
      .def(
          "project",
          [](const LinkSurface& s, py::handle point) {
            if (s.empty()) throw py::value_error("project: the link has no surface (no collision shapes)");
            return s.project(toVector3(point, "point"));
          },
          py::arg("point"), "The surface point nearest to `point` (link frame).");

  py::class_<ContactParticleFilterSettings> settings(m, "ContactParticleFilterSettings");
  settings.def(py::init<>())
      .def_readwrite("max_contacts", &ContactParticleFilterSettings::max_contacts)
      .def_readwrite("particles_per_contact", &ContactParticleFilterSettings::particles_per_contact)
      .def_readwrite("exploration_particles_per_link", &ContactParticleFilterSettings::exploration_particles_per_link)
      .def_readwrite("surface_samples_per_link", &ContactParticleFilterSettings::surface_samples_per_link)
      .def_readwrite("friction_coefficient", &ContactParticleFilterSettings::friction_coefficient)
      .def_readwrite("residual_noise", &ContactParticleFilterSettings::residual_noise)
      .def_readwrite("detection_threshold", &ContactParticleFilterSettings::detection_threshold)
      .def_readwrite("new_contact_gain", &ContactParticleFilterSettings::new_contact_gain)
      .def_readwrite("removal_gain", &ContactParticleFilterSettings::removal_gain)
      .def_readwrite("force_prior", &ContactParticleFilterSettings::force_prior)
      .def_readwrite("distal_link_penalty", &ContactParticleFilterSettings::distal_link_penalty)
      .def_readwrite("point_refinement", &ContactParticleFilterSettings::point_refinement)
      .def_readwrite("point_memory", &ContactParticleFilterSettings::point_memory)
      .def_readwrite("memory", &ContactParticleFilterSettings::memory)
      .def_readwrite("settle_time", &ContactParticleFilterSettings::settle_time)
      .def_readwrite("reseed_fraction", &ContactParticleFilterSettings::reseed_fraction)
      .def_readwrite("seed", &ContactParticleFilterSettings::seed);
  defArray(settings, "link_penalty", &ContactParticleFilterSettings::link_penalty, "[chi^2] per moving link (nv), or empty");
  defArray(settings, "walk_steps", &ContactParticleFilterSettings::walk_steps, "[m], the three random walks' sigma");

  py::class_<BaseWrenchRows> rows(m, "BaseWrenchRows", "The base sensor's rows of one localizer run: b = W_ext - P tau_ext.");
  rows.def(py::init<>())
      .def(py::init([](py::handle wrench, py::handle sigma, py::handle joint_coupling) {
             BaseWrenchRows r;
             r.wrench = toVector(wrench, "wrench", 6);
             r.sigma = toVector(sigma, "sigma", 6);
             r.joint_coupling = toMatrix(joint_coupling, "joint_coupling", 6, -1);
             return r;
           }),
           py::arg("wrench"), py::arg("sigma"), py::arg("joint_coupling"));
  defArray(rows, "wrench", &BaseWrenchRows::wrench);
  defArray(rows, "sigma", &BaseWrenchRows::sigma);
  defArray(rows, "joint_coupling", &BaseWrenchRows::joint_coupling, "P, 6 x nv (zero: the wrench alone)");

  py::class_<SizedContactParticleFilter>(m, "ContactParticleFilter",
                                         "Where the arm is touched, from tau_ext (and the base rows): per link in "
                                         "contact a surface point and the force there, world frame.")
      .def(py::init<const Model&, const ContactParticleFilterSettings&>(), py::arg("model"),
           py::arg("settings") = ContactParticleFilterSettings{})
      .def("reset", &SizedContactParticleFilter::reset, "Forgets every contact and reseeds the random draws.")
      .def(
          "update",
          [](SizedContactParticleFilter& f, py::handle q, py::handle external_torque, double elapsed,
             py::handle residual_sigma, std::optional<BaseWrenchRows> base) {
            const Eigen::VectorXd qv = toVector(q, "q", f.nq), tau = toVector(external_torque, "external_torque", f.nv);
            if (residual_sigma.is_none() && !base) {
              py::gil_scoped_release release;
              f.update(qv, tau, elapsed);
              return listOf(f.contacts());
            }
            const Eigen::VectorXd sigma = residual_sigma.is_none()
                                              ? Eigen::VectorXd::Constant(f.nv, f.settings().residual_noise)
                                              : toVector(residual_sigma, "residual_sigma", f.nv);
            if (!base) {
              py::gil_scoped_release release;
              f.update(qv, tau, elapsed, sigma);
              return listOf(f.contacts());
            }
            if (base->joint_coupling.cols() != f.nv)
              throw py::value_error("base.joint_coupling: expected shape (6, " + std::to_string(f.nv) + "), got (6, " +
                                    std::to_string(base->joint_coupling.cols()) + ")");
            py::gil_scoped_release release;
            f.update(qv, tau, elapsed, sigma, *base);
            return listOf(f.contacts());
          },
          py::arg("q"), py::arg("external_torque"), py::arg("elapsed"), py::arg("residual_sigma") = py::none(),
          py::arg("base") = py::none(),
          "One run on q and tau_ext [N m]; elapsed [s] since the previous run; residual_sigma: sigma per joint "
          "[N m] (default settings.residual_noise); base: the base sensor's BaseWrenchRows. Returns the contacts.")
      .def_property_readonly("contacts", [](const SizedContactParticleFilter& f) { return listOf(f.contacts()); })
      .def_property_readonly("free_cost", &SizedContactParticleFilter::freeCost, "[chi^2] of no contact")
      .def_property_readonly("residual_cost", &SizedContactParticleFilter::residualCost,
                             "[chi^2] left by the contacts found")
      .def_property_readonly("settings", &SizedContactParticleFilter::settings, py::return_value_policy::copy)
      .def("surface", &SizedContactParticleFilter::surface, py::arg("link"), py::return_value_policy::copy,
           "Link `link`'s surface as the filter samples it (a copy).");
}

void bindGravity(py::module_& m) {
  py::class_<GravitySample> sample(m, "GravitySample", "A configuration at rest and the gravity error e = g_true(q) - g(q) there.");
  sample.def(py::init<>())
      .def(py::init([](py::handle q, py::handle gravity_error) {
             return GravitySample{toVector(q, "q", -1), toVector(gravity_error, "gravity_error", -1)};
           }),
           py::arg("q"), py::arg("gravity_error"));
  defArray(sample, "q", &GravitySample::q);
  defArray(sample, "gravity_error", &GravitySample::gravity_error);

  py::class_<GravityParameterSettings>(m, "GravityParameterSettings")
      .def(py::init<>())
      .def_readwrite("links", &GravityParameterSettings::links, "the identified links (1..n); a list: assign it whole")
      .def_readwrite("mass_tolerance", &GravityParameterSettings::mass_tolerance)
      .def_readwrite("center_tolerance", &GravityParameterSettings::center_tolerance)
      .def_readwrite("payload_link", &GravityParameterSettings::payload_link)
      .def_readwrite("payload_mass_prior", &GravityParameterSettings::payload_mass_prior)
      .def_readwrite("payload_moment_prior", &GravityParameterSettings::payload_moment_prior)
      .def_readwrite("torque_noise", &GravityParameterSettings::torque_noise)
      .def_readwrite("memory", &GravityParameterSettings::memory)
      .def_readwrite("calibration", &GravityParameterSettings::calibration, "GravitySample list (a copy)");

  py::class_<PayloadEstimate> payload(m, "PayloadEstimate", "A link's identified error as a point mass (link frame).");
  payload.def(py::init<>())
      .def_readwrite("link", &PayloadEstimate::link)
      .def_readwrite("mass", &PayloadEstimate::mass)
      .def_readwrite("mass_sigma", &PayloadEstimate::mass_sigma);
  defArray(payload, "center", &PayloadEstimate::center);
  defArray(payload, "moment_sigma", &PayloadEstimate::moment_sigma);

  const auto q_of = [](const GravityParameterEstimator& e, py::handle q) { return toVector(q, "q", e.model().nq()); };
  py::class_<GravityParameterEstimator>(m, "GravityParameterEstimator",
                                        "Least-squares masses and first moments of some links from gravity errors, "
                                        "with the arm's tolerance as prior.")
      .def(py::init<const Model&, const GravityParameterSettings&>(), py::arg("model"), py::arg("settings"))
      .def("reset", &GravityParameterEstimator::reset)
      .def(
          "add",
          [](GravityParameterEstimator& e, py::handle q, py::handle gravity_error, double elapsed) {
            return e.add(toVector(q, "q", e.model().nq()), toVector(gravity_error, "gravity_error", e.model().nv()),
                         elapsed);
          },
          py::arg("q"), py::arg("gravity_error"), py::arg("elapsed") = 0.0,
          "One sample; False (and nothing changed) if it is not finite.")
      .def_property_readonly("parameters", [](const GravityParameterEstimator& e) { return Eigen::VectorXd(e.parameters()); },
                             "(dm, dh) per identified link [kg, kg m]")
      .def("covariance", &GravityParameterEstimator::covariance)
      .def_property_readonly("standard_deviations",
                             [](const GravityParameterEstimator& e) { return Eigen::VectorXd(e.standardDeviations()); })
      .def(
          "gravity_error",
          [q_of](GravityParameterEstimator& e, py::handle q) { return Eigen::VectorXd(e.gravityError(q_of(e, q))); },
          py::arg("q"), "Y(q) dphi [N m]")
      .def(
          "gravity_error_deviation",
          [q_of](GravityParameterEstimator& e, py::handle q) {
            return Eigen::VectorXd(e.gravityErrorDeviation(q_of(e, q)));
          },
          py::arg("q"))
      .def(
          "significant_at",
          [q_of](GravityParameterEstimator& e, py::handle q, double threshold) {
            return e.significantAt(q_of(e, q), threshold);
          },
          py::arg("q"), py::arg("threshold"))
      .def(
          "gravity_error_of",
          [q_of](GravityParameterEstimator& e, py::handle q, py::handle parameters) {
            const Eigen::VectorXd qv = q_of(e, q), p = toVector(parameters, "parameters", e.parameters().size());
            return Eigen::VectorXd(e.gravityErrorOf(qv, p));
          },
          py::arg("q"), py::arg("parameters"), "Y(q) phi for other parameters phi (4 per identified link)")
      .def(
          "payload",
          [](const GravityParameterEstimator& e, size_t i) {
            if (i >= e.settings().links.size())
              throw py::index_error("payload: " + std::to_string(i) + " is not one of the " +
                                    std::to_string(e.settings().links.size()) + " identified links");
            return e.payload(i);
          },
          py::arg("i"), "The error of settings.links[i] as a point mass.")
      .def_property_readonly("samples", &GravityParameterEstimator::samples)
      .def_property_readonly("settings", &GravityParameterEstimator::settings, py::return_value_policy::copy);

  m.def("identify_gravity_parameters", &identifyGravityParameters, py::arg("model"), py::arg("settings"),
        py::arg("samples"), "A static identification: the estimate after every sample (memory 0).");
  m.def(
      "is_payload",
      [](double mass_error, py::handle moment_error, const GravityParameterSettings& settings) {
        return isPayload(mass_error, toVector3(moment_error, "moment_error"), settings);
      },
      py::arg("mass_error"), py::arg("moment_error"), py::arg("settings"));
  m.def(
      "identified_inertia",
      [](const Inertia& nominal, double mass_error, py::handle moment_error, const GravityParameterSettings& settings,
         bool payload_link) {
        return identifiedInertia(nominal, mass_error, toVector3(moment_error, "moment_error"), settings, payload_link);
      },
      py::arg("nominal"), py::arg("mass_error"), py::arg("moment_error"), py::arg("settings"), py::arg("payload_link"));
}

void bindProprioceptive(py::module_& m) {
  py::class_<ProprioceptiveContactEstimatorSettings>(m, "ProprioceptiveContactEstimatorSettings")
      .def(py::init<>())
      .def_readwrite("observer", &ProprioceptiveContactEstimatorSettings::observer)
      .def_readwrite("localizer", &ProprioceptiveContactEstimatorSettings::localizer,
                     "its residual_noise is not used (the noise model is)")
      .def_readwrite("position_noise", &ProprioceptiveContactEstimatorSettings::position_noise)
      .def_readwrite("velocity_noise", &ProprioceptiveContactEstimatorSettings::velocity_noise)
      .def_readwrite("torque_noise", &ProprioceptiveContactEstimatorSettings::torque_noise)
      .def_readwrite("residual_floor", &ProprioceptiveContactEstimatorSettings::residual_floor)
      .def_readwrite("base_sensor", &ProprioceptiveContactEstimatorSettings::base_sensor)
      .def_readwrite("base_force_noise", &ProprioceptiveContactEstimatorSettings::base_force_noise)
      .def_readwrite("base_moment_noise", &ProprioceptiveContactEstimatorSettings::base_moment_noise)
      .def_readwrite("base_force_floor", &ProprioceptiveContactEstimatorSettings::base_force_floor)
      .def_readwrite("base_moment_floor", &ProprioceptiveContactEstimatorSettings::base_moment_floor)
      .def_readwrite("tare_time", &ProprioceptiveContactEstimatorSettings::tare_time)
      .def_readwrite("gravity", &ProprioceptiveContactEstimatorSettings::gravity)
      .def("observer_settle_time", &ProprioceptiveContactEstimatorSettings::observerSettleTime, "5 / K_O [s]");

  using Estimator = ProprioceptiveContactEstimator;
  const auto model_of = [](const Estimator& e) -> const Model& { return e.observer().model(); };
  py::class_<Estimator>(m, "ProprioceptiveContactEstimator",
                        "The contact estimator a robot runs on its joint torque (and base) sensors: observers, "
                        "tare, noise model and contact particle filter; ContactFeedback out.")
      .def(py::init<const Model&, const ProprioceptiveContactEstimatorSettings&>(), py::arg("model"),
           py::arg("settings") = ProprioceptiveContactEstimatorSettings{})
      .def("reset", &Estimator::reset, "Forgets everything: the next observe() starts the observers and the tare.")
      .def(
          "observe",
          [model_of](Estimator& e, double time, py::handle q, py::handle v, py::handle joint_torque,
                     py::handle base_wrench) {
            const Readings r(model_of(e), q, v, joint_torque, base_wrench);
            py::gil_scoped_release release;
            return e.observe(r.at(time));
          },
          py::arg("time"), py::arg("q"), py::arg("v"), py::arg("joint_torque"), py::arg("base_wrench") = py::none(),
          "One sample: time [s], q, v, the link-side joint torque [N m] and the base sensor's wrench (6,) over "
          "the period just ended (None without one). False: refused (not finite, or no base wrench with "
          "base_sensor), nothing changed.")
      .def(
          "localize",
          [](Estimator& e, double time) {
            {
              py::gil_scoped_release release;
              e.localize(time);
            }
            return listOf(e.contacts());
          },
          py::arg("time"), "A localizer run on the latest accepted sample; the ContactFeedback found (none before the tare ends).")
      .def(
          "update",
          [model_of](Estimator& e, double time, py::handle q, py::handle v, py::handle joint_torque,
                     py::handle base_wrench) {
            const Readings r(model_of(e), q, v, joint_torque, base_wrench);
            {
              py::gil_scoped_release release;
              e.update(r.at(time));
            }
            return listOf(e.contacts());
          },
          py::arg("time"), py::arg("q"), py::arg("v"), py::arg("joint_torque"), py::arg("base_wrench") = py::none(),
          "observe() then localize(time).")
      .def_property_readonly("contacts", [](const Estimator& e) { return listOf(e.contacts()); })
      .def_property_readonly("tared", &Estimator::tared)
      .def_property_readonly("tare", [](const Estimator& e) { return Eigen::VectorXd(e.tare()); }, "[N m], nv")
      .def_property_readonly("base_tare", [](const Estimator& e) { return Vector6d(e.baseTare()); })
      .def_property_readonly("external_torque", [](const Estimator& e) { return Eigen::VectorXd(e.externalTorque()); },
                             "tau_ext the latest localize() ran on, tared and gravity-corrected")
      .def_property_readonly("external_wrench", [](const Estimator& e) { return Vector6d(e.externalWrench()); })
      .def_property_readonly("torque_sigma", [](const Estimator& e) { return Eigen::VectorXd(e.torqueSigma()); })
      .def_property_readonly("wrench_sigma", [](const Estimator& e) { return Vector6d(e.wrenchSigma()); })
      .def_property_readonly("base_rows", &Estimator::baseRows, py::return_value_policy::copy)
      .def_property_readonly("observer_residual",
                             [](const Estimator& e) { return Eigen::VectorXd(e.observer().residual()); },
                             "the joints' observer's r, before the tare")
      .def_property_readonly("base_observer_residual",
                             [](const Estimator& e) -> std::optional<Vector6d> {
                               if (!e.baseObserver()) return std::nullopt;
                               return e.baseObserver()->residual();
                             },
                             "the base observer's r (None without the base sensor)")
      .def_property_readonly("free_cost", [](const Estimator& e) { return e.localizer().freeCost(); })
      .def_property_readonly("residual_cost", [](const Estimator& e) { return e.localizer().residualCost(); })
      .def_property_readonly("gravity",
                             [](const Estimator& e) -> std::optional<GravityParameterEstimator> {
                               if (!e.gravity()) return std::nullopt;
                               return *e.gravity();
                             },
                             "a copy of the tare's gravity identification, or None")
      .def_property_readonly("settings", &Estimator::settings, py::return_value_policy::copy);
}

void bindOffsetFree(py::module_& m) {
  py::class_<DisturbanceEstimatorSettings>(m, "DisturbanceEstimatorSettings")
      .def(py::init<>())
      .def_readwrite("observer", &DisturbanceEstimatorSettings::observer)
      .def_readwrite("gravity", &DisturbanceEstimatorSettings::gravity)
      .def_readwrite("remainder_time_constant", &DisturbanceEstimatorSettings::remainder_time_constant)
      .def_readwrite("tare_time", &DisturbanceEstimatorSettings::tare_time)
      .def_readwrite("contact_hold", &DisturbanceEstimatorSettings::contact_hold)
      .def_readwrite("surprise", &DisturbanceEstimatorSettings::surprise)
      .def_readwrite("gravity_decimation", &DisturbanceEstimatorSettings::gravity_decimation)
      .def_readwrite("output_time_constant", &DisturbanceEstimatorSettings::output_time_constant)
      .def_readwrite("significance", &DisturbanceEstimatorSettings::significance)
      .def_readwrite("learning_speed", &DisturbanceEstimatorSettings::learning_speed)
      .def_readwrite("learn_in_contact", &DisturbanceEstimatorSettings::learn_in_contact)
      .def_readwrite("learn_after_tare", &DisturbanceEstimatorSettings::learn_after_tare);

  const auto model_of = [](const DisturbanceEstimator& e) -> const Model& { return e.observer().model(); };
  py::class_<DisturbanceEstimator>(m, "DisturbanceEstimator",
                                   "The joint torque the controller's model does not explain, d, for the "
                                   "offset-free MPC (Controller.update's known_torque).")
      .def(py::init<const Model&, const DisturbanceEstimatorSettings&>(), py::arg("model"),
           py::arg("settings") = DisturbanceEstimatorSettings{})
      .def(
          "reset",
          [model_of](DisturbanceEstimator& e, py::handle q, py::handle v, double time) {
            e.reset(toVector(q, "q", model_of(e).nq()), toVector(v, "v", model_of(e).nv()), time);
          },
          py::arg("q"), py::arg("v"), py::arg("time") = 0.0)
      .def(
          "update",
          [model_of](DisturbanceEstimator& e, double time, py::handle q, py::handle v, py::handle joint_torque,
                     std::optional<std::vector<ContactFeedback>> feedback) {
            const Model& model = model_of(e);
            const Eigen::VectorXd qv = toVector(q, "q", model.nq()), vv = toVector(v, "v", model.nv()),
                                  tv = toVector(joint_torque, "joint_torque", model.nv());
            const std::vector<ContactFeedback> contacts = feedback ? std::move(*feedback) : std::vector<ContactFeedback>{};
            py::gil_scoped_release release;
            return Eigen::VectorXd(e.update(time, qv, vv, tv, contacts));
          },
          py::arg("time"), py::arg("q"), py::arg("v"), py::arg("joint_torque"), py::arg("feedback") = py::none(),
          "One control period: q, v at time, the link-side joint torque over the period and the contact "
          "feedback now; returns d [N m] as handed on.")
      .def_property_readonly("disturbance", [](const DisturbanceEstimator& e) { return Eigen::VectorXd(e.disturbance()); })
      .def_property_readonly("estimate", [](const DisturbanceEstimator& e) { return Eigen::VectorXd(e.estimate()); })
      .def_property_readonly("payload", &DisturbanceEstimator::payload, py::return_value_policy::copy)
      .def_property_readonly("remainder", [](const DisturbanceEstimator& e) { return Eigen::VectorXd(e.remainder()); })
      .def_property_readonly("unexplained", [](const DisturbanceEstimator& e) { return Eigen::VectorXd(e.unexplained()); })
      .def_property_readonly("observer_residual",
                             [](const DisturbanceEstimator& e) { return Eigen::VectorXd(e.observer().residual()); })
      .def_property_readonly("learning", &DisturbanceEstimator::learning)
      .def_property_readonly("ok", &DisturbanceEstimator::ok)
      .def_property_readonly("gravity",
                             [](const DisturbanceEstimator& e) -> std::optional<GravityParameterEstimator> {
                               if (!e.gravity()) return std::nullopt;
                               return *e.gravity();
                             },
                             "a copy of the gravity estimate, or None")
      .def_property_readonly("settings", &DisturbanceEstimator::settings, py::return_value_policy::copy);

  py::class_<JointTorqueFeedbackSettings>(m, "JointTorqueFeedbackSettings")
      .def(py::init<>())
      .def_readwrite("time_constant", &JointTorqueFeedbackSettings::time_constant)
      .def_readwrite("limit", &JointTorqueFeedbackSettings::limit)
      .def_readwrite("sample_period", &JointTorqueFeedbackSettings::sample_period);

  py::class_<JointTorqueFeedback>(m, "JointTorqueFeedback",
                                  "The joints' losses between drive and torque sensor, measured and added to the next command.")
      .def(py::init<int, const JointTorqueFeedbackSettings&>(), py::arg("nv"),
           py::arg("settings") = JointTorqueFeedbackSettings{})
      .def("reset", &JointTorqueFeedback::reset)
      .def(
          "update",
          [](JointTorqueFeedback& f, py::handle applied, py::handle joint_torque) {
            const Eigen::Index nv = f.compensation().size();
            return f.update(toVector(applied, "applied", nv), toVector(joint_torque, "joint_torque", nv));
          },
          py::arg("applied"), py::arg("joint_torque"),
          "One period: the torque applied (after clamping) and the link-side torque read; False if not finite.")
      .def_property_readonly("compensation", [](const JointTorqueFeedback& f) { return Eigen::VectorXd(f.compensation()); },
                             "l [N m], what to add to the next command")
      .def_property_readonly("settings", &JointTorqueFeedback::settings, py::return_value_policy::copy);
}

void bindVelocityFilter(py::module_& m) {
  py::class_<JointVelocityFilterSettings>(m, "JointVelocityFilterSettings")
      .def(py::init<>())
      .def_readwrite("cutoff_frequency", &JointVelocityFilterSettings::cutoff_frequency)
      .def_readwrite("sample_period", &JointVelocityFilterSettings::sample_period);

  py::class_<JointVelocityFilter>(m, "JointVelocityFilter",
                                  "The joint velocity from encoder readings: their backward difference, low-passed at first order.")
      .def(py::init<int, const JointVelocityFilterSettings&>(), py::arg("nq"),
           py::arg("settings") = JointVelocityFilterSettings{})
      .def(
          "reset",
          [](JointVelocityFilter& f, py::handle q, py::handle v) {
            const Eigen::Index n = f.velocity().size();
            f.reset(toVector(q, "q", n), toVector(v, "v", n));
          },
          py::arg("q"), py::arg("v"), "Starts from readings q and a known velocity v.")
      .def(
          "update",
          [](JointVelocityFilter& f, py::handle q) {
            return Eigen::VectorXd(f.update(toVector(q, "q", f.velocity().size())));
          },
          py::arg("q"), "One sample later: the readings q; returns v_hat [rad/s] (non-finite q changes nothing).")
      .def_property_readonly("velocity", [](const JointVelocityFilter& f) { return Eigen::VectorXd(f.velocity()); })
      .def_property_readonly("gain", &JointVelocityFilter::gain, "beta = 1 - exp(-2 pi f_c dt)")
      .def_property_readonly("settings", &JointVelocityFilter::settings, py::return_value_policy::copy);
}

}  // namespace

void bindEstimation(py::module_& m) {
  bindObservers(m);
  bindLocalizer(m);
  bindGravity(m);
  bindProprioceptive(m);
  bindOffsetFree(m);
  bindVelocityFilter(m);
}

}  // namespace cfmpc_python
