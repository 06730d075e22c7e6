//! The round loop of SPEC section 4 as a stepping API.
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

use core::fmt;

use heapless::Vec;

use crate::error::SetupError;
use crate::grid::{Cell, Dims, Dir, Grid};
use crate::map::KnownMap;
use crate::methods::{Method, MethodKind};
use crate::search::Bfs;
use crate::sense::{AgentId, World, sense};
use crate::team::Team;

/// Default view range `R`.
pub const DEFAULT_VIEW_RANGE: u8 = 2;

/// Run settings.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Config {
    /// View range `R` (1 up to the maze's larger side).
    pub view_range: u8,
    /// Rounds after which a run stops with [`StopReason::RoundLimit`]; `None` takes
    /// [`Config::default_round_limit`].
    pub round_limit: Option<u32>,
}

impl Default for Config {
    fn default() -> Self {
        Config {
            view_range: DEFAULT_VIEW_RANGE,
            round_limit: None,
        }
    }
}

impl Config {
    /// Ten rounds per cell, plus 100: every method that makes progress finishes far sooner.
    pub const fn default_round_limit(dims: Dims) -> u32 {
        10 * dims.len() as u32 + 100
    }
}

/// Why a run ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum StopReason {
    /// Coverage reached 1.
    Explored,
    /// A round in which no agent had a path (goal-based methods).
    Stuck,
    /// HEDAC: the tenth round without any move.
    Stalled,
    /// The round limit was reached.
    RoundLimit,
}

impl StopReason {
    /// The name used in outputs.
    pub const fn name(self) -> &'static str {
        match self {
            StopReason::Explored => "explored",
            StopReason::Stuck => "stuck",
            StopReason::Stalled => "stalled",
            StopReason::RoundLimit => "round_limit",
        }
    }
}

impl fmt::Display for StopReason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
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

/// A team of at most `AGENTS` agents exploring a maze of at most `CELLS` cells with method `M`.
#[derive(Clone, Debug)]
pub struct Explorer<const CELLS: usize, const AGENTS: usize, M> {
    team: Team<CELLS, AGENTS>,
    method: M,
    bfs: Bfs<CELLS>,
    rounds: u32,
    round_limit: u32,
    cost: u64,
    next_agent: usize,
    in_round: bool,
    moved_in_round: usize,
    idle_rounds: u32,
    begun: bool,
    stop: Option<StopReason>,
}

impl<const CELLS: usize, const AGENTS: usize, M: Method<CELLS, AGENTS>> Explorer<CELLS, AGENTS, M> {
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
                range: DEFAULT_VIEW_RANGE,
            },
            method,
            bfs: Bfs::new(),
            rounds: 0,
            round_limit: 0,
            cost: 0,
            next_agent: 0,
            in_round: false,
            moved_in_round: 0,
            idle_rounds: 0,
            begun: false,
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
        let dims = grid.dims();
        if let Some(c) = grid.open_ring_cell() {
            let (row, col) = dims.coords(c);
            return Err(self.fail(SetupError::OpenBorder { row, col }));
        }
        for (agent, &c) in starts.iter().enumerate() {
            if c.index() < dims.len() && !grid.is_free(c) {
                let (row, col) = dims.coords(c);
                return Err(self.fail(SetupError::StartOnWall { agent, row, col }));
            }
        }
        self.reset_blind(dims, starts, config)
    }

    fn fail(&mut self, e: SetupError) -> SetupError {
        self.stop = Some(StopReason::RoundLimit);
        self.team.pos.clear();
        self.team.goals.clear();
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
            if let Some(other) = starts[..agent].iter().position(|&p| p == c) {
                return Err(self.fail(SetupError::SharedStart { agent, other }));
            }
        }
        let team = &mut self.team;
        team.map.reset(dims);
        team.range = r;
        team.pos.clear();
        team.goals.clear();
        for &c in starts {
            // Capacity was checked above.
            let _ = team.pos.push(c);
            let _ = team.goals.push(c);
            team.map.set_occupied(c, true);
        }
        self.rounds = 0;
        self.round_limit = config
            .round_limit
            .unwrap_or(Config::default_round_limit(dims));
        self.cost = 0;
        self.next_agent = 0;
        self.in_round = false;
        self.moved_in_round = 0;
        self.idle_rounds = 0;
        self.begun = false;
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
        self.method.assign(&mut self.team, &mut self.bfs, true);
        self.begun = true;
        Ok(())
    }

    /// Advances one agent: at the start of a round checks whether the run is over, then plans
    /// and moves the next agent in order and merges what it senses; after the last agent of
    /// the round assigns goals and applies the method's idle rule.
    pub fn step_agent<W: World>(&mut self, world: &mut W) -> Result<Step, W::Error> {
        if let Some(r) = self.stop {
            return Ok(Step::Finished(r));
        }
        self.begin(world)?;
        if !self.in_round {
            if self.team.map.is_complete() {
                return Ok(self.finish(StopReason::Explored));
            }
            if self.rounds >= self.round_limit {
                return Ok(self.finish(StopReason::RoundLimit));
            }
            self.rounds += 1;
            self.moved_in_round = 0;
            self.in_round = true;
            self.method.begin_round(&self.team);
        }
        let i = self.next_agent;
        let from = self.team.pos[i];
        let dims = self.team.dims();
        let planned = self.method.next_cell(&self.team, i, &mut self.bfs);
        let mut step = Step::Stayed { agent: i };
        if let Some(to) = planned {
            if let Some(dir) = Dir::between(&dims, from, to) {
                if self.team.map.is_passable(to, true) {
                    world.drive(i, from, dir)?;
                    self.team.map.set_occupied(from, false);
                    self.team.map.set_occupied(to, true);
                    self.team.pos[i] = to;
                    self.cost += 1;
                    self.moved_in_round += 1;
                    step = Step::Moved { agent: i, from, to };
                }
            }
        }
        let sensed = sense(
            &mut self.team.map,
            world,
            i,
            self.team.pos[i],
            self.team.range,
        );
        self.next_agent += 1;
        if self.next_agent == self.team.len() {
            self.end_round();
        }
        sensed.map(|()| step)
    }

    fn end_round(&mut self) {
        self.next_agent = 0;
        self.in_round = false;
        self.method.assign(&mut self.team, &mut self.bfs, false);
        if self.moved_in_round == 0 {
            self.idle_rounds += 1;
            let (limit, reason) = self.method.idle_stop();
            if self.idle_rounds >= limit {
                self.stop = Some(reason);
            }
        }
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
            if !self.in_round {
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
            .kind()
            .uses_goals()
            .then_some(&self.team.goals[..])
    }

    /// The method.
    pub fn method(&self) -> &M {
        &self.method
    }

    /// Which method.
    pub fn kind(&self) -> MethodKind {
        self.method.kind()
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
