//! Capacity tiers and method dispatch, each written once.
//!
//! The core's capacities are compile-time constants; the host picks the smallest [`Tier`]
//! that fits a maze and a team, so a 15x15 run does not pay for a 255x255 one. A job that
//! needs the capacities implements [`InTier`] and [`Tier::dispatch`] instantiates it;
//! [`simulate`] is that job for a whole run, and the only place a method is built from its
//! [`MethodKind`].

use fixed::types::I16F16;
use mazeswarm_core::grid::Grid;
use mazeswarm_core::methods::{CuBso, CuJgr, CuMnm, CuNew, FloodFill, Hedac, Nf};
use mazeswarm_core::wire::dirty_words;
use mazeswarm_core::{Cell, Config, MethodKind, SetupError};
use rand_core::SeedableRng;
use rand_xoshiro::Xoshiro256PlusPlus;

use super::drive::drive;
use super::{FieldType, Maze, MethodSpec, Record, RunResult, SimError};
use crate::scenario::{MAX_AGENTS, MAX_SIDE};

/// The capacities a maze and team run in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Tier {
    /// Up to 1024 cells (32x32) and 16 agents, on the caller's stack.
    Small,
    /// Up to 4096 cells (64x64) and 64 agents.
    Medium,
    /// Up to 255x255 and 64 agents.
    Large,
}

/// Work that needs the core's capacities as constants: run with those of a [`Tier`].
pub trait InTier {
    /// What the work returns.
    type Output;
    /// Does the work with capacity `C` cells and `A` agents.
    ///
    /// `W` is `mazeswarm_core::wire::dirty_words(C)`: the words of a set of `C` cells, which
    /// a generic `C` cannot compute on stable Rust.
    fn run<const C: usize, const A: usize, const W: usize>(self) -> Self::Output;
}

impl Tier {
    /// The smallest tier for a `rows x cols` maze and `agents` agents.
    pub fn of(rows: usize, cols: usize, agents: usize) -> Result<Tier, SetupError> {
        if agents > MAX_AGENTS {
            return Err(SetupError::TooManyAgents {
                agents,
                capacity: MAX_AGENTS,
            });
        }
        let cells = rows * cols;
        if cells <= 1024 && agents <= 16 {
            Ok(Tier::Small)
        } else if cells <= 4096 {
            Ok(Tier::Medium)
        } else if rows <= MAX_SIDE && cols <= MAX_SIDE {
            Ok(Tier::Large)
        } else {
            Err(SetupError::MazeTooLarge {
                rows,
                cols,
                capacity: MAX_SIDE * MAX_SIDE,
            })
        }
    }

    /// Runs `job` with this tier's capacities, on the calling thread.
    pub fn dispatch<J: InTier>(self, job: J) -> J::Output {
        match self {
            Tier::Small => run_in::<J, 1024, 16, { dirty_words(1024) }>(job),
            Tier::Medium => run_in::<J, 4096, { MAX_AGENTS }, { dirty_words(4096) }>(job),
            Tier::Large => run_in::<J, 65025, { MAX_AGENTS }, { dirty_words(65025) }>(job),
        }
    }

    /// The stack a planner of this tier needs beyond a normal thread's (cu_bso's table and
    /// HEDAC's field take up to several MiB), if any.
    pub const fn planner_stack(self) -> Option<usize> {
        match self {
            Tier::Small => None,
            Tier::Medium => Some(64 << 20),
            Tier::Large => Some(512 << 20),
        }
    }
}

/// One tier's instance of a job, never inlined: inlined, the three tiers' instances would
/// share one stack frame as large as the largest tier's, and a small run on a normal thread
/// would pay (and overflow) for the 255x255 one.
#[inline(never)]
fn run_in<J: InTier, const C: usize, const A: usize, const W: usize>(job: J) -> J::Output {
    job.run::<C, A, W>()
}

/// Runs one exploration of `maze` from `starts`.
pub fn simulate(
    maze: &Maze,
    starts: &[(usize, usize)],
    spec: &MethodSpec,
    record: Record<'_>,
) -> Result<RunResult, SimError> {
    let tier = Tier::of(maze.rows, maze.cols, starts.len())?;
    let job = Simulate {
        maze,
        starts,
        spec,
        record,
    };
    match tier.planner_stack() {
        None => tier.dispatch(job),
        // Build the planners of the larger tiers on a thread with room for them.
        Some(bytes) => on_big_stack(bytes, || tier.dispatch(job)),
    }
}

pub(crate) fn on_big_stack<T: Send>(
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

/// [`simulate`] in one tier.
struct Simulate<'m, 'r> {
    maze: &'m Maze,
    starts: &'m [(usize, usize)],
    spec: &'m MethodSpec,
    record: Record<'r>,
}

impl InTier for Simulate<'_, '_> {
    type Output = Result<RunResult, SimError>;

    fn run<const C: usize, const A: usize, const W: usize>(self) -> Self::Output {
        let Simulate {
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
}
