"""naowalk.Env keeps Gymnasium's API contract: spaces, types, shapes, seeding, errors."""
import numpy as np
import pytest

import naowalk

TASKS = ["walk-residual", "push-residual", "walk-direct"]


def rollout(env, seed, steps, action_seed=0):
    obs, _ = env.reset(seed=seed)
    rng = np.random.default_rng(action_seed)
    trace = [obs]
    for _ in range(steps):
        low, high = env.action_space.low, env.action_space.high
        action = rng.uniform(low, high).astype(np.float32) if env.task != "walk-direct" else \
            env.world.sensors["joint_angle_rad"].astype(np.float32)
        obs, reward, terminated, truncated, _ = env.step(action)
        trace.append(np.append(obs, reward))
        if terminated or truncated:
            break
    return np.concatenate(trace)


def step_until_done(env, steps):
    """Zero actions until the episode ends or `steps` were taken: (terminated, the last info)."""
    zero = np.zeros(env.action_space.shape, dtype=np.float32)
    terminated, info = False, {}
    for _ in range(steps):
        _, _, terminated, truncated, info = env.step(zero)
        if terminated or truncated:
            break
    return terminated, info


@pytest.mark.parametrize("task", TASKS)
def test_spaces_and_step_types(task):
    env = naowalk.Env(task)
    n = 22
    assert env.action_space.shape == (n,) and env.action_space.dtype == np.float32
    assert env.action_space.low.shape == (n,) and env.action_space.high.shape == (n,)
    assert np.all(env.action_space.low < env.action_space.high)
    assert env.observation_space.dtype == np.float32
    assert len(env.observation_names) == env.observation_space.shape[0]
    obs, info = env.reset(seed=0)
    assert isinstance(obs, np.ndarray) and obs.dtype == np.float32 and obs.shape == env.observation_space.shape
    assert isinstance(info, dict)
    action = env.action_space.sample()
    assert env.action_space.contains(action)
    result = env.step(action)
    assert len(result) == 5
    obs, reward, terminated, truncated, info = result
    assert obs.dtype == np.float32 and obs.shape == env.observation_space.shape
    assert isinstance(reward, float) and isinstance(terminated, bool) and isinstance(truncated, bool)
    assert isinstance(info, dict) and "time_s" in info


def test_residual_bounds_and_direct_bounds_are_the_joint_limits():
    assert np.all(naowalk.Env("walk-residual").action_space.low == -1.0)
    direct = naowalk.Env("walk-direct")
    limits = naowalk.load_robot(0).joint_limits_rad.astype(np.float32)
    assert np.array_equal(direct.action_space.low, limits[:, 0])
    assert np.array_equal(direct.action_space.high, limits[:, 1])


@pytest.mark.parametrize("task", TASKS)
def test_same_seed_same_episode_other_seed_other_episode(task):
    push = {"push_earliest_s": 0.1, "push_latest_s": 0.4} if task == "push-residual" else {}
    env = naowalk.Env(task, noise="noise_ga.yaml", episode_seconds=0.6, **push)
    a = rollout(env, seed=5, steps=30)
    b = rollout(naowalk.Env(task, noise="noise_ga.yaml", episode_seconds=0.6, **push), seed=5, steps=30)
    c = rollout(env, seed=6, steps=30)
    assert np.array_equal(a, b)
    assert not np.array_equal(a, c)


def test_reset_without_seed_continues_the_seed_stream():
    one = naowalk.Env(noise="noise_ga.yaml")
    two = naowalk.Env(noise="noise_ga.yaml")
    one.reset(seed=9)
    two.reset(seed=9)
    first, info_one = one.reset()
    second, info_two = two.reset()
    assert np.array_equal(first, second) and info_one["episode_seed"] == info_two["episode_seed"] != 9


def test_episode_truncates_after_episode_seconds_then_needs_reset():
    env = naowalk.Env(episode_seconds=0.1)
    with pytest.raises(ValueError, match="reset"):
        env.step(np.zeros(22, np.float32))
    assert env.world.time_s == 0.0
    env.reset(seed=1)
    zeros = np.zeros(22, np.float32)
    flags = [env.step(zeros)[3] for _ in range(5)]
    assert flags == [False] * 4 + [True]
    with pytest.raises(ValueError, match="reset"):
        env.step(zeros)
    env.reset()
    env.step(zeros)


