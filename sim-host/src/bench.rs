//! `mazeswarm bench`: the benchmarks behind BENCHMARKS.md — replay time of the golden
//! scenarios against the published code's own time, and agent-steps per second per method.
//!
//! These are measurements, not tests: nothing here passes or fails.
//!
//! Times are the process's CPU time (`CLOCK_PROCESS_CPUTIME_ID`; the benchmarks run one
//! exploration at a time), which is the wall time on an idle machine and, unlike wall time,
//! does not grow when other processes share the cores. Elsewhere than on Unix it is the
//! wall time.

use std::fmt::Write as _;
use std::path::Path;
use std::time::{Duration, Instant};

use anyhow::Context as _;
use mazeswarm_core::methods::Params;
use mazeswarm_core::{MethodKind, StopReason};

use crate::scenario::Scenario;
use mazeswarm_core::methods::HedacField;

use crate::sim::{Maze, Planner, Record, RunSpec, simulate};

/// A clock for the benchmarks: CPU time of this process where available, else wall time.
#[derive(Clone, Copy, Debug)]
pub struct Clock(Result<Duration, Instant>);

impl Clock {
    /// The time now.
    pub fn now() -> Clock {
        Clock(process_cpu_time().ok_or_else(Instant::now))
    }

    /// Time since `self`, in seconds.
    pub fn secs(&self) -> f64 {
        match self.0 {
            Ok(t0) => process_cpu_time().map_or(0.0, |t| t.saturating_sub(t0).as_secs_f64()),
            Err(t0) => t0.elapsed().as_secs_f64(),
        }
    }
}

#[cfg(unix)]
fn process_cpu_time() -> Option<Duration> {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `ts` is a valid, writable timespec; the call only writes it.
    let rc = unsafe { libc::clock_gettime(libc::CLOCK_PROCESS_CPUTIME_ID, &mut ts) };
    (rc == 0).then(|| Duration::new(ts.tv_sec as u64, ts.tv_nsec as u32))
}

#[cfg(not(unix))]
fn process_cpu_time() -> Option<Duration> {
    None
}

/// One golden file's timing.
#[derive(Clone, Debug)]
pub struct GoldenTiming {
    /// Scenario name.
    pub name: String,
    /// Method.
    pub method: MethodKind,
    /// Our mean wall time per replay, seconds.
    pub ours_s: f64,
    /// The published code's time, seconds.
    pub reference_s: f64,
}

/// Replays every `*.json` in `dir` `repeats` times and times it.
pub fn time_goldens(dir: &Path, repeats: u32) -> anyhow::Result<Vec<GoldenTiming>> {
    let mut files: Vec<_> = std::fs::read_dir(dir)
        .with_context(|| dir.display().to_string())?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .collect();
    files.sort();
    let mut out = Vec::new();
    for f in files {
        let s = Scenario::from_file(&f).with_context(|| f.display().to_string())?;
        let reference_s = s
            .expected
            .as_ref()
            .and_then(|e| e.get("reference_wall_s"))
            .and_then(|v| v.as_f64())
            .unwrap_or(f64::NAN);
        // The exploration as `replay` runs it (trace and goals recorded), without the lower
        // bound that `replay` adds to its result: that is not the published code's work.
        let maze = Maze::from_rows(&s.maze);
        let spec = RunSpec::of(&s, Planner::Team);
        let t = Clock::now();
        for _ in 0..repeats.max(1) {
            let record = Record {
                trace: true,
                ..Record::default()
            };
            simulate(&maze, &s.starts, &spec, record).with_context(|| f.display().to_string())?;
        }
        out.push(GoldenTiming {
            name: s.name.clone(),
            method: s.method,
            ours_s: t.secs() / f64::from(repeats.max(1)),
            reference_s,
        });
    }
    Ok(out)
}

/// What a timed batch of runs did: agent steps, seconds of simulation, cells of a maze.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Timed {
    steps: u64,
    secs: f64,
    cells: usize,
}

