"""World.save_state / restore_state: a restored world, the same or a fresh one, repeats the saved
world's future bit for bit; a state of another robot is refused."""
import copy
import math

import numpy as np
import pytest

import naowalk


def _drive(world, servo, ticks, start):
    """Swings the legs through the agent's servo; returns each tick's hash and sensor copies."""
    names = world.joint_names
    hold = np.zeros(len(names))
    hold[names.index("LShoulderPitch")] = hold[names.index("RShoulderPitch")] = math.pi / 2
    record = []
    for k in range(start, start + ticks):
        q = hold.copy()
        q[names.index("LKneePitch")] = 0.5 + 0.2 * math.sin(0.15 * k)
        q[names.index("RKneePitch")] = 0.5 - 0.2 * math.sin(0.15 * k)
        world.set_joint_velocities(servo.compute(world.sensors["joint_angle_rad"], q))
        if k == start + 5:
            world.apply_torso_force([10.0, -5.0, 0.0])
        world.step()
        sensors = {name: np.array(value, copy=True) for name, value in world.sensors.items()}
        record.append((world.trajectory_hash, world.time_s, sensors))
    return record


def _same(a, b):
    assert len(a) == len(b)
    for (hash_a, time_a, sensors_a), (hash_b, time_b, sensors_b) in zip(a, b):
        assert hash_a == hash_b and time_a == time_b
        for name in sensors_a:
            np.testing.assert_array_equal(sensors_a[name], sensors_b[name], err_msg=name)


def test_restore_repeats_the_future_in_the_same_and_a_fresh_world():
    world = naowalk.World(robot=0, seed=3)
    model = naowalk.load_robot(0)
    _drive(world, naowalk.AgentServo(model), 60, 0)
    # The agent's servo carries its own state (the velocity in flight): it is rebuilt by
    # replaying, since AgentServo is not copyable from Python; so the fork starts it fresh.
    state = world.save_state()
    assert state.step_count == 60 and state.trajectory_hash == world.trajectory_hash
    original = _drive(world, naowalk.AgentServo(model), 50, 60)

    world.restore_state(state)
    _same(_drive(world, naowalk.AgentServo(model), 50, 60), original)

    fresh = naowalk.World(robot=0, seed=99)
    fresh.restore_state(copy.copy(state))
    _same(_drive(fresh, naowalk.AgentServo(model), 50, 60), original)


def test_a_state_of_another_robot_is_refused():
    state = naowalk.World(robot=0).save_state()
    with pytest.raises(naowalk.ModelError, match="nao_type3.urdf"):
        naowalk.World(robot=3).restore_state(state)
