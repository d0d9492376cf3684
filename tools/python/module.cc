// naowalk._core: the C++ API in Python's terms (pybind11 + numpy). The package naowalk
// (naowalk/__init__.py) resolves data paths and wraps this in World, Env and VectorEnv.
//
// Conventions: arrays are float64 (sim) or float32 (env observations and actions); sensor
// arrays are live read-only views into the world (no copy); ground truth and results are
// copies. Bad input raises ValueError/TypeError (ConfigError and ModelError are ValueError
// subclasses) with naowalk's message, before anything changes. Calls that run the simulator
// release the GIL.
//
// A world's state (World.save_state / restore_state) is an opaque, copyable WorldState held in
// memory, not bytes: it is not serialised. Env's reset(options={"state": ...}) does not take
// it yet.
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <string>

#include "sim/world.h"
#include "tools/agent/agent_run.h"
#include "tools/loop/closed_loop.h"
#include "tools/loop/controller_registry.h"
#include "tools/loop/mlp_policy.h"
#include "tools/loop/noise_file.h"
#include "tools/loop/paper_controller.h"
#include "tools/loop/run_report.h"
#include "tools/loop/scenario.h"
#include "tools/loop/servo_stage.h"
#include "tools/python/vector_env.h"
#include "tools/python/walk_env.h"
#ifdef NAOWALK_HAVE_RENDER
#include "sim/render/renderer.h"
#endif

namespace py = pybind11;
using namespace naowalk;

namespace {

using ModelPtr = std::shared_ptr<sim::RobotModel>;  // pybind11 holders cannot be const

// A read-only array over memory owned by `base` (no copy).
template <typename T>
py::array ReadOnlyView(std::vector<py::ssize_t> shape, std::vector<py::ssize_t> strides, const T* data,
                       py::handle base) {
  py::array a(py::dtype::of<T>(), std::move(shape), std::move(strides), data, base);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

py::array_t<double> Copy3(const Eigen::Vector3d& v) {
  py::array_t<double> a(3);
  for (int k = 0; k < 3; ++k) a.mutable_at(k) = v[k];
  return a;
}

py::array_t<double> CopyPose(const Eigen::Isometry3d& T) {
  py::array_t<double> a({4, 4});
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) a.mutable_at(r, c) = T.matrix()(r, c);
  return a;
}

// The world's sensors as live views (they change when the world steps; copy to keep).
py::dict SensorViews(const sim::SensorReadings& s, py::handle base) {
  const py::ssize_t n = static_cast<py::ssize_t>(s.joint_angle_rad.size());
  const py::ssize_t foot_stride = sizeof(sim::FootSensor);
  py::dict d;
  d["time_s"] = s.time_s;
  d["joint_angle_rad"] = ReadOnlyView<double>({n}, {sizeof(double)}, s.joint_angle_rad.data(), base);
  d["joint_rate_radps"] = ReadOnlyView<double>({n}, {sizeof(double)}, s.joint_rate_radps.data(), base);
  d["gyro_T"] = ReadOnlyView<double>({3}, {sizeof(double)}, s.gyro_T.data(), base);
  d["accel_T"] = ReadOnlyView<double>({3}, {sizeof(double)}, s.accel_T.data(), base);
  d["foot_in_contact"] = ReadOnlyView<bool>({2}, {foot_stride}, &s.feet[0].in_contact, base);
  d["foot_force_F"] = ReadOnlyView<double>({2, 3}, {foot_stride, sizeof(double)}, s.feet[0].force_F.data(), base);
  d["foot_cop_F"] = ReadOnlyView<double>({2, 3}, {foot_stride, sizeof(double)}, s.feet[0].cop_F.data(), base);
  d["foot_force_W"] = ReadOnlyView<double>({2, 3}, {foot_stride, sizeof(double)}, s.feet[0].force_W.data(), base);
  d["foot_cop_W"] = ReadOnlyView<double>({2, 3}, {foot_stride, sizeof(double)}, s.feet[0].cop_W.data(), base);
  return d;
}

// Reads members of a named GroundTruth only: no Eigen expression of a temporary (which would
// dangle; GCC warns -Wdangling-pointer / -Wmaybe-uninitialized).
py::dict GroundTruthDict(const sim::GroundTruth& g) {
  py::dict d;
  d["time_s"] = g.time_s;
  d["T_WT"] = CopyPose(g.T_WT);
  py::array_t<double> p_WT(3);
  for (int k = 0; k < 3; ++k) p_WT.mutable_at(k) = g.T_WT.matrix()(k, 3);
  d["p_WT"] = p_WT;
  d["v_WT"] = Copy3(g.v_WT);
  d["w_WT"] = Copy3(g.w_WT);
  d["p_WCom"] = Copy3(g.p_WCom);
  d["T_WF_left"] = CopyPose(g.T_WF[0]);
  d["T_WF_right"] = CopyPose(g.T_WF[1]);
  return d;
}

// A shape as Python writes it: (22,) or (4, 22).
std::string ShapeText(const std::vector<py::ssize_t>& shape) {
  std::string text = "(";
  for (size_t i = 0; i < shape.size(); ++i) text += (i ? ", " : "") + std::to_string(shape[i]);
  return text + (shape.size() == 1 ? ",)" : ")");
}

// A 1-D float64 vector of `expected` finite numbers from any array-like, or a clear error.
std::vector<double> JointVector(const py::handle& value, size_t expected, const char* what) {
  auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(value);
  if (!a) {
    PyErr_Clear();
    throw py::type_error(std::string("naowalk: ") + what + ": expected an array of " + std::to_string(expected) +
                         " numbers, got " + std::string(py::str(py::type::handle_of(value).attr("__name__"))));
  }
  if (a.ndim() != 1 || static_cast<size_t>(a.size()) != expected)
    throw py::value_error(std::string("naowalk: ") + what + ": expected shape (" + std::to_string(expected) +
                          ",), got " + ShapeText(std::vector<py::ssize_t>(a.shape(), a.shape() + a.ndim())));
  std::vector<double> v(a.data(), a.data() + a.size());
  for (size_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i]))
      throw py::value_error(std::string("naowalk: ") + what + "[" + std::to_string(i) +
                            "]: expected a finite number, got " + std::to_string(v[i]));
  return v;
}