/// Runs `spec` on `runs` generated mazes (seeds `seed_base + run`) of `size`, obstacle
/// probability `p`, `agents` agents, and times the runs (not the generation).
fn time_runs(
    spec: &RunSpec,
    (size, p, agents): (usize, f64, usize),
    runs: u32,
    seed_base: u64,
) -> anyhow::Result<Timed> {
    let mut t = Timed::default();
    for run in 0..runs {
        let (maze, starts) = Maze::generate(size, p, agents, seed_base + u64::from(run))
            .with_context(|| format!("size {size} p {p} agents {agents}"))?;
        t.cells = maze.rows * maze.cols;
        let start = Clock::now();
        let r = simulate(&maze, &starts, spec, Record::default())?;
        t.secs += start.secs();
        t.steps += u64::from(r.rounds) * agents as u64;
    }
    Ok(t)
}

/// Agent-steps per second of `kind` on `runs` generated mazes of `size` for each `p`.
pub fn steps_per_second(
    kind: MethodKind,
    field: HedacField,
    size: usize,
    agents: usize,
    p: f64,
    runs: u32,
) -> anyhow::Result<f64> {
    let spec = RunSpec::new(kind).with_field(field);
    let t = time_runs(&spec, (size, p, agents), runs, 0xbe9c_0000)?;
    Ok(t.steps as f64 / t.secs.max(1e-12))
}

/// The whole benchmark as Markdown.
pub fn report(golden_dir: &Path, repeats: u32, runs: u32) -> anyhow::Result<String> {
    let mut md = String::new();
    let timings = time_goldens(golden_dir, repeats)?;
    let _ = writeln!(
        md,
        "### Golden replays ({} files, mean of {repeats} replays each)\n",
        timings.len()
    );
    let _ = writeln!(
        md,
        "| method | files | ours (ms, total) | published (ms, total) | speed-up |"
    );
    let _ = writeln!(md, "|---|---:|---:|---:|---:|");
    let (mut all_ours, mut all_ref) = (0.0, 0.0);
    for m in MethodKind::ALL {
        let ts: Vec<_> = timings.iter().filter(|t| t.method == m).collect();
        if ts.is_empty() {
            continue;
        }
        let ours: f64 = ts.iter().map(|t| t.ours_s).sum();
        let theirs: f64 = ts.iter().map(|t| t.reference_s).sum();
        all_ours += ours;
        all_ref += theirs;
        let _ = writeln!(
            md,
            "| {m} | {} | {:.3} | {:.1} | {:.0}x |",
            ts.len(),
            ours * 1e3,
            theirs * 1e3,
            theirs / ours
        );
    }
    let _ = writeln!(
        md,
        "| **all** | {} | {:.3} | {:.1} | {:.0}x |\n",
        timings.len(),
        all_ours * 1e3,
        all_ref * 1e3,
        all_ref / all_ours
    );
    let _ = writeln!(
        md,
        "### Agent-steps per second, 15x15, {runs} generated mazes per cell\n"
    );
    let _ = writeln!(
        md,
        "| method | p=0.85, 1 agent | p=0.85, 10 agents | p=0.15, 1 agent | p=0.15, 10 agents |"
    );
    let _ = writeln!(md, "|---|---:|---:|---:|---:|");
    let rows: Vec<(MethodKind, HedacField, &str)> = MethodKind::ALL
        .into_iter()
        .map(|m| (m, HedacField::F64, m.name()))
        .chain([
            (MethodKind::Hedac, HedacField::F32, "hedac (f32)"),
            (MethodKind::Hedac, HedacField::Fixed, "hedac (I16F16)"),
        ])
        .collect();
    for (m, field, label) in rows {
        let mut line = format!("| {label} |");
        for p in [0.85, 0.15] {
            for agents in [1, 10] {
                let sps = steps_per_second(m, field, 15, agents, p, runs)?;
                let _ = write!(line, " {} |", human(sps));
            }
        }
        let _ = writeln!(md, "{line}");
    }
    md.push('\n');
    md.push_str(&decentralized_cost(runs.div_ceil(4))?);
    Ok(md)
}

