//! Running explorations on the host: the maze as owned data, capacity tiers, and the result of
//! one run (metrics, trace, goals, planning time).
//!
//! The core's capacities are compile-time constants; the host picks the smallest tier that
//! fits a maze and a team, so a 15x15 run does not pay for a 255x255 one.

use std::fmt::Write as _;
use std::time::Instant;

use fixed::types::I16F16;
use mazeswarm_core::energy::{Activity, EnergyModel, Odometry};
use mazeswarm_core::grid::{Dims, Grid, Terrain};
use mazeswarm_core::methods::{CuBso, CuJgr, CuMnm, CuNew, FloodFill, Hedac, Nf, Params};
use mazeswarm_core::{Cell, Config, Explorer, Knowledge, Method, MethodKind, Metrics, SetupError};
use rand_core::SeedableRng;
use rand_xoshiro::Xoshiro256PlusPlus;
use serde::Serialize;

use crate::scenario::{MAX_AGENTS, MAX_SIDE, Scenario};

/// A maze owned by the host: `rows x cols`, row-major, `true` = free.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Maze {
    /// Rows.
    pub rows: usize,
    /// Columns.
    pub cols: usize,
    /// Row-major cells, `true` = free.
    pub free: Vec<bool>,
}

impl Maze {
    /// From rows of `#` and `.` (already checked, as a [`Scenario`]'s are).
    pub fn from_rows(rows: &[String]) -> Maze {
        let cols = rows.first().map_or(0, |r| r.len());
        let free = rows
            .iter()
            .flat_map(|r| r.bytes().map(|b| b == b'.'))
            .collect();
        Maze {
            rows: rows.len(),
            cols,
            free,
        }
    }

    /// The rows as `#`/`.` strings.
    pub fn to_rows(&self) -> Vec<String> {
        self.free
            .chunks(self.cols)
            .map(|r| r.iter().map(|&f| if f { '.' } else { '#' }).collect())
            .collect()
    }

    /// Number of free cells.
    pub fn free_count(&self) -> usize {
        self.free.iter().filter(|&&f| f).count()
    }

    fn from_grid<const C: usize>(g: &Grid<C>) -> Maze {
        let d = g.dims();
        Maze {
            rows: d.rows(),
            cols: d.cols(),
            free: d.cells().map(|c| g.is_free(c)).collect(),
        }
    }

    pub(crate) fn to_grid<const C: usize>(&self) -> Result<Grid<C>, SetupError> {
        let too_large = SetupError::MazeTooLarge {
            rows: self.rows,
            cols: self.cols,
            capacity: C,
        };
        let dims = Dims::new(self.rows, self.cols).ok_or(too_large)?;
        let mut g = Grid::<C>::new(dims).ok_or(too_large)?;
        for (c, &f) in dims.cells().zip(&self.free) {
            g.set(c, if f { Terrain::Free } else { Terrain::Wall });
        }
        Ok(g)
    }

    /// Generates a maze with the core generator and places `agents` agents, all from one
    /// `Xoshiro256PlusPlus` seeded with `seed`.
    pub fn generate(
        size: usize,
        p: f64,
        agents: usize,
        seed: u64,
    ) -> Result<(Maze, Vec<(usize, usize)>), SetupError> {
        let side = mazeswarm_core::maze::generated_side(size);
        if side <= 32 {
            generate_in::<1024>(size, p, agents, seed)
        } else if side <= 64 {
            generate_in::<4096>(size, p, agents, seed)
        } else if side <= MAX_SIDE {
            generate_in::<65025>(size, p, agents, seed)
        } else {
            Err(SetupError::MazeTooLarge {
                rows: side,
                cols: side,
                capacity: MAX_SIDE * MAX_SIDE,
            })
        }
    }
}

fn generate_in<const C: usize>(
    size: usize,
    p: f64,
    agents: usize,
    seed: u64,
) -> Result<(Maze, Vec<(usize, usize)>), SetupError> {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let grid: Grid<C> = mazeswarm_core::maze::generate(size, size, p, &mut rng)?;
    let mut starts: heapless::Vec<Cell, { MAX_AGENTS }> = heapless::Vec::new();
    mazeswarm_core::maze::place_agents(&grid, agents, &mut rng, &mut starts)?;
    let d = grid.dims();
    Ok((
        Maze::from_grid(&grid),
        starts.iter().map(|&c| d.coords(c)).collect(),
    ))
}

