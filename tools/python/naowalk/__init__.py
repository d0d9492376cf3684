"""naowalk in Python: the simulated Nao, the closed loop and Gymnasium-style environments.

    import naowalk
    world = naowalk.World(robot=0)                 # nao_type0, SimSpark's physics and timing
    summary = naowalk.run_scenario("forward", params="walk_forward.yaml")
    env = naowalk.Env("walk-residual")             # Gymnasium API: reset(), step(), spaces
    vec = naowalk.VectorEnv(8, "walk-residual", threads=2)

Data (models/, configs/) is found relative to this package: <prefix>/share/naowalk when
installed, build/share/naowalk (links to the source tree) in the build tree. Names such as
"forward" or "walk_forward.yaml" are looked up there; paths are used as given.

Errors raise ValueError (ConfigError and ModelError are subclasses) or TypeError with
naowalk's message. world.save_state() returns a WorldState from which world.restore_state(state), or
another World of the same robot and config, continues bit for bit.
"""
import os as _os

from . import _core
from ._core import (AgentServo, ConfigError, ModelError, MlpPolicy, RobotModel, WalkParams,  # noqa: F401
                    WorldConfig, WorldState, __version__, controller_names, has_renderer, load_policy)

__all__ = ["World", "Env", "VectorEnv", "run_scenario", "run_agent", "load_robot", "load_world_config", "load_walk_params",
           "load_scenario", "data_dir", "ConfigError", "ModelError", "AgentServo", "WorldState",
           "controller_names", "has_renderer", "load_policy", "MlpPolicy"]


def _find_data_dir():
    here = _os.path.dirname(_os.path.abspath(__file__))
    tried = []
    directory = here
    for _ in range(6):
        directory = _os.path.dirname(directory)
        candidate = _os.path.join(directory, "share", "naowalk")
        tried.append(candidate)
        if _os.path.isdir(_os.path.join(candidate, "configs")) and _os.path.isdir(_os.path.join(candidate, "models")):
            return candidate
    raise ImportError("naowalk: expected models/ and configs/ in share/naowalk above " + here + ", got none in "
                      + ", ".join(tried) + "; reinstall with cmake --install")


_DATA_DIR = _find_data_dir()


def data_dir():
    """The directory holding naowalk's models/ and configs/."""
    return _DATA_DIR


def _config_path(name):
    """A path as given, else a bare file name in the data directory's configs/ (".yaml" added
    when it has no extension), as the CLI's --params, --noise and --config resolve it."""
    return _core.config_file_path(_os.path.join(_DATA_DIR, "configs"), name)


def load_robot(robot=0):
    """A RobotModel: robot type 0-4 (models/nao_type<N>.urdf), a URDF path, or a RobotModel."""
    if isinstance(robot, RobotModel):
        return robot
    if isinstance(robot, bool) or not isinstance(robot, (int, str, _os.PathLike)):
        raise TypeError("naowalk: robot: expected a robot type 0-4, a URDF path or a RobotModel, got "
                        + type(robot).__name__)
    if isinstance(robot, int):
        if not 0 <= robot <= 4:
            raise ValueError("naowalk: robot: expected a robot type 0-4, got %d" % robot)
        robot = _os.path.join(_DATA_DIR, "models", "nao_type%d.urdf" % robot)
    return _core.load_robot_model(_os.fspath(robot))


def load_world_config(config=None, timing=None):
    """A WorldConfig: None (SimSpark's defaults), a YAML path or a WorldConfig; `timing` overrides
    the agent timing ("simspark" or "ideal")."""
    if config is None:
        result = WorldConfig()
    elif isinstance(config, WorldConfig):
        result = config
    else:
        result = _core.load_world_config(_config_path(_os.fspath(config)))
    if timing is not None:
        result.timing = timing
    return result


def load_walk_params(params="walk_forward.yaml"):
    """WalkParams from a file name in configs/ or a path (or WalkParams as given)."""
    if isinstance(params, WalkParams):
        return params
    return _core.load_walk_params(_config_path(_os.fspath(params)))


def load_scenario(scenario="forward"):
    """A Scenario: a name of configs/scenarios (forward, omni, ...) or a YAML path."""
    if isinstance(scenario, _core.Scenario):
        return scenario
    scenario = _os.fspath(scenario)
    if _os.path.sep in scenario or scenario.endswith(".yaml"):
        return _core.load_scenario(scenario)
    return _core.load_scenario(_core.scenario_path(_os.path.join(_DATA_DIR, "configs"), scenario))


def _apply_noise(noise, config, scenario):
    if noise is None:
        return config, scenario
    return _core.apply_noise(_core.load_noise(_config_path(_os.fspath(noise))), config, scenario)


