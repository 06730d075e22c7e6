//! The world of the PettingZoo environment: a generated maze, robots moved by the actions
//! of a policy (N, S, E, W, stay), each sensing with core's `sense` after its move in the
//! team's order, as in the model; and the built-in methods as policies.
//!
//! Without a radio range every robot's map is the team's (the paper's perfect
//! communication). With one, every robot has its own map: what it sensed, plus what it
//! decoded from the frames it heard — every robot's turn goes out as the radio planner's
//! report frames (core's `Link`, the host's air with its range, model and losses:
//! [`crate::radio`]).
//!
//! [`Env`] is one environment, [`BatchEnv`] many stepped at once on every core (numpy in,
//! numpy out), [`Planner`] a built-in method's moves for an environment's robots.

use std::sync::atomic::{AtomicU64, Ordering};

use mazeswarm_core::grid::{Dir, Grid};
use mazeswarm_core::map::KnownMap;
use mazeswarm_core::methods::Params;
use mazeswarm_core::patch::Patch;
use mazeswarm_core::sense::sense;
use mazeswarm_core::{AnyMethod, Cell, Config, Knowledge, MethodKind};
use mazeswarm_sim::air::{AirStats, Comm, CommModel};
use mazeswarm_sim::sim::{Maze, RoundState};
use mazeswarm_sim::tier::{InTier, Tier};
use numpy::ndarray::{Array1, Array2, Array3, Array4};
use numpy::{
    IntoPyArray, PyArray1, PyArray2, PyArray3, PyArray4, PyReadonlyArray1, PyReadonlyArray2,
};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rand_xoshiro::Xoshiro256PlusPlus;
use rayon::prelude::*;

use crate::explorer::{Planner as TeamPlanner, code};
use crate::radio::{Radio, view_patch};
use crate::tiered::{cells_of, grid_of, on_stack};
use crate::{args, maze_array, value_error};

/// The actions: 0 north, 1 south, 2 east, 3 west, 4 stay.
pub const ACTIONS: [Option<Dir>; 5] =
    [Some(Dir::N), Some(Dir::S), Some(Dir::E), Some(Dir::W), None];

/// Stay.
pub const STAY: u8 = 4;

/// An environment's settings, checked.
#[derive(Clone, Copy, Debug)]
pub struct Settings {
    /// Maze size (as `--size`).
    pub size: usize,
    /// Obstacle probability.
    pub obstacle_prob: f64,
    /// Robots.
    pub agents: usize,
    /// View range.
    pub view_range: u8,
    /// The radio: `None`, every robot's map is the team's.
    pub comm: Option<Comm>,
    /// With a radio: the probability that a frame is lost on its way to a receiver.
    pub loss_prob: f64,
    /// Subtracted from every robot's reward every step.
    pub step_cost: f32,
    /// Rounds after which an episode is truncated (`None`: core's default round limit).
    pub max_rounds: Option<u32>,
}

/// How an episode stands after a step.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Status {
    /// Explored: the map (the union of the robots' maps) is complete, or nothing unknown is
    /// reachable.
    pub terminated: bool,
    /// The round limit was reached.
    pub truncated: bool,
}

/// The world of one environment, in any tier.
pub trait World: Send + Sync {
    /// A new episode on `maze` from `starts` (the radio's losses seeded by `seed`); every
    /// robot senses from its start.
    fn reset(&mut self, maze: &Maze, starts: &[(usize, usize)], seed: u64) -> Result<(), String>;
    /// One round: robot `i` plays `actions[i]` (anything but 0..=4 is an invalid move);
    /// its reward is written to `rewards[i]`.
    fn step(&mut self, actions: &[u8], rewards: &mut [f32]) -> Status;
    /// Every robot's map (`agents x rows x cols`, 0 unknown, 1 free, 2 wall) and position.
    fn observe(&self, maps: &mut [i8], pos: &mut [i64]);
    /// Rounds played.
    fn rounds(&self) -> u32;
    /// Moves made.
    fn cost(&self) -> u64;
    /// The episode's status.
    fn status(&self) -> Status;
    /// Invalid moves of every robot in this episode.
    fn invalid(&self) -> &[u32];
    /// Cells every robot's own sensing added to its map in the last step.
    fn new_cells(&self) -> &[u32];
    /// Known interior / interior cells of the team (the union).
    fn coverage(&self) -> f64;
    /// The union of the maps, the truth and positions, for `render`.
    fn state(&self) -> RoundState;
    /// A built-in method's planner following this episode.
    fn planner(&self, kind: MethodKind, params: &Params) -> Result<Box<dyn Shadow>, String>;
    /// Robot positions after every round since the reset, flattened.
    fn history(&self) -> &[Cell];
    /// With a radio: what the air carried in this episode.
    fn comm_stats(&self) -> Option<AirStats>;
    /// With a radio: for every robot, the latest report it heard from every robot (its own
    /// for itself) as `(row, col, round)`, `-1`s where none; `agents x agents x 3`.
    fn heard(&self, out: &mut [i64]);
}

/// A built-in method's planner kept in step with an environment's episode.
pub trait Shadow: Send + Sync {
    /// Plays the rounds of `history` it has not yet seen (robots' positions after every
    /// round), each robot's turn as reported: its cell and what it sensed there.
    fn sync(&mut self, history: &[Cell]);
    /// The moves the method would make now, one action per robot.
    fn moves(&mut self) -> Vec<u8>;
}

