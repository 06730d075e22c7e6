//! The explorations every firmware binary runs: generated mazes from fixed seeds, the agents
//! placed by the core, the whole run driven one agent at a time through the planner's
//! stepping API against a simulated [`Fleet`]. `cargo xtask qemu` runs the same seeds and
//! settings with `mazeswarm run` on the host and compares the results.

use heapless::Vec;
use mazeswarm_core::grid::{Cell, Grid};
use mazeswarm_core::metrics::TraceHash;
use mazeswarm_core::search::Layout;
use mazeswarm_core::{Config, Explorer, Method, SetupError, Step, StopReason, maze};
use rand_core::SeedableRng;
use rand_xoshiro::Xoshiro256PlusPlus;

use crate::robot::{Chassis, Fleet, FleetError};
use crate::sim::{NoDelay, Position, SimDrive, SimLed, SimSensor};

/// One exploration to run: the maze side, obstacle probability, agents and seed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Case {
    /// Requested maze side (as `mazeswarm run --size`).
    pub size: usize,
    /// Obstacle probability.
    pub p: f64,
    /// Agents.
    pub agents: usize,
    /// Seed of the maze and starts (as `mazeswarm run --seed`).
    pub seed: u64,
}

/// 15x15, both densities, 1, 4 and 10 agents, two seeds each.
pub const CASES_15: [Case; 12] = {
    let mut out = [Case {
        size: 15,
        p: 0.85,
        agents: 1,
        seed: 1,
    }; 12];
    let ps = [0.85, 0.15];
    let agents = [1, 4, 10];
    let mut i = 0;
    while i < 12 {
        out[i] = Case {
            size: 15,
            p: ps[i / 6],
            agents: agents[(i / 2) % 3],
            seed: 1 + (i % 2) as u64,
        };
        i += 1;
    }
    out
};

/// 63x63 (the largest generated maze of a 64x64 capacity), 16 agents, both densities.
pub const CASES_63: [Case; 2] = [
    Case {
        size: 63,
        p: 0.85,
        agents: 16,
        seed: 1,
    },
    Case {
        size: 63,
        p: 0.15,
        agents: 16,
        seed: 1,
    },
];

/// What one exploration gave.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Outcome {
    /// The method's name.
    pub method: &'static str,
    /// Rounds.
    pub rounds: u32,
    /// Total moves.
    pub cost: u64,
    /// Why it ended.
    pub stop: StopReason,
    /// [`TraceHash`] of the whole trace.
    pub checksum: u64,
    /// Agent steps taken (calls of `step_agent` that moved or stayed).
    pub steps: u64,
    /// Ticks of the caller's clock spent in `step_agent`.
    pub ticks: u64,
    /// Times the status LED was lit (one per move).
    pub blinks: u32,
    /// Deepest stack below the exploration's own frame while the planner ran (its calls and
    /// the simulated robots' sensor and drive calls it makes), bytes; 0 if not measured.
    pub planner_stack: usize,
}

/// Measures the stack the planner's calls use, apart from the harness around them.
pub trait StackProbe {
    /// Marks the stack below the caller's frame as unused.
    fn mark(&mut self);
    /// The deepest the stack has been below the marked frame since, bytes.
    fn depth(&mut self) -> usize;
}

/// No measurement (on the host).
impl StackProbe for () {
    fn mark(&mut self) {}
    fn depth(&mut self) -> usize {
        0
    }
}

/// Why a case could not be run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum CaseError {
    /// Bad settings.
    Setup(SetupError),
    /// The simulated fleet failed (it never should).
    Fleet(FleetError),
}

/// Runs `case` with the method `make` makes, reading `clock` around every agent step.
pub fn run_case<const CELLS: usize, const AGENTS: usize, S: Layout, M: Method<AGENTS, S>>(
    case: &Case,
    make: impl FnOnce() -> M,
    clock: &mut dyn FnMut() -> u64,
    probe: &mut impl StackProbe,
) -> Result<Outcome, CaseError> {
    let mut world: Grid<CELLS> = Grid::empty();
    let mut starts: Vec<Cell, AGENTS> = Vec::new();
    make_world(case, &mut world, &mut starts)?;
    explore(&world, &starts, make, clock, probe)
}

