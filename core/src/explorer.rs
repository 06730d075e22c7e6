//! The round loop of docs/model.md §4 as a stepping API.
//!
//! An [`Explorer`] owns the team's state, the method and the search scratch. The caller drives
//! it one agent ([`Explorer::step_agent`]) or one round ([`Explorer::step_round`]) at a time
//! against a [`World`], or to the end ([`Explorer::run`]), and reads positions, goals, the map,
//! the metrics and the stop reason in between.
//!
//! ```
//! use mazeswarm_core::{Config, Explorer, grid::Grid, methods::CuNew};
//! let mut world: Grid<49> = Grid::from_ascii(
//!     "#######\n#.....#\n#.###.#\n#.....#\n#.#.#.#\n#.....#\n#######").unwrap();
//! let d = world.dims();
//! let starts = [d.cell(1, 1).unwrap(), d.cell(5, 5).unwrap()];
//! let mut ex: Explorer<49, 2, CuNew> =
//!     Explorer::new(&world, &starts, CuNew::default(), Config::default()).unwrap();
//! let reason = ex.run(&mut world).unwrap();
//! assert_eq!(reason, mazeswarm_core::StopReason::Explored);
//! assert!(ex.map().is_complete());
//! ```

use heapless::Vec;

use crate::error::SetupError;
use crate::grid::{Cell, Dims, Dir, Grid};
use crate::map::{Knowledge, KnownMap};
use crate::methods::{Method, MethodKind};
use crate::patch::Patch;
use crate::search::{Bfs, Blocking, Layout};
use crate::sense::{AgentId, World, sense};
use crate::team::Team;
use crate::util::first_n;

pub use crate::stop::StopReason;

mod cycle;
mod decided;
mod replica;

use cycle::{CycleWatch, state_hash};

/// Default view range `R`.
pub const DEFAULT_VIEW_RANGE: u8 = 2;

/// Run settings: [`Config::new`] and the `with_*` methods (or the public fields of a default),
/// so a setting added later does not break a caller (smoltcp's `Config` is the model).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub struct Config {
    /// View range `R` (1 up to the maze's larger side).
    pub view_range: u8,
    /// Rounds after which a run stops with [`StopReason::RoundLimit`]; `None` takes
    /// [`Config::default_round_limit`].
    pub round_limit: Option<u32>,
    /// Rounds without any newly known cell after which a run stops with
    /// [`StopReason::NoProgress`] (agents going round in circles); `None` takes
    /// [`Config::default_progress_window`].
    pub progress_window: Option<u32>,
}

impl Default for Config {
    fn default() -> Self {
        Config::new()
    }
}

impl Config {
    /// View range [`DEFAULT_VIEW_RANGE`], the default round limit and progress window.
    pub const fn new() -> Config {
        Config {
            view_range: DEFAULT_VIEW_RANGE,
            round_limit: None,
            progress_window: None,
        }
    }

    /// With view range `view_range`.
    #[must_use]
    pub const fn with_view_range(self, view_range: u8) -> Config {
        Config { view_range, ..self }
    }

    /// With round limit `round_limit` (`None`: [`Config::default_round_limit`]).
    #[must_use]
    pub const fn with_round_limit(self, round_limit: Option<u32>) -> Config {
        Config {
            round_limit,
            ..self
        }
    }

    /// With progress window `window` (`None`: [`Config::default_progress_window`]).
    #[must_use]
    pub const fn with_progress_window(self, window: Option<u32>) -> Config {
        Config {
            progress_window: window,
            ..self
        }
    }

    /// Ten rounds per cell, plus 100: every method that makes progress finishes far sooner.
    pub const fn default_round_limit(dims: Dims) -> u32 {
        10 * dims.len() as u32 + 100
    }

    /// One round per cell, plus 100: longer than any walk to a frontier, so a run that learns
    /// nothing for that long is going round in circles.
    pub const fn default_progress_window(dims: Dims) -> u32 {
        dims.len() as u32 + 100
    }
}