/// The number type of HEDAC's field.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum FieldType {
    /// 64-bit float, as published.
    #[default]
    F64,
    /// 32-bit float.
    F32,
    /// 16.16 fixed point (`fixed::types::I16F16`).
    Fixed,
}

/// Which method to run and how.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MethodSpec {
    /// The method.
    pub kind: MethodKind,
    /// Its parameters.
    pub params: Params,
    /// HEDAC's number type.
    pub field: FieldType,
    /// View range.
    pub view_range: u8,
    /// Round limit (`None`: the core's default).
    pub round_limit: Option<u32>,
    /// Faults to inject.
    pub faults: Faults,
}

/// Faults injected into a run (see `mazeswarm_core::faults`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, serde::Deserialize)]
pub struct Faults {
    /// `(agent, round)`: the robot fails before round `round` (1-based) and never acts again.
    pub fail: Option<(usize, u32)>,
    /// Probability per robot and turn that its observations reach the team a round late.
    pub loss: f64,
}

impl Faults {
    /// True when nothing is injected.
    pub fn is_none(&self) -> bool {
        self.fail.is_none() && self.loss == 0.0
    }

    /// `none`, `fail0@10`, `loss0.2` or `fail0@10+loss0.2`: the name used in tables.
    pub fn label(&self) -> String {
        let mut parts = Vec::new();
        if let Some((a, r)) = self.fail {
            parts.push(format!("fail{a}@{r}"));
        }
        if self.loss > 0.0 {
            parts.push(format!("loss{}", self.loss));
        }
        if parts.is_empty() {
            "none".to_owned()
        } else {
            parts.join("+")
        }
    }
}

impl MethodSpec {
    /// The spec of a scenario file.
    pub fn of(s: &Scenario) -> MethodSpec {
        MethodSpec {
            kind: s.method,
            params: s.params,
            field: FieldType::F64,
            view_range: s.view_range,
            round_limit: None,
            faults: Faults::default(),
        }
    }
}

/// A callback that is shown every round (see [`RoundView`]).
pub type RoundHook<'a> = dyn FnMut(&RoundView<'_>) + Send + 'a;

/// What a [`RoundHook`] sees after a round: its numbers, and on demand a picture of the
/// known map or the whole state (both cost a pass over the map, so only when asked).
pub struct RoundView<'a> {
    /// The method's name.
    pub method: &'static str,
    /// Rounds so far (0: after the initial sensing).
    pub round: u32,
    /// Total moves so far.
    pub cost: u64,
    /// Known interior / interior cells.
    pub coverage: f64,
    picture: &'a dyn Fn() -> String,
    state: &'a dyn Fn() -> RoundState,
}

impl RoundView<'_> {
    /// The known map as text ([`render`]).
    pub fn picture(&self) -> String {
        (self.picture)()
    }

    /// The known map, the truth, positions and goals.
    pub fn state(&self) -> RoundState {
        (self.state)()
    }
}

impl std::fmt::Debug for RoundView<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("RoundView")
            .field("method", &self.method)
            .field("round", &self.round)
            .field("cost", &self.cost)
            .field("coverage", &self.coverage)
            .finish_non_exhaustive()
    }
}

/// The team's state after a round, as owned data.
#[derive(Clone, Debug, PartialEq)]
pub struct RoundState {
    /// Rows.
    pub rows: usize,
    /// Columns.
    pub cols: usize,
    /// Row-major: what the team knows of each cell.
    pub known: Vec<Knowledge>,
    /// Row-major: whether each cell is really free.
    pub free: Vec<bool>,
    /// `(row, col)` of every agent.
    pub positions: Vec<(usize, usize)>,
    /// `(row, col)` of every agent's goal, for goal-based methods.
    pub goals: Option<Vec<(usize, usize)>>,
}