struct Ws<const C: usize, const A: usize, const W: usize> {
    s: Settings,
    truth: Grid<C>,
    /// Without a radio: the team's map (one).
    maps: Vec<KnownMap<C>>,
    /// With a radio: every robot's map and link, and the air.
    radio: Option<Radio<C, A, W>>,
    /// With a radio: the union of the robots' maps.
    union: Option<KnownMap<C>>,
    starts: Vec<Cell>,
    pos: Vec<Cell>,
    invalid: Vec<u32>,
    new_cells: Vec<u32>,
    rounds: u32,
    cost: u64,
    round_limit: u32,
    status: Status,
    history: Vec<Cell>,
    /// A known free cell with an unknown neighbour that a robot can reach, once found: it
    /// stays reachable (what the robots can reach over known free cells only grows), so
    /// while it has an unknown neighbour no search is needed.
    witness: Option<Cell>,
    /// Scratch of the reachability search.
    seen: Vec<bool>,
    stack: Vec<Cell>,
}

impl<const C: usize, const A: usize, const W: usize> Ws<C, A, W> {
    fn new(s: Settings) -> Self {
        Ws {
            s,
            truth: Grid::empty(),
            maps: Vec::new(),
            radio: None,
            union: None,
            starts: Vec::new(),
            pos: Vec::new(),
            invalid: Vec::new(),
            new_cells: Vec::new(),
            rounds: 0,
            cost: 0,
            round_limit: 0,
            status: Status::default(),
            history: Vec::new(),
            witness: None,
            seen: Vec::new(),
            stack: Vec::new(),
        }
    }

    fn team(&self) -> &KnownMap<C> {
        match (&self.union, self.maps.first()) {
            (Some(u), _) => u,
            (None, Some(m)) => m,
            // Never: reset makes at least one map.
            (None, None) => &self.maps[0],
        }
    }

    /// Whether a robot can reach an unknown cell of the team's map (walls block).
    fn unknown_reachable(&mut self) -> bool {
        let map = match (&self.union, self.maps.first()) {
            (Some(u), _) => u,
            (None, Some(m)) => m,
            (None, None) => return false,
        };
        let dims = map.dims();
        let unknown_next_to = |c: Cell| {
            [Dir::N, Dir::S, Dir::E, Dir::W]
                .into_iter()
                .filter_map(|d| dims.step(c, d))
                .any(|n| map.is_unknown(n))
        };
        if self.witness.is_some_and(unknown_next_to) {
            return true;
        }
        self.witness = None;
        self.seen.clear();
        self.seen.resize(dims.len(), false);
        self.stack.clear();
        for &p in &self.pos {
            if let Some(s) = self.seen.get_mut(p.index()) {
                if !*s {
                    *s = true;
                    self.stack.push(p);
                }
            }
        }
        while let Some(c) = self.stack.pop() {
            for d in [Dir::N, Dir::S, Dir::E, Dir::W] {
                let Some(n) = dims.step(c, d) else { continue };
                match map.knowledge(n) {
                    Knowledge::Unknown => {
                        self.witness = Some(c);
                        return true;
                    }
                    Knowledge::Wall => {}
                    Knowledge::Free => {
                        if let Some(s) = self.seen.get_mut(n.index()) {
                            if !*s {
                                *s = true;
                                self.stack.push(n);
                            }
                        }
                    }
                }
            }
        }
        false
    }

    /// Robot `i`'s map: its own with a radio, else the team's.
    fn map(&self, i: usize) -> &KnownMap<C> {
        match &self.radio {
            Some(r) => &r.robots[i].ear.map,
            None => &self.maps[0],
        }
    }

    /// Robot `i` senses from where it stands: into its own map (and, with a radio, the
    /// union, and its report goes out on the air). The cells its map learned, and whether
    /// the team's map learned any.
    fn sense_and_tell(&mut self, i: usize) -> (usize, bool) {
        let at = self.pos[i];
        let range = self.s.view_range;
        match self.radio.as_mut() {
            None => {
                let m = &mut self.maps[0];
                let before = m.unknown_count();
                let Ok(()) = sense(m.as_mut_view(), &mut self.truth, i, at, range);
                let new = before - m.unknown_count();
                (new, new > 0)
            }
            Some(radio) => {
                // What `sense` learns from here, once (its cells, then merged like `sense`
                // merges them; a test checks the maps against the team map's `sense`).
                let view = view_patch(&self.truth, at, range);
                let m = &mut radio.robots[i].ear.map;
                let mut learned = Patch::around(self.truth.dims(), at);
                for (c, t) in view.iter() {
                    if m.learn(c, t) {
                        learned.insert(c, t);
                    }
                }
                let new = learned.len();
                let mut team = false;
                if let Some(u) = self.union.as_mut() {
                    for (c, t) in view.iter() {
                        team |= u.learn(c, t);
                    }
                }
                radio.report(&self.truth, i, learned, &self.pos);
                (new, team)
            }
        }
    }
}

