//! The follow-up paper's limited-communication model ("p2"), as its published code runs it
//! (docs/paper2.md): every robot keeps its own map and exchanges it with robots within
//! Manhattan range after every single move; the maze is split into Voronoi regions of the
//! starts; goals come from goal groups whose maps are merged for free; a central observer
//! (`[CENTRAL]`) decides when the run ends and which region a finished robot takes next.
//! Any of the seven methods runs under it; cu_new under it is the paper's CU-LVP.
//!
//! This is a simulator of a team with a central observer, not robot firmware: it lives in
//! the host crate.
//!
//! ```
//! use mazeswarm_core::MethodKind;
//! use mazeswarm_sim::p2::{P2Spec, P2Stop, simulate};
//! use mazeswarm_sim::sim::Maze;
//! let (maze, starts) = Maze::generate(15, 0.85, 4, 7).unwrap();
//! let r = simulate(&maze, &starts, &P2Spec::new(MethodKind::CuNew, 7)).unwrap();
//! assert_eq!(r.stopped, P2Stop::Complete);
//! assert_eq!(r.comm_cost, r.comm_pairs * 2 * 15 * 15);
//! ```

mod goals;
mod grid;
mod hedac;
mod observer;
mod pyset;
mod region;
mod run;
mod team;
pub mod validate;

use std::fmt;

use mazeswarm_core::MethodKind;
use rand_core::SeedableRng;
use rand_xoshiro::Xoshiro256PlusPlus;
use serde::Serialize;

use crate::sim::Maze;
use crate::sweep::mix;

/// How a p2 run ended.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum P2Stop {
    /// The union of the robots' maps is complete (the observer's stop rule).
    #[default]
    Complete,
    /// Every robot stood still in one round (not HEDAC).
    Stuck,
    /// HEDAC: the tenth round without a move.
    Stalled,
    /// The safety limit on rounds (not part of the published model).
    RoundLimit,
}

impl fmt::Display for P2Stop {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            P2Stop::Complete => "complete",
            P2Stop::Stuck => "stuck",
            P2Stop::Stalled => "stalled",
            P2Stop::RoundLimit => "round_limit",
        })
    }
}

/// One p2 run's settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct P2Spec {
    /// The method (any of [`MethodKind::ALL`]); cu_new is CU-LVP.
    pub method: MethodKind,
    /// View range (the paper: 2).
    pub view_range: u8,
    /// Broadcast range, Manhattan; `None`: `floor(max(rows, cols) / 4)` as the paper.
    pub range: Option<usize>,
    /// lambda; `None`: the paper's (0.2 for cu_new, 0.8 for cu_jgr).
    pub lambda: Option<f64>,
    /// HEDAC's alpha (10).
    pub hedac_alpha: f64,
    /// HEDAC's Jacobi sweeps (100).
    pub hedac_iterations: u32,
    /// Seed of the run's own random source: the initial goals (a random free cell each, as
    /// the published experiments) and cu_mnm's path ties. Not the maze's seed.
    pub seed: u64,
    /// Rounds after which the run stops (`None`: 10 per cell of the grid, a guard only).
    pub round_limit: Option<u32>,
}

impl P2Spec {
    /// The paper's settings for `method`.
    pub fn new(method: MethodKind, seed: u64) -> P2Spec {
        P2Spec {
            method,
            view_range: 2,
            range: None,
            lambda: None,
            hedac_alpha: 10.0,
            hedac_iterations: 100,
            seed,
            round_limit: None,
        }
    }
}