def test_zero_residual_walks_like_the_paper_closed_loop():
    env = naowalk.Env(episode_seconds=2.0)
    env.reset(seed=1)
    total = 0.0
    while True:
        _, reward, terminated, truncated, info = env.step(np.zeros(22, np.float32))
        total += reward
        if terminated or truncated:
            break
    summary = naowalk.run_scenario("forward", params="walk_forward.yaml", seconds=2.0, seed=1)
    assert "%016x" % env.world.trajectory_hash == summary["trajectory_hash"]
    assert info["distance_x_m"] == pytest.approx(summary["distance_x_m"], abs=1e-12)
    assert total == pytest.approx(info["episode_return"])


def test_bad_actions_raise_and_leave_the_world_untouched():
    env = naowalk.Env()
    env.reset(seed=0)
    env.step(np.zeros(22, np.float32))
    state = (env.world.trajectory_hash, env.world.time_s, env.world.sensors["joint_angle_rad"].copy())
    with pytest.raises(ValueError, match=r"expected shape \(22,\), got \(21,\)"):
        env.step(np.zeros(21, np.float32))
    with pytest.raises(ValueError, match=r"expected shape \(22,\), got \(2, 22\)"):
        env.step(np.zeros((2, 22)))
    bad = np.zeros(22, np.float32)
    bad[7] = np.nan
    with pytest.raises(ValueError, match=r"action\[7\] \(\w+\): expected a finite number, got nan"):
        env.step(bad)
    bad[7] = np.inf
    with pytest.raises(ValueError, match="finite"):
        env.step(bad)
    with pytest.raises(TypeError, match="expected a float array"):
        env.step("forward")
    assert env.world.trajectory_hash == state[0] and env.world.time_s == state[1]
    assert np.array_equal(env.world.sensors["joint_angle_rad"], state[2])
    env.step(np.zeros(22))  # float64 is converted


def test_bad_options_raise():
    with pytest.raises(ValueError, match="walk-residual, push-residual, walk-direct, run"):
        naowalk.Env("fly")
    with pytest.raises(TypeError, match="unknown option 'speed'"):
        naowalk.Env(speed=2)
    with pytest.raises(ValueError, match="residual_scale_rad"):
        naowalk.Env(residual_scale_rad=5)
    with pytest.raises(ValueError, match="render_mode"):
        naowalk.Env(render_mode="human")


@pytest.mark.skipif(not naowalk.has_renderer, reason="naowalk built without OSMesa")
def test_render_gives_an_rgb_array():
    env = naowalk.Env(render_mode="rgb_array", render_size=(160, 120))
    assert env.render().shape == (120, 160, 3), "before reset: the robot at the origin"
    env.reset(seed=0)
    frame = env.render()
    assert frame.shape == (120, 160, 3) and frame.dtype == np.uint8
    assert len(np.unique(frame.reshape(-1, 3), axis=0)) > 10
    env.step(np.zeros(22, np.float32))
    assert env.render().shape == (120, 160, 3)
    with pytest.raises(ValueError, match="rgb_array"):
        naowalk.Env().render()


def test_residual_on_chosen_joints():
    env = naowalk.Env(residual_joints=naowalk.SAGITTAL_LEG_JOINTS, episode_seconds=1.0)
    assert env.action_space.shape == (6,)
    env.reset(seed=2)
    for _ in range(50):
        *_, truncated, info = env.step(np.zeros(6, np.float32))
    assert truncated
    assert "%016x" % env.world.trajectory_hash == naowalk.run_scenario("forward", seconds=1.0, seed=2)["trajectory_hash"]
    with pytest.raises(ValueError, match=r"expected shape \(6,\), got \(22,\)"):
        env.step(np.zeros(22, np.float32))
    with pytest.raises(ValueError, match=r"residual_joints: expected actuated joint names .*got \"LElbow\""):
        naowalk.Env(residual_joints=["LElbow"])
    with pytest.raises(ValueError, match="expected none for walk-direct"):
        naowalk.Env("walk-direct", residual_joints=["LHipPitch"])
    with pytest.raises(TypeError, match="list of joint names"):
        naowalk.Env(residual_joints="LHipPitch")