impl<const C: usize, const A: usize, const W: usize> World for Ws<C, A, W> {
    fn reset(&mut self, maze: &Maze, starts: &[(usize, usize)], seed: u64) -> Result<(), String> {
        self.truth = grid_of(maze).map_err(|e| e.to_string())?;
        let dims = self.truth.dims();
        self.starts = cells_of(dims, starts).map_err(|e| e.to_string())?;
        self.pos.clone_from(&self.starts);
        let fresh = KnownMap::<C>::new(dims).ok_or("the maze does not fit its tier")?;
        match self.s.comm {
            Some(comm) => {
                self.maps.clear();
                self.radio = Some(Radio::new(
                    comm,
                    self.s.loss_prob,
                    seed,
                    self.pos.len(),
                    &fresh,
                )?);
                self.union = Some(fresh);
            }
            None => {
                self.maps = vec![fresh];
                self.radio = None;
                self.union = None;
            }
        }
        self.invalid = vec![0; self.pos.len()];
        self.new_cells = vec![0; self.pos.len()];
        self.rounds = 0;
        self.cost = 0;
        self.round_limit = self
            .s
            .max_rounds
            .unwrap_or(Config::default_round_limit(dims));
        self.history.clear();
        self.witness = None;
        // Round 0: every robot's first view from its start (its first report).
        if let Some(r) = self.radio.as_mut() {
            r.begin_round(0);
        }
        for i in 0..self.pos.len() {
            self.sense_and_tell(i);
        }
        self.status = Status {
            terminated: self.team().is_complete() || !self.unknown_reachable(),
            truncated: false,
        };
        Ok(())
    }

    fn step(&mut self, actions: &[u8], rewards: &mut [f32]) -> Status {
        if self.status.terminated || self.status.truncated {
            rewards.iter_mut().for_each(|r| *r = 0.0);
            return self.status;
        }
        let dims = self.truth.dims();
        let mut learned = false;
        if let Some(r) = self.radio.as_mut() {
            r.begin_round(self.rounds + 1);
        }
        for i in 0..self.pos.len() {
            let from = self.pos[i];
            let a = actions.get(i).copied().unwrap_or(STAY);
            match ACTIONS.get(usize::from(a)) {
                Some(Some(d)) => {
                    let to = dims
                        .step(from, *d)
                        .filter(|&t| self.truth.is_free(t) && !self.pos.contains(&t));
                    match to {
                        Some(t) => {
                            self.pos[i] = t;
                            self.cost += 1;
                        }
                        None => self.invalid[i] += 1,
                    }
                }
                Some(None) => {}
                None => self.invalid[i] += 1,
            }
            let (new, team) = self.sense_and_tell(i);
            learned |= team;
            self.new_cells[i] = new as u32;
            if let Some(r) = rewards.get_mut(i) {
                *r = new as f32 - self.s.step_cost;
            }
        }
        self.rounds += 1;
        self.history.extend_from_slice(&self.pos);
        // What is unknown can only stop being reachable when something was learned.
        let explored = self.team().is_complete() || (learned && !self.unknown_reachable());
        self.status = Status {
            terminated: explored,
            truncated: !explored && self.rounds >= self.round_limit,
        };
        self.status
    }

    fn observe(&self, maps: &mut [i8], pos: &mut [i64]) {
        let dims = self.truth.dims();
        let cells = dims.len();
        let per_robot = self.radio.is_some();
        for (i, out) in maps.chunks_exact_mut(cells).enumerate() {
            let m = self.map(i);
            for (o, c) in out.iter_mut().zip(dims.cells()) {
                *o = code(m.knowledge(c));
            }
            if !per_robot {
                break;
            }
        }
        if !per_robot {
            // Every robot's map is the team's: the first robot's, copied.
            let (first, rest) = maps.split_at_mut(cells.min(maps.len()));
            for out in rest.chunks_exact_mut(cells) {
                out.copy_from_slice(first);
            }
        }
        for (out, &p) in pos.chunks_exact_mut(2).zip(&self.pos) {
            out[0] = dims.row(p) as i64;
            out[1] = dims.col(p) as i64;
        }
    }

    fn rounds(&self) -> u32 {
        self.rounds
    }

    fn cost(&self) -> u64 {
        self.cost
    }

    fn status(&self) -> Status {
        self.status
    }

    fn invalid(&self) -> &[u32] {
        &self.invalid
    }

    fn new_cells(&self) -> &[u32] {
        &self.new_cells
    }

    fn coverage(&self) -> f64 {
        self.team().coverage()
    }

    fn state(&self) -> RoundState {
        let d = self.truth.dims();
        let map = self.team();
        RoundState {
            rows: d.rows(),
            cols: d.cols(),
            known: d.cells().map(|c| map.knowledge(c)).collect(),
            free: d.cells().map(|c| self.truth.is_free(c)).collect(),
            positions: self.pos.iter().map(|&c| d.coords(c)).collect(),
            goals: None,
        }
    }

    fn planner(&self, kind: MethodKind, params: &Params) -> Result<Box<dyn Shadow>, String> {
        let tier = tier_of(&self.s)?;
        tier.dispatch(MakeShadow {
            truth: &self.truth,
            starts: &self.starts,
            kind,
            params,
            view_range: self.s.view_range,
            round_limit: self.s.max_rounds,
        })
    }

    fn history(&self) -> &[Cell] {
        &self.history
    }

    fn comm_stats(&self) -> Option<AirStats> {
        self.radio.as_ref().map(Radio::stats)
    }