// A C-contiguous float32 array of the given shape from any array-like, or a clear error.
py::array_t<float, py::array::c_style | py::array::forcecast> FloatArray(const py::handle& value,
                                                                         const std::vector<py::ssize_t>& shape,
                                                                         const char* what) {
  auto describe = [](const std::vector<py::ssize_t>& s) { return ShapeText(s); };
  auto a = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(value);
  if (!a) {
    PyErr_Clear();
    throw py::type_error(std::string("naowalk: ") + what + ": expected a float array of shape " + describe(shape) +
                         ", got " + std::string(py::str(py::type::handle_of(value).attr("__name__"))));
  }
  const std::vector<py::ssize_t> got(a.shape(), a.shape() + a.ndim());
  if (got != shape)
    throw py::value_error(std::string("naowalk: ") + what + ": expected shape " + describe(shape) + ", got " +
                          describe(got));
  return a;
}

// The run's report (tools/loop/run_report.h) as the dict json.loads makes of `naowalk walk
// --json`: the CLI's keys, values and spellings.
py::object SummaryDict(const loop::RunSummary& s, const sim::WorldConfig& config, double wall_time_s,
                       const loop::MlpPolicy* policy) {
  const common::Summary report =
      loop::RunReport(s, static_cast<long long>(s.seed), sim::ToString(config.timing), sim::ToString(s.final_status),
                      wall_time_s, loop::RecordPolicy(policy));
  return py::module_::import("json").attr("loads")(report.ToJson());
}

// A Python object as a loop::Controller: tick(sensors, command) returns the joint targets (rad),
// which the loop's servo stage turns into the joint velocities sent; optional initial_pose()
// and reset(). `command` is the loop::StepCommand as a dict (walk, step_x_m, step_y_m,
// step_theta_rad); `params` gives the servo's settings, and the paper engine's stand pose when
// the object has no initial_pose(). Runs with the GIL taken for each call; a Python exception
// (or a bad return) ends the run and reaches the caller of run_scenario.
class PythonController : public loop::Controller {
 public:
  PythonController(py::object object, const sim::RobotModel& model, const walk::WalkParams& params)
      : object_(std::move(object)),
        joint_count_(model.actuated_joints.size()),
        servo_{params.servo_kp_per_s, params.servo_latency_compensation} {
    if (!py::hasattr(object_, "tick"))
      throw py::type_error("naowalk: controller: expected an object with tick(sensors, command), got " +
                           std::string(py::str(py::type::handle_of(object_).attr("__name__"))));
    if (!py::hasattr(object_, "initial_pose")) stand_pose_ = loop::PaperWalkController(model, params).InitialPose();
  }
  std::vector<double> InitialPose() const override {
    py::gil_scoped_acquire gil;
    if (!py::hasattr(object_, "initial_pose")) return stand_pose_;
    return JointVector(object_.attr("initial_pose")(), joint_count_, "controller.initial_pose()");
  }
  loop::ServoSettings servo() const override { return servo_; }
  void Reset() override {
    py::gil_scoped_acquire gil;
    if (py::hasattr(object_, "reset")) object_.attr("reset")();
  }
  void Tick(const sim::SensorReadings& sensors, const loop::StepCommand& command,
            loop::ControllerOutput& out) override {
    {
      py::gil_scoped_acquire gil;
      // Copies: the controller may keep what it is given.
      py::dict views = SensorViews(sensors, py::none());
      py::dict copies;
      for (auto item : views)
        copies[item.first] = py::isinstance<py::array>(item.second)
                                 ? py::object(py::array::ensure(item.second).attr("copy")())
                                 : py::reinterpret_borrow<py::object>(item.second);
      py::dict cmd;
      cmd["walk"] = command.walk;
      cmd["step_x_m"] = command.step_x_m;
      cmd["step_y_m"] = command.step_y_m;
      cmd["step_theta_rad"] = command.step_theta_rad;
      const std::vector<double> q = JointVector(object_.attr("tick")(copies, cmd), joint_count_, "controller.tick()");
      std::copy(q.begin(), q.end(), out.q_target.begin());
    }
    out.telemetry.phase = "python";
  }

