"""Gymnasium-style environments of the simulated Nao; the task logic runs in C++
(tools/python/walk_env.h), this layer only adapts it to Gymnasium's API.

Tasks (observation, action, reward, termination: see TASKS and the README):
  walk-residual  the paper's engine walks (params from configs/walk_forward.yaml by default);
                 the action in [-1, 1]^k is a bounded residual, chosen by `residual`:
                 "joints" (default): residual_scale_rad * action is added to the targets of its k
                   residual_joints (default: all 22; SAGITTAL_LEG_JOINTS are 6, LEG_JOINTS 10);
                 "step": the 3 components times (step_scale_x_m, step_scale_y_m,
                   step_scale_theta_rad) = (0.03 m, 0.03 m, 0.1 rad) are added to the step command
                   (step_x_m, step_y_m, step_theta_rad) the engine gets each tick;
                 "step+joints": the 3 step components, then the joint residuals.
  push-residual  walk-residual with one push per episode: a horizontal force on the torso for
                 push_duration_s (0.1 s), at a time in [push_earliest_s, push_latest_s] (2-5 s),
                 of an impulse in [push_min_ns, push_max_ns] (0.5-4 N s) and a direction in
                 [0, 360) deg (or push_direction_deg +- push_direction_spread_deg), all drawn from
                 the episode seed; info()["push"] says which.
  walk-direct    the action is the 22 joint targets (rad, within the joint limits).
  run            from the stand pose (scenario "run", walk_forward_ga.yaml's stand), go as far
                 forward as possible in 10 s: the action in [-1, 1]^18 moves the arm and leg
                 joints but the hip yaw-pitch from the stand, action_scale_rad per unit, on a
                 clock of stride_period_s; the observation is what an agent perceives from a stock
                 server and the clock (tools/loop/run_task.h). Its settings: RUN_SETTINGS.
Reward options of the residual tasks: effort_weight, fall_penalty, and the dense balance terms
tilt_weight and angular_rate_weight (the torso's squared tilt and roll and pitch rate; 0).
"""

import numpy as np

from . import _core

try:
    import gymnasium as _gym
    from gymnasium.spaces import Box
    _EnvBase = _gym.Env
except ImportError:  # Debian has no gymnasium: the same API without it.
    _gym = None
    from .spaces import Box
    _EnvBase = object

TASKS = {
    "walk-residual": "the paper's engine walks forward; action = bounded offsets of its joint targets",
    "push-residual": "walk-residual with a random push in every episode; recover and keep walking",
    "walk-direct": "action = the joint targets themselves (rad)",
    "run": "from standing, as far forward as possible in 10 s; action = joint offsets from the stand on a clock",
}
# The run task's settings, from its one table in C++ (tools/loop/run_task.h): name -> row with
# default, min, max, unit and meaning.
RUN_SETTINGS = {row["name"]: row for row in _core.run_setting_table()}

_SETTINGS = ("episode_seconds", "residual", "residual_scale_rad", "step_scale_x_m", "step_scale_y_m",
             "step_scale_theta_rad", "effort_weight", "fall_penalty", "tilt_weight", "angular_rate_weight",
             "residual_joints", "push_min_ns", "push_max_ns", "push_earliest_s", "push_latest_s", "push_duration_s",
             "push_direction_deg", "push_direction_spread_deg")
RESIDUALS = ("joints", "step", "step+joints")
# The sagittal leg joints: a residual there changes the stride, not the lateral balance.
SAGITTAL_LEG_JOINTS = ["LHipPitch", "LKneePitch", "LAnklePitch", "RHipPitch", "RKneePitch", "RAnklePitch"]
# Every leg joint but the shared hip yaw-pitch: sagittal and lateral balance (ankle, hip and step).
LEG_JOINTS = ["LHipRoll", "LHipPitch", "LKneePitch", "LAnklePitch", "LAnkleRoll",
              "RHipRoll", "RHipPitch", "RKneePitch", "RAnklePitch", "RAnkleRoll"]


