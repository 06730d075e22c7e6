//! The round loop of a team run (one planner for the whole team, [`Planner::Team`]): faults
//! injected, the lossy link, odometry, the trace and goals recorded, planning timed, the
//! per-round hook called, and the metrics of the end as a [`RunResult`].
//!
//! [`Planner::Team`]: super::Planner::Team

use std::time::Instant;

use mazeswarm_core::energy::{EnergyModel, Odometry};
use mazeswarm_core::grid::Grid;
use mazeswarm_core::methods::{AnyMethod, Build};
use mazeswarm_core::{Cell, Config, Explorer, Method, Metrics, SetupError};
use rand_core::SeedableRng;
use rand_xoshiro::Xoshiro256PlusPlus;

use super::view::show;
use super::{Faults, Maze, Record, RunResult, RunSpec, SimError};
use crate::tier::{InTier, Tier};

/// A team run of `spec` in `tier` (on the caller's thread).
pub(super) fn simulate_in(
    tier: Tier,
    maze: &Maze,
    starts: &[(usize, usize)],
    spec: &RunSpec,
    record: Record<'_>,
) -> Result<RunResult, SimError> {
    tier.dispatch(InTeam {
        maze,
        starts,
        spec,
        record,
    })
}

/// [`simulate_in`] in one tier.
struct InTeam<'m, 'r> {
    maze: &'m Maze,
    starts: &'m [(usize, usize)],
    spec: &'m RunSpec,
    record: Record<'r>,
}

impl InTier for InTeam<'_, '_> {
    type Output = Result<RunResult, SimError>;

    fn run<const C: usize, const A: usize, const WORDS: usize>(self) -> Self::Output {
        let InTeam {
            maze,
            starts,
            spec,
            record,
        } = self;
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
        let config = Config::new()
            .with_view_range(spec.view_range)
            .with_round_limit(spec.round_limit);
        let job = Drive::<C> {
            grid,
            starts: &cells,
            config,
            faults: &spec.faults,
            seed: spec.params.seed,
            record,
        };
        spec.kind
            .build::<C, A, Xoshiro256PlusPlus, _>(&spec.params, job)
            .map_err(SetupError::Param)?
    }
}

/// The parts of one team run, handed to the method's constructor ([`Build`]).
struct Drive<'a, 'r, const C: usize> {
    grid: Grid<C>,
    starts: &'a [Cell],
    config: Config,
    faults: &'a Faults,
    seed: u64,
    record: Record<'r>,
}

impl<const C: usize, const A: usize> Build<C, A, Xoshiro256PlusPlus> for Drive<'_, '_, C> {
    type Output = Result<RunResult, SimError>;

    fn with<M>(self, make: impl Fn() -> M) -> Self::Output
    where
        M: Method<A> + Method<A, u8> + Into<AnyMethod<C, A, Xoshiro256PlusPlus>>,
    {
        drive::<C, A, M>(self, make())
    }
}

fn drive<const C: usize, const A: usize, M: Method<A>>(
    parts: Drive<'_, '_, C>,
    method: M,
) -> Result<RunResult, SimError> {
    let Drive {
        mut grid,
        starts,
        config,
        faults,
        seed,
        mut record,
    } = parts;
    let mut ex: Box<Explorer<C, A, M>> = Box::new(Explorer::new(&grid, starts, method, config)?);
    if let Some(&(agent, _)) = faults.fail.iter().find(|&&(a, _)| a >= starts.len()) {
        return Err(SimError::Setup(SetupError::StartOutside { agent }));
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
    let uses_goals = ex.goals().is_some();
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
        for &(agent, round) in &faults.fail {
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
        method: ex.method_name(),
        rounds: m.rounds,
        cost: m.cost,
        stopped: stop,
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
        comm: None,
        p2: None,
    })
}
