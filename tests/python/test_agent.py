"""naowalk.run_agent against the loopback replay server (recorded rcssserver3d sessions): the same
summary as `naowalk agent --json`, to the last digit, and a Python controller on the server."""
import json
import os
import subprocess

import numpy as np
import pytest

import naowalk

# The keys a clock or a free port decides.
_VARYING = ("wall_time_s", "realtime_factor", "server", "trainer")


class ReplayServer:
    """agent_replay_server on a free port, with a monitor (trainer) port."""

    def __init__(self, transcript="transcript_type0_gt.txt", *extra):
        self.process = subprocess.Popen([os.environ["NAOWALK_REPLAY_SERVER"], transcript, "0", *extra],
                                        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        words = self.process.stdout.readline().split()  # "port N [monitor M]"
        self.port = int(words[1])
        self.monitor_port = int(words[3]) if len(words) > 3 else 0

    def finish(self):
        _, err = self.process.communicate(timeout=60)
        return self.process.returncode, err


def test_run_agent_equals_the_cli_to_the_last_digit():
    server = ReplayServer("transcript_type0_gt.txt", "none", "0", "trainer")
    cli = subprocess.run([os.environ["NAOWALK_CLI"], "agent", "--scenario", "forward", "--params", "walk_forward_ga",
                          "--seconds", "8", "--port", str(server.port), "--monitor-port", str(server.monitor_port),
                          "--quiet", "--json", "-"], capture_output=True, text=True, timeout=120)
    assert cli.returncode == 0, cli.stderr
    assert server.finish()[0] == 0
    expected = json.loads(cli.stdout)
    server = ReplayServer("transcript_type0_gt.txt", "none", "0", "trainer")
    got = naowalk.run_agent("forward", params="walk_forward_ga", seconds=8.0, port=server.port,
                            monitor_port=server.monitor_port)
    code, err = server.finish()
    assert code == 0, err
    assert list(got) == list(expected)
    for key in _VARYING:
        del got[key], expected[key]
    assert got == expected
    assert got["status"] == "ok" and got["ground_truth"] == "server" and got["walk_ticks"] == 400


class HoldStill:
    """A Python controller: the paper engine's stand pose, held."""

    def __init__(self):
        self.pose = None
        self.ticks = 0

    def tick(self, sensors, command):
        if self.pose is None:
            self.pose = np.array(sensors["joint_angle_rad"], dtype=float)
        self.ticks += 1
        return self.pose


def test_a_python_controller_plays_on_the_server():
    server = ReplayServer("transcript_type0_gt.txt", "none", "0", "trainer")
    controller = HoldStill()
    got = naowalk.run_agent("forward", controller=controller, seconds=2.0, port=server.port,
                            monitor_port=server.monitor_port)
    code, err = server.finish()
    assert code == 0, err  # every reply valid: each effector once, within its limits, one (syn)
    assert got["status"] == "ok" and got["walk_ticks"] == 100
    assert controller.ticks == 100


def test_many_walks_on_one_connection():
    server = ReplayServer("transcript_type0_gt.txt", "none", "0", "trainer")
    walks = naowalk.run_agent("forward", seconds=1.0, settle_s=0.4, walks=3, port=server.port,
                              monitor_port=server.monitor_port)
    assert server.finish()[0] == 0
    assert [w["walk_index"] for w in walks] == [0, 1, 2]
    assert all(w["status"] == "ok" and w["walk_ticks"] == 50 for w in walks)


def test_without_the_trainer_a_path_out_of_the_own_half_is_refused():
    with pytest.raises(ValueError, match="scenario map-forward-left leaves the own half"):
        naowalk.run_agent("map-forward-left", trainer=False, port=1)
    with pytest.raises(ValueError, match="walks: expected 1 without the trainer"):
        naowalk.run_agent("forward", trainer=False, walks=2, port=1)


def test_no_server_is_a_clear_error():
    with pytest.raises(ValueError, match="127.0.0.1:1: expected an rcssserver3d accepting agents"):
        naowalk.run_agent("forward", port=1, timeout_s=1.0)