def _spec(task, robot=None, params=None, scenario=None, config=None, timing=None, noise=None, **settings):
    """Loads everything a WalkEnv needs; unknown options are errors."""
    import naowalk

    if params is None:
        params = "walk_forward_ga.yaml" if task == "run" else "walk_forward.yaml"
    if scenario is None:
        scenario = "run" if task == "run" else "forward"
    task_settings = _core.TaskSettings()
    task_settings.task = task
    for key, value in settings.items():
        if key in RUN_SETTINGS:
            if task != "run":
                raise TypeError("naowalk: Env: %s: expected it with task='run' only, got task=%r" % (key, task))
            try:
                task_settings.set_run_setting(key, float(value))
            except ValueError as e:
                raise ValueError("naowalk: Env: " + str(e)) from None
            continue
        if key not in _SETTINGS:
            raise TypeError("naowalk: Env: unknown option %r; expected one of robot, params, scenario, config, "
                            "timing, noise, render_mode, render_size, camera, %s" % (key, ", ".join(_SETTINGS + tuple(RUN_SETTINGS))))
        if key == "residual_joints":
            if value is None:
                continue
            if isinstance(value, str) or not all(isinstance(name, str) for name in value):
                raise TypeError("naowalk: Env: residual_joints: expected a list of joint names, got %r" % (value,))
            task_settings.residual_joints = list(value)
        elif key == "residual":
            if value not in RESIDUALS:
                raise ValueError("naowalk: Env: residual: expected one of %s, got %r" % (", ".join(RESIDUALS), value))
            task_settings.residual = value
        else:
            setattr(task_settings, key, float(value))
    walk_params = naowalk.load_walk_params(params)
    model = naowalk.load_robot(walk_params.robot_type if robot is None else robot)
    world_config, scenario = naowalk._apply_noise(noise, naowalk.load_world_config(config, timing),
                                                  naowalk.load_scenario(scenario))
    return (model, world_config, scenario, walk_params, task_settings)


def _observation_space(size):
    return Box(low=-np.inf, high=np.inf, shape=(size,), dtype=np.float32)


