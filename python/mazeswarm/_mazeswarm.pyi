"""Typed interface of the Rust extension ``mazeswarm._mazeswarm``."""

from typing import Dict, List, Optional, Tuple, Union

import numpy as np
import numpy.typing as npt

def generate_maze(
    size: int = 15, obstacle_prob: float = 0.85, seed: int = 1
) -> npt.NDArray[np.bool_]:
    """The maze ``mazeswarm maze`` prints, as a bool array (True = free)."""

def generate_scenario(
    size: int = 15,
    obstacle_prob: float = 0.85,
    agents: int = 4,
    seed: int = 1,
    method: str = "cu_new",
) -> str:
    """The scenario ``mazeswarm maze --agents`` prints, as JSON."""

def methods() -> List[str]:
    """The names of the built-in methods."""

def replay_json(text: str, name: str = "scenario") -> str:
    """The JSON line ``mazeswarm replay`` prints for a scenario's JSON."""

def run_json(settings: str, model: str = "ours") -> str:
    """The JSON line ``mazeswarm run --json`` (``--model MODEL``) prints for a JSON map of
    run's flags."""

def sweep_json(
    methods: Optional[List[str]] = None,
    sizes: Optional[List[int]] = None,
    agents: Optional[List[int]] = None,
    obstacle_probs: Optional[List[float]] = None,
    runs: Optional[int] = None,
    lambdas: Optional[List[float]] = None,
    jgr_lambda: Optional[float] = None,
    view_range: int = 2,
    seed: int = 1,
    timing: bool = True,
    preset: Optional[str] = None,
    shard: Union[str, Tuple[int, int], None] = None,
    energy: Optional[str] = None,
    fail_rounds: Optional[List[int]] = None,
    loss_probs: Optional[List[float]] = None,
    comm_ranges: Optional[List[Union[int, str]]] = None,
    comm_model: Optional[str] = None,
    mtu: Optional[int] = None,
    claim_expiry: Optional[int] = None,
    zones: bool = False,
    no_zones: bool = False,
    presume: Optional[str] = None,
    relay: Optional[str] = None,
) -> str:
    """The runs of a sweep (the rows of ``runs.csv``) as a JSON list."""

class Explorer:
    """A team exploring a maze with a built-in method, one round per ``step()``."""

    def __init__(
        self,
        maze: npt.NDArray[np.bool_],
        starts: List[Tuple[int, int]],
        method: str = "cu_new",
        *,
        view_range: int = 2,
        lambda_: Optional[float] = None,
        hedac_alpha: Optional[float] = None,
        hedac_iterations: Optional[int] = None,
        hedac_field: str = "f64",
        method_seed: int = 0,
        round_limit: Optional[int] = None,
    ) -> None: ...
    def step(self) -> Optional[str]:
        """One round; the stop reason once the run is over, else None."""
    def run(self) -> str:
        """Steps to the end; the stop reason."""
    @property
    def known_map(self) -> npt.NDArray[np.int8]:
        """rows x cols: 0 unknown, 1 free, 2 wall."""
    @property
    def positions(self) -> npt.NDArray[np.int64]:
        """agents x 2: (row, col)."""
    @property
    def goals(self) -> Optional[List[Tuple[int, int]]]:
        """Every agent's goal, or None for HEDAC."""
    @property
    def done(self) -> bool: ...
    @property
    def rounds(self) -> int: ...
    @property
    def method(self) -> str: ...
    @property
    def metrics(self) -> dict:
        """rounds, cost, coverage, efficiency, map_quality, ..., stopped."""

class Env:
    """One environment's world (``mazeswarm.env.MazeswarmEnv`` wraps it)."""

    def __init__(
        self,
        size: int = 15,
        obstacle_prob: float = 0.85,
        agents: int = 4,
        seed: int = 1,
        view_range: int = 2,
        comm_range: Union[int, str, None] = None,
        comm_model: str = "manhattan",
        loss_prob: float = 0.0,
        mtu: Optional[int] = None,
        step_cost: float = 0.1,
        max_rounds: Optional[int] = None,
    ) -> None: ...
    def reset(
        self, seed: Optional[int] = None
    ) -> Tuple[npt.NDArray[np.int8], npt.NDArray[np.int64]]: ...
    def step(
        self, actions: npt.NDArray[np.int64]
    ) -> Tuple[
        npt.NDArray[np.int8], npt.NDArray[np.int64], npt.NDArray[np.float32], bool, bool
    ]: ...
    def observe(self) -> Tuple[npt.NDArray[np.int8], npt.NDArray[np.int64]]: ...
    def render_rgb(self, cell: int = 16) -> npt.NDArray[np.uint8]: ...
    @property
    def maze(self) -> npt.NDArray[np.bool_]: ...
    @property
    def starts(self) -> List[Tuple[int, int]]: ...
    @property
    def seed(self) -> int: ...
    @property
    def agents(self) -> int: ...
    @property
    def shape(self) -> Tuple[int, int]: ...
    @property
    def rounds(self) -> int: ...
    @property
    def cost(self) -> int: ...
    @property
    def max_rounds(self) -> int: ...
    @property
    def coverage(self) -> float: ...
    @property
    def status(self) -> Tuple[bool, bool]: ...
    @property
    def invalid_moves(self) -> List[int]: ...
    @property
    def new_cells(self) -> List[int]: ...
    @property
    def heard(self) -> Optional[npt.NDArray[np.int64]]: ...
    @property
    def comm_stats(self) -> Optional[Dict[str, int]]: ...

class BatchEnv:
    """``num_envs`` environments stepped together in Rust on every core."""

    def __init__(
        self,
        num_envs: int,
        size: int = 15,
        obstacle_prob: float = 0.85,
        agents: int = 4,
        seed: int = 1,
        view_range: int = 2,
        comm_range: Union[int, str, None] = None,
        comm_model: str = "manhattan",
        loss_prob: float = 0.0,
        mtu: Optional[int] = None,
        step_cost: float = 0.1,
        max_rounds: Optional[int] = None,
    ) -> None: ...
    def reset(
        self, seed: Optional[int] = None
    ) -> Tuple[npt.NDArray[np.int8], npt.NDArray[np.int64]]:
        """maps envs x agents x rows x cols, positions envs x agents x 2."""
    def step(
        self, actions: npt.NDArray[np.int64]
    ) -> Tuple[
        npt.NDArray[np.int8],
        npt.NDArray[np.int64],
        npt.NDArray[np.float32],
        npt.NDArray[np.bool_],
        npt.NDArray[np.bool_],
    ]:
        """actions envs x agents; an episode that ends is reset at once."""
    @property
    def num_envs(self) -> int: ...
    @property
    def agents(self) -> int: ...
    @property
    def shape(self) -> Tuple[int, int]: ...
    @property
    def seeds(self) -> List[int]: ...

class Planner:
    """A built-in method's moves for an ``Env``'s robots."""

    def __init__(
        self,
        method: str = "cu_new",
        *,
        lambda_: Optional[float] = None,
        hedac_alpha: Optional[float] = None,
        hedac_iterations: Optional[int] = None,
        hedac_field: str = "f64",
        method_seed: int = 0,
    ) -> None: ...
    def moves(self, env: Env) -> List[int]: ...
    @property
    def method(self) -> str: ...