/// Time per agent step of decentralized runs with a perfect radio against the team
/// planner's, on the same mazes, two ways: the planner's own calls (every robot's
/// `catch_up` and `act`, without the encoding of its frames, against the team planner's
/// `step_round`: the `planning_s` of both results), and the whole simulation (encoding every
/// frame and decoding it at every receiver, the simulated air and the union of the maps
/// included).
/// A robot plans only its own goal when the method plans in order (docs/decentralized.md
/// §4), so its share of a round's planning is about one agent's; cu_bso's assignment needs
/// every agent's distances, and HEDAC's field is every robot's own.
pub fn decentralized_cost(runs: u32) -> anyhow::Result<String> {
    use crate::air::Comm;
    let mut md = String::new();
    let _ = writeln!(
        md,
        "### Decentralized planning against the team planner, 15x15, {runs} generated mazes per cell
"
    );
    let _ = writeln!(
        md,
        "Time per agent step with a perfect radio, as a multiple of the team planner's on the same mazes (the decisions are the same): *planner*, the robots' planner calls (`catch_up` and `act`; the `planning_s` of the results) against the team planner's; *run*, the whole simulation: every frame encoded and decoded by every receiver, the simulated air and the union of the maps included.\n"
    );
    let _ = writeln!(
        md,
        "| method | p=0.85, 4 agents: planner | run | p=0.85, 10 agents: planner | run | p=0.15, 4 agents: planner | run | p=0.15, 10 agents: planner | run |"
    );
    let _ = writeln!(md, "|---|---:|---:|---:|---:|---:|---:|---:|---:|");
    for m in MethodKind::ALL {
        let spec = RunSpec::new(m);
        let mut line = format!("| {m} |");
        for p in [0.85, 0.15] {
            for agents in [4usize, 10] {
                let (mut team, mut robots) = (Timed::default(), Timed::default());
                let (mut team_plan, mut robots_plan) = (0.0, 0.0);
                for run in 0..runs {
                    let (maze, starts) =
                        Maze::generate(15, p, agents, 0xbe9c_0000 + u64::from(run))?;
                    let t = Clock::now();
                    let r = simulate(&maze, &starts, &spec, Record::default())?;
                    team.secs += t.secs();
                    team_plan += r.planning_s;
                    team.steps += u64::from(r.rounds) * agents as u64;
                    let t = Clock::now();
                    let radio = spec.clone().with_planner(Planner::Radio(Comm::PERFECT));
                    let d = simulate(&maze, &starts, &radio, Record::default())?;
                    robots.secs += t.secs();
                    robots_plan += d.planning_s;
                    let simulated = d.comm.map_or(d.rounds, |c| c.rounds_simulated);
                    robots.steps += u64::from(simulated) * agents as u64;
                }
                let per = |secs: f64, t: &Timed| secs / t.steps.max(1) as f64;
                let ratio = |a: f64, b: f64| a / b.max(1e-15);
                let _ = write!(
                    line,
                    " {:.2}x | {:.2}x |",
                    ratio(per(robots_plan, &robots), per(team_plan, &team)),
                    ratio(per(robots.secs, &robots), per(team.secs, &team))
                );
            }
        }
        let _ = writeln!(md, "{line}");
    }
    Ok(md)
}

fn human(v: f64) -> String {
    if v >= 1e6 {
        format!("{:.2} M", v / 1e6)
    } else if v >= 1e3 {
        format!("{:.1} k", v / 1e3)
    } else {
        format!("{v:.0}")
    }
}

/// A maze and its starts.
type Case = (Maze, Vec<(usize, usize)>);

/// How one HEDAC field type fares against `f64` on a set of scenarios.
#[derive(Clone, Debug, Default)]
struct FieldTally {
    decisions: u64,
    agreeing: u64,
    identical_runs: u32,
    rounds: u64,
    explored: u32,
}