/// One p2 run's counts, as the published code counts them.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct P2Result {
    /// `p2`.
    pub model: &'static str,
    /// The method's name.
    pub method: &'static str,
    /// Grid rows.
    pub rows: usize,
    /// Grid columns.
    pub cols: usize,
    /// Robots.
    pub agents: usize,
    /// Broadcast range used.
    pub range: usize,
    /// Rounds until the stop.
    pub rounds: u32,
    /// Moves of all robots.
    pub cost: u64,
    /// The published count: `2 x rows x cols` cells per ordered pair in range per broadcast.
    pub comm_cost: u64,
    /// The same exchanges priced at 2 bits a cell: `2 x ceil(rows x cols / 4)` bytes per
    /// ordered pair (two maps, each packed four cells to a byte).
    pub comm_bytes_2bit: u64,
    /// Ordered pairs that exchanged, over the run.
    pub comm_pairs: u64,
    /// Coverage of the union of the maps at the stop.
    pub coverage: f64,
    /// Known interior cells of the union whose value matches the truth / interior cells.
    pub map_quality: f64,
    /// The published code's map quality of the union: 1 - (cells where "known free" and
    /// "truly free" disagree) / all cells (docs/metrics.md §1).
    pub published_map_quality: f64,
    /// Interior cells no robot knows at the stop.
    pub unknown_left: usize,
    /// Of those, the cells no robot can reach from where it stands through cells the union
    /// does not know as walls (walls block, robots do not).
    pub unreachable_left: usize,
    /// Why the run stopped.
    pub stopped: P2Stop,
}

/// A p2 run that cannot start.
#[derive(Clone, Debug, PartialEq)]
pub enum P2Error {
    /// Not one of the seven methods.
    Method(MethodKind),
    /// No robots.
    NoAgents,
    /// A start outside the maze or on a wall.
    StartNotFree(usize, (usize, usize)),
    /// Two robots on one cell.
    SameStart(usize, usize),
    /// The maze is smaller than 3x3 or its cells do not match its size.
    BadMaze,
    /// The maze has more cells than the round counter can guard.
    TooLarge,
}

impl fmt::Display for P2Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            P2Error::Method(m) => write!(
                f,
                "method {} is not one of the paper's seven, which the p2 model runs",
                m.name()
            ),
            P2Error::NoAgents => f.write_str("the p2 model needs at least one robot"),
            P2Error::StartNotFree(k, (r, c)) => {
                write!(
                    f,
                    "robot {k}'s start ({r}, {c}) is not a free cell of the maze"
                )
            }
            P2Error::SameStart(a, b) => write!(f, "robots {a} and {b} start on the same cell"),
            P2Error::BadMaze => f.write_str("the maze must be at least 3x3, rows x cols cells"),
            P2Error::TooLarge => f.write_str("the maze is too large for the p2 model"),
        }
    }
}

impl std::error::Error for P2Error {}

/// Counts of a run in progress.
#[derive(Clone, Copy, Debug, Default)]
struct Tally {
    rounds: u32,
    cost: u64,
    pairs: u64,
    stopped: P2Stop,
}

