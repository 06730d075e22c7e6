"""Agent steps per second of the environments: one environment (the extension's Env, and
the PettingZoo ParallelEnv around it) and the batched BatchEnv, random actions.

    python python/examples/benchmark.py [--size 15] [--agents 4] [--envs 1024] [--seconds 3]
        [--comm-range R|inf] [--loss-prob Q]

With --comm-range every robot's map is its own and its turns go out as the radio planner's
frames (docs/python.md, "The radio").

Prints one Markdown table (BENCHMARKS.md, "The Python package").
"""

import argparse
import os
import time

import numpy as np

import mazeswarm
from mazeswarm.env import parallel_env


def timed(step, seconds, batch=100):
    """(calls, wall seconds, CPU seconds of the process) of calling step() for about
    `seconds` of wall time."""
    n, t0, c0 = 0, time.perf_counter(), time.process_time()
    deadline = t0 + seconds
    while True:
        for _ in range(batch):
            step()
        n += batch
        t = time.perf_counter()
        if t >= deadline:
            return n, t - t0, time.process_time() - c0


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--size", type=int, default=15)
    ap.add_argument("--agents", type=int, default=4)
    ap.add_argument("--envs", type=int, default=1024)
    ap.add_argument("--seconds", type=float, default=3.0)
    ap.add_argument("--comm-range", default=None)
    ap.add_argument("--loss-prob", type=float, default=0.0)
    a = ap.parse_args()
    comm = None if a.comm_range is None else (a.comm_range if a.comm_range == "inf" else int(a.comm_range))
    radio = dict(comm_range=comm, loss_prob=a.loss_prob)
    rng = np.random.default_rng(0)
    rows = []

    # The extension's Env: one round per call, numpy in and out.
    core = mazeswarm._mazeswarm.Env(size=a.size, agents=a.agents, **radio, max_rounds=200)
    acts = rng.integers(0, 5, size=(4096, a.agents))
    k = [0]

    def core_step():
        i = k[0] = (k[0] + 1) % len(acts)
        _, _, _, te, tr = core.step(acts[i])
        if te or tr:
            core.reset()

    n, t, c = timed(core_step, a.seconds)
    rows.append(("Env.step (extension, one env)", n * a.agents, t, c, n))

    # The PettingZoo ParallelEnv: dicts in and out.
    env = parallel_env(size=a.size, agents=a.agents, **radio, max_rounds=200)
    env.reset(seed=1)
    names = env.possible_agents
    dicts = [dict(zip(names, map(int, r))) for r in acts]

    def pz_step():
        i = k[0] = (k[0] + 1) % len(dicts)
        env.step(dicts[i])
        if not env.agents:
            env.reset()

    n, t, c = timed(pz_step, a.seconds)
    rows.append(("ParallelEnv.step (PettingZoo, one env)", n * a.agents, t, c, n))

    # The same with the cu_new planner choosing every move (the published code's step).
    cu_new = mazeswarm.policy("cu_new")
    env.reset(seed=1)

    def planned_step():
        env.step(cu_new(env))
        if not env.agents:
            env.reset()

    n, t, c = timed(planned_step, a.seconds)
    rows.append(("ParallelEnv.step + policy('cu_new') (one env)", n * a.agents, t, c, n))

    # The batch: every environment one round per call, on every core.
    b = mazeswarm.BatchEnv(a.envs, size=a.size, agents=a.agents, **radio, max_rounds=200)
    bacts = [rng.integers(0, 5, size=(a.envs, a.agents)) for _ in range(8)]

    def batch_step():
        i = k[0] = (k[0] + 1) % len(bacts)
        b.step(bacts[i])

    timed(batch_step, 0.2, batch=1)
    n, t, c = timed(batch_step, a.seconds, batch=1)
    rows.append((f"BatchEnv.step ({a.envs} envs)", n * a.envs * a.agents, t, c, n))

    print(
        f"{a.size}x{a.size}, {a.agents} robots, comm_range {a.comm_range}, loss_prob {a.loss_prob}, random actions, "
        f"{os.cpu_count()} cores, load average {os.getloadavg()[0]:.1f}"
    )
    print()
    print("| environment | agent steps / s (wall) | agent steps / CPU-s | µs per call (wall) | CPU µs per call |")
    print("|---|---:|---:|---:|---:|")
    for name, steps, t, c, calls in rows:
        print(
            f"| {name} | {steps / t / 1e6:.2f} M | {steps / c / 1e6:.2f} M "
            f"| {t / calls * 1e6:.1f} | {c / calls * 1e6:.1f} |"
        )


if __name__ == "__main__":
    main()