fn state_of<const C: usize, const A: usize, M: Method<C, A>>(
    ex: &Explorer<C, A, M>,
    truth: &Grid<C>,
) -> RoundState {
    let map = ex.map();
    let d = map.dims();
    let at = |cs: &[Cell]| cs.iter().map(|&c| d.coords(c)).collect::<Vec<_>>();
    RoundState {
        rows: d.rows(),
        cols: d.cols(),
        known: d.cells().map(|c| map.knowledge(c)).collect(),
        free: d.cells().map(|c| truth.is_free(c)).collect(),
        positions: at(ex.positions()),
        goals: ex.goals().map(at),
    }
}

fn show<const C: usize, const A: usize, M: Method<C, A>>(
    hook: &mut RoundHook<'_>,
    ex: &Explorer<C, A, M>,
    truth: &Grid<C>,
) {
    hook(&RoundView {
        method: ex.kind().name(),
        round: ex.rounds(),
        cost: ex.cost(),
        coverage: ex.map().coverage(),
        picture: &|| render(ex, truth),
        state: &|| state_of(ex, truth),
    });
}

/// What to record besides the metrics.
#[derive(Default)]
pub struct Record<'a> {
    /// Positions after every round (and goals, for goal-based methods).
    pub trace: bool,
    /// Called after the initial sensing (round 0) and after every round.
    pub on_round: Option<&'a mut RoundHook<'a>>,
}

impl std::fmt::Debug for Record<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Record")
            .field("trace", &self.trace)
            .field("on_round", &self.on_round.is_some())
            .finish()
    }
}

/// One run's result.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RunResult {
    /// Method name.
    pub method: &'static str,
    /// Rounds.
    pub rounds: u32,
    /// Total moves.
    pub cost: u64,
    /// `explored`, `stuck`, `stalled` or `round_limit`.
    pub stopped: &'static str,
    /// Known interior / interior cells.
    pub coverage: f64,
    /// Known interior cells / cost (docs/metrics.md §1).
    pub efficiency: f64,
    /// All interior cells / cost (the published code's efficiency).
    pub published_efficiency: f64,
    /// Known interior cells matching the truth / interior cells.
    pub map_quality: f64,
    /// The published code's map quality.
    pub published_map_quality: f64,
    /// Sum of the measured time of every round, in seconds.
    pub planning_s: f64,
    /// (planning time / agents) x rounds, as the paper computes exploration time.
    pub exploration_time_s: f64,
    /// Interior cells still unknown at the end.
    pub unknown_left: usize,
    /// Interior cells still unknown that no working agent can reach.
    pub unreachable_left: usize,
    /// Observations the lossy link delayed by a round.
    pub messages_delayed: u64,
    /// Livelocks broken: a repeated state on an unchanged map made an agent give way.
    pub cycles_broken: u32,
    /// Checksum of the whole trace (core's `TraceHash`), as the firmware reports it.
    pub trace_checksum: String,
    /// What the robots did: the units of the energy figure.
    #[serde(flatten, with = "ActivityDef")]
    pub activity: Activity,
    /// The energy of `activity` under the default model (`EnergyModel::TURTLEBOT3_BURGER`;
    /// [`RunResult::priced`] re-prices it), joules.
    pub energy_j: f64,
    /// Fewest rounds any team could need on this maze from these starts (docs/lower-bound.md);
    /// `null` if not computed or the maze cannot be explored completely.
    pub rounds_lower_bound: Option<u32>,
    /// Fewest moves any team could need.
    pub cost_lower_bound: Option<u64>,
    /// `rounds / rounds_lower_bound` of a run that explored its maze.
    pub gap: Option<f64>,
    /// `trace[r]` = positions after round `r + 1`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub trace: Option<Vec<Vec<[usize; 2]>>>,
    /// `goals[0]` = initial goals, `goals[r]` = goals after round `r`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub goals: Option<Vec<Vec<[usize; 2]>>>,
}

/// Serializes core's [`Activity`] (core has no serde).
#[derive(Serialize)]
#[serde(remote = "Activity")]
struct ActivityDef {
    moves: u64,
    turns_90: u64,
    turns_180: u64,
    idle_rounds: u64,
    radio_tx_bytes: u64,
    radio_rx_bytes: u64,
}

