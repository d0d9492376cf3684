"""The policy file (naowalk.policy.write_policy) evaluated by naowalk's C++ equals torch's
forward pass: to 1e-9 against torch in double precision, to 1e-6 against torch's float32."""
import numpy as np
import pytest

import naowalk
from naowalk.policy import write_policy

torch = pytest.importorskip("torch")


@pytest.mark.parametrize("activation", ["Tanh", "ReLU"])
def test_cpp_evaluation_equals_torch(tmp_path, activation):
    torch.manual_seed(7)
    act = getattr(torch.nn, activation)
    net = torch.nn.Sequential(torch.nn.Linear(85, 64), act(), torch.nn.Linear(64, 64), act(), torch.nn.Linear(64, 3))
    rng = np.random.default_rng(3)
    mean = rng.normal(size=85)
    std = rng.uniform(0.1, 3.0, size=85)
    path = tmp_path / "policy.yaml"
    write_policy(str(path), net, mean, std, task="push-residual", residual="step", episode_seconds=8.0,
                 header="a test policy")
    policy = naowalk.load_policy(str(path))
    assert (policy.observation_size, policy.action_size, policy.task, policy.residual) == (85, 3, "push-residual",
                                                                                          "step")
    assert policy.episode_seconds == 8.0
    net64 = net.double()
    worst64 = worst32 = 0.0
    for _ in range(50):
        obs = rng.normal(size=85) * 3.0
        x = torch.from_numpy((obs - mean) / std)
        with torch.no_grad():
            expected64 = net64(x).numpy()
            expected32 = net.float()(x.float()).double().numpy()
            net.double()
        got = policy.evaluate(obs)
        worst64 = max(worst64, float(np.max(np.abs(got - expected64))))
        worst32 = max(worst32, float(np.max(np.abs(got - expected32))))
    assert worst64 < 1e-9, worst64
    assert worst32 < 1e-6, worst32


def test_a_bad_file_is_a_clear_error(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text("format: naowalk-policy-1\ntask: push-residual\n")
    with pytest.raises(ValueError, match="bad.yaml: residual: expected a value, got nothing"):
        naowalk.load_policy(str(path))
    with pytest.raises(ValueError, match="expected an observation of 85 numbers"):
        torch.manual_seed(0)
        net = torch.nn.Sequential(torch.nn.Linear(85, 3))
        good = tmp_path / "good.yaml"
        write_policy(str(good), net, np.zeros(85), np.ones(85))
        naowalk.load_policy(str(good)).evaluate(np.zeros(84))
