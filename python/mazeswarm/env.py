"""A PettingZoo ``ParallelEnv`` of multi-robot maze exploration.

``parallel_env(**settings)`` makes one, as PettingZoo's own environments are made::

    from mazeswarm.env import parallel_env
    env = parallel_env(size=15, agents=4, comm_range=3)
    obs, infos = env.reset(seed=1)
    while env.agents:
        obs, rewards, terms, truncs, infos = env.step(
            {a: env.action_space(a).sample() for a in env.agents})

Every step is one round of the model: robot 0, 1, ... in turn moves (action 0 N, 1 S,
2 E, 3 W, 4 stay; a move into a wall, off the maze or onto another robot is a no-op,
counted in ``infos[a]["invalid_moves"]``) and senses from where it stands. A robot's
observation is its known map (``rows x cols`` int8: 0 unknown, 1 free, 2 wall) and its
position ``(row, col)``. Without ``comm_range`` every robot's map is the team's (perfect
communication, as in the paper). With one, a robot's map holds what it sensed plus what it
decoded from the radio frames it heard: every robot's turn (its position and the cells its
sensing added) goes out as the radio planner's report frames (at most ``mtu`` bytes each,
with the digest and catch-up exchange), heard within ``comm_range`` cells (Manhattan, or
also in line of sight with ``comm_model="los"``) and lost with probability ``loss_prob``
per frame and receiver; ``infos[a]["heard"]`` is the latest report robot ``a`` decoded from
every robot, ``(row, col, round)`` (``-1`` where none).

Reward of a robot in a step: the cells its own sensing added to its map, minus
``step_cost`` (default 0.1). The episode terminates when the team's map (the union of the
robots' maps) is complete or nothing unknown is reachable, and is truncated after
``max_rounds`` rounds (default: the planner's round limit, 10 per cell + 100).

Settings: ``size`` (15), ``obstacle_prob`` (0.85), ``agents`` (4), ``seed`` (1, the maze
of the first ``reset()`` without a seed; each further one takes the next seed),
``view_range`` (2), ``comm_range`` (None, a whole number of cells, or "inf"),
``comm_model`` ("manhattan" or "los"), ``loss_prob`` (0), ``mtu`` (None: 64 bytes),
``step_cost`` (0.1), ``max_rounds`` (None),
``render_mode`` (None or "rgb_array"), ``render_cell`` (16 px).
"""

from __future__ import annotations

from typing import Any, Dict, List, Optional, Tuple

import numpy as np
from gymnasium import spaces
from pettingzoo import ParallelEnv

from . import _mazeswarm

__all__ = ["ACTIONS", "MazeswarmEnv", "parallel_env"]

#: The actions, by number.
ACTIONS = ("N", "S", "E", "W", "stay")


