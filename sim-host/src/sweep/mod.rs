//! `mazeswarm sweep`: the paper's experiment (docs/model.md §8) as a paired, parallel sweep.
//!
//! Run `i` of a (size, p, agents) group uses the same maze and starts for every method,
//! derived from the seed and the group alone, so methods are compared on identical scenarios
//! and results do not depend on the number of threads. `--shard K/N` runs the runs with
//! `i % N == K - 1`; `merge` joins shards into the outputs a single run writes.
//!
//! - this module: the settings, groups, seeds, rows and the parallel run;
//! - [`files`]: `runs.csv` and `sweep.json` written and read, checked against each other,
//!   and `merge`;
//! - [`journal`]: the state of a sweep under way, which `sweep --resume` finishes;
//! - [`eta`]: how long the rest of a sweep will take, from the explorations timed so far;
//! - [`settings`]: what `--preset` takes beside a preset, and `--model`, for the CLI and
//!   the Python package alike;
//! - [`error`]: what can go wrong in all of it.

mod condition;
pub mod error;
pub mod eta;
pub mod files;
pub mod journal;
pub mod settings;

use std::time::{Duration, Instant};

pub use condition::{Condition, fault_label};

use mazeswarm_core::methods::Params;
use mazeswarm_core::{MethodKind, StopReason};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::air::{Comm, CommModel, CommRange, Presume, Relay};
use crate::sim::{Maze, Record, RunSpec, StopReasonDef, simulate};

pub use error::SweepError;
pub use files::{check_runs, csv_bytes, merge, read_config, read_runs, runs_csv, write_atomic};

/// A method with its lambda: one line of every table and plot.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Variant {
    /// The method.
    #[serde(with = "method_name")]
    pub method: MethodKind,
    /// Its lambda, for methods that have one.
    pub lambda: Option<f64>,
}

impl Variant {
    /// `cu_new` or `cu_new(λ=0.5)` when a lambda sweep shows several.
    pub fn label(&self, show_lambda: bool) -> String {
        match self.lambda {
            Some(l) if show_lambda => format!("{}(λ={l})", self.method),
            _ => self.method.name().to_owned(),
        }
    }
}

mod method_name {
    use mazeswarm_core::MethodKind;
    use serde::{Deserialize, Deserializer, Serializer};

    pub fn serialize<S: Serializer>(m: &MethodKind, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(m.name())
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<MethodKind, D::Error> {
        let s = String::deserialize(d)?;
        s.parse().map_err(serde::de::Error::custom)
    }
}

/// The sweep's settings, saved as `sweep.json` beside its outputs.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SweepConfig {
    /// Methods with their lambdas, in the order of every table (Copeland ties go to the first).
    pub variants: Vec<Variant>,
    /// Requested maze sides.
    pub sizes: Vec<usize>,
    /// Team sizes.
    pub agents: Vec<usize>,
    /// Obstacle probabilities.
    pub obstacle_probs: Vec<f64>,
    /// Runs per group.
    pub runs: u32,
    /// View range.
    pub view_range: u8,
    /// Base seed.
    pub seed: u64,
    /// Whether planning times are measured (off: blank, for byte-identical outputs).
    pub timing: bool,
    /// `(k, n)`: this output holds shard k of n (1-based), if sharded.
    pub shard: Option<(u32, u32)>,
    /// Fault settings run besides the fault-free one, on the same scenarios.
    #[serde(default)]
    pub faults: Vec<Condition>,
    /// The energy prices of `energy_j`.
    #[serde(default)]
    pub energy: crate::energy::Prices,
    /// Runs per group for these sizes instead of `runs` (larger mazes vary less from run
    /// to run, so fewer runs give the same confidence).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub runs_by_size: Vec<(usize, u32)>,
    /// Team sizes for these sizes instead of `agents`.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub agents_by_size: Vec<(usize, Vec<usize>)>,
    /// Who hears whom within range in the decentralized conditions (`Condition::range`).
    #[serde(default, skip_serializing_if = "is_default")]
    pub comm_model: CommModel,
    /// The radio's MTU in the decentralized conditions.
    #[serde(default = "default_mtu", skip_serializing_if = "is_default_mtu")]
    pub mtu: usize,
    /// Rounds after which an unheard teammate's claims lapse in the decentralized conditions
    /// (`None`: the core's default).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub claim_expiry: Option<u32>,
    /// Robots choose goals in their zone first in the decentralized conditions.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub zones: bool,
    /// What robots are told of the cells teammates have seen in the decentralized conditions
    /// (`Comm::presume`; an experiment when not `off`).
    #[serde(default, skip_serializing_if = "is_default")]
    pub presume: Presume,
    /// What robots forward of what they heard in the decentralized conditions
    /// (`Comm::relay`, docs/decentralized.md §15).
    #[serde(default, skip_serializing_if = "is_default")]
    pub relay: Relay,
}