/// The maze and the starts of a case, as `mazeswarm run` makes them: one
/// `Xoshiro256PlusPlus` seeded with the case's seed generates the maze, then places the agents.
/// Kept out of line so its scratch and the planner never share the stack.
#[inline(never)]
pub fn make_world<const CELLS: usize, const AGENTS: usize>(
    case: &Case,
    world: &mut Grid<CELLS>,
    starts: &mut Vec<Cell, AGENTS>,
) -> Result<(), CaseError> {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(case.seed);
    maze::generate_into(world, case.size, case.size, case.p, &mut rng).map_err(CaseError::Setup)?;
    maze::place_agents(world, case.agents, &mut rng, starts).map_err(CaseError::Setup)
}

/// Explores `world` from `starts` through a simulated fleet, one agent step at a time;
/// `probe` measures the stack of every planner call made from this frame.
#[inline(never)]
pub fn explore<const CELLS: usize, const AGENTS: usize, S: Layout, M: Method<AGENTS, S>>(
    world: &Grid<CELLS>,
    starts: &[Cell],
    make: impl FnOnce() -> M,
    clock: &mut dyn FnMut() -> u64,
    probe: &mut impl StackProbe,
) -> Result<Outcome, CaseError> {
    let mut positions: Vec<Position, AGENTS> = Vec::new();
    for &c in starts {
        // At most AGENTS starts (checked by the setup): the push cannot fail (heapless's
        // `collect` would panic instead).
        let _ = positions.push(Position::new(c));
    }
    let mut fleet: Fleet<SimSensor<'_, CELLS>, SimDrive<'_, CELLS>, SimLed, NoDelay, AGENTS> =
        Fleet::new(SimLed::default(), NoDelay::default(), 0);
    for pos in &positions {
        let robot = Chassis {
            sensor: SimSensor::new(world, pos),
            drive: SimDrive::new(world, pos),
        };
        if fleet.push(robot).is_err() {
            return Err(CaseError::Setup(SetupError::TooManyAgents {
                agents: starts.len(),
                capacity: AGENTS,
            }));
        }
    }
    // Built in place: `idle` is const and `reset` fills it, so the planner is never copied.
    // The method is made here, into the explorer: a method with a large state (HEDAC's
    // field) built by the caller and passed down would sit on the stack twice.
    let mut ex: Explorer<CELLS, AGENTS, M, S> = Explorer::idle(make());
    let name = ex.method_name();
    probe.mark();
    ex.reset(world, starts, Config::default())
        .map_err(CaseError::Setup)?;
    let dims = world.dims();
    let mut hash = TraceHash::new();
    let (mut steps, mut ticks) = (0u64, 0u64);
    ex.begin(&mut fleet).map_err(CaseError::Fleet)?;
    let stop = loop {
        let t0 = clock();
        let step = ex.step_agent(&mut fleet).map_err(CaseError::Fleet)?;
        ticks += clock().wrapping_sub(t0);
        match step {
            Step::Finished(r) => break r,
            Step::Moved { .. } | Step::Stayed { .. } => steps += 1,
        }
        if !ex.in_round() {
            hash.push(&dims, ex.positions());
        }
    };
    // The simulated robots must be where the planner thinks they are.
    for (i, pos) in positions.iter().enumerate() {
        if ex.positions().get(i) != Some(&pos.get()) {
            return Err(CaseError::Fleet(FleetError::NoSuchRobot(i)));
        }
    }
    Ok(Outcome {
        method: name,
        rounds: ex.rounds(),
        cost: ex.cost(),
        stop,
        checksum: hash.value(),
        steps,
        ticks,
        blinks: fleet.moves(),
        planner_stack: probe.depth(),
    })
}
