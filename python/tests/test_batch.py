"""The batched environment is many single environments stepped at once."""

import numpy as np

import mazeswarm
from mazeswarm.env import parallel_env


import pytest


@pytest.mark.parametrize("radio", [dict(), dict(comm_range=2), dict(comm_range=3, loss_prob=0.3)])
def test_batch_equals_single_envs(radio):
    n, agents = 5, 3
    b = mazeswarm.BatchEnv(n, size=11, agents=agents, seed=10, step_cost=0.5, max_rounds=60, **radio)
    maps, pos = b.reset(seed=10)
    singles = [mazeswarm._mazeswarm.Env(size=11, agents=agents, seed=10 + k, step_cost=0.5, max_rounds=60, **radio) for k in range(n)]
    for k, e in enumerate(singles):
        m, p = e.reset(10 + k)
        assert np.array_equal(maps[k], m) and np.array_equal(pos[k], p)
    rng = np.random.default_rng(0)
    ended = 0
    for _ in range(400):
        acts = rng.integers(0, 5, size=(n, agents))
        maps, pos, rew, term, trunc = b.step(acts)
        for k, e in enumerate(singles):
            m, p, r, te, tr = e.step(acts[k])
            assert te == term[k] and tr == trunc[k]
            assert np.allclose(rew[k], r)
            if te or tr:
                ended += 1
                m, p = e.reset(e.seed + n)
            assert np.array_equal(maps[k], m)
            assert np.array_equal(pos[k], p)
    assert ended > 0
    assert b.seeds == [e.seed for e in singles]