fn is_default<T: Default + PartialEq>(t: &T) -> bool {
    *t == T::default()
}

fn default_mtu() -> usize {
    mazeswarm_core::wire::DEFAULT_MTU
}

fn is_default_mtu(m: &usize) -> bool {
    *m == default_mtu()
}

impl SweepConfig {
    /// The paper's protocol: all seven methods, 15x15, agents 1..10, p 0.85 and 0.15, 1000
    /// runs, view range 2, lambda 0.2 (cu_new) and 0.8 (cu_jgr).
    pub fn paper() -> SweepConfig {
        SweepConfig {
            variants: MethodKind::ALL
                .into_iter()
                .map(|m| Variant {
                    method: m,
                    lambda: m.default_lambda(),
                })
                .collect(),
            sizes: vec![15],
            agents: vec![1, 2, 4, 6, 8, 10],
            obstacle_probs: vec![0.85, 0.15],
            runs: 1000,
            view_range: 2,
            seed: 1,
            timing: true,
            shard: None,
            faults: Vec::new(),
            energy: crate::energy::Prices::default(),
            runs_by_size: Vec::new(),
            agents_by_size: Vec::new(),
            comm_model: CommModel::Manhattan,
            mtu: default_mtu(),
            claim_expiry: None,
            zones: false,
            presume: Presume::Off,
            relay: Comm::PERFECT.relay,
        }
    }

    /// The follow-up paper's protocol (`sweep --preset paper2`, docs/paper2.md §1): every
    /// method on 15x15 and 31x31, p 0.85 and 0.15, 1 to 10 agents (31x31 also 15 and 20),
    /// 500 runs, view range 2, decentralized with the range `floor(max(rows, cols) / 4)` and
    /// zones (docs/decentralized.md §12), and the follow-up paper's own model (condition
    /// `p2`, docs/paper2.md §6) on the same mazes and starts, for the paired comparison; the
    /// team planner on the same mazes is the reference condition.
    pub fn paper2() -> SweepConfig {
        SweepConfig {
            sizes: vec![15, 31],
            agents: vec![1, 2, 4, 6, 8, 10],
            agents_by_size: vec![(31, vec![1, 2, 4, 6, 8, 10, 15, 20])],
            runs: 500,
            faults: vec![
                Condition {
                    range: Some(CommRange::Quarter),
                    ..Condition::default()
                },
                Condition::P2,
            ],
            zones: true,
            ..SweepConfig::paper()
        }
    }

    /// The lambda study (`sweep --preset lambda-study`): cu_new with lambda 0, 0.1, 0.2,
    /// 0.3, 0.5, 0.8 and 1 on sizes 15, 31, 63 and 127, p 0.15, 0.5 and 0.85, 2, 4, 8 and 16
    /// agents, paired across lambdas. Runs per group fall with the size, as the runs' spread
    /// does (see docs/results/lambda-study).
    pub fn lambda_study() -> SweepConfig {
        SweepConfig {
            variants: [0.0, 0.1, 0.2, 0.3, 0.5, 0.8, 1.0]
                .into_iter()
                .map(|l| Variant {
                    method: MethodKind::CuNew,
                    lambda: Some(l),
                })
                .collect(),
            sizes: vec![15, 31, 63, 127],
            agents: vec![2, 4, 8, 16],
            obstacle_probs: vec![0.15, 0.5, 0.85],
            runs: 8000,
            runs_by_size: vec![(31, 900), (63, 450), (127, 220)],
            ..SweepConfig::paper()
        }
    }

