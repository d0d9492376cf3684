"""naowalk.VectorEnv: batched steps, same-step auto-reset, bit-identical whatever the threads."""
import numpy as np
import pytest

import naowalk


def run(threads, steps=40, n=4):
    vec = naowalk.VectorEnv(n, "walk-residual", threads=threads, noise="noise_ga.yaml", episode_seconds=0.3)
    obs, _ = vec.reset(seed=100)
    rng = np.random.default_rng(0)
    trace = [obs]
    for _ in range(steps):
        obs, reward, terminated, truncated, info = vec.step(rng.uniform(-1, 1, (n, 22)).astype(np.float32))
        trace += [obs, reward[:, None], terminated[:, None], truncated[:, None]]
    return np.concatenate([t.astype(np.float64) for t in trace], axis=None)


def test_results_are_bit_identical_for_any_thread_count():
    one = run(1)
    assert np.array_equal(one, run(2))
    assert np.array_equal(one, run(3))


def test_shapes_types_and_auto_reset():
    vec = naowalk.VectorEnv(3, "walk-residual", threads=2, episode_seconds=0.1)
    assert vec.num_envs == 3 and vec.threads == 2
    assert vec.single_action_space.shape == (22,) and vec.action_space.shape == (3, 22)
    obs, info = vec.reset(seed=0)
    assert obs.shape == (3, vec.single_observation_space.shape[0]) and obs.dtype == np.float32
    zeros = np.zeros((3, 22), np.float32)
    for k in range(5):
        obs, reward, terminated, truncated, info = vec.step(zeros)
        assert reward.shape == (3,) and reward.dtype == np.float64
        assert terminated.dtype == np.bool_ and truncated.dtype == np.bool_
    assert truncated.all() and not terminated.any()
    assert info["_final_observation"].all() and info["final_observation"].shape == obs.shape
    assert np.array_equal(info["episode_length"], [5, 5, 5])
    assert not np.array_equal(info["final_observation"], obs), "obs holds the new episodes' first observations"
    time_fraction = naowalk.Env().observation_names.index("episode_time_fraction")
    assert np.all(obs[:, time_fraction] == 0.0) and np.all(info["final_observation"][:, time_fraction] == 1.0)


def test_environment_i_is_env_seeded_seed_plus_i():
    vec = naowalk.VectorEnv(2, "walk-residual", threads=2, noise="noise_ga.yaml", episode_seconds=0.2)
    batch, _ = vec.reset(seed=40)
    env = naowalk.Env("walk-residual", noise="noise_ga.yaml", episode_seconds=0.2)
    single, _ = env.reset(seed=41)
    assert np.array_equal(batch[1], single)
    action = np.full(22, 0.3, np.float32)
    for _ in range(3):
        batch, *_ = vec.step(np.stack([action, action]))
        single, *_ = env.step(action)
    assert np.array_equal(batch[1], single)


def test_bad_actions_raise_and_change_nothing():
    vec = naowalk.VectorEnv(2, "walk-residual", threads=2)
    vec.reset(seed=0)
    with pytest.raises(ValueError, match=r"expected shape \(2, 22\), got \(22,\)"):
        vec.step(np.zeros(22, np.float32))
    bad = np.zeros((2, 22), np.float32)
    bad[1, 3] = np.nan
    with pytest.raises(ValueError, match=r"environment 1: naowalk env: action\[3\]"):
        vec.step(bad)
    with pytest.raises(ValueError, match="threads"):
        naowalk.VectorEnv(2, threads=0)
    with pytest.raises(ValueError, match="n: expected"):
        naowalk.VectorEnv(0)