    fn heard(&self, out: &mut [i64]) {
        let Some(radio) = &self.radio else {
            return;
        };
        let dims = self.truth.dims();
        let n = self.pos.len();
        for (robot, rows) in radio.robots.iter().zip(out.chunks_exact_mut(3 * n)) {
            for (h, o) in robot.heard.iter().zip(rows.chunks_exact_mut(3)) {
                let v = h.map_or([-1, -1, -1], |(c, r)| {
                    [dims.row(c) as i64, dims.col(c) as i64, i64::from(r)]
                });
                o.copy_from_slice(&v);
            }
        }
    }
}

struct MakeWorld(Settings);

impl InTier for MakeWorld {
    type Output = Box<dyn World>;

    fn run<const C: usize, const A: usize, const W: usize>(self) -> Self::Output {
        Box::new(Ws::<C, A, W>::new(self.0))
    }
}

struct MakeShadow<'a, const C: usize> {
    truth: &'a Grid<C>,
    starts: &'a [Cell],
    kind: MethodKind,
    params: &'a Params,
    view_range: u8,
    round_limit: Option<u32>,
}

impl<const G: usize> InTier for MakeShadow<'_, G> {
    type Output = Result<Box<dyn Shadow>, String>;

    fn run<const C: usize, const A: usize, const W: usize>(self) -> Self::Output {
        // The world's tier and this one are the same tier: G == C.
        let mut truth = Grid::<C>::new(self.truth.dims()).ok_or("tier mismatch")?;
        for c in self.truth.dims().cells() {
            truth.set(c, self.truth.terrain(c));
        }
        let method = AnyMethod::<C, A, Xoshiro256PlusPlus>::seeded(self.kind, self.params)
            .map_err(|e| e.to_string())?;
        let config = Config::new()
            .with_view_range(self.view_range)
            .with_round_limit(self.round_limit);
        let mut ex = Box::new(Sh {
            ex: TeamPlanner::<C, A>::new(&truth, self.starts, method, config)
                .map_err(|e| e.to_string())?,
            truth,
            synced: 0,
            agents: self.starts.len(),
            range: self.view_range,
        });
        let Ok(()) = ex.ex.begin(&mut ex.truth);
        Ok(ex)
    }
}

struct Sh<const C: usize, const A: usize> {
    ex: TeamPlanner<C, A>,
    truth: Grid<C>,
    /// Rounds of the history played.
    synced: usize,
    agents: usize,
    range: u8,
}

impl<const C: usize, const A: usize> Sh<C, A> {
    /// What a robot at `at` senses: the cells of core's `sense` from there, as a patch.
    fn view(&self, at: Cell) -> Patch {
        view_patch(&self.truth, at, self.range)
    }
}

impl<const C: usize, const A: usize> Shadow for Sh<C, A> {
    fn sync(&mut self, history: &[Cell]) {
        let rounds = history.len() / self.agents.max(1);
        while self.synced < rounds {
            let start = self.synced * self.agents;
            for i in 0..self.agents {
                let Some(&to) = history.get(start + i) else {
                    break;
                };
                let seen = self.view(to);
                let _ = self.ex.step_decided(to, &seen);
                // The turns of a stopped planner are no-ops; its moves are stays.
                let _ = i;
            }
            self.synced += 1;
        }
    }

    fn moves(&mut self) -> Vec<u8> {
        let dims = self.truth.dims();
        let before: Vec<Cell> = self.ex.positions().to_vec();
        let mut next = self.ex.clone();
        let Ok(_) = next.step_round(&mut self.truth);
        before
            .iter()
            .zip(next.positions())
            .map(|(&from, &to)| {
                Dir::between(&dims, from, to)
                    .and_then(|d| ACTIONS.iter().position(|&a| a == Some(d)))
                    .map_or(STAY, |a| a as u8)
            })
            .collect()
    }
}

/// The tier of an environment's maze and team.
fn tier_of(s: &Settings) -> Result<Tier, String> {
    let side = mazeswarm_core::maze::generated_side(s.size);
    Tier::of(side, side, s.agents).map_err(|e| e.to_string())
}

/// The maze and starts of an episode with seed `seed`: `Maze::generate`, as `run` makes them.
fn episode(s: &Settings, seed: u64) -> Result<(Maze, Vec<(usize, usize)>), String> {
    Maze::generate(s.size, s.obstacle_prob, s.agents, seed).map_err(|e| e.to_string())
}