    /// Runs per group of maze side `size`.
    pub fn runs_for(&self, size: usize) -> u32 {
        self.runs_by_size
            .iter()
            .find(|&&(s, _)| s == size)
            .map_or(self.runs, |&(_, r)| r)
    }

    /// The fault conditions, the fault-free one first.
    pub fn conditions(&self) -> Vec<Condition> {
        let mut c = vec![Condition::default()];
        c.extend(self.faults.iter().copied().filter(|f| !f.is_none()));
        c
    }

    /// True when several variants share a method (a lambda sweep).
    pub fn is_lambda_sweep(&self) -> bool {
        self.variants.iter().any(|v| {
            self.variants
                .iter()
                .filter(|w| w.method == v.method)
                .count()
                > 1
        })
    }

    /// Team sizes of maze side `size`.
    pub fn agents_for(&self, size: usize) -> &[usize] {
        self.agents_by_size
            .iter()
            .find(|(s, _)| *s == size)
            .map_or(&self.agents, |(_, a)| a)
    }

    /// The groups, in order.
    pub fn groups(&self) -> Vec<Group> {
        let mut g = Vec::new();
        for &size in &self.sizes {
            for &p in &self.obstacle_probs {
                for &agents in self.agents_for(size) {
                    g.push(Group { size, p, agents });
                }
            }
        }
        g
    }

    /// The runs this configuration (or shard) holds of a group of maze side `size`.
    pub fn run_indices(&self, size: usize) -> Vec<u32> {
        let runs = self.runs_for(size);
        match self.shard {
            Some((k, n)) => (0..runs).filter(|i| i % n == k - 1).collect(),
            None => (0..runs).collect(),
        }
    }

    /// Number of explorations.
    pub fn len(&self) -> usize {
        self.groups()
            .iter()
            .map(|g| self.run_indices(g.size).len())
            .sum::<usize>()
            * self.conditions().len()
            * self.variants.len()
    }

    /// True if there is nothing to run.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// The methods that choose their goals by zone (`--zones`): the others decide as without.
pub const ZONE_READERS: &str = "cu_new and nf";

/// True if `m` reads the robots' zones (`--zones`): what the method declares of itself
/// (core's `Properties::zones`).
pub fn reads_zones(m: MethodKind) -> bool {
    crate::run::properties_of(m).zones
}

/// The methods that read the cells presumed seen (`--presume`).
pub const PRESUMED_READERS: &str = "cu_new";

/// True if `m` reads the cells presumed seen (`--presume`): what the method declares of
/// itself (core's `Properties::presumed`).
pub fn reads_presumed(m: MethodKind) -> bool {
    crate::run::properties_of(m).presumed
}

/// A (size, p, agents) group.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Group {
    /// Requested side.
    pub size: usize,
    /// Obstacle probability.
    pub p: f64,
    /// Agents.
    pub agents: usize,
}

/// SplitMix64's finaliser: a well-mixed 64-bit function of its input.
pub const fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// The seed of run `run` of `group`: the same for every method.
pub fn maze_seed(seed: u64, group: &Group, run: u32) -> u64 {
    let mut h = mix(seed);
    for v in [
        group.size as u64,
        group.p.to_bits(),
        group.agents as u64,
        u64::from(run),
    ] {
        h = mix(h ^ v);
    }
    h
}

