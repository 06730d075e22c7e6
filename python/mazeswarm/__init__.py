"""mazeswarm: multi-robot maze exploration at Rust speed.

The planner of the SETN 2024 paper (cu_new) and its baselines, the maze generator, the
experiments (``run``, ``replay``, ``sweep``) and a PettingZoo environment
(``mazeswarm.env.parallel_env``), all over the same Rust code as the ``mazeswarm`` command
line, so the same seeds give the same numbers.

>>> import mazeswarm
>>> maze = mazeswarm.generate_maze(15, 0.85, seed=1)
>>> maze.shape
(15, 15)
"""

from __future__ import annotations

import json
import os
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np

from . import _mazeswarm
from ._mazeswarm import BatchEnv, Explorer, generate_maze, methods

__all__ = [
    "BatchEnv",
    "Explorer",
    "Policy",
    "generate_maze",
    "generate_scenario",
    "methods",
    "policy",
    "replay",
    "run",
    "sweep",
]

__version__ = "0.1.0"


def generate_scenario(
    size: int = 15,
    obstacle_prob: float = 0.85,
    agents: int = 4,
    seed: int = 1,
    method: str = "cu_new",
) -> Dict[str, Any]:
    """The scenario ``mazeswarm maze --agents AGENTS`` prints, as a dict (``replay`` takes it)."""
    return json.loads(
        _mazeswarm.generate_scenario(size, obstacle_prob, agents, seed, method)
    )


def replay(scenario: Union[Dict[str, Any], str, "os.PathLike[str]"]) -> Dict[str, Any]:
    """Replays a scenario: a dict as ``generate_scenario`` returns it, or the path of a
    scenario file (docs/scenario-format.md). Returns the dict ``mazeswarm replay`` prints
    for it (name, method, rounds, cost, stopped, coverage, ..., trace, goals)."""
    if isinstance(scenario, dict):
        text = json.dumps(scenario)
        name = str(scenario.get("name", "scenario"))
    else:
        path = os.fspath(scenario)
        try:
            with open(path, encoding="utf-8") as f:
                text = f.read()
        except OSError as e:
            raise ValueError(f"{path}: {e.strerror}") from None
        name = os.path.splitext(os.path.basename(path))[0]
    return json.loads(_mazeswarm.replay_json(text, name))


class Policy:
    """A built-in method as a policy of ``mazeswarm.env`` environments.

    ``policy(env)`` returns ``{agent: action}``: every robot's next move as the method's
    planner of the whole team would make it now, on the team's knowledge. Stepping an
    environment with it is the method's run on that maze (the same rounds and cost as
    ``run``). Build it with ``mazeswarm.policy(name)``.
    """

    def __init__(self, method: str = "cu_new", **params: Any) -> None:
        self._planner = _mazeswarm.Planner(method, **params)

    @property
    def method(self) -> str:
        """The method's name."""
        return self._planner.method

    def moves(self, env: Any) -> List[int]:
        """Every robot's next action (0 N, 1 S, 2 E, 3 W, 4 stay), in robot order."""
        core = getattr(env, "core", env)
        if not isinstance(core, _mazeswarm.Env):
            raise ValueError("policy: expects a mazeswarm.env environment")
        return list(self._planner.moves(core))

    def __call__(self, env: Any) -> Dict[str, int]:
        names = getattr(env, "possible_agents", None)
        moves = self.moves(env)
        if names is None:
            names = [f"robot_{i}" for i in range(len(moves))]
        live = set(getattr(env, "agents", names))
        return {a: int(m) for a, m in zip(names, moves) if a in live}

    def __repr__(self) -> str:
        return f"mazeswarm.policy({self.method!r})"


def policy(method: str = "cu_new", **params: Any) -> Policy:
    """A built-in method (``"cu_new"``, ``"nf"``, ...) as a policy: see ``Policy``.

    Keywords: ``lambda_``, ``hedac_alpha``, ``hedac_iterations``, ``method_seed``."""
    return Policy(method, **params)


def run(**settings: Any) -> Dict[str, Any]:
    """One exploration of a generated maze with the keywords of ``mazeswarm run``, its flags
    with ``_`` for ``-``: ``method``, ``model`` (``"ours"`` or ``"p2"``, the follow-up
    paper's model), ``size``, ``obstacle_prob``, ``agents``, ``seed``, ``view_range``,
    ``lambda_``, ``hedac_alpha``, ``hedac_iterations``, ``hedac_field`` (``"f64"``, ``"f32"``
    or ``"fixed"``), ``method_seed``, ``fail`` (a list of ``(robot, round)``), ``loss_prob``,
    and the radio's ``decentralized``, ``comm_range`` (cells, ``"inf"`` or ``"quarter"``),
    ``comm_model``, ``mtu``, ``claim_expiry``, ``zones``, ``presume``, ``relay``;
    ``energy``. Returns the dict ``mazeswarm run --json`` prints for the same flags.
    (``--render``, ``--view-of``, ``--gif`` and ``--json`` are the command line's outputs,
    not keywords.)"""
    if "lambda_" in settings:
        settings["lambda"] = settings.pop("lambda_")
    model = settings.pop("model", "ours")
    if not isinstance(model, str):
        raise ValueError(f"model: {model!r} is not a model (ours or p2)")
    return json.loads(_mazeswarm.run_json(json.dumps(settings), model))


def sweep(as_frame: Optional[bool] = None, **settings: Any) -> Any:
    """The paired experiment of ``mazeswarm sweep``, with its flags' defaults (the paper's
    protocol: 84,000 explorations, a few seconds) and its keywords, the flags with ``_`` for
    ``-`` and lists for its comma-separated values: ``methods``, ``sizes``, ``agents``,
    ``obstacle_probs``, ``runs``, ``lambdas``, ``jgr_lambda``, ``view_range``, ``seed``,
    ``timing`` (a bool), ``preset`` (``"paper"``, ``"lambda-study"`` or ``"paper2"``; as
    with ``--preset``, ``methods`` and ``sizes`` then choose some of the preset's and ``runs``
    replaces its runs), ``model`` (``"ours"`` drops a preset's p2 runs, ``"p2"`` adds the
    follow-up paper's model on the same mazes, as ``--model``),
    ``shard`` (``"K/N"`` or ``(K, N)``), ``energy``; the faults ``fail_rounds`` and
    ``loss_probs``; the radio's ``comm_ranges`` (cells, ``"inf"`` or ``"quarter"``),
    ``comm_model``, ``mtu``, ``claim_expiry``, ``zones``, ``no_zones``, ``presume``, ``relay``. A bad
    value, or one that would change nothing, is a ``ValueError`` with the CLI's message.
    Its runs (the rows of ``runs.csv``, one dict per run) as a list, or a pandas DataFrame
    when pandas is installed (``as_frame=None``) or asked for (``as_frame=True``).
    (``--out``, ``--paper``, ``--threads`` and ``--resume`` are about the CLI's files and
    threads, not keywords.)"""
    rows = json.loads(_mazeswarm.sweep_json(**settings))
    if as_frame is False:
        return rows
    try:
        import pandas as pd  # type: ignore[import-not-found]
    except ImportError:
        if as_frame:
            raise
        return rows
    return pd.DataFrame(rows)