/// The settings of `parallel_env(**settings)`, checked with the CLI's messages.
#[allow(
    clippy::too_many_arguments,
    reason = "the keywords of the Python constructor"
)]
fn settings(
    size: i64,
    obstacle_prob: f64,
    agents: i64,
    view_range: i64,
    comm_range: Option<&Bound<'_, PyAny>>,
    comm_model: &str,
    loss_prob: f64,
    mtu: Option<i64>,
    step_cost: f32,
    max_rounds: Option<u32>,
) -> PyResult<Settings> {
    let size = args::size(size)?;
    let view_range = args::view_range(view_range)?;
    let side = mazeswarm_core::maze::generated_side(size);
    if usize::from(view_range) > side {
        return Err(value_error(format!(
            "view_range: {view_range} is larger than the maze's side {side}"
        )));
    }
    let model: CommModel = comm_model
        .parse()
        .map_err(|e| value_error(format!("comm_model: {e}")))?;
    let comm = match comm_range {
        None => None,
        Some(r) if r.is_none() => None,
        Some(r) => {
            let range = if r.extract::<String>().is_ok_and(|s| s == "inf") {
                None
            } else {
                let n: i64 = r.extract().map_err(|_| {
                    value_error(format!(
                        "comm_range: {r} is not a range: give a whole number of cells or \"inf\""
                    ))
                })?;
                args::comm_range(Some(n))?
            };
            Some(Comm {
                model,
                ..Comm::range(range)
            })
        }
    };
    let loss_prob = args::prob("loss_prob", loss_prob)?;
    let comm = match (comm, mtu) {
        (Some(c), Some(m)) => Some(Comm {
            mtu: args::mtu(m)?,
            ..c
        }),
        (c, _) => c,
    };
    if comm.is_none() {
        // Without a range every robot's map is the team's: no frames to size or lose.
        if mtu.is_some() {
            return Err(value_error(
                "mtu: sizes the radio's frames, and this environment has none: give comm_range too (or leave mtu out)",
            ));
        }
        if loss_prob > 0.0 {
            return Err(value_error(
                "loss_prob: loses the radio's frames, and this environment has none: give comm_range too (or leave loss_prob out)",
            ));
        }
    } else if view_range > mazeswarm_core::robot::MAX_VIEW_RANGE {
        return Err(value_error(format!(
            "view_range: {view_range} is larger than a radio robot's limit {} (a turn's news must fit one report; without comm_range the environment takes up to the maze's side)",
            mazeswarm_core::robot::MAX_VIEW_RANGE
        )));
    }
    if !step_cost.is_finite() {
        return Err(value_error(format!(
            "step_cost: {step_cost} is not a finite number"
        )));
    }
    if max_rounds == Some(0) {
        return Err(value_error("max_rounds: 0 is not in 1.."));
    }
    Ok(Settings {
        size,
        obstacle_prob: args::prob("obstacle_prob", obstacle_prob)?,
        agents: args::agents(agents)?,
        view_range,
        comm,
        loss_prob,
        step_cost,
        max_rounds,
    })
}

static NEXT_ID: AtomicU64 = AtomicU64::new(1);

/// One environment: `reset`, `step` with one action per robot, observations as arrays.
#[pyclass(module = "mazeswarm._mazeswarm")]
pub struct Env {
    s: Settings,
    world: Box<dyn World>,
    maze: Maze,
    starts: Vec<(usize, usize)>,
    seed: u64,
    id: u64,
    episode: u64,
}

impl Env {
    fn observation<'py>(&self, py: Python<'py>) -> ObsOut<'py> {
        let (a, r, c) = (self.s.agents, self.maze.rows, self.maze.cols);
        let mut maps = Array3::<i8>::zeros((a, r, c));
        let mut pos = Array2::<i64>::zeros((a, 2));
        if let (Some(m), Some(p)) = (maps.as_slice_mut(), pos.as_slice_mut()) {
            self.world.observe(m, p);
        }
        (maps.into_pyarray(py), pos.into_pyarray(py))
    }
}

/// What `reset` and `observe` return: maps and positions.
type ObsOut<'py> = (Bound<'py, PyArray3<i8>>, Bound<'py, PyArray2<i64>>);

/// What a batch's `reset` returns: maps and positions of every environment.
type BatchObs<'py> = (Bound<'py, PyArray4<i8>>, Bound<'py, PyArray3<i64>>);

/// What `step` returns: maps, positions, rewards, terminated, truncated.
type StepOut<'py> = (
    Bound<'py, PyArray3<i8>>,
    Bound<'py, PyArray2<i64>>,
    Bound<'py, PyArray1<f32>>,
    bool,
    bool,
);