/// One row of `runs.csv`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunRow {
    /// Method name.
    pub method: String,
    /// Lambda (blank for methods without one).
    pub lambda: Option<f64>,
    /// Requested side.
    pub size: usize,
    /// Obstacle probability.
    pub obstacle_prob: f64,
    /// Agents.
    pub agents: usize,
    /// Run index within the group.
    pub run: u32,
    /// Seed of the maze and starts.
    pub maze_seed: u64,
    /// Rounds.
    pub rounds: u32,
    /// Total moves.
    pub cost: u64,
    /// Known interior cells / cost.
    pub efficiency: f64,
    /// Known interior cells matching the truth / interior cells.
    pub map_quality: f64,
    /// Known interior / interior cells.
    pub coverage: f64,
    /// Stop reason (`explored`, `stuck`, `stalled`, `round_limit`, `no_progress`,
    /// `unreachable`).
    #[serde(with = "StopReasonDef")]
    pub stopped: StopReason,
    /// Fault setting (`none`, `fail0@10`, `loss0.2`, `range3`: [`Condition::label`]).
    #[serde(default, with = "fault_label")]
    pub fault: Condition,
    /// Unknown cells no working agent could reach at the end.
    #[serde(default)]
    pub unreachable_left: usize,
    /// Measured planning time of the whole run (blank with `--timing off`).
    pub planning_s: Option<f64>,
    /// Exploration time as the paper computes it (blank with `--timing off`).
    pub exploration_time_s: Option<f64>,
    /// 90 degree turns (blank for the p2 model, which records no trace; so the other units
    /// of the energy and `energy_j`).
    #[serde(default)]
    pub turns_90: Option<u64>,
    /// 180 degree turns.
    #[serde(default)]
    pub turns_180: Option<u64>,
    /// Rounds an active robot stood still, summed over robots.
    #[serde(default)]
    pub idle_rounds: Option<u64>,
    /// Radio bytes sent.
    #[serde(default)]
    pub radio_tx_bytes: Option<u64>,
    /// Radio bytes received.
    #[serde(default)]
    pub radio_rx_bytes: Option<u64>,
    /// Energy under the sweep's prices, joules.
    #[serde(default)]
    pub energy_j: Option<f64>,
    /// Fewest rounds any team could need on the run's maze and starts (docs/lower-bound.md).
    #[serde(default)]
    pub rounds_lower_bound: Option<u32>,
    /// Fewest moves any team could need.
    #[serde(default)]
    pub cost_lower_bound: Option<u64>,
    /// `rounds / rounds_lower_bound` of a run that explored its maze.
    #[serde(default)]
    pub gap: Option<f64>,
    /// Decentralized runs: the round at which every robot's own map was complete (blank if
    /// some robot never completed it, and for the team planner).
    #[serde(default)]
    pub rounds_all_know: Option<u32>,
    /// Decentralized runs: bytes of the frames sent (each broadcast once).
    #[serde(default)]
    pub comm_bytes: u64,
    /// Decentralized runs: frames sent.
    #[serde(default)]
    pub comm_frames: u64,
    /// Decentralized runs: cells carried by the frames sent.
    #[serde(default)]
    pub comm_cells: u64,
    /// Decentralized runs: frames lost on the way to a robot in range.
    #[serde(default)]
    pub frames_dropped: u64,
    /// p2 runs: the published count of communication, `2 x rows x cols` cells per ordered
    /// pair in range per broadcast (blank for our planners).
    #[serde(default)]
    pub comm_cost: Option<u64>,
    /// p2 runs: the same exchanges priced at 2 bits a cell, bytes (blank for our planners).
    #[serde(default)]
    pub comm_bytes_2bit: Option<u64>,
}

/// One run's scenario: its group, run index, seed, maze and starts.
type Scenario = (Group, u32, u64, Maze, Vec<(usize, usize)>);

/// Which run a row is, fault setting aside: method, lambda, group and run index.
pub type RunKey = (String, Option<u64>, usize, u64, usize, u32);

impl RunRow {
    /// The row's (size, p, agents) group.
    pub fn group(&self) -> Group {
        Group {
            size: self.size,
            p: self.obstacle_prob,
            agents: self.agents,
        }
    }

    /// True for a run of variant `v` in group `g` (any fault setting).
    pub fn is_of(&self, v: &Variant, g: &Group) -> bool {
        self.method == v.method.name() && self.lambda == v.lambda && self.group() == *g
    }

    /// The row's identity apart from its fault setting.
    pub fn key(&self) -> RunKey {
        (
            self.method.clone(),
            self.lambda.map(f64::to_bits),
            self.size,
            self.obstacle_prob.to_bits(),
            self.agents,
            self.run,
        )
    }
}

/// Where the runs of a configuration go: each row's group, fault condition, variant and run.
#[derive(Clone, Debug)]
pub struct Layout<'a> {
    cfg: &'a SweepConfig,
    groups: Vec<Group>,
    conditions: Vec<Condition>,
}

/// A run's place in a sweep: group, fault condition and variant (positions in
/// [`SweepConfig::groups`], [`SweepConfig::conditions`] and `variants`) and run index.
pub type Place = (usize, usize, usize, u32);

