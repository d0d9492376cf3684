"""walk-residual with residual="step": the action moves the engine's step command."""
import numpy as np
import pytest

import naowalk


def walk(env, action, seed):
    """One episode with a constant action; returns the last info."""
    env.reset(seed=seed)
    while True:
        *_, terminated, truncated, info = env.step(action)
        if terminated or truncated:
            return info


def test_step_action_space_and_bounds():
    env = naowalk.Env(residual="step")
    assert env.action_space.shape == (3,) and env.action_space.dtype == np.float32
    assert np.all(env.action_space.low == -1.0) and np.all(env.action_space.high == 1.0)
    assert env.action_names == ["step_x_m", "step_y_m", "step_theta_rad"]
    assert env.observation_space.shape == (naowalk.Env().observation_space.shape[0] + 2,)
    assert env.observation_names[-2:] == ["engine_heading_rad", "engine_lateral_m"]
    both = naowalk.Env(residual="step+joints", residual_joints=naowalk.SAGITTAL_LEG_JOINTS)
    assert both.action_space.shape == (9,)
    assert both.action_names == ["step_x_m", "step_y_m", "step_theta_rad"] + naowalk.SAGITTAL_LEG_JOINTS
    assert naowalk.Env(residual="step+joints").action_space.shape == (25,)
    vec = naowalk.VectorEnv(2, residual="step")
    assert vec.single_action_space.shape == (3,) and vec.action_space.shape == (2, 3)


@pytest.mark.parametrize("residual", ["step", "step+joints"])
def test_zero_step_action_is_the_engine_bit_for_bit(residual):
    env = naowalk.Env(residual=residual, episode_seconds=2.0)
    info = walk(env, np.zeros(env.action_space.shape, np.float32), seed=3)
    summary = naowalk.run_scenario("forward", params="walk_forward.yaml", seconds=2.0, seed=3)
    assert "%016x" % env.world.trajectory_hash == summary["trajectory_hash"]
    assert info["distance_x_m"] == summary["distance_x_m"]


def test_longer_steps_walk_farther():
    env = naowalk.Env(residual="step", episode_seconds=3.0)
    zero = walk(env, np.zeros(3, np.float32), seed=4)
    longer = walk(env, np.array([1.0, 0.0, 0.0], np.float32), seed=4)
    shorter = walk(env, np.array([-1.0, 0.0, 0.0], np.float32), seed=4)
    assert not zero["fell"] and not longer["fell"] and not shorter["fell"]
    assert longer["distance_x_m"] > zero["distance_x_m"] + 0.05 > shorter["distance_x_m"] + 0.1
    # Beyond +-1 the action is clamped: the same walk as +1.
    clamped = walk(env, np.array([5.0, 0.0, 0.0], np.float32), seed=4)
    assert clamped["distance_x_m"] == longer["distance_x_m"]


def test_turn_action_turns():
    env = naowalk.Env(residual="step", episode_seconds=3.0)
    walk(env, np.array([0.0, 0.0, 1.0], np.float32), seed=5)
    T = env.world.ground_truth()["T_WT"]
    assert np.arctan2(T[1, 0], T[0, 0]) > 0.3  # ~0.1 rad more per step, to the left


def test_bad_step_actions_raise_and_leave_the_world_untouched():
    env = naowalk.Env(residual="step")
    env.reset(seed=0)
    env.step(np.zeros(3, np.float32))
    state = (env.world.trajectory_hash, env.world.time_s)
    with pytest.raises(ValueError, match=r"expected shape \(3,\), got \(22,\)"):
        env.step(np.zeros(22, np.float32))
    with pytest.raises(ValueError, match=r"action\[2\] \(step_theta_rad\): expected a finite number, got nan"):
        env.step(np.array([0.0, 0.0, np.nan], np.float32))
    with pytest.raises(ValueError, match=r"action\[0\] \(step_x_m\): expected a finite number, got inf"):
        env.step(np.array([np.inf, 0.0, 0.0], np.float32))
    assert (env.world.trajectory_hash, env.world.time_s) == state
    vec = naowalk.VectorEnv(2, residual="step")
    vec.reset(seed=0)
    with pytest.raises(ValueError, match=r"step_y_m\): expected a finite number"):
        vec.step(np.array([[0, 0, 0], [0, np.nan, 0]], np.float32))


def test_bad_step_options_raise():
    with pytest.raises(ValueError, match=r"residual: expected one of joints, step, step\+joints, got 'stride'"):
        naowalk.Env(residual="stride")
    with pytest.raises(ValueError, match=r"step_scale_x_m: expected a number in \[0.000000, 0.100000\], got 0.5"):
        naowalk.Env(residual="step", step_scale_x_m=0.5)
    with pytest.raises(ValueError, match="residual_joints: expected none with residual=step"):
        naowalk.Env(residual="step", residual_joints=["LHipPitch"])
    with pytest.raises(ValueError, match="residual: expected joints for walk-direct .*got step"):
        naowalk.Env("walk-direct", residual="step")