/// Runs `spec.method` under the p2 model on `maze` from `starts` (row, column).
pub fn simulate(
    maze: &Maze,
    starts: &[(usize, usize)],
    spec: &P2Spec,
) -> Result<P2Result, P2Error> {
    if !MethodKind::ALL.contains(&spec.method) {
        return Err(P2Error::Method(spec.method));
    }
    if starts.is_empty() {
        return Err(P2Error::NoAgents);
    }
    if maze.rows < 3 || maze.cols < 3 || maze.free.len() != maze.rows * maze.cols {
        return Err(P2Error::BadMaze);
    }
    let dims = grid::Dims {
        rows: maze.rows,
        cols: maze.cols,
    };
    let limit = spec
        .round_limit
        .unwrap_or(u32::try_from(dims.len().saturating_mul(10)).map_err(|_| P2Error::TooLarge)?);
    let mut cells = Vec::with_capacity(starts.len());
    for (k, &(r, c)) in starts.iter().enumerate() {
        let i = r * maze.cols + c;
        if r >= maze.rows || c >= maze.cols || maze.free.get(i) != Some(&true) {
            return Err(P2Error::StartNotFree(k, (r, c)));
        }
        if let Some(j) = cells.iter().position(|&x| x == i) {
            return Err(P2Error::SameStart(j, k));
        }
        cells.push(i);
    }
    let range = spec.range.unwrap_or(maze.rows.max(maze.cols) / 4);
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(mix(spec.seed ^ 0x7032_6d6f_6465_6c00));
    let mut team = team::Team::new(dims, maze.free.clone(), spec.view_range, range, &cells);
    // Random initial goals, as the published experiments draw them (decisive only where a
    // rule keeps a goal it cannot improve on: cu_bso's all-unreachable ties, HEDAC's first
    // fallback).
    let free: Vec<usize> = (0..dims.len())
        .filter(|&i| maze.free.get(i) == Some(&true))
        .collect();
    for g in team.goal.iter_mut() {
        let k = mazeswarm_core::util::below(&mut rng, free.len() as u32) as usize;
        *g = free.get(k).copied().unwrap_or(*g);
    }
    let rule = goals::Rule {
        kind: spec.method,
        lambda_new: spec.lambda.unwrap_or(0.2),
        lambda_jgr: spec.lambda.unwrap_or(0.8),
    };
    let (t, obs) = run::run(
        &mut team,
        &rule,
        (spec.hedac_alpha, spec.hedac_iterations),
        limit,
        &mut rng,
    );
    let end = End::of(&team, dims);
    let len = dims.len() as u64;
    Ok(P2Result {
        model: "p2",
        method: spec.method.name(),
        rows: maze.rows,
        cols: maze.cols,
        agents: starts.len(),
        range,
        rounds: t.rounds,
        cost: t.cost,
        comm_cost: t.pairs * 2 * len,
        comm_bytes_2bit: t.pairs * 2 * len.div_ceil(4),
        comm_pairs: t.pairs,
        coverage: obs.coverage(),
        map_quality: end.matching as f64 / dims.interior().max(1) as f64,
        published_map_quality: 1.0 - end.published_wrong as f64 / dims.len().max(1) as f64,
        unknown_left: end.unknown,
        unreachable_left: end.unreachable,
        stopped: t.stopped,
    })
}

/// What the union of the robots' maps holds at the stop, against the truth: the figures of
/// docs/metrics.md §1 for a p2 run (read after the run, by no robot).
struct End {
    /// Known interior cells whose value matches the truth.
    matching: usize,
    /// Cells, ring included, where "known free" and "truly free" disagree.
    published_wrong: usize,
    /// Interior cells no robot knows.
    unknown: usize,
    /// Of those, the cells no robot can reach through cells not known as walls.
    unreachable: usize,
}

impl End {
    fn of(team: &team::Team, dims: grid::Dims) -> End {
        let len = dims.len();
        // The union: a cell is known if some robot knows it; a wall if some robot saw one.
        let mut known = vec![false; len];
        let mut wall = vec![false; len];
        for k in 0..team.n() {
            for (x, &v) in team.map(k).iter().enumerate() {
                if v != grid::UNKNOWN {
                    known[x] = true;
                    wall[x] |= v == grid::WALL;
                }
            }
        }
        let truly_free = |x: usize| team.truth.get(x) == Some(&true);
        let mut end = End {
            matching: 0,
            published_wrong: 0,
            unknown: 0,
            unreachable: 0,
        };
        for x in 0..len {
            if (known[x] && !wall[x]) != truly_free(x) {
                end.published_wrong += 1;
            }
            if dims.on_ring(x) {
                continue;
            }
            if !known[x] {
                end.unknown += 1;
            } else if wall[x] != truly_free(x) {
                end.matching += 1;
            }
        }
        if end.unknown > 0 {
            // Breadth-first from every robot through cells not known as walls.
            let mut seen = vec![false; len];
            let mut queue: std::collections::VecDeque<usize> = team.pos.iter().copied().collect();
            for &p in &team.pos {
                if let Some(s) = seen.get_mut(p) {
                    *s = true;
                }
            }
            while let Some(x) = queue.pop_front() {
                for d in [grid::N, grid::S, grid::W, grid::E] {
                    if let Some(y) = dims.offset(x, d, 1)
                        && !wall[y]
                        && !seen[y]
                    {
                        seen[y] = true;
                        queue.push_back(y);
                    }
                }
            }
            end.unreachable = (0..len)
                .filter(|&x| !dims.on_ring(x) && !known[x] && !seen[x])
                .count();
        }
        end
    }
}