def test_push_residual_pushes_once_per_episode_and_says_which():
    env = naowalk.Env("push-residual", episode_seconds=6.0)
    _, info = env.reset(seed=3)
    push = info["push"]
    assert 2.0 <= push["at_s"] <= 5.0 and push["duration_s"] == 0.1 and 0.5 <= push["impulse_ns"] <= 4.0
    assert -180.0 <= push["direction_deg"] <= 180.0
    assert env.reset(seed=3)[1]["push"] == push and env.reset(seed=4)[1]["push"] != push
    strong = naowalk.Env("push-residual", episode_seconds=6.0, push_min_ns=20.0, push_max_ns=20.0)
    strong.reset(seed=3)
    terminated, _ = step_until_done(strong, 300)
    assert terminated  # 20 N s fells the engine alone
    with pytest.raises(ValueError, match="push_latest_s"):
        naowalk.Env("push-residual", episode_seconds=3.0)  # the default window ends at 5 s


def test_balance_terms_subtract_the_torsos_tilt_and_roll_pitch_rate():
    options = dict(episode_seconds=2.0, push_min_ns=3.0, push_max_ns=3.0, push_earliest_s=0.5, push_latest_s=0.5)
    plain = naowalk.Env("push-residual", **options)
    weighted = naowalk.Env("push-residual", tilt_weight=2.0, angular_rate_weight=0.02, **options)
    plain.reset(seed=5)
    weighted.reset(seed=5)
    zero = np.zeros(plain.action_space.shape, dtype=np.float32)
    largest = 0.0
    for _ in range(100):
        _, r_plain, done, truncated, _ = plain.step(zero)
        _, r_weighted, _, _, _ = weighted.step(zero)
        truth = weighted.world.ground_truth()
        tilt = np.arccos(np.clip(truth["T_WT"][2, 2], -1.0, 1.0))
        w = truth["w_WT"]
        cost = 2.0 * tilt ** 2 + 0.02 * (w[0] ** 2 + w[1] ** 2)
        assert r_plain - r_weighted == pytest.approx(cost, rel=1e-9, abs=1e-12)
        largest = max(largest, cost)
        if done or truncated:
            break
    assert largest > 0.05  # the push at 0.5 s tilts the torso: the terms are felt
    with pytest.raises(ValueError, match="tilt_weight"):
        naowalk.Env("push-residual", tilt_weight=-1.0)


def test_push_direction_can_be_narrowed_to_one_side():
    directions = []
    for seed in range(20):
        env = naowalk.Env("push-residual", episode_seconds=6.0, push_direction_deg=90.0, push_direction_spread_deg=45.0)
        directions.append(env.reset(seed=seed)[1]["push"]["direction_deg"])
    assert all(45.0 <= d <= 135.0 for d in directions) and max(directions) - min(directions) > 30.0
    exact = naowalk.Env("push-residual", episode_seconds=6.0, push_direction_deg=-90.0, push_direction_spread_deg=0.0)
    assert exact.reset(seed=1)[1]["push"]["direction_deg"] == pytest.approx(-90.0, abs=1e-9)
    # The default spread (180) draws any direction, as before the setting existed.
    assert naowalk.Env("push-residual", episode_seconds=6.0).reset(seed=3)[1]["push"] == \
        naowalk.Env("push-residual", episode_seconds=6.0, push_direction_deg=45.0).reset(seed=3)[1]["push"]
    with pytest.raises(ValueError, match="push_direction_spread_deg"):
        naowalk.Env("push-residual", episode_seconds=6.0, push_direction_spread_deg=200.0)


def test_info_fell_counts_a_dead_world(tmp_path):
    # QuickStep diverges on this model: the episode ends because the world died, and info says
    # it fell, as terminated does, though the world's fall detector (off here) never fired.
    config = tmp_path / "quick_step.yaml"
    config.write_text("physics: {stepper: quick_step}\nfall: {min_torso_height_m: 0, min_torso_up_z: -1}\n")
    env = naowalk.Env("walk-residual", config=str(config), episode_seconds=10.0)
    env.reset(seed=1)
    terminated, info = step_until_done(env, 500)
    assert terminated and info["fell"] is True
