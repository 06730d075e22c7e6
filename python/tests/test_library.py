"""The library: mazes, the stepping Explorer, replay, and the same numbers as the CLI."""

import json

import numpy as np
import pytest

import mazeswarm
from conftest import run_cli


def rows_of(maze):
    return ["".join("." if f else "#" for f in row) for row in maze]


def test_generate_maze_is_the_cli_maze(cli):
    for size, p, seed in [(15, 0.85, 1), (21, 0.15, 7), (9, 0.5, 123)]:
        maze = mazeswarm.generate_maze(size, p, seed)
        assert maze.dtype == np.bool_
        code, out, _ = run_cli(
            cli, "maze", "--size", str(size), "--obstacle-prob", str(p), "--seed", str(seed)
        )
        assert code == 0
        assert rows_of(maze) == out.split()


def test_generate_scenario_is_the_cli_scenario(cli):
    s = mazeswarm.generate_scenario(15, 0.85, 4, 3)
    code, out, _ = run_cli(cli, "maze", "--agents", "4", "--seed", "3")
    assert code == 0
    assert s == json.loads(out)


def test_explorer_stepped_to_the_end_is_the_replay():
    s = mazeswarm.generate_scenario(15, 0.85, 4, 1)
    maze = np.array([[c == "." for c in r] for r in s["maze"]])
    ex = mazeswarm.Explorer(maze, [tuple(p) for p in s["starts"]], "cu_new")
    known = ex.known_map
    assert known.shape == (15, 15) and known.dtype == np.int8
    # The ring is known wall from the start, the starts known free.
    assert (known[0] == 2).all()
    for r, c in s["starts"]:
        assert known[r, c] == 1
    trace = []
    while not ex.done:
        ex.step()
        if not ex.done:
            trace.append(ex.positions.tolist())
    ref = mazeswarm.replay(s)
    m = ex.metrics
    assert m["rounds"] == ref["rounds"]
    assert m["cost"] == ref["cost"]
    assert m["stopped"] == ref["stopped"]
    assert trace == ref["trace"]
    assert ex.goals == [tuple(g) for g in ref["goals"][-1]]


def test_explorer_goals_are_none_for_hedac():
    s = mazeswarm.generate_scenario(9, 0.85, 2, 1)
    maze = np.array([[c == "." for c in r] for r in s["maze"]])
    ex = mazeswarm.Explorer(maze, [tuple(p) for p in s["starts"]], "hedac")
    assert ex.goals is None
    assert ex.run() in ("explored", "stuck", "stalled", "no_progress", "unreachable", "round_limit")


def test_replay_of_a_file_and_a_dict_agree(tmp_path):
    s = mazeswarm.generate_scenario(11, 0.15, 3, 5, "nf")
    f = tmp_path / "s.json"
    f.write_text(json.dumps(s))
    a, b = mazeswarm.replay(s), mazeswarm.replay(f)
    a.pop("planning_s"), b.pop("planning_s")
    a.pop("exploration_time_s"), b.pop("exploration_time_s")
    assert a == b
    assert a["method"] == "nf"


def test_explorer_hedac_field_is_the_run():
    # 15x15, 2 robots, seed 2: the three field types take different runs (54, 52, 361 rounds).
    s = mazeswarm.generate_scenario(15, 0.85, 2, 2, "hedac")
    maze = np.array([[c == "." for c in r] for r in s["maze"]])
    seen = set()
    for field in ("f64", "f32", "fixed"):
        ex = mazeswarm.Explorer(maze, [tuple(p) for p in s["starts"]], "hedac", hedac_field=field)
        ex.run()
        ref = mazeswarm.run(method="hedac", hedac_field=field, size=15, agents=2, seed=2)
        got = (ex.metrics["rounds"], ex.metrics["cost"])
        assert got == (ref["rounds"], ref["cost"]), field
        seen.add(got)
    assert len(seen) == 3


def test_explorer_bad_method_parameters():
    maze = mazeswarm.generate_maze(9, 0.85, 1)
    with pytest.raises(ValueError, match="hedac_field: "):
        mazeswarm.Explorer(maze, [(1, 1)], "hedac", hedac_field="f16")
    with pytest.raises(ValueError, match="hedac_alpha: -1"):
        mazeswarm.Explorer(maze, [(1, 1)], "hedac", hedac_alpha=-1.0)
    with pytest.raises(ValueError, match="hedac_field: "):
        mazeswarm.policy("hedac", hedac_field="f16")
