"""run and sweep: the CLI's numbers for the same settings."""

import csv
import json

import pytest

import mazeswarm
from conftest import run_cli


@pytest.mark.parametrize(
    "kwargs, flags",
    [
        (dict(method="cu_new", agents=4, seed=1), ["--agents", "4", "--seed", "1"]),
        (dict(method="nf", agents=2, seed=7, size=21, obstacle_prob=0.15),
         ["--method", "nf", "--agents", "2", "--seed", "7", "--size", "21", "--obstacle-prob", "0.15"]),
        (dict(method="cu_new", agents=3, seed=2, lambda_=0.5), ["--agents", "3", "--seed", "2", "--lambda", "0.5"]),
        (dict(method="cu_new", agents=4, seed=3, comm_range=3), ["--agents", "4", "--seed", "3", "--comm-range", "3"]),
        (dict(method="nf", agents=3, seed=4, comm_range="inf", comm_model="los"),
         ["--method", "nf", "--agents", "3", "--seed", "4", "--comm-range", "inf", "--comm-model", "los"]),
        (dict(agents=4, seed=5, fail=[(1, 10)], loss_prob=0.2), ["--agents", "4", "--seed", "5", "--fail", "1@10", "--loss-prob", "0.2"]),
    ],
)
def test_run_is_the_cli_run(cli, kwargs, flags):
    r = mazeswarm.run(**kwargs)
    code, out, err = run_cli(cli, "run", "--json", *flags)
    assert code == 0, err
    c = json.loads(out)
    for k in ("rounds", "cost", "stopped", "coverage", "trace_checksum", "energy_j", "rounds_lower_bound"):
        assert r[k] == c[k], k
    assert set(r) == set(c)


def test_the_issue_command(cli):
    code, out, _ = run_cli(cli, "run", "--agents", "4", "--seed", "1", "--json")
    assert mazeswarm.run(method="cu_new", agents=4, seed=1)["rounds"] == json.loads(out)["rounds"]


@pytest.mark.parametrize(
    "kwargs, flags",
    [
        (dict(agents=0), ["--agents", "0"]),
        (dict(obstacle_prob=2.0), ["--obstacle-prob", "2"]),
        (dict(method="hedac", zones=True), ["--method", "hedac", "--zones"]),
    ],
)
def test_run_errors(cli, kwargs, flags):
    with pytest.raises(ValueError) as e:
        mazeswarm.run(**kwargs)
    code, _, err = run_cli(cli, "run", *flags)
    assert code == 2
    assert "\n" not in str(e.value)
    # Either the run's check (the same message) or clap's range check names the value.
    assert str(e.value) in err or any(w in err for w in str(e.value).split()[:2])


def test_run_unknown_keyword():
    with pytest.raises(ValueError, match="bogus"):
        mazeswarm.run(bogus=1)


def test_sweep_is_the_cli_sweep(cli, tmp_path):
    rows = mazeswarm.sweep(
        as_frame=False, methods=["cu_new", "nf"], agents=[2, 3], obstacle_probs=[0.85],
        runs=3, sizes=[11], timing=False,
    )
    assert len(rows) == 2 * 2 * 3
    code, _, err = run_cli(
        cli, "sweep", "--methods", "cu_new,nf", "--agents", "2,3", "--obstacle-probs", "0.85",
        "--runs", "3", "--sizes", "11", "--timing", "off", "--out", str(tmp_path),
    )
    assert code == 0, err
    with open(tmp_path / "runs.csv", newline="") as f:
        ref = list(csv.DictReader(f))
    key = lambda r: (r["method"], int(r["agents"]), int(r["run"]))
    mine = {key(r): r for r in rows}
    assert len(ref) == len(mine)
    for r in ref:
        m = mine[key(r)]
        assert int(r["rounds"]) == m["rounds"]
        assert int(r["cost"]) == m["cost"]