#[pymethods]
impl Env {
    #[new]
    #[pyo3(signature = (size = 15, obstacle_prob = 0.85, agents = 4, seed = 1, view_range = 2,
        comm_range = None, comm_model = "manhattan", loss_prob = 0.0, mtu = None, step_cost = 0.1,
        max_rounds = None))]
    #[allow(
        clippy::too_many_arguments,
        reason = "the keywords of the Python constructor"
    )]
    fn new(
        size: i64,
        obstacle_prob: f64,
        agents: i64,
        seed: i128,
        view_range: i64,
        comm_range: Option<&Bound<'_, PyAny>>,
        comm_model: &str,
        loss_prob: f64,
        mtu: Option<i64>,
        step_cost: f32,
        max_rounds: Option<u32>,
    ) -> PyResult<Self> {
        let s = settings(
            size,
            obstacle_prob,
            agents,
            view_range,
            comm_range,
            comm_model,
            loss_prob,
            mtu,
            step_cost,
            max_rounds,
        )?;
        let seed = args::seed(seed)?;
        let tier = tier_of(&s).map_err(value_error)?;
        let mut world = tier.dispatch(MakeWorld(s));
        let (maze, starts) = episode(&s, seed).map_err(value_error)?;
        world.reset(&maze, &starts, seed).map_err(value_error)?;
        Ok(Env {
            s,
            world,
            maze,
            starts,
            seed,
            id: NEXT_ID.fetch_add(1, Ordering::Relaxed),
            episode: 0,
        })
    }

    /// A new episode on the maze of `seed` (None: the last episode's seed + 1); every robot
    /// senses from its start.
    #[pyo3(signature = (seed = None))]
    fn reset<'py>(&mut self, py: Python<'py>, seed: Option<i128>) -> PyResult<ObsOut<'py>> {
        let seed = match seed {
            Some(s) => args::seed(s)?,
            None if self.episode == 0 => self.seed,
            None => self.seed.wrapping_add(1),
        };
        let (maze, starts) = episode(&self.s, seed).map_err(value_error)?;
        self.world
            .reset(&maze, &starts, seed)
            .map_err(value_error)?;
        self.maze = maze;
        self.starts = starts;
        self.seed = seed;
        self.episode += 1;
        Ok(self.observation(py))
    }

    /// One round: robot i plays actions[i] (0 N, 1 S, 2 E, 3 W, 4 stay), in order, each
    /// sensing after its move.
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        actions: PyReadonlyArray1<'_, i64>,
    ) -> PyResult<StepOut<'py>> {
        let acts = actions.as_array();
        if acts.len() != self.s.agents {
            return Err(value_error(format!(
                "actions: {} actions for {} robots",
                acts.len(),
                self.s.agents
            )));
        }
        let acts: Vec<u8> = acts
            .iter()
            .map(|&a| u8::try_from(a).unwrap_or(u8::MAX))
            .collect();
        let mut rewards = vec![0f32; self.s.agents];
        let st = self.world.step(&acts, &mut rewards);
        let (maps, pos) = self.observation(py);
        Ok((
            maps,
            pos,
            Array1::from_vec(rewards).into_pyarray(py),
            st.terminated,
            st.truncated,
        ))
    }

    /// Every robot's map (agents x rows x cols int8: 0 unknown, 1 free, 2 wall) and
    /// position (agents x 2 int64).
    fn observe<'py>(&self, py: Python<'py>) -> ObsOut<'py> {
        self.observation(py)
    }

    /// The team's known map, robots and truth as an `H x W x 3` uint8 image, in the colours
    /// of `mazeswarm run --gif`.
    #[pyo3(signature = (cell = 16))]
    fn render_rgb<'py>(&self, py: Python<'py>, cell: u16) -> PyResult<Bound<'py, PyArray3<u8>>> {
        if !(2..=64).contains(&cell) {
            return Err(value_error(format!("cell: {cell} is not in 2..=64")));
        }
        let (h, w, px) = mazeswarm_sim::gif::rgb_image(&self.world.state(), cell);
        Array3::from_shape_vec((h, w, 3), px)
            .map(|a| a.into_pyarray(py))
            .map_err(value_error)
    }

    /// The episode's maze (bool, True = free).
    #[getter]
    fn maze<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<bool>>> {
        maze_array(py, &self.maze)
    }

    /// The episode's starts.
    #[getter]
    fn starts(&self) -> Vec<(usize, usize)> {
        self.starts.clone()
    }

    /// The episode's seed.
    #[getter]
    fn seed(&self) -> u64 {
        self.seed
    }

    /// Robots.
    #[getter]
    fn agents(&self) -> usize {
        self.s.agents
    }

    /// (rows, cols) of the maze.
    #[getter]
    fn shape(&self) -> (usize, usize) {
        (self.maze.rows, self.maze.cols)
    }

    /// Rounds played in this episode.
    #[getter]
    fn rounds(&self) -> u32 {
        self.world.rounds()
    }

    /// Moves made in this episode.
    #[getter]
    fn cost(&self) -> u64 {
        self.world.cost()
    }

    /// The round limit of an episode.
    #[getter]
    fn max_rounds(&self) -> u32 {
        self.s.max_rounds.unwrap_or_else(|| {
            let side = mazeswarm_core::maze::generated_side(self.s.size);
            mazeswarm_core::grid::Dims::new(side, side).map_or(0, Config::default_round_limit)
        })
    }

    /// Known interior / interior cells of the team.
    #[getter]
    fn coverage(&self) -> f64 {
        self.world.coverage()
    }

    /// (terminated, truncated).
    #[getter]
    fn status(&self) -> (bool, bool) {
        let s = self.world.status();
        (s.terminated, s.truncated)
    }

    /// Invalid moves of every robot in this episode.
    #[getter]
    fn invalid_moves(&self) -> Vec<u32> {
        self.world.invalid().to_vec()
    }

    /// Cells every robot's own sensing added to its map in the last step.
    #[getter]
    fn new_cells(&self) -> Vec<u32> {
        self.world.new_cells().to_vec()
    }

    /// With a comm range: for every robot, the latest report it decoded from every robot
    /// (its own for itself) as (row, col, round), -1s where none, an `agents x agents x 3`
    /// int64 array; None without a radio.
    #[getter]
    fn heard<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray3<i64>>> {
        self.world.comm_stats()?;
        let a = self.s.agents;
        let mut out = Array3::<i64>::from_elem((a, a, 3), -1);
        if let Some(o) = out.as_slice_mut() {
            self.world.heard(o);
        }
        Some(out.into_pyarray(py))
    }

    /// With a comm range: what the air carried in this episode (frames, bytes and cells
    /// sent, digests, frames received, dropped on the way, rejected by a receiver, cells
    /// caught up), as a dict; None without a radio.
    #[getter]
    fn comm_stats<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        let Some(st) = self.world.comm_stats() else {
            return Ok(None);
        };
        let d = PyDict::new(py);
        d.set_item("frames", st.frames)?;
        d.set_item("bytes", st.bytes)?;
        d.set_item("cells", st.cells)?;
        d.set_item("digests", st.digests)?;
        d.set_item("received", st.received)?;
        d.set_item("bytes_received", st.bytes_received)?;
        d.set_item("dropped", st.dropped)?;
        d.set_item("rejected", st.rejected)?;
        d.set_item("cells_caught_up", st.cells_caught_up)?;
        Ok(Some(d))
    }
}