/// The checks of a run's setup that need the true maze, beyond those of a maze known by its
/// dimensions ([`Explorer::blind`]): the outer ring is wall and no start is on a wall. The
/// team planner makes them in [`Explorer::new`]; a simulator of robots that each know only
/// the dimensions makes them once for the world.
pub fn check_world<const CELLS: usize>(
    grid: &Grid<CELLS>,
    starts: &[Cell],
) -> Result<(), SetupError> {
    let dims = grid.dims();
    if let Some(c) = grid.open_ring_cell() {
        let (row, col) = dims.coords(c);
        return Err(SetupError::OpenBorder { row, col });
    }
    for (agent, &c) in starts.iter().enumerate() {
        if c.index() < dims.len() && !grid.is_free(c) {
            let (row, col) = dims.coords(c);
            return Err(SetupError::StartOnWall { agent, row, col });
        }
    }
    Ok(())
}

/// What one call of [`Explorer::step_agent`] did.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Step {
    /// The agent moved one cell.
    Moved {
        /// Which agent.
        agent: AgentId,
        /// From where.
        from: Cell,
        /// To where.
        to: Cell,
    },
    /// The agent stayed (no path, or nowhere better to go).
    Stayed {
        /// Which agent.
        agent: AgentId,
    },
    /// The run is over.
    Finished(StopReason),
}

/// How an agent's turn is played: planned by this explorer, or reported from elsewhere (see
/// [`Explorer::step_reported`]).
#[derive(Clone, Copy, Debug)]
enum Turn<'a> {
    Plan,
    Reported {
        to: Option<Cell>,
        learned: &'a Patch,
        replan: bool,
    },
}

/// The world of a reported turn: never asked anything.
struct NoWorld;

impl World for NoWorld {
    type Error = core::convert::Infallible;

    fn look(&mut self, _: AgentId, _: Cell, _: Dir, _: u8) -> Result<u8, Self::Error> {
        Ok(0)
    }
}

/// A team of at most `AGENTS` agents exploring a maze of at most `CELLS` cells with method `M`,
/// its searches at width `S` (`u16`; `u8` for at most 255 cells halves their scratch, and
/// decides the same: [`search`](crate::search)).
#[derive(Clone, Debug)]
pub struct Explorer<const CELLS: usize, const AGENTS: usize, M, S: Layout = u16> {
    team: Team<CELLS, AGENTS>,
    method: M,
    bfs: Bfs<CELLS, S>,
    rounds: u32,
    round_limit: u32,
    progress_window: u32,
    last_progress: u32,
    unknown_before: usize,
    pending: Vec<Option<Cell>, AGENTS>,
    merged_in_round: bool,
    cycle: CycleWatch,
    cost: u64,
    next_agent: usize,
    in_round: bool,
    moved_in_round: usize,
    idle_rounds: u32,
    begun: bool,
    /// A robot's replica that ends each round at the first turn of the next one
    /// ([`defer_round_end`](Explorer::defer_round_end)).
    defer_round_end: bool,
    stop: Option<StopReason>,
}