class MazeswarmEnv(ParallelEnv):
    """Multi-robot exploration of a generated maze (see the module's documentation)."""

    metadata = {"name": "mazeswarm_v0", "render_modes": ["rgb_array"], "is_parallelizable": True}

    def __init__(
        self,
        size: int = 15,
        obstacle_prob: float = 0.85,
        agents: int = 4,
        seed: int = 1,
        view_range: int = 2,
        comm_range: Optional[Any] = None,
        comm_model: str = "manhattan",
        loss_prob: float = 0.0,
        mtu: Optional[int] = None,
        step_cost: float = 0.1,
        max_rounds: Optional[int] = None,
        render_mode: Optional[str] = None,
        render_cell: int = 16,
    ) -> None:
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode: {render_mode!r} is not None or 'rgb_array'")
        if not isinstance(render_cell, int) or not 2 <= render_cell <= 64:
            raise ValueError(f"render_cell: {render_cell!r} is not in 2..=64")
        self.core = _mazeswarm.Env(
            size=size,
            obstacle_prob=obstacle_prob,
            agents=agents,
            seed=seed,
            view_range=view_range,
            comm_range=comm_range,
            comm_model=comm_model,
            loss_prob=loss_prob,
            mtu=mtu,
            step_cost=step_cost,
            max_rounds=max_rounds,
        )
        self.render_mode = render_mode
        self.render_cell = render_cell
        self.possible_agents: List[str] = [f"robot_{i}" for i in range(self.core.agents)]
        self.agents: List[str] = []
        rows, cols = self.core.shape
        self._obs_space = spaces.Dict(
            {
                "map": spaces.Box(0, 2, shape=(rows, cols), dtype=np.int8),
                "position": spaces.Box(
                    0, max(rows, cols) - 1, shape=(2,), dtype=np.int64
                ),
            }
        )
        self._act_space = spaces.Discrete(len(ACTIONS))
        self._observation_spaces = {a: self._obs_space for a in self.possible_agents}
        self._action_spaces = {a: self._act_space for a in self.possible_agents}
        self._started = False
        self._radio = comm_range is not None

    def observation_space(self, agent: str) -> spaces.Space:
        """Every robot's: ``{"map": Box(0, 2, (rows, cols), int8), "position": Box(2,)}``."""
        return self._observation_spaces[agent]

    def action_space(self, agent: str) -> spaces.Space:
        """``Discrete(5)``: 0 N, 1 S, 2 E, 3 W, 4 stay."""
        return self._action_spaces[agent]

    def _obs(self, maps: np.ndarray, pos: np.ndarray) -> Dict[str, Dict[str, np.ndarray]]:
        # Robots leave an episode only all together, at its end: every robot is live here.
        return {a: {"map": maps[i], "position": pos[i]} for i, a in enumerate(self.possible_agents)}

    def _infos(self) -> Dict[str, Dict[str, Any]]:
        invalid = self.core.invalid_moves
        new = self.core.new_cells
        infos = {
            a: {"invalid_moves": invalid[i], "new_cells": new[i]}
            for i, a in enumerate(self.possible_agents)
        }
        if self._radio:
            heard = self.core.heard
            for i, a in enumerate(self.possible_agents):
                infos[a]["heard"] = heard[i]
        return infos

    def reset(
        self, seed: Optional[int] = None, options: Optional[Dict[str, Any]] = None
    ) -> Tuple[Dict[str, Any], Dict[str, Any]]:
        """A new episode: the maze of ``seed`` (None: the settings' seed at first, then the
        next seed each time), every robot at its start having sensed."""
        if seed is None and not self._started:
            seed = self.core.seed
        maps, pos = self.core.reset(seed)
        self._started = True
        self.agents = list(self.possible_agents)
        return self._obs(maps, pos), self._infos()

    def step(self, actions: Dict[str, Any]):
        """One round; ``actions`` maps every live robot to its action (a missing one stays)."""
        if not self.agents:
            raise ValueError("step: the episode is over; call reset()")
        acts = np.array([actions.get(a, 4) for a in self.possible_agents], dtype=np.int64)
        maps, pos, rewards, terminated, truncated = self.core.step(acts)
        live = self.agents
        obs = self._obs(maps, pos)
        rew = dict(zip(live, rewards.tolist()))
        terms = {a: terminated for a in live}
        truncs = {a: truncated for a in live}
        infos = self._infos()
        if terminated or truncated:
            self.agents = []
        return obs, rew, terms, truncs, infos

    def render(self) -> Optional[np.ndarray]:
        """With ``render_mode="rgb_array"``: the team's map, the truth where unknown, the
        robots, as an ``H x W x 3`` uint8 image in ``mazeswarm run --gif``'s colours."""
        if self.render_mode is None:
            return None
        return self.core.render_rgb(self.render_cell)

    def close(self) -> None:
        """Nothing to release."""

    def state(self) -> np.ndarray:
        """Every robot's map, ``agents x rows x cols`` int8 (all the team's map without a
        radio range)."""
        maps, _ = self.core.observe()
        return maps


def parallel_env(**settings: Any) -> MazeswarmEnv:
    """A ``MazeswarmEnv`` with ``settings`` (see the module's documentation)."""
    return MazeswarmEnv(**settings)


def batch_env(num_envs: int, **settings: Any) -> _mazeswarm.BatchEnv:
    """``num_envs`` environments of ``settings`` stepped together in Rust: see
    ``mazeswarm.BatchEnv``."""
    return _mazeswarm.BatchEnv(num_envs, **settings)