/// `num_envs` environments stepped together in Rust on every core. Environment k's first
/// episode has seed `seed + k`; an episode that ends is reset at once with its seed +
/// `num_envs`, and the observation `step` returns for it is the new episode's first.
#[pyclass(module = "mazeswarm._mazeswarm")]
pub struct BatchEnv {
    s: Settings,
    worlds: Vec<Box<dyn World>>,
    seeds: Vec<u64>,
    rows: usize,
    cols: usize,
}

/// What a batch step returns.
type BatchOut<'py> = (
    Bound<'py, PyArray4<i8>>,
    Bound<'py, PyArray3<i64>>,
    Bound<'py, PyArray2<f32>>,
    Bound<'py, PyArray1<bool>>,
    Bound<'py, PyArray1<bool>>,
);

impl BatchEnv {
    fn reset_all(&mut self, base: u64) -> Result<(), String> {
        let s = self.s;
        let n = self.worlds.len() as u64;
        self.seeds = (0..n).map(|k| base.wrapping_add(k)).collect();
        self.worlds
            .par_iter_mut()
            .zip(self.seeds.par_iter())
            .try_for_each(|(w, &seed)| {
                let (maze, starts) = episode(&s, seed)?;
                w.reset(&maze, &starts, seed)
            })
    }

    fn arrays(&self) -> (Array4<i8>, Array3<i64>) {
        let (e, a) = (self.worlds.len(), self.s.agents);
        (
            Array4::zeros((e, a, self.rows, self.cols)),
            Array3::zeros((e, a, 2)),
        )
    }
}

#[pymethods]
impl BatchEnv {
    #[new]
    #[pyo3(signature = (num_envs, size = 15, obstacle_prob = 0.85, agents = 4, seed = 1,
        view_range = 2, comm_range = None, comm_model = "manhattan", loss_prob = 0.0, mtu = None,
        step_cost = 0.1, max_rounds = None))]
    #[allow(
        clippy::too_many_arguments,
        reason = "the keywords of the Python constructor"
    )]
    fn new(
        num_envs: usize,
        size: i64,
        obstacle_prob: f64,
        agents: i64,
        seed: i128,
        view_range: i64,
        comm_range: Option<&Bound<'_, PyAny>>,
        comm_model: &str,
        loss_prob: f64,
        mtu: Option<i64>,
        step_cost: f32,
        max_rounds: Option<u32>,
    ) -> PyResult<Self> {
        if num_envs == 0 {
            return Err(value_error("num_envs: 0 is not in 1.."));
        }
        let s = settings(
            size,
            obstacle_prob,
            agents,
            view_range,
            comm_range,
            comm_model,
            loss_prob,
            mtu,
            step_cost,
            max_rounds,
        )?;
        let seed = args::seed(seed)?;
        let tier = tier_of(&s).map_err(value_error)?;
        let side = mazeswarm_core::maze::generated_side(s.size);
        let mut b = BatchEnv {
            s,
            worlds: (0..num_envs).map(|_| tier.dispatch(MakeWorld(s))).collect(),
            seeds: Vec::new(),
            rows: side,
            cols: side,
        };
        b.reset_all(seed).map_err(value_error)?;
        Ok(b)
    }

    /// Resets every environment, environment k on seed `seed + k` (None: the seeds go on
    /// from where they are). maps: envs x agents x rows x cols int8; positions:
    /// envs x agents x 2.
    #[pyo3(signature = (seed = None))]
    fn reset<'py>(&mut self, py: Python<'py>, seed: Option<i128>) -> PyResult<BatchObs<'py>> {
        let base = match seed {
            Some(s) => args::seed(s)?,
            None => self
                .seeds
                .first()
                .map_or(1, |&s| s.wrapping_add(self.worlds.len() as u64)),
        };
        py.detach(|| self.reset_all(base)).map_err(value_error)?;
        let (mut maps, mut pos) = self.arrays();
        let cells = self.s.agents * self.rows * self.cols;
        if let (Some(m), Some(p)) = (maps.as_slice_mut(), pos.as_slice_mut()) {
            let worlds = &self.worlds;
            py.detach(|| {
                worlds
                    .par_iter()
                    .zip(m.par_chunks_mut(cells))
                    .zip(p.par_chunks_mut(2 * self.s.agents))
                    .for_each(|((w, m), p)| w.observe(m, p));
            });
        }
        Ok((maps.into_pyarray(py), pos.into_pyarray(py)))
    }

    /// One round of every environment: actions is an envs x agents integer array (0 N,
    /// 1 S, 2 E, 3 W, 4 stay). rewards: envs x agents float32; terminated, truncated: one
    /// bool per environment, of the step just played (an ended episode is reset at once).
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        actions: PyReadonlyArray2<'_, i64>,
    ) -> PyResult<BatchOut<'py>> {
        let acts = actions.as_array();
        let (e, a) = (self.worlds.len(), self.s.agents);
        if acts.dim() != (e, a) {
            return Err(value_error(format!(
                "actions: shape {:?}, expected ({e}, {a}) (envs, agents)",
                acts.dim()
            )));
        }
        let acts: Vec<u8> = acts
            .iter()
            .map(|&x| u8::try_from(x).unwrap_or(u8::MAX))
            .collect();
        let (mut maps, mut pos) = self.arrays();
        let mut rewards = vec![0f32; e * a];
        let mut term = vec![false; e];
        let mut trunc = vec![false; e];
        let cells = a * self.rows * self.cols;
        let s = self.s;
        let n = e as u64;
        let (Some(m), Some(p)) = (maps.as_slice_mut(), pos.as_slice_mut()) else {
            return Err(value_error("internal: arrays not contiguous"));
        };
        let (worlds, seeds) = (&mut self.worlds, &mut self.seeds);
        let res: Result<(), String> = py.detach(|| {
            worlds
                .par_iter_mut()
                .zip(seeds.par_iter_mut())
                .zip(acts.par_chunks(a))
                .zip(rewards.par_chunks_mut(a))
                .zip(m.par_chunks_mut(cells))
                .zip(p.par_chunks_mut(2 * a))
                .zip(term.par_iter_mut().zip(trunc.par_iter_mut()))
                .try_for_each(|((((((w, seed), act), rew), m), p), (te, tr))| {
                    let st = w.step(act, rew);
                    *te = st.terminated;
                    *tr = st.truncated;
                    if st.terminated || st.truncated {
                        *seed = seed.wrapping_add(n);
                        let (maze, starts) = episode(&s, *seed)?;
                        w.reset(&maze, &starts, *seed)?;
                    }
                    w.observe(m, p);
                    Ok(())
                })
        });
        res.map_err(value_error)?;
        Ok((
            maps.into_pyarray(py),
            pos.into_pyarray(py),
            Array2::from_shape_vec((e, a), rewards)
                .map_err(value_error)?
                .into_pyarray(py),
            Array1::from_vec(term).into_pyarray(py),
            Array1::from_vec(trunc).into_pyarray(py),
        ))
    }

    /// Environments.
    #[getter]
    fn num_envs(&self) -> usize {
        self.worlds.len()
    }

    /// Robots per environment.
    #[getter]
    fn agents(&self) -> usize {
        self.s.agents
    }

    /// (rows, cols) of the mazes.
    #[getter]
    fn shape(&self) -> (usize, usize) {
        (self.rows, self.cols)
    }

    /// The seed of every environment's current episode.
    #[getter]
    fn seeds(&self) -> Vec<u64> {
        self.seeds.clone()
    }
}