impl RunResult {
    /// The result with the lower bound of its maze and starts and its gap to it.
    pub fn bounded(mut self, bound: Option<crate::bound::Bound>) -> Self {
        self.rounds_lower_bound = bound.map(|b| b.rounds);
        self.cost_lower_bound = bound.map(|b| b.cost);
        self.gap = crate::bound::Bound::gap(bound, self.rounds, self.stopped == "explored");
        self
    }

    /// The result with its energy priced by `model`.
    pub fn priced(mut self, model: &EnergyModel) -> Self {
        self.energy_j = model.joules(&self.activity);
        self
    }
}

/// Why a run could not be made.
#[derive(Debug)]
pub enum SimError {
    /// Invalid setup.
    Setup(SetupError),
    /// The worker thread for a large planner could not be started.
    Thread(String),
}

impl std::fmt::Display for SimError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SimError::Setup(e) => e.fmt(f),
            SimError::Thread(e) => write!(f, "cannot start a thread for a large planner: {e}"),
        }
    }
}

impl std::error::Error for SimError {}

impl From<SetupError> for SimError {
    fn from(e: SetupError) -> Self {
        SimError::Setup(e)
    }
}

/// Runs one exploration of `maze` from `starts`.
pub fn simulate(
    maze: &Maze,
    starts: &[(usize, usize)],
    spec: &MethodSpec,
    record: Record<'_>,
) -> Result<RunResult, SimError> {
    let cells = maze.rows * maze.cols;
    let agents = starts.len();
    if agents > MAX_AGENTS {
        return Err(SetupError::TooManyAgents {
            agents,
            capacity: MAX_AGENTS,
        }
        .into());
    }
    if cells <= 1024 && agents <= 16 {
        simulate_in::<1024, 16>(maze, starts, spec, record)
    } else if cells <= 4096 {
        // Planners of the larger tiers take up to several MiB (cu_bso's table, HEDAC's
        // field): build them on a thread with room for them.
        on_big_stack(64 << 20, || {
            simulate_in::<4096, { MAX_AGENTS }>(maze, starts, spec, record)
        })
    } else if maze.rows <= MAX_SIDE && maze.cols <= MAX_SIDE {
        on_big_stack(512 << 20, || {
            simulate_in::<65025, { MAX_AGENTS }>(maze, starts, spec, record)
        })
    } else {
        Err(SetupError::MazeTooLarge {
            rows: maze.rows,
            cols: maze.cols,
            capacity: MAX_SIDE * MAX_SIDE,
        }
        .into())
    }
}

fn on_big_stack<T: Send>(
    bytes: usize,
    f: impl FnOnce() -> Result<T, SimError> + Send,
) -> Result<T, SimError> {
    std::thread::scope(|s| {
        match std::thread::Builder::new()
            .stack_size(bytes)
            .spawn_scoped(s, f)
        {
            Ok(h) => h.join().unwrap_or_else(|e| std::panic::resume_unwind(e)),
            Err(e) => Err(SimError::Thread(e.to_string())),
        }
    })
}

