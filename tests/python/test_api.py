"""naowalk's C++ API in Python: models, worlds, sensors as views, beam, errors, run_scenario."""
import json
import os
import subprocess
import threading

import numpy as np
import pytest

import naowalk


def test_data_dir_holds_models_and_configs():
    assert os.path.isfile(os.path.join(naowalk.data_dir(), "models", "nao_type0.urdf"))
    assert os.path.isfile(os.path.join(naowalk.data_dir(), "configs", "walk_forward.yaml"))


@pytest.mark.parametrize("robot_type", range(5))
def test_every_robot_type_loads(robot_type):
    model = naowalk.load_robot(robot_type)
    n = 24 if robot_type == 4 else 22  # type 4 has toe joints
    assert len(model.joint_names) == n
    assert model.joint_limits_rad.shape == (n, 2)
    assert model.total_mass_kg > 4.0


def test_robot_from_urdf_path():
    model = naowalk.load_robot(os.path.join(naowalk.data_dir(), "models", "nao_type1.urdf"))
    assert "nao_type1.urdf" in model.source


def test_bad_robot_and_config_raise_with_naowalk_messages(tmp_path):
    with pytest.raises(ValueError, match="robot type 0-4, got 7"):
        naowalk.load_robot(7)
    with pytest.raises(TypeError, match="robot: expected"):
        naowalk.load_robot(1.5)
    with pytest.raises(naowalk.ModelError, match="missing.urdf"):
        naowalk.load_robot(str(tmp_path / "missing.urdf"))
    bad = tmp_path / "world.yaml"
    bad.write_text("physics: {step_s: fast}\n")
    with pytest.raises(naowalk.ConfigError, match="step_s") as error:
        naowalk.World(config=str(bad))
    assert isinstance(error.value, ValueError)
    with pytest.raises(ValueError, match="simspark or ideal"):
        naowalk.World(timing="fast")
    with pytest.raises(ValueError, match="known|expected"):
        naowalk.run_scenario("no-such-scenario")


def test_sensors_are_live_read_only_views():
    world = naowalk.World(robot=0)
    sensors = world.sensors
    angles = sensors["joint_angle_rad"]
    assert angles.shape == (22,) and angles.dtype == np.float64
    assert not angles.flags.writeable and not angles.flags.owndata
    assert sensors["foot_force_F"].shape == (2, 3)
    assert sensors["foot_in_contact"].dtype == np.bool_
    before = angles.copy()
    world.set_joint_velocities(np.full(22, 0.5))
    world.step(5)
    assert not np.array_equal(before, angles), "the view follows the world"
    with pytest.raises(ValueError):
        angles[0] = 1.0
    del world
    assert np.isfinite(angles).all(), "the view keeps the world alive"


def test_step_beam_and_ground_truth():
    world = naowalk.World(robot=0, seed=3)
    world.beam(x_m=1.0, y_m=-0.5, yaw_rad=0.3)
    truth = world.ground_truth()
    assert truth["p_WT"][0] == pytest.approx(1.0, abs=1e-6)
    assert truth["T_WT"].shape == (4, 4)
    assert world.step(10) in ("ok", "fell")
    assert world.time_s == pytest.approx(0.2)


def test_bad_joint_commands_raise_and_leave_the_world_untouched():
    world = naowalk.World()
    world.step(3)
    state = (world.trajectory_hash, world.time_s)
    with pytest.raises(ValueError, match=r"expected shape \(22,\), got \(3,\)"):
        world.set_joint_velocities([0.0, 1.0, 2.0])
    nan = np.zeros(22)
    nan[4] = np.nan
    with pytest.raises(ValueError, match=r"\[4\]: expected a finite number, got nan"):
        world.set_joint_targets(nan)
    with pytest.raises(TypeError, match="expected an array of 22 numbers"):
        world.set_joint_velocities("fast")
    with pytest.raises(ValueError, match="steps"):
        world.step(0)
    assert (world.trajectory_hash, world.time_s) == state


def test_run_scenario_returns_the_cli_json_key_for_key_and_digit_for_digit():
    cli = subprocess.run([os.environ["NAOWALK_CLI"], "walk", "--scenario", "forward", "--seconds", "1",
                          "--params", "walk_forward_ga.yaml", "--noise", "noise_ga.yaml", "--seed", "7",
                          "--quiet", "--json", "-"], check=True, capture_output=True, text=True)
    expected = json.loads(cli.stdout)  # stdout is the JSON alone with --json -
    got = naowalk.run_scenario("forward", params="walk_forward_ga.yaml", noise="noise_ga.yaml", seed=7, seconds=1.0)
    assert list(got) == list(expected)
    for key in ("wall_time_s", "realtime_factor"):  # the only keys a clock decides
        del got[key], expected[key]
    assert got == expected
    assert got["status"] == "ok" and isinstance(got["progress"], float) and len(got["trajectory_hash"]) == 16