impl<'a> Layout<'a> {
    /// The layout of `cfg`.
    pub fn new(cfg: &'a SweepConfig) -> Self {
        Layout {
            cfg,
            groups: cfg.groups(),
            conditions: cfg.conditions(),
        }
    }

    /// Where `row` goes in the sweep, or `None` if no run of the sweep (or of its shard) would
    /// write it: another group, method, fault setting, run index or maze seed.
    pub fn place(&self, row: &RunRow) -> Option<Place> {
        let g = self.groups.iter().position(|g| *g == row.group())?;
        let c = self.conditions.iter().position(|c| *c == row.fault)?;
        let v = self
            .cfg
            .variants
            .iter()
            .position(|v| row.is_of(v, &self.groups[g]))?;
        let in_shard = self.cfg.shard.is_none_or(|(k, n)| row.run % n == k - 1);
        let seed = maze_seed(self.cfg.seed, &self.groups[g], row.run);
        (row.run < self.cfg.runs_for(row.size) && in_shard && row.maze_seed == seed)
            .then_some((g, c, v, row.run))
    }

    /// The stratum of a place: its group, condition and variant, for [`Plan::strata`].
    pub fn stratum(&self, (g, c, v, _): Place) -> usize {
        (g * self.conditions.len() + c) * self.cfg.variants.len() + v
    }

    /// Number of strata: groups x conditions x variants.
    pub fn strata(&self) -> usize {
        self.groups.len() * self.conditions.len() * self.cfg.variants.len()
    }
}

/// What a sweep is about to run, for an estimate of its time ([`eta::Eta`]).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Plan {
    /// Explorations to run in each stratum (a group, a fault condition and a variant:
    /// [`Layout::stratum`]), whose explorations cost about the same.
    pub strata: Vec<usize>,
    /// The first explorations run: one of each stratum that has any.
    pub sample: usize,
    /// Explorations already done (a resumed sweep's).
    pub done: usize,
}

/// One exploration just finished, as [`Progress::finished`] hears of it.
#[derive(Clone, Copy, Debug)]
pub struct Finished<'a> {
    /// Its row.
    pub row: &'a RunRow,
    /// Its stratum ([`Plan::strata`]).
    pub stratum: usize,
    /// The time it took.
    pub took: Duration,
}

/// What a sweep tells its caller as it goes ([`run_with`]).
pub trait Progress: Sync {
    /// Once the mazes are made, before the first exploration: what is to run.
    fn planned(&self, _plan: &Plan) {}
    /// After each exploration, from the worker thread that ran it; an error stops the sweep.
    fn finished(&self, _done: &Finished<'_>) -> Result<(), SweepError> {
        Ok(())
    }
}

/// A function called after every exploration.
struct EachRun<'a>(&'a (dyn Fn() + Sync));

impl Progress for EachRun<'_> {
    fn finished(&self, _done: &Finished<'_>) -> Result<(), SweepError> {
        (self.0)();
        Ok(())
    }
}

/// Runs the sweep; `progress` is called after every exploration.
pub fn run(cfg: &SweepConfig, progress: &(dyn Fn() + Sync)) -> Result<Vec<RunRow>, SweepError> {
    run_with(cfg, Vec::new(), &EachRun(progress))
}