/// A built-in method as a policy: `moves(env)` is the action of every robot of `env` that
/// the method's planner of the whole team would choose now, on the team's knowledge (the
/// union of the robots' maps). Stepping an environment with these moves is the method's run
/// (same rounds and cost as `run` on the same maze).
#[pyclass(module = "mazeswarm._mazeswarm")]
pub struct Planner {
    kind: MethodKind,
    params: Params,
    shadow: Option<Box<dyn Shadow>>,
    /// The environment and episode the shadow follows.
    follows: (u64, u64),
}

#[pymethods]
impl Planner {
    #[new]
    #[pyo3(signature = (method = "cu_new", *, lambda_ = None, hedac_alpha = None,
        hedac_iterations = None, hedac_field = "f64", method_seed = 0))]
    fn new(
        method: &str,
        lambda_: Option<f64>,
        hedac_alpha: Option<f64>,
        hedac_iterations: Option<u32>,
        hedac_field: &str,
        method_seed: u64,
    ) -> PyResult<Self> {
        let params = args::params(
            lambda_,
            hedac_alpha,
            hedac_iterations,
            hedac_field,
            method_seed,
        )?;
        Ok(Planner {
            kind: args::method(method)?,
            params,
            shadow: None,
            follows: (0, 0),
        })
    }

    /// Every robot's next action (0 N, 1 S, 2 E, 3 W, 4 stay) in `env` (an `Env`).
    fn moves(&mut self, py: Python<'_>, env: PyRef<'_, Env>) -> PyResult<Vec<u8>> {
        if env.s.view_range > mazeswarm_core::robot::MAX_VIEW_RANGE {
            return Err(value_error(format!(
                "a planner policy takes view ranges up to {}",
                mazeswarm_core::robot::MAX_VIEW_RANGE
            )));
        }
        let tier = tier_of(&env.s).map_err(value_error)?;
        let key = (env.id, env.episode);
        let fresh = self.follows != key || self.shadow.is_none();
        let (kind, params) = (self.kind, self.params);
        let world = &env.world;
        let shadow = &mut self.shadow;
        let r: Result<Vec<u8>, String> = py.detach(|| {
            on_stack(tier, || {
                if fresh {
                    *shadow = Some(world.planner(kind, &params)?);
                }
                let Some(sh) = shadow.as_mut() else {
                    return Err("no planner".to_owned());
                };
                sh.sync(world.history());
                Ok(sh.moves())
            })?
        });
        self.follows = key;
        r.map_err(value_error)
    }

    /// The method's name.
    #[getter]
    fn method(&self) -> &'static str {
        self.kind.name()
    }
}