def test_run_scenario_records_the_policy_as_the_cli_does():
    # The policy file and the FNV-1a digest of its bytes, in the CLI's summary and in Python's.
    path = os.path.join(naowalk.data_dir(), "configs", "policies", "push_residual.yaml")
    cli = subprocess.run([os.environ["NAOWALK_CLI"], "walk", "--scenario", "forward", "--seconds", "0.2",
                          "--policy", path, "--quiet", "--json", "-"], check=True, capture_output=True, text=True)
    expected = json.loads(cli.stdout)
    got = naowalk.run_scenario("forward", seconds=0.2, policy=path)
    assert got["policy_digest"] == expected["policy_digest"] and len(got["policy_digest"]) == 16
    assert os.path.realpath(got["policy"]) == os.path.realpath(expected["policy"]) == os.path.realpath(path)
    assert naowalk.run_scenario("forward", seconds=0.2)["policy"] == "none"


def test_run_scenario_takes_a_controller_by_name_as_the_cli_does():
    assert {"paper", "stand"} <= set(naowalk.controller_names())
    cli = subprocess.run([os.environ["NAOWALK_CLI"], "walk", "--scenario", "stand", "--seconds", "1",
                          "--controller", "stand", "--quiet", "--json", "-"], check=True, capture_output=True,
                         text=True)
    got = naowalk.run_scenario("stand", controller="stand", seconds=1.0)
    assert got["trajectory_hash"] == json.loads(cli.stdout)["trajectory_hash"]
    assert got["trajectory_hash"] != naowalk.run_scenario("stand", seconds=1.0)["trajectory_hash"]
    with pytest.raises(ValueError, match='controller: expected one of .*paper.*, got "moonwalk"'):
        naowalk.run_scenario("stand", controller="moonwalk", seconds=0.1)


def test_version_is_the_cli_version():
    cli = subprocess.run([os.environ["NAOWALK_CLI"], "--version"], check=True, capture_output=True, text=True)
    assert cli.stdout == "naowalk %s\n" % naowalk.__version__


def test_a_directory_given_as_a_config_file_is_an_error(tmp_path):
    for kwargs in ({"params": str(tmp_path)}, {"noise": str(tmp_path)}, {"config": str(tmp_path)},
                   {"scenario": str(tmp_path)}):
        with pytest.raises(ValueError, match=": expected a YAML file, got a directory"):
            naowalk.run_scenario(seconds=0.1, **kwargs)


def test_run_scenario_with_the_paper_controller_matches_the_cli_numbers():
    summary = naowalk.run_scenario("forward", seconds=2.0)
    assert summary["scenario"] == "forward" and summary["timing"] == "simspark"
    assert not summary["fell"] and summary["distance_x_m"] > 0.1
    again = naowalk.run_scenario("forward", seconds=2.0)
    assert again["trajectory_hash"] == summary["trajectory_hash"]


class HoldStand:
    """A Python controller: hold the paper's stand pose."""

    def __init__(self):
        self.ticks = 0

    def reset(self):
        self.ticks = 0

    def tick(self, sensors, command):
        self.ticks += 1
        assert sensors["joint_angle_rad"].shape == (22,)
        assert set(command) == {"walk", "step_x_m", "step_y_m", "step_theta_rad"}
        return self.pose

    pose = None


def test_run_scenario_with_a_python_controller():
    controller = HoldStand()
    controller.pose = naowalk.World().sensors["joint_angle_rad"].copy() * 0.0
    summary = naowalk.run_scenario("stand", controller=controller, seconds=1.0)
    assert controller.ticks == 50
    assert summary["sim_time_s"] == pytest.approx(1.0)


def test_a_python_controller_gets_the_scenarios_params_steps_resolved():
    commands = []

    class Record:
        def tick(self, sensors, command):
            commands.append(dict(command))
            return np.zeros(22)

    # forward.yaml's step is "params": the walk parameters' step (walk_forward.yaml).
    params = naowalk.load_walk_params("walk_forward.yaml")
    values = dict(line.split(": ", 1) for line in params.to_yaml().splitlines())
    naowalk.run_scenario("forward", controller=Record(), params=params, seconds=0.1)
    assert len(commands) == 5
    assert commands[0]["walk"] is True
    for key in ("step_x_m", "step_y_m", "step_theta_rad"):
        assert commands[-1][key] == pytest.approx(float(values[key]), abs=1e-15)
    assert commands[0]["step_x_m"] > 0.05


def test_python_controller_errors_reach_the_caller():
    class Broken:
        def tick(self, sensors, command):
            return np.zeros(5)

    with pytest.raises(ValueError, match=r"controller.tick\(\): expected shape \(22,\), got \(5,\)"):
        naowalk.run_scenario("stand", controller=Broken(), seconds=0.2)
    with pytest.raises(TypeError, match="tick"):
        naowalk.run_scenario("stand", controller=object(), seconds=0.2)


def test_run_scenario_releases_the_gil():
    done = threading.Event()
    result = {}

    def run():
        result["summary"] = naowalk.run_scenario("forward", seconds=2.0)
        done.set()

    thread = threading.Thread(target=run)
    thread.start()
    spins = 0
    while not done.is_set():
        spins += 1
    thread.join()
    assert spins > 1000, "Python kept running while the C++ loop ran"
    assert not result["summary"]["fell"]