class Env(_EnvBase):
    """One simulated Nao with Gymnasium's API.

    Env(task, robot=None, params="walk_forward.yaml", scenario="forward", config=None, timing=None,
        noise=None, episode_seconds=10, residual="joints", residual_scale_rad=0.05,
        step_scale_x_m=0.03, step_scale_y_m=0.03, step_scale_theta_rad=0.1, effort_weight=0.05,
        fall_penalty=5, tilt_weight=0, angular_rate_weight=0, residual_joints=None,
        push_min_ns=0.5, push_max_ns=4, push_earliest_s=2, push_latest_s=5, push_duration_s=0.1,
        push_direction_deg=0, push_direction_spread_deg=180 (push-residual),
        render_mode=None, render_size=(320, 240), camera="follow")

    reset(seed=None, options=None) -> (obs, info); step(action) -> (obs, reward, terminated,
    truncated, info); render() -> (H, W, 3) uint8 with render_mode="rgb_array". The same seed
    gives the same episode bit for bit; reset() without a seed continues the seed stream.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 50}

    def __init__(self, task="walk-residual", render_mode=None, render_size=(320, 240), camera="follow", **options):
        if task not in TASKS:
            raise ValueError("naowalk: Env: task: expected one of %s, got %r" % (", ".join(TASKS), task))
        if render_mode not in (None, "rgb_array"):
            raise ValueError("naowalk: Env: render_mode: expected None or 'rgb_array', got %r" % (render_mode,))
        self.task = task
        self.render_mode = render_mode
        self._render_size = tuple(render_size)
        self._camera = camera
        self._renderer = None
        self._spec_args = _spec(task, **options)
        self._core = _core.WalkEnv(*self._spec_args)
        self.observation_space = _observation_space(self._core.observation_size)
        self.action_space = Box(low=self._core.action_low, high=self._core.action_high, dtype=np.float32)
        self.observation_names = self._core.observation_names
        self.action_names = self._core.action_names  # step_x_m, step_y_m, step_theta_rad or joint names
        self.joint_names = self._spec_args[0].joint_names

    def reset(self, seed=None, options=None):
        if _gym is not None:
            super().reset(seed=seed)
        if seed is not None and (isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0):
            raise TypeError("naowalk: Env.reset: seed: expected None or an integer >= 0, got %r" % (seed,))
        if options:
            raise ValueError("naowalk: Env.reset: options: expected None (none are defined yet), got %r" % (options,))
        obs = self._core.reset(None if seed is None else int(seed))
        return obs, self._core.info()

    def step(self, action):
        obs, reward, terminated, truncated = self._core.step(action)
        return obs, reward, terminated, truncated, self._core.info()

    def render(self):
        if self.render_mode != "rgb_array":
            raise ValueError("naowalk: Env.render: expected render_mode='rgb_array' at construction, got %r"
                             % (self.render_mode,))
        if not _core.has_renderer:
            raise RuntimeError("naowalk: Env.render: this naowalk was built without the renderer "
                               "(install OSMesa and libpng: tools/scripts/install_deps.sh, then rebuild)")
        if self._renderer is None:
            self._renderer = _core.Renderer(self._render_size[0], self._render_size[1], self._camera)
        info = self._core.info()
        speed = info["distance_x_m"] / info["time_s"] if info["time_s"] > 0 else 0.0
        return self._renderer.render(self._core.world, self.task, speed)

    @property
    def world(self):
        """The underlying naowalk world (read-only use: sensors, ground_truth(), trajectory_hash)."""
        return self._core.world

    def close(self):
        self._renderer = None


class VectorEnv:
    """n environments stepped in C++ on `threads` threads with the GIL released.

    VectorEnv(n, task, threads=1, **options) with Env's options. reset(seed=None) seeds
    environment i with seed + i. step(actions (n, 22)) -> batched (obs, reward, terminated,
    truncated, info); an environment whose episode ends is reset in the same step: its row of
    obs is the new episode's first observation, info["final_observation"][i] its last one
    (valid where info["_final_observation"][i]), with info["episode_return"], ["episode_length"]
    and ["episode_distance_x_m"]. Results do not depend on the thread count.
    """

    metadata = {"autoreset_mode": "same-step"}

    def __init__(self, n, task="walk-residual", threads=1, **options):
        if task not in TASKS:
            raise ValueError("naowalk: VectorEnv: task: expected one of %s, got %r" % (", ".join(TASKS), task))
        self.task = task
        self.num_envs = int(n)
        self._core = _core.VectorWalkEnv(*_spec(task, **options), n=int(n), threads=int(threads))
        one = self._core.env(0)
        self.single_observation_space = _observation_space(one.observation_size)
        self.single_action_space = Box(low=one.action_low, high=one.action_high, dtype=np.float32)
        self.observation_space = Box(low=-np.inf, high=np.inf, shape=(self.num_envs, one.observation_size),
                                     dtype=np.float32)
        self.action_space = Box(low=np.tile(one.action_low, (self.num_envs, 1)),
                                high=np.tile(one.action_high, (self.num_envs, 1)), dtype=np.float32)
        self.threads = self._core.threads
        self.action_names = one.action_names

    def reset(self, seed=None, options=None):
        if options:
            raise ValueError("naowalk: VectorEnv.reset: options: expected None, got %r" % (options,))
        return self._core.reset(None if seed is None else int(seed)), {}

    def step(self, actions):
        obs, reward, terminated, truncated, final_obs, final_return, final_length, final_distance = \
            self._core.step(actions)
        done = terminated | truncated
        info = {}
        if done.any():
            info = {"final_observation": final_obs, "_final_observation": done, "episode_return": final_return,
                    "episode_length": final_length, "episode_distance_x_m": final_distance}
        return obs, reward, terminated, truncated, info

    def close(self):
        pass
