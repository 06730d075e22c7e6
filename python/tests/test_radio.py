"""The environment's radio: with a comm range a robot's map is what it sensed plus what it
decoded from the radio planner's frames (range, model, MTU, losses)."""

import numpy as np
import pytest
from pettingzoo.test import parallel_api_test, parallel_seed_test

import mazeswarm
from mazeswarm._mazeswarm import Env
from mazeswarm.env import parallel_env


def known(m):
    return m != 0


def twins(steps, seed, agents, **radio):
    """(maps with `radio`, maps with range 0: each robot's own sensing only) after every
    step of the same random actions (moves do not depend on what a robot knows)."""
    a = Env(size=15, agents=agents, seed=seed, **radio)
    own = Env(size=15, agents=agents, seed=seed, comm_range=0)
    ma, _ = a.reset(seed)
    mo, _ = own.reset(seed)
    rng = np.random.default_rng(seed)
    out = [(ma, mo, a.heard)]
    for _ in range(steps):
        acts = rng.integers(0, 5, size=agents)
        ma, pa, *_ = a.step(acts)
        mo, po, *_ = own.step(acts)
        assert np.array_equal(pa, po)
        out.append((ma, mo, a.heard))
        if a.status != (False, False):
            break
    return a, out


def test_range_zero_hears_nothing():
    env, steps = twins(60, 1, 4, comm_range=0)
    for ma, mo, heard in steps:
        assert np.array_equal(ma, mo)
        for i in range(4):
            assert all(heard[i, j, 0] == -1 for j in range(4) if j != i)
    assert env.comm_stats["frames"] > 0 and env.comm_stats["received"] == 0


def test_a_robot_does_not_see_what_an_out_of_range_teammate_saw():
    # Two robots (no third to relay), a short range: while robot 0 has heard nothing of
    # robot 1, its map is exactly what it sensed itself, though robot 1 saw cells it lacks.
    checked = 0
    for seed in range(1, 30):
        env, steps = twins(40, seed, 2, comm_range=2)
        for ma, mo, heard in steps:
            if heard[0, 1, 0] != -1:
                break
            assert np.array_equal(ma[0], mo[0])
            if (known(mo[1]) & ~known(ma[0])).any():
                checked += 1
    assert checked > 20


def test_in_range_a_robot_gets_its_teammates_cells_through_frames():
    # Infinite range, no loss: every report reaches every robot in the same round, so after
    # every step each robot's map is the team's (the union of what the robots sensed).
    env, steps = twins(80, 3, 4, comm_range="inf")
    for ma, mo, heard in steps:
        union = known(mo).any(axis=0)
        for i in range(4):
            assert np.array_equal(known(ma[i]), union)
            # It decoded every teammate's latest report, of this round.
            assert (heard[i, :, 2] == heard[i, i, 2]).all()
    st = env.comm_stats
    assert st["frames"] > 0 and st["received"] == 3 * st["frames"]
    assert st["dropped"] == 0


def test_in_range_every_map_is_the_team_map():
    # Infinite range, no loss: every robot's map equals the map of the environment without a
    # radio (one team map, sensed with core's `sense`), step by step on the same actions.
    for seed in (1, 2, 3):
        radio = Env(size=15, agents=4, seed=seed, comm_range="inf")
        team = Env(size=15, agents=4, seed=seed)
        mr, _ = radio.reset(seed)
        mt, _ = team.reset(seed)
        rng = np.random.default_rng(seed)
        for _ in range(120):
            assert all(np.array_equal(mr[i], mt[0]) for i in range(4))
            acts = rng.integers(0, 5, size=4)
            mr, pr, rr, ter, trr = radio.step(acts)
            mt, pt, rt, tet, trt = team.step(acts)
            assert np.array_equal(pr, pt) and (ter, trr) == (tet, trt)
            if ter or trr:
                break
        assert radio.coverage == team.coverage