@pytest.mark.parametrize(
    "kwargs, flags",
    [
        # --preset with --methods, --sizes and --runs choosing part of it (paper2: our radio
        # planner and the p2 model beside the team planner).
        (dict(preset="paper2", methods=["nf", "cu_new"], sizes=[15], runs=2),
         ["--preset", "paper2", "--methods", "nf,cu_new", "--sizes", "15", "--runs", "2"]),
        # --model ours drops the preset's p2 runs; --model p2 adds them to a plain sweep.
        (dict(preset="paper2", methods=["hedac"], sizes=[15], runs=1, model="ours"),
         ["--preset", "paper2", "--methods", "hedac", "--sizes", "15", "--runs", "1", "--model", "ours"]),
        (dict(methods=["cu_bso"], sizes=[9], agents=[2], obstacle_probs=[0.85], runs=3, model="p2"),
         ["--methods", "cu_bso", "--sizes", "9", "--agents", "2", "--obstacle-probs", "0.85",
          "--runs", "3", "--model", "p2"]),
    ],
)
def test_sweep_preset_and_model_are_the_cli_sweep(cli, tmp_path, kwargs, flags):
    rows = mazeswarm.sweep(as_frame=False, timing=False, **kwargs)
    code, _, err = run_cli(cli, "sweep", *flags, "--timing", "off", "--out", str(tmp_path))
    assert code == 0, err
    with open(tmp_path / "runs.csv", newline="") as f:
        ref = list(csv.DictReader(f))
    key = lambda r: (r["method"], int(r["size"]), float(r["obstacle_prob"]), int(r["agents"]),
                     int(r["run"]), r["fault"])
    mine = {key(r): r for r in rows}
    assert len(ref) == len(mine) == len(rows)
    for r in ref:
        m = mine[key(r)]
        for col in ("rounds", "cost"):
            assert int(r[col]) == m[col], (key(r), col)
        assert r["stopped"] == m["stopped"]
    faults = {r["fault"] for r in ref}
    assert ("p2" in faults) == (kwargs.get("model") != "ours"), faults


def test_sweep_bad_arguments():
    with pytest.raises(ValueError, match="runs"):
        mazeswarm.sweep(runs=0)
    with pytest.raises(ValueError, match="twice"):
        mazeswarm.sweep(methods=["nf", "nf"], runs=1)
    with pytest.raises(ValueError, match="size"):
        mazeswarm.sweep(sizes=[3], runs=1)
    with pytest.raises(ValueError, match='model: "ours2" is not a model'):
        mazeswarm.sweep(model="ours2", runs=1)


def test_run_model_p2_is_the_cli(cli):
    r = mazeswarm.run(model="p2", method="cu_new", agents=4, seed=2)
    code, out, err = run_cli(cli, "run", "--model", "p2", "--agents", "4", "--seed", "2", "--json")
    assert code == 0, err
    cli_line = json.loads(out)
    # Everything but the two measured times, which differ from run to run.
    timed = ("planning_s", "exploration_time_s")
    for d in (r, cli_line):
        for k in timed:
            assert d.pop(k) >= 0
    assert r == cli_line
    assert r["model"] == "p2" and "comm_cost" in r and "comm_bytes_2bit" in r
    with pytest.raises(ValueError, match="work with --model p2"):
        mazeswarm.run(model="p2", comm_range=3)
    with pytest.raises(ValueError, match="is not a model"):
        mazeswarm.run(model="p3")


def test_run_hedac_field_is_the_cli(cli):
    r = mazeswarm.run(method="hedac", hedac_field="fixed", agents=2, seed=3, size=11)
    code, out, err = run_cli(
        cli, "run", "--method", "hedac", "--hedac-field", "fixed", "--agents", "2",
        "--seed", "3", "--size", "11", "--json",
    )
    assert code == 0, err
    c = json.loads(out)
    assert (r["rounds"], r["cost"], r["trace_checksum"]) == (c["rounds"], c["cost"], c["trace_checksum"])


# Faults and radio: every keyword of `mazeswarm sweep`'s faults and radio at once.
RADIO_SWEEP = dict(
    methods=["cu_new", "nf"], agents=[2, 3], obstacle_probs=[0.85], runs=2, sizes=[11],
    timing=False, fail_rounds=[6], loss_probs=[0.2], comm_ranges=[2, "inf"],
    comm_model="los", mtu=32, claim_expiry=5, zones=True,
)
RADIO_FLAGS = [
    "--methods", "cu_new,nf", "--agents", "2,3", "--obstacle-probs", "0.85", "--runs", "2",
    "--sizes", "11", "--timing", "off", "--fail-rounds", "6", "--loss-probs", "0.2",
    "--comm-ranges", "2,inf", "--comm-model", "los", "--mtu", "32", "--claim-expiry", "5",
    "--zones",
]