fn simulate_in<const C: usize, const A: usize>(
    maze: &Maze,
    starts: &[(usize, usize)],
    spec: &MethodSpec,
    record: Record<'_>,
) -> Result<RunResult, SimError> {
    let grid: Grid<C> = maze.to_grid()?;
    let dims = grid.dims();
    let mut cells: heapless::Vec<Cell, A> = heapless::Vec::new();
    for (agent, &(r, c)) in starts.iter().enumerate() {
        let cell = dims.cell(r, c).ok_or(SetupError::StartOutside { agent })?;
        cells.push(cell).map_err(|_| SetupError::TooManyAgents {
            agents: starts.len(),
            capacity: A,
        })?;
    }
    spec.params.validate().map_err(SetupError::Param)?;
    let config = Config {
        view_range: spec.view_range,
        round_limit: spec.round_limit,
        progress_window: None,
    };
    let p = &spec.params;
    let lambda = p.lambda_for(spec.kind);
    macro_rules! go {
        ($m:expr) => {
            drive::<C, A, _>(grid, &cells, $m, config, &spec.faults, p.seed, record)
        };
    }
    match (spec.kind, spec.field) {
        (MethodKind::CuNew, _) => go!(CuNew::new(lambda)),
        (MethodKind::Nf, _) => go!(Nf),
        (MethodKind::CuMnm, _) => go!(CuMnm::new(Xoshiro256PlusPlus::seed_from_u64(p.seed))),
        (MethodKind::CuJgr, _) => go!(CuJgr::new(lambda)),
        (MethodKind::CuBso, _) => go!(CuBso::<C, A>::new()),
        (MethodKind::FloodFill, _) => go!(FloodFill),
        (MethodKind::CuZone, _) => {
            go!(mazeswarm_core::methods::CuZone::<C, A>::with_lambda(lambda))
        }
        (MethodKind::Hedac, FieldType::F64) => {
            go!(Hedac::<f64, C>::new(p.hedac_alpha, p.hedac_iterations))
        }
        (MethodKind::Hedac, FieldType::F32) => {
            go!(Hedac::<f32, C>::new(p.hedac_alpha, p.hedac_iterations))
        }
        (MethodKind::Hedac, FieldType::Fixed) => {
            go!(Hedac::<I16F16, C>::new(p.hedac_alpha, p.hedac_iterations))
        }
    }
}

#[allow(clippy::too_many_arguments, reason = "the run's parts, passed once")]
fn drive<const C: usize, const A: usize, M: Method<C, A>>(
    mut grid: Grid<C>,
    starts: &[Cell],
    method: M,
    config: Config,
    faults: &Faults,
    seed: u64,
    mut record: Record<'_>,
) -> Result<RunResult, SimError> {
    let mut ex: Box<Explorer<C, A, M>> = Box::new(Explorer::new(&grid, starts, method, config)?);
    if let Some((agent, _)) = faults.fail {
        if agent >= starts.len() {
            return Err(SimError::Setup(SetupError::StartOutside { agent }));
        }
    }
    let truth = grid.clone();
    let mut grid = mazeswarm_core::faults::LossyLink::new(
        &mut grid,
        faults.loss,
        Xoshiro256PlusPlus::seed_from_u64(seed ^ 0x6c6f_7373_6c69_6e6b),
    );
    let dims = truth.dims();
    let coords = |cs: &[Cell]| -> Vec<[usize; 2]> {
        cs.iter().map(|&c| [dims.row(c), dims.col(c)]).collect()
    };
    let uses_goals = ex.kind().uses_goals();
    let mut trace = record.trace.then(Vec::new);
    let mut goals = (record.trace && uses_goals).then(Vec::new);
    let mut planning = 0.0f64;
    let mut hash = mazeswarm_core::metrics::TraceHash::new();
    let t0 = Instant::now();
    let Ok(()) = ex.begin(&mut grid);
    planning += t0.elapsed().as_secs_f64();
    if let Some(g) = goals.as_mut() {
        g.push(coords(ex.team().goals()));
    }
    if let Some(cb) = record.on_round.as_mut() {
        show(&mut **cb, &ex, &truth);
    }
    let mut odo = Odometry::<A>::new(starts.len());
    let mut at_start: Vec<Cell> = ex.positions().to_vec();
    let stop = loop {
        if let Some((agent, round)) = faults.fail {
            if !ex.in_round() && ex.rounds() + 1 >= round {
                ex.fail_agent(agent);
            }
        }
        let before = ex.rounds();
        let t = Instant::now();
        let Ok(done) = ex.step_round(&mut grid);
        planning += t.elapsed().as_secs_f64();
        if ex.rounds() > before {
            odo.round(&dims, &at_start, ex.positions(), |a| ex.team().is_active(a));
            at_start.clear();
            at_start.extend_from_slice(ex.positions());
            hash.push(&dims, ex.positions());
            if let Some(t) = trace.as_mut() {
                t.push(coords(ex.positions()));
            }
            if let Some(g) = goals.as_mut() {
                g.push(coords(ex.team().goals()));
            }
            if let Some(cb) = record.on_round.as_mut() {
                show(&mut **cb, &ex, &truth);
            }
        }
        if let Some(r) = done {
            break r;
        }
    };
    let messages_delayed = grid.lost();
    let m = Metrics::of(&ex, &truth);
    let agents = starts.len();
    Ok(RunResult {
        method: ex.kind().name(),
        rounds: m.rounds,
        cost: m.cost,
        stopped: stop.name(),
        coverage: m.coverage(),
        efficiency: m.efficiency(),
        published_efficiency: m.published_efficiency(),
        map_quality: m.map_quality(),
        published_map_quality: m.published_map_quality,
        planning_s: planning,
        exploration_time_s: mazeswarm_core::metrics::exploration_time(planning, agents, m.rounds),
        unknown_left: ex.map().unknown_count(),
        unreachable_left: ex.unreachable_unknown(),
        messages_delayed,
        cycles_broken: ex.cycles_broken(),
        trace_checksum: format!("{:#018x}", hash.value()),
        activity: odo.activity(),
        energy_j: EnergyModel::default().joules(&odo.activity()),
        rounds_lower_bound: None,
        cost_lower_bound: None,
        gap: None,
        trace,
        goals,
    })
}