impl<const CELLS: usize, const AGENTS: usize, M: Method<AGENTS, S>, S: Layout>
    Explorer<CELLS, AGENTS, M, S>
{
    const CAPACITY_OK: () = assert!(AGENTS > 0, "AGENTS must be at least 1");

    /// An explorer for the maze `grid` (its truth is used only to check the starts: inside,
    /// on free cells, distinct, and a wall ring).
    pub fn new(
        grid: &Grid<CELLS>,
        starts: &[Cell],
        method: M,
        config: Config,
    ) -> Result<Self, SetupError> {
        let mut ex = Self::idle(method);
        ex.reset(grid, starts, config)?;
        Ok(ex)
    }

    /// An explorer for a maze known only by its dimensions, as on a robot: the starts must be
    /// inside and distinct, and the outer ring is assumed to be wall.
    pub fn blind(
        dims: Dims,
        starts: &[Cell],
        method: M,
        config: Config,
    ) -> Result<Self, SetupError> {
        let mut ex = Self::idle(method);
        ex.reset_blind(dims, starts, config)?;
        Ok(ex)
    }

    /// An explorer with no maze yet: [`reset`](Self::reset) it before stepping (stepping an
    /// idle explorer finishes at once). `const`, so the whole planner can be a `static` or be
    /// built in place on a small stack.
    pub const fn idle(method: M) -> Self {
        let () = Self::CAPACITY_OK;
        Explorer {
            team: Team {
                map: KnownMap::empty(),
                pos: Vec::new(),
                goals: Vec::new(),
                active: Vec::new(),
                range: DEFAULT_VIEW_RANGE,
                zone: None,
                planned: u64::MAX,
            },
            method,
            bfs: Bfs::new(),
            rounds: 0,
            round_limit: 0,
            progress_window: 0,
            last_progress: 0,
            unknown_before: 0,
            pending: Vec::new(),
            merged_in_round: false,
            cycle: CycleWatch::new(),
            cost: 0,
            next_agent: 0,
            in_round: false,
            moved_in_round: 0,
            idle_rounds: 0,
            begun: false,
            defer_round_end: false,
            stop: Some(StopReason::RoundLimit),
        }
    }

    /// Starts a new exploration of `grid` in place, keeping the method (and its memory).
    /// Checks the starts as [`new`](Self::new) does; on error the explorer is left idle.
    pub fn reset(
        &mut self,
        grid: &Grid<CELLS>,
        starts: &[Cell],
        config: Config,
    ) -> Result<(), SetupError> {
        if let Err(e) = check_world(grid, starts) {
            return Err(self.fail(e));
        }
        self.reset_blind(grid.dims(), starts, config)
    }

    fn fail(&mut self, e: SetupError) -> SetupError {
        self.stop = Some(StopReason::RoundLimit);
        self.team.pos.clear();
        self.team.goals.clear();
        self.team.active.clear();
        self.team.zone = None;
        self.pending.clear();
        e
    }

    /// [`reset`](Self::reset) for a maze known only by its dimensions (see [`blind`](Self::blind)).
    pub fn reset_blind(
        &mut self,
        dims: Dims,
        starts: &[Cell],
        config: Config,
    ) -> Result<(), SetupError> {
        let (rows, cols) = (dims.rows(), dims.cols());
        if rows < 3 || cols < 3 {
            return Err(self.fail(SetupError::MazeTooSmall { rows, cols }));
        }
        if dims.len() > CELLS {
            return Err(self.fail(SetupError::MazeTooLarge {
                rows,
                cols,
                capacity: CELLS,
            }));
        }
        if starts.is_empty() {
            return Err(self.fail(SetupError::NoAgents));
        }
        if starts.len() > AGENTS {
            return Err(self.fail(SetupError::TooManyAgents {
                agents: starts.len(),
                capacity: AGENTS,
            }));
        }
        let r = config.view_range;
        if r == 0 || usize::from(r) > rows.max(cols) {
            return Err(self.fail(SetupError::ViewRange {
                range: r,
                max: rows.max(cols),
            }));
        }
        for (agent, &c) in starts.iter().enumerate() {
            if c.index() >= dims.len() {
                return Err(self.fail(SetupError::StartOutside { agent }));
            }
            if dims.is_ring(c) {
                let (row, col) = dims.coords(c);
                return Err(self.fail(SetupError::StartOnWall { agent, row, col }));
            }
            if let Some(other) = starts.iter().take(agent).position(|&p| p == c) {
                return Err(self.fail(SetupError::SharedStart { agent, other }));
            }
        }
        let team = &mut self.team;
        team.map.reset(dims);
        team.range = r;
        team.pos.clear();
        team.goals.clear();
        team.active.clear();
        team.zone = None;
        team.planned = u64::MAX;
        self.pending.clear();
        for &c in starts {
            // Capacity was checked above.
            let _ = team.pos.push(c);
            let _ = team.goals.push(c);
            let _ = team.active.push(true);
            let _ = self.pending.push(None);
            team.map.set_occupied(c, true);
        }
        self.rounds = 0;
        self.round_limit = config
            .round_limit
            .unwrap_or(Config::default_round_limit(dims));
        self.progress_window = config
            .progress_window
            .unwrap_or(Config::default_progress_window(dims));
        self.last_progress = 0;
        self.unknown_before = team.map.unknown_count();
        self.merged_in_round = false;
        self.cycle = CycleWatch::new();
        self.cost = 0;
        self.next_agent = 0;
        self.in_round = false;
        self.moved_in_round = 0;
        self.idle_rounds = 0;
        self.begun = false;
        self.defer_round_end = false;
        self.stop = None;
        Ok(())
    }

    /// The initial sensing of every agent and the initial goal assignment. Called by the
    /// first step if the caller does not call it first.
    pub fn begin<W: World>(&mut self, world: &mut W) -> Result<(), W::Error> {
        if self.begun {
            return Ok(());
        }
        for (i, &p) in self.team.pos.iter().enumerate() {
            sense(&mut self.team.map, world, i, p, self.team.range)?;
        }
        self.begin_known();
        Ok(())
    }

    /// Advances one agent: at the start of a round checks whether the run is over, then plans
    /// and moves the next agent in order and merges what it senses; after the last agent of
    /// the round assigns goals and applies the method's idle rule.
    pub fn step_agent<W: World>(&mut self, world: &mut W) -> Result<Step, W::Error> {
        self.turn(world, Turn::Plan)
    }

    /// One agent's turn, planned here ([`Turn::Plan`]) or reported from elsewhere: the one
    /// implementation behind [`step_agent`](Self::step_agent) and
    /// [`step_reported`](Self::step_reported).
    fn turn<W: World>(&mut self, world: &mut W, how: Turn<'_>) -> Result<Step, W::Error> {
        self.end_deferred_round();
        if let Some(r) = self.stop {
            return Ok(Step::Finished(r));
        }
        match how {
            Turn::Plan => self.begin(world)?,
            Turn::Reported { .. } => self.begin_known(),
        }
        if !self.in_round {
            if let Some(r) = self.check_stop() {
                return Ok(self.finish(r));
            }
            self.rounds += 1;
            self.moved_in_round = 0;
            self.merged_in_round = false;
            self.in_round = true;
            self.method.begin_round(&self.team);
        }
        let i = self.next_agent;
        let range = self.team.range;
        let mut step = Step::Stayed { agent: i };
        let mut sensed = Ok(());
        if self.team.is_active(i) {
            // What this robot sensed a round ago and the link delayed reaches the team now.
            let delayed = self.pending.get_mut(i).and_then(Option::take);
            if let (Turn::Plan, Some(p)) = (how, delayed) {
                if let Err(e) = sense(&mut self.team.map, world, i, p, range) {
                    self.set_pending(i, Some(p));
                    return Err(e);
                }
                self.merged_in_round = true;
            }
            let from = self.team.position(i);
            let dims = self.team.dims();
            let planned = if self.cycle.yielder == Some(i) {
                // This agent gives way for one round to break a detected cycle.
                self.cycle.yielder = None;
                self.cycle.yielded_in_round = true;
                None
            } else {
                match how {
                    Turn::Plan => self.method.next_cell(&self.team, i, &mut self.bfs.view()),
                    Turn::Reported { replan, .. } => {
                        if replan {
                            let _ = self.method.next_cell(&self.team, i, &mut self.bfs.view());
                        }
                        None
                    }
                }
            };
            let moved_to = match (how, planned) {
                (Turn::Plan, Some(to)) => {
                    // Only into a cell the team knows to be free and nobody occupies.
                    let known_free = self.team.map.knowledge(to) == Knowledge::Free;
                    match Dir::between(&dims, from, to).filter(|_| known_free) {
                        Some(dir) if self.team.map.is_passable(to, true) => {
                            world.drive(i, from, dir)?;
                            Some(to)
                        }
                        _ => None,
                    }
                }
                // Where the agent says it is, even if this explorer missed its earlier moves.
                (Turn::Reported { to: Some(to), .. }, _) => {
                    Some(to).filter(|&to| to != from && to.index() < dims.len())
                }
                _ => None,
            };
            if let Some(to) = moved_to {
                self.team.map.set_occupied(from, false);
                self.team.map.set_occupied(to, true);
                if let Some(p) = self.team.pos.get_mut(i) {
                    *p = to;
                }
                self.cost += 1;
                self.moved_in_round += 1;
                step = Step::Moved { agent: i, from, to };
            }
            let at = self.team.position(i);
            match how {
                Turn::Plan => {
                    if world.delivered(i) {
                        sensed = sense(&mut self.team.map, world, i, at, range);
                    } else {
                        self.set_pending(i, Some(at));
                    }
                }
                Turn::Reported { to, learned, .. } => {
                    // Reported cells only fill what is unknown: what this map knows (its own
                    // sensing, the ring) is never overwritten by a report.
                    for (c, t) in learned {
                        if self.team.map.is_unknown(c) {
                            self.team.map.learn(c, t);
                        }
                    }
                    // An unheard turn may have moved or learned: not an idle round.
                    self.merged_in_round |= to.is_none();
                }
            }
        }
        self.next_agent += 1;
        if self.next_agent == self.team.len() && !self.defer_round_end {
            self.end_round(core::iter::empty());
        }
        sensed.map(|()| step)
    }

    /// The checks at the start of a round: complete, round limit, progress window, and for
    /// methods that need it, whether anything unknown can still be reached.
    fn check_stop(&mut self) -> Option<StopReason> {
        if self.team.map.is_complete() {
            return Some(StopReason::Explored);
        }
        if self.rounds >= self.round_limit {
            return Some(StopReason::RoundLimit);
        }
        if self.rounds - self.last_progress >= self.progress_window {
            return Some(StopReason::NoProgress);
        }
        let waiting = self.pending.iter().any(Option::is_some);
        if self.method.properties().stop_policy.when_unreachable
            && !waiting
            && !self.unknown_reachable()
        {
            return Some(StopReason::Unreachable);
        }
        None
    }

    /// Ends the round: `goals` first (goals the agents chose elsewhere, see
    /// [`end_deferred_round_with`](Self::end_deferred_round_with)), then the assignment, the
    /// idle rule and the cycle watch.
    fn end_round(&mut self, goals: impl IntoIterator<Item = (AgentId, Cell)>) {
        self.next_agent = 0;
        self.in_round = false;
        let unknown = self.team.map.unknown_count();
        let learned = unknown < self.unknown_before;
        // The state the round ended in, for the cycle watch: the positions now and the goals
        // followed in the round (which, with the map unchanged, determine every later round).
        let state = (!learned && self.moved_in_round > 0).then(|| state_hash(&self.team));
        for (agent, goal) in goals {
            let _ = self.set_reported_goal(agent, goal);
        }
        self.method
            .assign(&mut self.team, &mut self.bfs.view(), false);
        if learned {
            self.last_progress = self.rounds;
            self.unknown_before = unknown;
        }
        let yielded = core::mem::take(&mut self.cycle.yielded_in_round);
        let waiting = self.pending.iter().any(Option::is_some);
        if self.moved_in_round == 0 && !self.merged_in_round && !waiting && !yielded {
            self.idle_rounds += 1;
            let policy = self.method.properties().stop_policy;
            if self.idle_rounds >= policy.idle_rounds {
                self.stop = Some(policy.idle_reason);
                return;
            }
        }
        let Some(h) = state else {
            self.cycle.restart(None);
            return;
        };
        if self.cycle.see(h) {
            // The same positions and goals on an unchanged map: the run would repeat
            // itself for ever. One agent gives way for a round, a different one each time.
            let active: Vec<AgentId, AGENTS> = first_n(self.team.active_agents());
            if let Some(&a) = active.get(
                (self.cycle.breaks as usize)
                    .checked_rem(active.len())
                    .unwrap_or(0),
            ) {
                self.cycle.yielder = Some(a);
                self.cycle.breaks += 1;
            }
            self.cycle.restart(Some(h));
        }
    }

    /// Cycles broken so far: times a repeated state on an unchanged map made an agent give
    /// way for a round (0 in every run the published model finishes).
    pub fn cycles_broken(&self) -> u32 {
        self.cycle.breaks
    }

    /// Robot `agent` fails now: it stops moving and sensing, stays where it is as an
    /// obstacle, its delayed observations are lost, and assignments ignore it (cu_new no
    /// longer reserves its goal). Returns false if there is no such working robot.
    pub fn fail_agent(&mut self, agent: AgentId) -> bool {
        if !self.team.is_active(agent) {
            return false;
        }
        let at = self.team.position(agent);
        let team = &mut self.team;
        if let (Some(a), Some(g)) = (team.active.get_mut(agent), team.goals.get_mut(agent)) {
            *a = false;
            *g = at;
        }
        self.set_pending(agent, None);
        true
    }

    /// Sets (or clears) the delayed observation of `agent`.
    fn set_pending(&mut self, agent: AgentId, p: Option<Cell>) {
        if let Some(slot) = self.pending.get_mut(agent) {
            *slot = p;
        }
    }

    /// Unknown cells that no working agent can reach (walls block, agents do not): what no
    /// method could ever explore from here.
    pub fn unreachable_unknown(&mut self) -> usize {
        let starts: Vec<Cell, AGENTS> = first_n(self.team.active_positions());
        if starts.is_empty() {
            return self.team.map.unknown_count();
        }
        self.bfs
            .run_multi(&self.team.map, &starts, Blocking::NoAgents);
        let bfs = &self.bfs;
        self.team
            .map
            .unknown_cells()
            .filter(|&c| bfs.is_unreached(c))
            .count()
    }

    /// True if a working agent can reach an unknown cell (walls block, agents do not): the
    /// search stops at the nearest one.
    fn unknown_reachable(&mut self) -> bool {
        let starts: Vec<Cell, AGENTS> = first_n(self.team.active_positions());
        let map = &self.team.map;
        self.bfs
            .run_nearest_multi(map, &starts, Blocking::NoAgents, |c| map.is_unknown(c))
            .is_some()
    }

    /// Observations the link has delayed and not yet delivered.
    pub fn pending_deliveries(&self) -> usize {
        self.pending.iter().filter(|p| p.is_some()).count()
    }

    fn finish(&mut self, reason: StopReason) -> Step {
        self.stop = Some(reason);
        Step::Finished(reason)
    }

    /// Advances to the end of the current round (a whole round if none is under way).
    /// Returns the stop reason once the run is over.
    pub fn step_round<W: World>(&mut self, world: &mut W) -> Result<Option<StopReason>, W::Error> {
        loop {
            if let Step::Finished(r) = self.step_agent(world)? {
                return Ok(Some(r));
            }
            if !self.in_round || self.next_agent >= self.team.len() {
                return Ok(self.stop);
            }
        }
    }

    /// Runs to the end.
    pub fn run<W: World>(&mut self, world: &mut W) -> Result<StopReason, W::Error> {
        loop {
            if let Some(r) = self.step_round(world)? {
                return Ok(r);
            }
        }
    }

    /// The team's state: map, positions, goals.
    pub fn team(&self) -> &Team<CELLS, AGENTS> {
        &self.team
    }

    /// The known map.
    pub fn map(&self) -> &KnownMap<CELLS> {
        &self.team.map
    }

    /// Every agent's position.
    pub fn positions(&self) -> &[Cell] {
        &self.team.pos
    }

    /// Every agent's goal, for goal-based methods.
    pub fn goals(&self) -> Option<&[Cell]> {
        self.method
            .properties()
            .uses_goals
            .then_some(&self.team.goals[..])
    }

    /// The method.
    pub fn method(&self) -> &M {
        &self.method
    }

    /// Which built-in method (`None` for one defined elsewhere).
    pub fn kind(&self) -> Option<MethodKind> {
        self.method.properties().kind
    }

    /// The method's name.
    pub fn method_name(&self) -> &'static str {
        self.method.properties().name
    }

    /// Rounds started so far.
    pub fn rounds(&self) -> u32 {
        self.rounds
    }

    /// Total moves of all agents.
    pub fn cost(&self) -> u64 {
        self.cost
    }

    /// The round limit in force.
    pub fn round_limit(&self) -> u32 {
        self.round_limit
    }

    /// Why the run ended, once it has.
    pub fn stop_reason(&self) -> Option<StopReason> {
        self.stop
    }

    /// True between the first and the last agent of a round.
    pub fn in_round(&self) -> bool {
        self.in_round
    }

    /// The agent that moves next.
    pub fn next_agent(&self) -> AgentId {
        self.next_agent
    }
}