/// HEDAC with `f32` and 16.16 fixed point against `f64`: on every f64 decision, whether the
/// other type picks the same cell from the same state; then whole runs of each type, their
/// rounds and whether the trace is identical. Scenarios: the hedac goldens in `golden_dir`
/// and `runs` generated 15x15 mazes per density (agents 1, 2, 4, 6, 8, 10 in turn).
pub fn hedac_fields(golden_dir: &Path, runs: u32) -> anyhow::Result<String> {
    use mazeswarm_core::grid::Grid;
    use mazeswarm_core::methods::Hedac;
    use mazeswarm_core::search::Bfs;
    use mazeswarm_core::{Cell, Config, Explorer, Method, Step};

    const C: usize = 1024;
    const A: usize = 16;
    let mut sets: Vec<(String, Vec<Case>)> = Vec::new();
    let mut goldens = Vec::new();
    let mut files: Vec<_> = std::fs::read_dir(golden_dir)
        .with_context(|| golden_dir.display().to_string())?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            p.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| n.starts_with("hedac-"))
        })
        .collect();
    files.sort();
    for f in files {
        let s = Scenario::from_file(&f).with_context(|| f.display().to_string())?;
        goldens.push((Maze::from_rows(&s.maze), s.starts));
    }
    sets.push((format!("hedac goldens ({})", goldens.len()), goldens));
    for p in [0.85, 0.15] {
        let mut v = Vec::new();
        for run in 0..runs {
            let agents = [1, 2, 4, 6, 8, 10][run as usize % 6];
            v.push(
                Maze::generate(15, p, agents, 0x4ed0_0000 + u64::from(run))
                    .with_context(|| format!("size 15 p {p} agents {agents}"))?,
            );
        }
        sets.push((format!("15x15, p = {p} ({runs})"), v));
    }

    let mut md = String::from(
        "| scenarios | field | f64 decisions reproduced | runs with the f64 trace | mean rounds (f64) | explored |\n|---|---|---:|---:|---:|---:|\n",
    );
    for (label, cases) in &sets {
        let mut t32 = FieldTally::default();
        let mut tfx = FieldTally::default();
        let mut t64 = FieldTally::default();
        for (maze, starts) in cases {
            let mut grid: Grid<C> = maze.to_grid()?;
            let d = grid.dims();
            let cells: Vec<Cell> = starts.iter().filter_map(|&(r, c)| d.cell(r, c)).collect();
            // The parameters of `RunSpec::new(MethodKind::Hedac)`, which the whole runs
            // below use, in the three number types side by side.
            let (alpha, iterations) = (
                Params::default().hedac_alpha,
                Params::default().hedac_iterations,
            );
            let mut ex: Box<Explorer<C, A, Hedac<f64, C>>> = Box::new(Explorer::new(
                &grid,
                &cells,
                Hedac::new(alpha, iterations),
                Config::default(),
            )?);
            let mut h32: Box<Hedac<f32, C>> = Box::new(Hedac::new(alpha, iterations));
            let mut hfx: Box<Hedac<fixed::types::I16F16, C>> =
                Box::new(Hedac::new(alpha, iterations));
            let mut bfs: Box<Bfs<C>> = Box::new(Bfs::new());
            let Ok(()) = ex.begin(&mut grid);
            loop {
                if !ex.in_round() {
                    h32.compute(ex.team());
                    hfx.compute(ex.team());
                }
                let agent = ex.next_agent();
                let c32 = Method::<A>::next_cell(&mut *h32, ex.team(), agent, &mut bfs.view());
                let cfx = Method::<A>::next_cell(&mut *hfx, ex.team(), agent, &mut bfs.view());
                let Ok(step) = ex.step_agent(&mut grid);
                let chosen = match step {
                    Step::Finished(_) => break,
                    Step::Moved { to, .. } => Some(to),
                    Step::Stayed { .. } => None,
                };
                for (t, c) in [(&mut t32, c32), (&mut tfx, cfx)] {
                    t.decisions += 1;
                    t.agreeing += u64::from(c == chosen);
                }
            }
            let record = || Record {
                trace: true,
                ..Record::default()
            };
            let spec = |field| RunSpec::new(MethodKind::Hedac).with_field(field);
            let r64 = simulate(maze, starts, &spec(HedacField::F64), record())?;
            t64.rounds += u64::from(r64.rounds);
            t64.explored += u32::from(r64.stopped == StopReason::Explored);
            for (t, field) in [(&mut t32, HedacField::F32), (&mut tfx, HedacField::Fixed)] {
                let r = simulate(maze, starts, &spec(field), record())?;
                t.rounds += u64::from(r.rounds);
                t.identical_runs += u32::from(r.trace == r64.trace);
                t.explored += u32::from(r.stopped == StopReason::Explored);
            }
        }
        let n = cases.len().max(1) as f64;
        let _ = writeln!(
            md,
            "| {label} | f64 | 100% | 100% | {:.2} | {:.0}% |",
            t64.rounds as f64 / n,
            100.0 * f64::from(t64.explored) / n
        );
        for (name, t) in [("f32", &t32), ("I16F16", &tfx)] {
            let _ = writeln!(
                md,
                "| {label} | {name} | {:.2}% | {:.1}% | {:.2} ({:+.1}%) | {:.0}% |",
                100.0 * t.agreeing as f64 / t.decisions.max(1) as f64,
                100.0 * f64::from(t.identical_runs) / n,
                t.rounds as f64 / n,
                100.0 * (t.rounds as f64 - t64.rounds as f64) / (t64.rounds as f64).max(1.0),
                100.0 * f64::from(t.explored) / n
            );
        }
    }
    Ok(md)
}