/// Runs the explorations of the sweep that `done` (rows of `cfg`'s runs, an interrupted
/// sweep's: see [`journal`]) does not hold and returns every row, `done`'s with the new ones,
/// in the order of [`run`]. One exploration of each stratum (group, condition and variant)
/// runs first, so that [`eta::Eta`] can soon tell the time of the rest.
pub fn run_with(
    cfg: &SweepConfig,
    done: Vec<RunRow>,
    progress: &dyn Progress,
) -> Result<Vec<RunRow>, SweepError> {
    let groups = cfg.groups();
    let layout = Layout::new(cfg);
    let n_cv = cfg.conditions().len() * cfg.variants.len();
    let mut finished = std::collections::HashSet::new();
    for r in &done {
        let (g, c, v, run) = layout.place(r).ok_or_else(|| SweepError::NotInSweep {
            path: None,
            line: None,
            run: r.run,
            method: r.method.clone(),
            group: r.group(),
        })?;
        finished.insert((g, run, c * cfg.variants.len() + v));
    }
    // Mazes first (one per group and run with something left to run), checked before any
    // exploration.
    let mut tasks = Vec::new();
    for (gi, g) in groups.iter().enumerate() {
        for r in cfg.run_indices(g.size) {
            if (0..n_cv).any(|cv| !finished.contains(&(gi, r, cv))) {
                tasks.push((*g, r));
            }
        }
    }
    let scenarios: Vec<Scenario> = tasks
        .par_iter()
        .map(|&(g, r)| {
            let s = maze_seed(cfg.seed, &g, r);
            Maze::generate(g.size, g.p, g.agents, s)
                .map(|(m, st)| (g, r, s, m, st))
                .map_err(|source| SweepError::Maze { group: g, source })
        })
        .collect::<Result<_, _>>()?;
    // The lower bound of each scenario, once for all its methods.
    let bounds: Vec<Option<crate::bound::Bound>> = scenarios
        .par_iter()
        .map(|(_, _, _, m, st)| crate::bound::of(m, st, cfg.view_range))
        .collect();
    let conditions = cfg.conditions();
    let energy = cfg.energy.model();
    let n_vars = cfg.variants.len();
    let group_of = |i: usize| {
        let g = &scenarios[i].0;
        groups.iter().position(|h| h == g).unwrap_or(usize::MAX)
    };
    let stratum = |i: usize, cv: usize| group_of(i) * n_cv + cv;
    // One exploration of each stratum first (the sample that times them), then the rest in
    // order; workers take them in that order (`par_bridge`).
    let mut plan = Plan {
        strata: vec![0; layout.strata()],
        sample: 0,
        done: done.len(),
    };
    let (mut sample, mut rest) = (Vec::new(), Vec::new());
    for (i, scenario) in scenarios.iter().enumerate() {
        for cv in 0..n_cv {
            if finished.contains(&(group_of(i), scenario.1, cv)) {
                continue;
            }
            let s = &mut plan.strata[stratum(i, cv)];
            if *s == 0 {
                sample.push((i, cv));
            } else {
                rest.push((i, cv));
            }
            *s += 1;
        }
    }
    plan.sample = sample.len();
    progress.planned(&plan);
    let jobs = sample.into_iter().chain(rest);
    let new_rows: Vec<(usize, usize, RunRow)> = jobs
        .map(|job| (job, Instant::now()))
        .par_bridge()
        .map(|((i, cv), t0)| {
            let (g, r, seed, maze, starts) = &scenarios[i];
            let (faults, v) = (conditions[cv / n_vars], cv % n_vars);
            let var = cfg.variants[v];
            let radio = Comm {
                model: cfg.comm_model,
                mtu: cfg.mtu,
                expiry: cfg.claim_expiry,
                zones: cfg.zones,
                presume: cfg.presume,
                relay: cfg.relay,
                ..Comm::PERFECT
            };
            let spec = RunSpec {
                kind: var.method,
                params: Params::new().with_lambda(var.lambda).with_seed(*seed),
                view_range: cfg.view_range,
                round_limit: None,
                faults: faults.faults(),
                planner: faults.planner(radio, maze.rows, maze.cols),
            };
            let mut res = simulate(maze, starts, &spec, Record::default())?;
            let comm = res.comm.take();
            let res = res.priced(&energy).bounded(bounds[i]);
            let act = res.measured_activity().copied();
            Ok((
                i,
                cv,
                t0,
                RunRow {
                    method: var.method.name().to_owned(),
                    lambda: var.lambda,
                    size: g.size,
                    obstacle_prob: g.p,
                    agents: g.agents,
                    run: *r,
                    maze_seed: *seed,
                    rounds: res.rounds,
                    cost: res.cost,
                    efficiency: res.efficiency,
                    map_quality: res.map_quality,
                    coverage: res.coverage,
                    stopped: res.stopped,
                    fault: faults,
                    unreachable_left: res.unreachable_left,
                    planning_s: cfg.timing.then_some(res.planning_s),
                    exploration_time_s: cfg.timing.then_some(res.exploration_time_s),
                    turns_90: act.map(|a| a.turns_90),
                    turns_180: act.map(|a| a.turns_180),
                    idle_rounds: act.map(|a| a.idle_rounds),
                    radio_tx_bytes: act.map(|a| a.radio_tx_bytes),
                    radio_rx_bytes: act.map(|a| a.radio_rx_bytes),
                    energy_j: res.measured_energy_j(),
                    rounds_lower_bound: res.rounds_lower_bound,
                    cost_lower_bound: res.cost_lower_bound,
                    gap: res.gap,
                    rounds_all_know: comm.as_ref().and_then(|c| c.rounds_all_know),
                    comm_bytes: comm.as_ref().map_or(0, |c| c.comm_bytes),
                    comm_frames: comm.as_ref().map_or(0, |c| c.comm_frames),
                    comm_cells: comm.as_ref().map_or(0, |c| c.comm_cells),
                    frames_dropped: comm.as_ref().map_or(0, |c| c.frames_dropped),
                    comm_cost: res.p2.map(|p| p.comm_cost),
                    comm_bytes_2bit: res.p2.map(|p| p.comm_bytes_2bit),
                },
            ))
        })
        .map(|r: Result<(usize, usize, Instant, RunRow), SweepError>| {
            let (i, cv, t0, row) = r?;
            progress.finished(&Finished {
                row: &row,
                stratum: stratum(i, cv),
                took: t0.elapsed(),
            })?;
            Ok((i, cv, row))
        })
        .collect::<Result<_, SweepError>>()?;
    let mut rows = done;
    rows.extend(new_rows.into_iter().map(|(_, _, r)| r));
    sort_rows(cfg, &mut rows);
    Ok(rows)
}