def test_sweep_with_faults_and_radio_is_the_cli_sweep(cli, tmp_path):
    rows = mazeswarm.sweep(as_frame=False, **RADIO_SWEEP)
    code, _, err = run_cli(cli, "sweep", *RADIO_FLAGS, "--out", str(tmp_path))
    assert code == 0, err
    with open(tmp_path / "runs.csv", newline="") as f:
        ref = list(csv.DictReader(f))
    key = lambda r: (r["method"], int(r["agents"]), int(r["run"]), r["fault"])
    mine = {key(r): r for r in rows}
    # 2 methods x 2 team sizes x 2 runs x (none, fail0@6, range2, range2+loss0.2, rangeinf,
    # rangeinf+loss0.2).
    assert len(ref) == len(mine) == 2 * 2 * 2 * 6
    faults = {r["fault"] for r in ref}
    assert {"none", "fail0@6", "range2", "range2+loss0.2", "rangeinf", "rangeinf+loss0.2"} == faults
    for r in ref:
        m = mine[key(r)]
        for col in ("rounds", "cost"):
            assert int(r[col]) == m[col], (key(r), col)
        assert r["stopped"] == m["stopped"]


@pytest.mark.parametrize(
    "kwargs, flags, phrase",
    [
        (dict(comm_model="los"), ["--comm-model", "los"], "sets the radio of the decentralized conditions"),
        (dict(mtu=32), ["--mtu", "32"], "sets the radio of the decentralized conditions"),
        (dict(loss_probs=[0.0]), ["--loss-probs", "0"], "is the loss-free condition"),
        (dict(comm_ranges=[-1]), ["--comm-ranges=-1"], "is negative: give a whole number of cells"),
        (dict(comm_ranges=["far"]), ["--comm-ranges", "far"], "is not a radio range"),
        (dict(comm_ranges=[3, 3]), ["--comm-ranges", "3,3"], "lists 3 twice"),
        (dict(comm_ranges=[3], mtu=10), ["--comm-ranges", "3", "--mtu", "10"], "is not an MTU"),
        (dict(comm_ranges=[3], presume="all"), ["--comm-ranges", "3", "--presume", "all"], "presume mode"),
        (dict(comm_ranges=[3], comm_model="air"), ["--comm-ranges", "3", "--comm-model", "air"], "is not a radio model"),
        (dict(methods=["hedac"], comm_ranges=[3], zones=True),
         ["--methods", "hedac", "--comm-ranges", "3", "--zones"], "has no effect on hedac"),
        (dict(methods=["nf"], comm_ranges=[3], presume="oracle"),
         ["--methods", "nf", "--comm-ranges", "3", "--presume", "oracle"], "has no effect on nf"),
        (dict(loss_probs=[1.5]), ["--loss-probs", "1.5"], "is outside [0, 1]"),
        (dict(shard="3/2"), ["--shard", "3/2"], "K must be in 1..=N"),
        (dict(preset="paper2", agents=[2]), ["--preset", "paper2", "--agents", "2"], "fixes the protocol"),
        (dict(preset="paper2", methods=["cu_zone"]), ["--preset", "paper2", "--methods", "cu_zone"],
         "cu_zone: the preset does not run it"),
        (dict(preset="paper2", sizes=[63]), ["--preset", "paper2", "--sizes", "63"],
         "63: the preset's sizes are 15, 31"),
        (dict(model="p2", methods=["cu_zone"]), ["--model", "p2", "--methods", "cu_zone"],
         "p2 runs the paper's seven methods, and cu_zone is not one of them"),
        (dict(sizes=[15, 14]), ["--sizes", "15,14"], "both make 15x15 mazes"),
    ],
)
def test_sweep_errors_are_the_cli_messages(cli, tmp_path, kwargs, flags, phrase):
    # runs=1 so that a check that failed to refuse would not start the paper's 84,000 runs
    # (a preset takes --runs too).
    kwargs = dict(runs=1, **kwargs)
    flags = ["--runs", "1", *flags]
    with pytest.raises(ValueError) as e:
        mazeswarm.sweep(**kwargs)
    msg = str(e.value)
    assert "\n" not in msg
    assert phrase in msg, msg
    code, _, err = run_cli(cli, "sweep", *flags, "--out", str(tmp_path / "o"))
    assert code != 0
    assert phrase in err, err
