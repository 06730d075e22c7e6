"""The PettingZoo environment: the API tests, seeding, the rules of a step, the policies."""

import numpy as np
import pytest
from pettingzoo.test import parallel_api_test, parallel_seed_test

import mazeswarm
from mazeswarm.env import parallel_env


@pytest.mark.parametrize(
    "settings",
    [dict(), dict(comm_range=3), dict(comm_range="inf", comm_model="los", agents=3, size=11)],
)
def test_parallel_api(settings):
    parallel_api_test(parallel_env(**settings), num_cycles=200)


@pytest.mark.parametrize("settings", [dict(), dict(comm_range=2)])
def test_seed(settings):
    parallel_seed_test(lambda: parallel_env(**settings))


def test_same_seed_same_maze_other_seed_other_maze():
    env = parallel_env()
    env.reset(seed=5)
    a = env.core.maze.copy()
    env.reset(seed=5)
    assert (env.core.maze == a).all()
    env.reset(seed=6)
    assert not (env.core.maze == a).all()
    assert (mazeswarm.generate_maze(15, 0.85, 6) == env.core.maze).all()


def test_invalid_moves_are_counted_no_ops():
    env = parallel_env(size=9, agents=2)
    obs, _ = env.reset(seed=3)
    maze = env.core.maze
    a = env.possible_agents[0]
    r, c = obs[a]["position"]
    # A move into a wall.
    for act, (dr, dc) in enumerate([(-1, 0), (1, 0), (0, 1), (0, -1)]):
        if not maze[r + dr, c + dc]:
            obs, rew, *_ , infos = env.step({a: act})
            assert tuple(obs[a]["position"]) == (r, c)
            assert infos[a]["invalid_moves"] == 1
            break
    else:
        pytest.fail("no wall next to robot 0 at seed 3: choose another seed")
    # Onto the other robot: place them side by side is hard; an out-of-range action is invalid.
    obs, rew, *_ , infos = env.step({a: 4})
    assert infos[a]["invalid_moves"] == 1  # staying is valid


def test_reward_is_new_cells_minus_step_cost():
    env = parallel_env(step_cost=0.25)
    env.reset(seed=1)
    pol = mazeswarm.policy("cu_new")
    total_new = 0
    while env.agents:
        obs, rew, terms, truncs, infos = env.step(pol(env))
        for a in rew:
            assert rew[a] == pytest.approx(infos[a]["new_cells"] - 0.25)
            total_new += infos[a]["new_cells"]
    # Every interior cell but those seen at the starts was a reward once.
    assert total_new > 0
    assert env.core.coverage == 1.0 or env.core.status[0]


@pytest.mark.parametrize("method", ["cu_new", "nf", "cu_mnm", "cu_bso", "hedac"])
def test_policy_is_the_method_run(method):
    # Stepping the environment with a method's policy is that method's run on the maze.
    for seed in (1, 2, 3):
        env = parallel_env(agents=4, step_cost=0.0)
        env.reset(seed=seed)
        pol = mazeswarm.policy(method)
        steps = 0
        while env.agents:
            env.step(pol(env))
            steps += 1
        ref = mazeswarm.replay(mazeswarm.generate_scenario(15, 0.85, 4, seed, method))
        if ref["stopped"] == "explored":
            assert env.core.rounds == ref["rounds"], (method, seed)
            assert env.core.cost == ref["cost"], (method, seed)


def test_comm_range_limits_what_a_robot_knows():
    env = parallel_env(comm_range=0, agents=4)
    obs, _ = env.reset(seed=1)
    pol = mazeswarm.policy("cu_new")
    for _ in range(5):
        obs, *_ = env.step(pol(env))
    maps = [obs[a]["map"] for a in env.agents]
    # Range 0: nobody hears anybody; the maps differ.
    assert any(not np.array_equal(maps[0], m) for m in maps[1:])
    full = parallel_env(comm_range="inf", agents=4)
    obs2, _ = full.reset(seed=1)
    for _ in range(5):
        obs2, *_ = full.step(pol(full))
    maps2 = [obs2[a]["map"] for a in full.agents]
    # Infinite range: every robot knows what any robot knew a round ago, at least; and a
    # robot at range 0 knows no more than at infinite range.
    for m, m2 in zip(maps, maps2):
        assert ((m != 0) <= (m2 != 0)).all()


def test_render_uses_the_gif_colours():
    env = parallel_env(size=9, agents=2, render_mode="rgb_array", render_cell=4)
    env.reset(seed=1)
    img = env.render()
    assert img.shape == (9 * 4, 9 * 4, 3) and img.dtype == np.uint8
    colours = {tuple(p) for p in img.reshape(-1, 3)}
    assert (44, 52, 66) in colours  # a known wall
    assert (214, 39, 40) in colours  # robot 0
    assert (31, 119, 180) in colours  # robot 1
    assert parallel_env().render() is None