def test_frames_are_at_most_the_mtu():
    small = Env(size=15, agents=4, seed=2, comm_range="inf", mtu=18)
    big = Env(size=15, agents=4, seed=2, comm_range="inf")
    small.reset(2)
    big.reset(2)
    for _ in range(10):
        small.step(np.full(4, 4))
        big.step(np.full(4, 4))
    s, b = small.comm_stats, big.comm_stats
    # The same cells, in more and smaller frames.
    assert s["cells"] == b["cells"]
    assert s["frames"] > b["frames"]
    assert s["bytes"] <= 18 * s["frames"]


def test_with_loss_frames_are_lost():
    env, steps = twins(80, 4, 4, comm_range="inf", loss_prob=0.5)
    st = env.comm_stats
    assert st["dropped"] > 0 and st["received"] > 0
    assert st["dropped"] + st["received"] == 3 * st["frames"]
    # Some robot missed cells a teammate sensed: its map is not the union.
    missed = any(
        not np.array_equal(known(ma[i]), known(mo).any(axis=0))
        for ma, mo, _ in steps
        for i in range(4)
    )
    assert missed
    # Everything lost: each robot's map is its own sensing.
    env, steps = twins(40, 4, 4, comm_range="inf", loss_prob=1.0)
    for ma, mo, _ in steps:
        assert np.array_equal(ma, mo)
    assert env.comm_stats["received"] == 0 and env.comm_stats["dropped"] > 0


def test_line_of_sight_hears_fewer():
    a, _ = twins(60, 5, 4, comm_range="inf", comm_model="los")
    b, _ = twins(60, 5, 4, comm_range="inf")
    assert a.comm_stats["received"] < b.comm_stats["received"]


def test_catch_up_after_a_gap():
    # Robots that meet again after being apart compare maps (digests) and fill each other
    # in (catch-up answers), as the radio planner's robots do.
    digests = caught = 0
    for seed in range(1, 6):
        env, _ = twins(150, seed, 4, comm_range=3)
        digests += env.comm_stats["digests"]
        caught += env.comm_stats["cells_caught_up"]
    assert digests > 0 and caught > 0


@pytest.mark.parametrize(
    "settings",
    [dict(comm_range=2, loss_prob=0.3), dict(comm_range="inf", mtu=18, agents=3, size=11)],
)
def test_parallel_api_with_frames(settings):
    parallel_api_test(parallel_env(**settings), num_cycles=200)


def test_seed_with_loss():
    parallel_seed_test(lambda: parallel_env(comm_range=3, loss_prob=0.4))


def test_infos_carry_what_was_heard():
    env = parallel_env(comm_range="inf", agents=3)
    _, infos = env.reset(seed=1)
    h = infos["robot_0"]["heard"]
    assert h.shape == (3, 3)
    # Round 0: every robot's first report, from its start.
    assert (h[:, 2] == 0).all()
    assert [tuple(x) for x in h[:, :2]] == [tuple(s) for s in env.core.starts]
    assert "heard" not in parallel_env().reset(seed=1)[1]["robot_0"]


@pytest.mark.parametrize(
    "settings, message",
    [
        (dict(mtu=64), "mtu: sizes the radio's frames"),
        (dict(loss_prob=0.2), "loss_prob: loses the radio's frames"),
        (dict(comm_range=3, loss_prob=1.5), "loss_prob: 1.5 is outside [0, 1]"),
        (dict(comm_range=3, mtu=10), 'mtu: "10" is not an MTU: give a frame size of 18 to 255 bytes'),
        (dict(comm_range=3, view_range=9), "view_range: 9 is larger than a radio robot's limit"),
    ],
)
def test_radio_settings_errors(settings, message):
    with pytest.raises(ValueError) as e:
        parallel_env(**settings)
    assert str(e.value).startswith(message)
    assert "\n" not in str(e.value)
    with pytest.raises(ValueError):
        mazeswarm.BatchEnv(2, **settings)