/// One point of the scaling benchmark: method, cells, seconds per agent step.
pub type ScalingPoint = (String, f64, f64);

/// Time per agent step of every method against the number of cells: `runs` generated mazes
/// per size (obstacle probability `p`, `agents` agents). Returns the Markdown table and the
/// points `(method, cells, seconds per agent step)`.
pub fn scaling(
    sizes: &[usize],
    agents: usize,
    p: f64,
    runs: u32,
) -> anyhow::Result<(String, Vec<ScalingPoint>)> {
    let mut md = format!(
        "| method |{}\n|---|{}\n",
        sizes
            .iter()
            .map(|&s| {
                let g = mazeswarm_core::maze::generated_side(s);
                format!(" {g}x{g} ({} cells) |", g * g)
            })
            .collect::<String>(),
        "---:|".repeat(sizes.len())
    );
    let mut points = Vec::new();
    for m in MethodKind::ALL {
        let mut line = format!("| {m} |");
        for &size in sizes {
            let t = time_runs(&RunSpec::new(m), (size, p, agents), runs, 0x5ca1_0000)?;
            let per_step = t.secs / t.steps.max(1) as f64;
            points.push((m.name().to_owned(), t.cells as f64, per_step));
            let _ = write!(line, " {:.2} µs |", per_step * 1e6);
        }
        let _ = writeln!(md, "{line}");
    }
    Ok((md, points))
}

/// One cell of [`per_step`]: a method, a team size, an obstacle probability, and what its
/// runs did.
#[derive(Clone, Copy, Debug)]
pub struct StepCell {
    /// Method.
    pub method: MethodKind,
    /// Obstacle probability.
    pub p: f64,
    /// Agents.
    pub agents: usize,
    /// Agent steps (rounds x agents) of all the cell's runs.
    pub steps: u64,
    /// CPU seconds of the runs (the exploration alone, as `bench speed`).
    pub secs: f64,
}

/// µs per agent step of each of `methods` on `runs` generated mazes of `size` for every team
/// size of `agents` and every obstacle probability of `probs` (the mazes and starts of
/// `bench speed`'s seeds), as a Markdown table, and the cells. Issue 27's target: cu_new at
/// most 1 µs on 15x15 for every team size of the paper. The agent steps of the whole command
/// are printed too, so that an instruction count of it (callgrind) divides into instructions
/// per agent step.
pub fn per_step(
    methods: &[MethodKind],
    size: usize,
    agents: &[usize],
    probs: &[f64],
    runs: u32,
) -> anyhow::Result<(String, Vec<StepCell>)> {
    let side = mazeswarm_core::maze::generated_side(size);
    let mut md = format!(
        "µs per agent step (CPU time, the exploration alone), {side}x{side}, {runs} generated mazes per cell\n\n| method | p |"
    );
    for a in agents {
        let _ = write!(md, " {a} |");
    }
    let _ = writeln!(
        md,
        " all |\n|---|---:|{}---:|",
        "---:|".repeat(agents.len())
    );
    let mut cells = Vec::new();
    let mut total_steps = 0u64;
    for &m in methods {
        for &p in probs {
            let _ = write!(md, "| {m} | {p} |");
            let (mut steps, mut secs) = (0u64, 0.0);
            for &a in agents {
                let t = time_runs(&RunSpec::new(m), (size, p, a), runs, 0xbe9c_0000)?;
                let _ = write!(md, " {:.3} |", t.secs / t.steps.max(1) as f64 * 1e6);
                cells.push(StepCell {
                    method: m,
                    p,
                    agents: a,
                    steps: t.steps,
                    secs: t.secs,
                });
                steps += t.steps;
                secs += t.secs;
            }
            total_steps += steps;
            let _ = writeln!(md, " {:.3} |", secs / steps.max(1) as f64 * 1e6);
        }
    }
    let _ = writeln!(md, "\nAgent steps in all: {total_steps}");
    Ok((md, cells))
}