class World(_core.World):
    """One simulated Nao in its own ODE world (sim/world.h).

    World(robot=0, config=None, seed=0, timing=None): robot type or URDF, world YAML or None
    for SimSpark's defaults, the sensor-noise seed. Step with set_joint_velocities() (SimSpark
    timing) or set_joint_targets() (ideal timing), then step(n). `sensors` gives live numpy views.
    """

    def __init__(self, robot=0, config=None, seed=0, timing=None):
        self.model = load_robot(robot)
        super().__init__(self.model, load_world_config(config, timing), seed)


def run_scenario(scenario="forward", controller=None, params=None, robot=None, config=None, noise=None, seed=1,
                 seconds=-1.0, timing=None, policy=None):
    """Runs a scenario closed loop in C++ and returns its summary dict (as `naowalk walk --json`).

    controller: a name of naowalk.controller_names() ("paper", the default with None, or "stand"),
    or an object with tick(sensors, command) -> joint targets (rad, model order) and optional
    initial_pose() and reset(); its targets go through the loop's servo stage, as the paper's do. command is the loop's StepCommand as a dict: walk (bool), step_x_m, step_y_m,
    step_theta_rad (the body displacement per step, m, m, rad), a scenario's `params` steps taken
    from params. params: walk parameters (default: the scenario's `params:`). robot: defaults to
    the params' robot_type. noise: e.g. "noise_ga.yaml". policy: a policy file (naowalk-policy-1) whose
    learned residual rides on the paper engine. Releases the GIL while it runs.
    """
    scenario = load_scenario(scenario)
    if params is None:
        params = scenario.params_path(_os.path.join(_DATA_DIR, "configs"))
    params = load_walk_params(params)
    model = load_robot(params.robot_type if robot is None else robot)
    world_config, scenario = _apply_noise(noise, load_world_config(config, timing), scenario)
    return _core.run_scenario(model, world_config, scenario, params, controller, seed, seconds, _policy_path(policy))


def _policy_path(policy):
    """A policy file's path: a path as given, or a name in configs/ (policies/push_residual.yaml)."""
    return "" if policy is None else _config_path(_os.fspath(policy))


def run_agent(scenario="forward", controller=None, params=None, host="127.0.0.1", port=3100, seconds=-1.0, robot=None,
              monitor_port=3200, trainer=True, settle_s=2.0, timeout_s=5.0, team="naowalk", unum=1,
              require_ground_truth=False, walks=1, policy=None):
    """Plays a scenario on a real rcssserver3d, as `naowalk agent`, and returns its summary dict
    (the keys of `naowalk agent --json`; a list of them, one per walk, for walks > 1).

    controller, params, robot and seconds as in run_scenario: a named controller or an object with
    tick(sensors, command); its targets go through the agent-side servo stage, as in the world.
    trainer: place the robot through the monitor port (monitor_port) in play mode PlayOn; False
    plays the player protocol alone (the beam) and refuses a scenario that leaves the own half.
    walks: walks on one connection, each placed again by the trainer. policy: a policy file
    (naowalk-policy-1) whose residual rides on the named controller, as in run_scenario. Raises ValueError when no
    server answers; a fault during a walk is the summary's status and error.
    """
    scenario = load_scenario(scenario)
    if params is None:
        params = scenario.params_path(_os.path.join(_DATA_DIR, "configs"))
    params = load_walk_params(params)
    if robot is not None and (isinstance(robot, bool) or not isinstance(robot, int) or not 0 <= robot <= 4):
        raise ValueError("naowalk: run_agent: robot: expected a robot type 0-4 (the server's), got %r" % (robot,))
    robot_type = params.robot_type if robot is None else robot
    return _core.run_agent(load_robot(robot_type), _os.path.join(_DATA_DIR, "models", "nao_joint_map.csv"), scenario,
                           params, controller, host, port, monitor_port, trainer, seconds, settle_s, timeout_s, team,
                           unum, require_ground_truth, walks, robot_type, _policy_path(policy))


from .env import Env, VectorEnv, TASKS, RESIDUALS, SAGITTAL_LEG_JOINTS, LEG_JOINTS  # noqa: E402,F401

try:  # Gymnasium's registry, when gymnasium is installed (Debian has none).
    import gymnasium as _gymnasium

    for _task in TASKS:
        _id = "naowalk/%s-v0" % _task
        if _id not in _gymnasium.registry:
            _gymnasium.register(id=_id, entry_point="naowalk.env:Env", kwargs={"task": _task})
except ImportError:
    pass