/// A picture of the known map: `#` wall, `.` free, `?` unknown, agents as `0-9a-zA-Z`,
/// goals as `*`, with the round's coverage.
pub fn render<const C: usize, const A: usize, M: Method<C, A>>(
    ex: &Explorer<C, A, M>,
    truth: &Grid<C>,
) -> String {
    let map = ex.map();
    let dims = map.dims();
    let mut out = String::new();
    let _ = writeln!(
        out,
        "round {}  cost {}  coverage {:.3}",
        ex.rounds(),
        ex.cost(),
        map.coverage()
    );
    let goals = ex.goals().unwrap_or(&[]);
    for r in 0..dims.rows() {
        for c in 0..dims.cols() {
            let Some(cell) = dims.cell(r, c) else {
                continue;
            };
            let ch = if let Some(i) = ex.positions().iter().position(|&p| p == cell) {
                agent_char(i)
            } else if goals.contains(&cell) && map.is_unknown(cell) {
                '*'
            } else {
                match map.knowledge(cell) {
                    Knowledge::Unknown => {
                        if truth.is_free(cell) {
                            '?'
                        } else {
                            '~'
                        }
                    }
                    Knowledge::Free => '.',
                    Knowledge::Wall => '#',
                }
            };
            out.push(ch);
        }
        out.push('\n');
    }
    out
}

fn agent_char(i: usize) -> char {
    const DIGITS: &[u8] = b"0123456789abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ@$";
    DIGITS.get(i).map_or('+', |&b| b as char)
}

/// Runs a scenario with its trace.
pub fn replay(s: &Scenario) -> Result<RunResult, SimError> {
    replay_with(s, None)
}

/// Runs a scenario with its trace, showing every round to `on_round`.
pub fn replay_with<'a>(
    s: &Scenario,
    on_round: Option<&'a mut RoundHook<'a>>,
) -> Result<RunResult, SimError> {
    let maze = Maze::from_rows(&s.maze);
    simulate(
        &maze,
        &s.starts,
        &MethodSpec::of(s),
        Record {
            trace: true,
            on_round,
        },
    )
    .map(|r| r.bounded(crate::bound::of(&maze, &s.starts, s.view_range)))
}

/// Reads and replays one scenario file: the JSON line `mazeswarm replay` prints for it, with
/// the scenario's `name` first, or what is wrong with the file.
pub fn replay_line(path: &std::path::Path) -> Result<String, String> {
    replay_line_with(path, None)
}

/// [`replay_line`], showing every round to `on_round`.
pub fn replay_line_with<'a>(
    path: &std::path::Path,
    on_round: Option<&'a mut RoundHook<'a>>,
) -> Result<String, String> {
    let s = Scenario::from_file(path).map_err(|e| e.to_string())?;
    let r = replay_with(&s, on_round).map_err(|e| e.to_string())?;
    let mut line = serde_json::Map::new();
    line.insert("name".into(), s.name.into());
    if let serde_json::Value::Object(o) = serde_json::to_value(&r).map_err(|e| e.to_string())? {
        line.extend(o);
    }
    serde_json::to_string(&line).map_err(|e| e.to_string())
}