 private:
  py::object object_;
  size_t joint_count_;
  loop::ServoSettings servo_;
  std::vector<double> stand_pose_;  // the paper engine's, when the object has no initial_pose()
};

py::array_t<float> ToArray(const std::vector<float>& v) {
  py::array_t<float> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

py::dict EnvInfo(const envs::WalkEnv& env) {
  py::dict d;
  d["time_s"] = env.world().time_s();
  d["episode_seed"] = env.episode_seed();
  d["distance_x_m"] = env.distance_x_m();
  d["episode_return"] = env.episode_return();
  d["fell"] = env.fell();       // the world's fall, or a dead world: what ends the episode
  if (!env.pushes().empty()) {  // push-residual: this episode's push
    const loop::Push& p = env.pushes().front();
    py::dict push;
    push["at_s"] = p.at_s;
    push["duration_s"] = p.duration_s;
    push["impulse_ns"] = p.force_n.norm() * p.duration_s;
    push["direction_deg"] = std::atan2(p.force_n.y(), p.force_n.x()) * 180.0 / M_PI;
    d["push"] = push;
  }
  return d;
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "naowalk's C++ core: robot models, worlds, the closed loop and the learning environments.";
  py::register_exception<sim::ConfigError>(m, "ConfigError", PyExc_ValueError);
  py::register_exception<sim::ModelError>(m, "ModelError", PyExc_ValueError);

  py::class_<sim::RobotModel, ModelPtr>(m, "RobotModel", "An immutable robot model loaded from a URDF.")
      .def_property_readonly("name", [](const sim::RobotModel& r) { return r.name; })
      .def_property_readonly("source", [](const sim::RobotModel& r) { return r.source; })
      .def_property_readonly("total_mass_kg", [](const sim::RobotModel& r) { return r.total_mass_kg; })
      .def_property_readonly(
          "joint_names",
          [](const sim::RobotModel& r) {
            std::vector<std::string> names;
            for (int j : r.actuated_joints) names.push_back(r.joints[j].name);
            return names;
          },
          "Actuated joints in model order (the order of every joint array).")
      .def_property_readonly(
          "joint_limits_rad",
          [](const sim::RobotModel& r) {
            py::array_t<double> a({static_cast<py::ssize_t>(r.actuated_joints.size()), py::ssize_t{2}});
            for (size_t i = 0; i < r.actuated_joints.size(); ++i) {
              a.mutable_at(i, 0) = r.joints[r.actuated_joints[i]].lower_rad;
              a.mutable_at(i, 1) = r.joints[r.actuated_joints[i]].upper_rad;
            }
            return a;
          },
          "(n, 2) lower and upper limits, rad.")
      .def("__repr__", [](const sim::RobotModel& r) {
        return "<naowalk.RobotModel " + r.name + " from " + r.source + ", " + std::to_string(r.actuated_joints.size()) +
               " joints>";
      });
  m.def(
      "load_robot_model",
      [](const std::string& path) { return std::make_shared<sim::RobotModel>(sim::LoadRobotModel(path)); },
      py::arg("urdf_path"), "Loads a URDF (raises ModelError naming the file and the problem).");

  py::class_<sim::WorldConfig>(m, "WorldConfig", "Physics, servo, sensor and fall settings (sim/world_config.h).")
      .def(py::init<>(), "The defaults: SimSpark's physics and agent timing.")
      .def_property(
          "timing", [](const sim::WorldConfig& c) { return std::string(sim::ToString(c.timing)); },
          [](sim::WorldConfig& c, const std::string& t) {
            if (t != "simspark" && t != "ideal")
              throw py::value_error("naowalk: timing: expected simspark or ideal, got \"" + t + "\"");
            c.timing = t == "simspark" ? sim::Timing::kSimSpark : sim::Timing::kIdeal;
          })
      .def_property_readonly("step_s", [](const sim::WorldConfig& c) { return c.physics.step_s; })
      .def("to_yaml", [](const sim::WorldConfig& c) { return sim::WorldConfigToYaml(c); });
  m.def("load_world_config", &sim::LoadWorldConfig, py::arg("yaml_path"));

  py::class_<walk::WalkParams>(m, "WalkParams", "The paper's walk engine parameters (walk/walk_params.h).")
      .def(py::init<>())
      .def_property_readonly("robot_type", [](const walk::WalkParams& p) { return p.robot_type; })
      .def("to_yaml", [](const walk::WalkParams& p) { return loop::WalkParamsToYaml(p); });
  m.def("load_walk_params", &loop::LoadWalkParams, py::arg("yaml_path"));

  py::class_<loop::Scenario>(m, "Scenario", "A walking experiment (tools/loop/scenario.h).")
      .def_property_readonly("name", [](const loop::Scenario& s) { return s.name; })
      .def_property_readonly("seconds", [](const loop::Scenario& s) { return s.seconds; })
      .def_property_readonly("source_path", [](const loop::Scenario& s) { return s.source_path; })
      .def("params_path",
           [](const loop::Scenario& s, const std::string& configs) { return loop::ParamsPath(s, configs); });
  m.def("load_scenario", &loop::LoadScenario, py::arg("yaml_path"));
  m.def("scenario_path", &loop::ScenarioPath, py::arg("configs_dir"), py::arg("name"));
  m.def("config_file_path", &loop::ConfigFilePath, py::arg("configs_dir"), py::arg("name"));

  py::class_<loop::NoiseConfig>(m, "NoiseConfig", "Sensor and beam noise (configs/noise_ga.yaml).");
  m.def("load_noise", &loop::LoadNoiseConfig, py::arg("yaml_path"));
  m.def("apply_noise", [](const loop::NoiseConfig& noise, sim::WorldConfig world, loop::Scenario scenario) {
    loop::ApplyNoise(noise, world, scenario);
    return py::make_tuple(world, scenario);
  });

  py::class_<sim::WorldState>(m, "WorldState", "A world's whole state from World.save_state (sim/world_state.h).")
      .def_property_readonly("step_count", [](const sim::WorldState& s) { return s.step_count; })
      .def_property_readonly("trajectory_hash", [](const sim::WorldState& s) { return s.trajectory_hash; })
      .def("__copy__", [](const sim::WorldState& s) { return sim::WorldState(s); })
      .def(
          "__deepcopy__", [](const sim::WorldState& s, py::dict) { return sim::WorldState(s); }, py::arg("memo"));

  py::class_<sim::World>(m, "World", "One simulated robot in its own ODE world (sim/world.h).")
      .def(py::init<ModelPtr, const sim::WorldConfig&, uint64_t>(), py::arg("model"), py::arg("config"),
           py::arg("seed") = 0)
      .def_property_readonly("joint_names",
                             [](const sim::World& w) {
                               std::vector<std::string> names;
                               for (int j : w.model().actuated_joints) names.push_back(w.model().joints[j].name);
                               return names;
                             })
      .def(
          "set_joint_targets",
          [](sim::World& w, const py::handle& angle, const py::handle& velocity) {
            const size_t n = w.model().actuated_joints.size();
            const std::vector<double> q = JointVector(angle, n, "joint targets (rad)");
            const std::vector<double> v = velocity.is_none()
                                              ? std::vector<double>{}
                                              : JointVector(velocity, n, "joint target velocities (rad/s)");
            w.SetJointTargets(q, v);
          },
          py::arg("angle_rad"), py::arg("velocity_radps") = py::none(),
          "Joint targets (rad, model order) for Timing 'ideal''s in-world servo; in 'simspark' timing use\n"
          "set_joint_velocities (or an AgentServo).")
      .def(
          "set_joint_velocities",
          [](sim::World& w, const py::handle& velocity) {
            w.SetJointVelocityCommands(
                JointVector(velocity, w.model().actuated_joints.size(), "joint velocities (rad/s)"));
          },
          py::arg("velocity_radps"), "SimSpark's effectors: joint velocities (rad/s), acting one cycle later.")
      .def(
          "apply_torso_force",
          [](sim::World& w, const py::handle& force) {
            const std::vector<double> f = JointVector(force, 3, "torso force (N)");
            w.ApplyTorsoForce(Eigen::Vector3d(f[0], f[1], f[2]));
          },
          py::arg("force_W"))
      .def(
          "step",
          [](sim::World& w, int steps) {
            if (steps < 1)
              throw py::value_error("naowalk: steps: expected an integer >= 1, got " + std::to_string(steps));
            sim::StepStatus status = sim::StepStatus::kOk;
            {
              py::gil_scoped_release release;
              for (int i = 0; i < steps && !w.dead(); ++i) status = w.Step();
            }
            return std::string(sim::ToString(status));
          },
          py::arg("steps") = 1,
          "Steps the world `steps` control periods (0.02 s each) with the last commands; returns the last\n"
          "status: ok, fell, non_finite, ode_error or bad_command. Releases the GIL.")
      .def(
          "beam",
          [](sim::World& w, double x, double y, double yaw, const py::handle& joints, double torso_z) {
            sim::BeamPose pose;
            pose.x_m = x;
            pose.y_m = y;
            pose.yaw_rad = yaw;
            pose.torso_z_m = torso_z;
            if (!joints.is_none())
              pose.joint_angle_rad = JointVector(joints, w.model().actuated_joints.size(), "beam joint angles (rad)");
            for (double v : {x, y, yaw, torso_z})
              if (!std::isfinite(v)) throw py::value_error("naowalk: beam: expected finite x, y, yaw, torso_z");
            w.Beam(pose);
          },
          py::arg("x_m") = 0.0, py::arg("y_m") = 0.0, py::arg("yaw_rad") = 0.0, py::arg("joint_angle_rad") = py::none(),
          py::arg("torso_z_m") = -1.0,
          "Puts the robot at (x, y, yaw) with the given joint angles and zero velocity; torso_z < 0 lowers it\n"
          "onto the ground. Resets the trajectory hash.")
      .def_property_readonly(
          "sensors", [](py::object self) { return SensorViews(self.cast<const sim::World&>().sensors(), self); },
          "What the robot perceives: a dict of live read-only numpy views (no copy; they change when the\n"
          "world steps, copy to keep).")
      .def(
          "ground_truth",
          [](const sim::World& w) {
            const sim::GroundTruth truth = w.ground_truth();
            return GroundTruthDict(truth);
          },
          "Exact torso, COM and feet state (copies).")
      .def("save_state", &sim::World::SaveState,
           "The whole simulation state, bit for bit (a WorldState, a copy): bodies, servo timing, sensor\n"
           "history and noise, time, fall flag.")
      .def(
          "restore_state",
          [](sim::World& w, const sim::WorldState& state) {
            py::gil_scoped_release release;
            w.RestoreState(state);
          },
          py::arg("state"),
          "Continues from a saved state exactly as the saving world would. The state must come from a world\n"
          "of an equal model and configuration: otherwise ModelError or ConfigError naming the difference.")
      .def_property_readonly("time_s", &sim::World::time_s)
      .def_property_readonly("fallen", &sim::World::fallen)
      .def_property_readonly("dead", &sim::World::dead)
      .def_property_readonly("trajectory_hash", &sim::World::trajectory_hash)
      .def_property_readonly("timing",
                             [](const sim::World& w) { return std::string(sim::ToString(w.config().timing)); });

  py::class_<loop::ServoStage>(
      m, "AgentServo",
      "The loop's servo stage, a SimSpark agent's joint servo: targets -> velocities (tools/loop/servo_stage.h).")
      .def(py::init([](const ModelPtr& model, double kp, bool latency_compensation) {
             return loop::ServoStage(*model, loop::ServoSettings{kp, latency_compensation});
           }),
           py::arg("model"), py::arg("kp_per_s") = 40.0, py::arg("latency_compensation") = true)
      .def("reset", &loop::ServoStage::Reset)
      .def("compute", [](loop::ServoStage& s, const py::handle& q, const py::handle& target) {
        const size_t n = s.in_flight().size();
        std::vector<double> v(n, 0.0);
        s.Compute(JointVector(q, n, "perceived angles (rad)"), JointVector(target, n, "joint targets (rad)"), v);
        return py::array_t<double>(static_cast<py::ssize_t>(n), v.data());
      });

  m.def(
      "run_scenario",
      [](const ModelPtr& model, const sim::WorldConfig& config, const loop::Scenario& scenario,
         const walk::WalkParams& params, py::object controller, uint64_t seed, double seconds,
         const std::string& policy_path) {
        const std::shared_ptr<const loop::MlpPolicy> policy =
            policy_path.empty() ? nullptr : std::make_shared<const loop::MlpPolicy>(loop::MlpPolicy::Load(policy_path));
        loop::RunOptions options;
        options.seed = seed;
        options.seconds = seconds;
        loop::ClosedLoop closed_loop(model, config);
        // The scenario's "params" steps take the walk parameters' step, whoever controls.
        const loop::Scenario resolved = loop::ResolveParamsSteps(scenario, params);
        loop::RunSummary summary;
        const auto start = std::chrono::steady_clock::now();
        if (controller.is_none() || py::isinstance<py::str>(controller)) {
          const std::string name = controller.is_none() ? "paper" : controller.cast<std::string>();
          const std::unique_ptr<loop::Controller> named = loop::MakeController(name, *model, params, policy);
          py::gil_scoped_release release;
          summary = closed_loop.Run(resolved, *named, options);
        } else {
          if (policy)
            throw py::value_error("naowalk: policy: expected a named controller (paper) under it, got an object");
          PythonController python(controller, *model, params);
          py::gil_scoped_release release;
          summary = closed_loop.Run(resolved, python, options);
        }
        return SummaryDict(summary, config,
                           std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
                           policy.get());
      },
      py::arg("model"), py::arg("config"), py::arg("scenario"), py::arg("params"), py::arg("controller") = py::none(),
      py::arg("seed") = 1, py::arg("seconds") = -1.0, py::arg("policy") = "",
      "Runs a scenario closed loop (tools/loop/closed_loop.h) with a named controller (None: \"paper\";\n"
      "naowalk.controller_names()) or a Python object with tick(sensors, command) -> joint targets; returns\n"
      "the summary dict. Releases the GIL (the Python controller takes it for each tick).");
  m.def("controller_names", &loop::ControllerNames, "The controllers run_scenario takes by name.");

  py::class_<loop::MlpPolicy, std::shared_ptr<loop::MlpPolicy>>(
      m, "MlpPolicy", "A policy file (tools/loop/mlp_policy.h) as naowalk's C++ evaluates it.")
      .def_property_readonly("observation_size", &loop::MlpPolicy::observation_size)
      .def_property_readonly("action_size", &loop::MlpPolicy::action_size)
      .def_property_readonly("task", &loop::MlpPolicy::task)
      .def_property_readonly("residual", &loop::MlpPolicy::residual)
      .def_property_readonly("episode_seconds", &loop::MlpPolicy::episode_seconds)
      .def_property_readonly("format_version", &loop::MlpPolicy::format_version)
      .def_property_readonly(
          "task_settings",
          [](const loop::MlpPolicy& p) {
            py::dict settings;
            for (const auto& [name, value] : p.task_settings()) settings[py::str(name)] = value;
            return settings;
          },
          "naowalk-policy-2: the task's settings by name.")
      .def(
          "evaluate",
          [](const loop::MlpPolicy& p, const py::array_t<double, py::array::c_style | py::array::forcecast>& obs) {
            if (obs.ndim() != 1 || obs.shape(0) != p.observation_size())
              throw py::value_error("naowalk: MlpPolicy.evaluate: expected an observation of " +
                                    std::to_string(p.observation_size()) + " numbers, got shape (" +
                                    std::to_string(obs.ndim() ? obs.shape(0) : 0) + (obs.ndim() > 1 ? ", ...)" : ")"));
            py::array_t<double> action(p.action_size());
            loop::MlpWorkspace workspace = p.MakeWorkspace();
            p.Evaluate(obs.data(), action.mutable_data(), workspace);
            return action;
          },
          py::arg("observation"), "The action for one observation, in double precision.");
  m.def(
      "load_policy",
      [](const std::string& path) { return std::make_shared<loop::MlpPolicy>(loop::MlpPolicy::Load(path)); },
      py::arg("path"), "Reads a policy file (naowalk-policy-1 or -2 YAML).");

  m.def(
      "run_agent",
      [](const ModelPtr& model, const std::string& joint_map_path, const loop::Scenario& scenario,
         const walk::WalkParams& params, py::object controller, const std::string& host, int port, int monitor_port,
         bool trainer, double seconds, double settle_s, double timeout_s, const std::string& team, int unum,
         bool require_ground_truth, int walks, int robot_type, const std::string& policy_path) {
        agent::AgentOptions options;
        options.host = host;
        options.port = port;
        options.monitor_port = monitor_port;
        options.trainer = trainer;
        options.seconds = seconds >= 0 ? seconds : scenario.seconds;
        options.settle_s = settle_s;
        options.timeout_s = timeout_s;
        options.team = team;
        options.unum = unum;
        options.robot_type = robot_type >= 0 ? robot_type : params.robot_type;
        options.require_ground_truth = require_ground_truth;
        if (walks < 1)
          throw py::value_error("naowalk: run_agent: walks: expected 1 or more, got " + std::to_string(walks));
        if (walks > 1 && !trainer)
          throw py::value_error("naowalk: run_agent: walks: expected 1 without the trainer, got " +
                                std::to_string(walks));
        const std::vector<agent::AgentJoint> joints =
            agent::MapJoints(*model, loop::LoadJointMap(joint_map_path), joint_map_path);
        const loop::Scenario resolved = loop::ResolveParamsSteps(scenario, params);
        const std::shared_ptr<const loop::MlpPolicy> policy =
            policy_path.empty() ? nullptr : std::make_shared<const loop::MlpPolicy>(loop::MlpPolicy::Load(policy_path));
        std::unique_ptr<loop::Controller> owned;
        if (controller.is_none() || py::isinstance<py::str>(controller)) {
          owned = loop::MakeController(controller.is_none() ? "paper" : controller.cast<std::string>(), *model, params,
                                       policy);
        } else {
          if (policy)
            throw py::value_error("naowalk: policy: expected a named controller (paper) under it, got an object");
          owned = std::make_unique<PythonController>(controller, *model, params);
        }
        if (!trainer) {
          std::string problem;
          {
            py::gil_scoped_release release;
            problem = agent::OwnHalfProblem(model, resolved, *owned, options.seconds);
          }
          if (!problem.empty()) throw py::value_error("naowalk: run_agent: trainer=False: " + problem);
        }
        agent::AgentSession session(*model, joints, options);
        py::list summaries;
        for (int k = 0; k < walks; ++k) {
          agent::AgentResult result;
          const auto start = std::chrono::steady_clock::now();
          {
            py::gil_scoped_release release;
            result = session.Run(resolved, *owned);
          }
          const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
          if (result.status == agent::AgentStatus::kNotConnected && k == 0)
            throw py::value_error("naowalk: run_agent: " + result.error);
          summaries.append(py::module_::import("json").attr("loads")(
              agent::AgentReport(result, options, wall, loop::RecordPolicy(policy.get())).ToJson()));
        }
        return walks == 1 ? py::object(summaries[0]) : py::object(summaries);
      },
      py::arg("model"), py::arg("joint_map_path"), py::arg("scenario"), py::arg("params"),
      py::arg("controller") = py::none(), py::arg("host") = "127.0.0.1", py::arg("port") = 3100,
      py::arg("monitor_port") = 3200, py::arg("trainer") = true, py::arg("seconds") = -1.0, py::arg("settle_s") = 2.0,
      py::arg("timeout_s") = 5.0, py::arg("team") = "naowalk", py::arg("unum") = 1,
      py::arg("require_ground_truth") = false, py::arg("walks") = 1, py::arg("robot_type") = -1, py::arg("policy") = "",
      "Plays a scenario on an rcssserver3d (tools/agent/agent_run.h) and returns naowalk agent --json's\n"
      "summary dict (a list of them for walks > 1). Releases the GIL (a Python controller takes it per tick).");

  py::class_<envs::TaskSettings>(m, "TaskSettings")
      .def(py::init<>())
      .def_readwrite("episode_seconds", &envs::TaskSettings::episode_seconds)
      .def_readwrite("residual_scale_rad", &envs::TaskSettings::residual_scale_rad)
      .def_readwrite("effort_weight", &envs::TaskSettings::effort_weight)
      .def_readwrite("fall_penalty", &envs::TaskSettings::fall_penalty)
      .def_readwrite("tilt_weight", &envs::TaskSettings::tilt_weight)
      .def_readwrite("angular_rate_weight", &envs::TaskSettings::angular_rate_weight)
      .def_readwrite("residual_joints", &envs::TaskSettings::residual_joints)
      .def_readwrite("step_scale_x_m", &envs::TaskSettings::step_scale_x_m)
      .def_readwrite("step_scale_y_m", &envs::TaskSettings::step_scale_y_m)
      .def_readwrite("step_scale_theta_rad", &envs::TaskSettings::step_scale_theta_rad)
      .def_readwrite("push_min_ns", &envs::TaskSettings::push_min_ns)
      .def_readwrite("push_max_ns", &envs::TaskSettings::push_max_ns)
      .def_readwrite("push_earliest_s", &envs::TaskSettings::push_earliest_s)
      .def_readwrite("push_direction_deg", &envs::TaskSettings::push_direction_deg)
      .def_readwrite("push_direction_spread_deg", &envs::TaskSettings::push_direction_spread_deg)
      .def_readwrite("push_latest_s", &envs::TaskSettings::push_latest_s)
      .def_readwrite("push_duration_s", &envs::TaskSettings::push_duration_s)
      .def_property(
          "residual", [](const envs::TaskSettings& s) { return std::string(envs::ToString(s.residual)); },
          [](envs::TaskSettings& s, const std::string& r) { s.residual = envs::ParseResidual(r); })
      .def_property(
          "task", [](const envs::TaskSettings& s) { return std::string(envs::ToString(s.task)); },
          [](envs::TaskSettings& s, const std::string& t) { s.task = envs::ParseTask(t); })
      .def(
          "set_run_setting",
          [](envs::TaskSettings& s, const std::string& name, double value) {
            loop::SetRunSetting(s.run, name, value);
            loop::CheckRunSettings(s.run);
          },
          py::arg("name"), py::arg("value"), "Sets one of the run task's settings (run_setting_table()).")
      .def(
          "run_setting",
          [](const envs::TaskSettings& s, const std::string& name) { return loop::GetRunSetting(s.run, name); },
          py::arg("name"));
  m.def(
      "run_setting_table",
      [] {
        py::list table;
        const loop::RunSettings defaults;
        for (const loop::TaskSetting& s : loop::RunSettingTable()) {
          py::dict row;
          row["name"] = s.name;
          row["default"] = defaults.*s.member;
          row["min"] = s.min;
          row["max"] = s.max;
          row["unit"] = s.unit;
          row["meaning"] = s.meaning;
          table.append(row);
        }
        return table;
      },
      "The run task's settings (tools/loop/run_task.h): name, default, min, max, unit, meaning.");

  auto make_spec = [](const ModelPtr& model, const sim::WorldConfig& world, const loop::Scenario& scenario,
                      const walk::WalkParams& params, const envs::TaskSettings& settings) {
    return envs::EnvSpec{model, world, scenario, params, settings};
  };

  py::class_<envs::WalkEnv>(m, "WalkEnv", "One learning environment (tools/python/walk_env.h).")
      .def(py::init([make_spec](const ModelPtr& model, const sim::WorldConfig& world, const loop::Scenario& scenario,
                                const walk::WalkParams& params, const envs::TaskSettings& settings) {
             return std::make_unique<envs::WalkEnv>(make_spec(model, world, scenario, params, settings));
           }),
           py::arg("model"), py::arg("world"), py::arg("scenario"), py::arg("params"), py::arg("settings"))
      .def_property_readonly("observation_size", &envs::WalkEnv::observation_size)
      .def_property_readonly("action_size", &envs::WalkEnv::action_size)
      .def_property_readonly("action_low", [](const envs::WalkEnv& e) { return ToArray(e.action_low()); })
      .def_property_readonly("action_high", [](const envs::WalkEnv& e) { return ToArray(e.action_high()); })
      .def_property_readonly("observation_names", &envs::WalkEnv::ObservationNames)
      .def_property_readonly("action_joints", &envs::WalkEnv::action_joints)
      .def_property_readonly("action_names", &envs::WalkEnv::action_names)
      .def(
          "reset",
          [](envs::WalkEnv& e, std::optional<uint64_t> seed) {
            py::array_t<float> obs(e.observation_size());
            float* o = obs.mutable_data();
            {
              py::gil_scoped_release release;
              e.Reset(seed, o);
            }
            return obs;
          },
          py::arg("seed") = py::none())
      .def(
          "step",
          [](envs::WalkEnv& e, const py::handle& action) {
            auto a = FloatArray(action, {e.action_size()}, "Env.step action");
            e.CheckAction(a.data());
            if (e.episode_over())
              throw py::value_error("naowalk: Env.step: expected reset() after the episode ended, got step()");
            py::array_t<float> obs(e.observation_size());
            float* o = obs.mutable_data();
            envs::StepResult r;
            {
              py::gil_scoped_release release;
              r = e.Step(a.data(), o);
            }
            return py::make_tuple(obs, r.reward, r.terminated, r.truncated);
          },
          py::arg("action"), "(obs, reward, terminated, truncated); raises before anything changes for a bad action.")
      .def("info", &EnvInfo)
      .def(
          "run_zero_action_steps",
          [](envs::WalkEnv& e, long steps) {
            std::vector<float> action(e.action_size(), 0.0f), obs(e.observation_size());
            if (e.spec().settings.task == envs::Task::kWalkDirect) {
              const std::vector<double> q = e.world().sensors().joint_angle_rad;
              for (int i = 0; i < e.action_size(); ++i) action[i] = static_cast<float>(q[i]);
            }
            py::gil_scoped_release release;
            for (long k = 0; k < steps; ++k) {
              const envs::StepResult r = e.Step(action.data(), obs.data());
              if (r.terminated || r.truncated) e.Reset(std::nullopt, obs.data());
            }
          },
          py::arg("steps"), "Benchmark aid: `steps` steps in C++ with a zero residual, resetting at episode ends.")
      .def_property_readonly("world", &envs::WalkEnv::world, py::return_value_policy::reference_internal);

  py::class_<envs::VectorWalkEnv>(m, "VectorWalkEnv", "n WalkEnvs on a thread pool (tools/python/vector_env.h).")
      .def(
          py::init([make_spec](const ModelPtr& model, const sim::WorldConfig& world, const loop::Scenario& scenario,
                               const walk::WalkParams& params, const envs::TaskSettings& settings, int n, int threads) {
            return std::make_unique<envs::VectorWalkEnv>(make_spec(model, world, scenario, params, settings), n,
                                                         threads);
          }),
          py::arg("model"), py::arg("world"), py::arg("scenario"), py::arg("params"), py::arg("settings"), py::arg("n"),
          py::arg("threads"))
      .def_property_readonly("count", &envs::VectorWalkEnv::count)
      .def_property_readonly("threads", &envs::VectorWalkEnv::threads)
      .def("env", &envs::VectorWalkEnv::env, py::return_value_policy::reference_internal, py::arg("index"))
      .def(
          "reset",
          [](envs::VectorWalkEnv& v, std::optional<uint64_t> seed) {
            py::array_t<float> obs(
                {static_cast<py::ssize_t>(v.count()), static_cast<py::ssize_t>(v.env(0).observation_size())});
            float* o = obs.mutable_data();
            {
              py::gil_scoped_release release;
              v.Reset(seed, o);
            }
            return obs;
          },
          py::arg("seed") = py::none())
      .def(
          "step",
          [](envs::VectorWalkEnv& v, const py::handle& actions) {
            const py::ssize_t n = v.count(), obs_size = v.env(0).observation_size();
            auto a = FloatArray(actions, {n, v.env(0).action_size()}, "VectorEnv.step actions");
            v.CheckActions(a.data());
            py::array_t<float> obs({n, obs_size}), final_obs({n, obs_size});
            py::array_t<double> reward(n), final_return(n), final_distance(n);
            py::array_t<bool> terminated(n), truncated(n);
            py::array_t<int> final_length(n);
            std::fill(final_obs.mutable_data(), final_obs.mutable_data() + n * obs_size, 0.0f);
            std::fill(final_return.mutable_data(), final_return.mutable_data() + n, 0.0);
            std::fill(final_distance.mutable_data(), final_distance.mutable_data() + n, 0.0);
            std::fill(final_length.mutable_data(), final_length.mutable_data() + n, 0);
            const envs::BatchOutput out{obs.mutable_data(),          reward.mutable_data(),
                                        terminated.mutable_data(),   truncated.mutable_data(),
                                        final_obs.mutable_data(),    final_return.mutable_data(),
                                        final_length.mutable_data(), final_distance.mutable_data()};
            {
              py::gil_scoped_release release;
              v.Step(a.data(), out);
            }
            return py::make_tuple(obs, reward, terminated, truncated, final_obs, final_return, final_length,
                                  final_distance);
          },
          py::arg("actions"));

  m.attr("__version__") = NAOWALK_VERSION;
#ifdef NAOWALK_HAVE_RENDER
  m.attr("has_renderer") = true;
  py::class_<render::Renderer>(m, "Renderer", "Off-screen OSMesa renderer (sim/render/renderer.h).")
      .def(py::init([](int width, int height, const std::string& camera, bool overlays) {
             render::RenderOptions options;
             options.width = width;
             options.height = height;
             options.camera = render::ParseCameraMode(camera);
             options.draw_overlays = overlays;
             options.draw_hud = overlays;
             return std::make_unique<render::Renderer>(options);
           }),
           py::arg("width") = 640, py::arg("height") = 480, py::arg("camera") = "follow", py::arg("overlays") = true)
      .def(
          "render",
          [](render::Renderer& r, const sim::World& world, const std::string& phase, double speed_x_mps) {
            sim::SceneSnapshot scene = world.Snapshot();
            scene.overlay.phase = phase;
            scene.overlay.speed_x_mps = speed_x_mps;
            render::Image image;
            {
              py::gil_scoped_release release;
              image = r.Render(scene);
            }
            py::array_t<uint8_t> rgb({image.height, image.width, 3});
            std::copy(image.rgb.begin(), image.rgb.end(), rgb.mutable_data());
            return rgb;
          },
          py::arg("world"), py::arg("phase") = "", py::arg("speed_x_mps") = 0.0,
          "The world as an (height, width, 3) uint8 RGB array, top row first.");
#else
  m.attr("has_renderer") = false;
#endif
}