/// Sorts rows into the canonical order of `cfg`, the order [`run`] returns: group, then fault
/// condition (the fault-free one first), then variant, then run.
pub fn sort_rows(cfg: &SweepConfig, rows: &mut [RunRow]) {
    let groups = cfg.groups();
    let conditions = cfg.conditions();
    let key = |r: &RunRow| {
        let f = conditions
            .iter()
            .position(|c| *c == r.fault)
            .unwrap_or(usize::MAX);
        let g = groups
            .iter()
            .position(|g| g.size == r.size && g.p == r.obstacle_prob && g.agents == r.agents)
            .unwrap_or(usize::MAX);
        let v = cfg
            .variants
            .iter()
            .position(|v| v.method.name() == r.method && v.lambda == r.lambda)
            .unwrap_or(usize::MAX);
        (g, f, v, r.run)
    };
    rows.sort_by_cached_key(key);
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `maze_seed(1, 15x15 p 0.85 4 agents, run 3)`.
    const PINNED: u64 = 12_794_307_693_502_818_023;

    #[test]
    fn seeds_depend_on_group_and_run_only() {
        let g = Group {
            size: 15,
            p: 0.85,
            agents: 4,
        };
        // Pinned: every sweep's mazes (and the tables made from them) come from this value,
        // so a change of the derivation fails here rather than silently moving the mazes.
        assert_eq!(maze_seed(1, &g, 3), PINNED);
        assert_ne!(maze_seed(1, &g, 3), maze_seed(1, &g, 4));
        assert_ne!(
            maze_seed(1, &g, 3),
            maze_seed(1, &Group { size: 17, ..g }, 3)
        );
        assert_ne!(
            maze_seed(1, &g, 3),
            maze_seed(1, &Group { p: 0.15, ..g }, 3)
        );
        assert_ne!(maze_seed(1, &g, 3), maze_seed(2, &g, 3));
        assert_ne!(
            maze_seed(1, &g, 3),
            maze_seed(1, &Group { agents: 6, ..g }, 3)
        );
    }

    #[test]
    fn shards_partition_the_runs() {
        let mut cfg = SweepConfig::paper();
        cfg.runs = 10;
        let all: Vec<u32> = (1..=3)
            .flat_map(|k| {
                let mut c = cfg.clone();
                c.shard = Some((k, 3));
                c.run_indices(15)
            })
            .collect();
        let mut sorted = all.clone();
        sorted.sort_unstable();
        assert_eq!(sorted, (0..10).collect::<Vec<_>>());
    }
}
