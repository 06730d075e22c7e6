//! The stepping `Explorer`: core's [`mazeswarm_core::Explorer`] with a built-in method on a
//! given maze, one round per `step()`, the known map and positions as numpy arrays between.
//! The round loop is core's; a run stepped to its end is `run`'s (same rounds, cost, map).

use mazeswarm_core::MethodKind;
use mazeswarm_core::grid::Grid;
use mazeswarm_core::methods::Params;
use mazeswarm_core::{AnyMethod, Config, Knowledge, Method, Metrics, StopReason};
use mazeswarm_sim::sim::Maze;
use mazeswarm_sim::tier::{InTier, Tier};
use numpy::{IntoPyArray, PyArray2, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rand_xoshiro::Xoshiro256PlusPlus;

use crate::tiered::{cells_of, grid_of, on_stack};
use crate::{args, value_error};

/// The planner of the host's runs: `AnyMethod` with cu_mnm's source seeded as `simulate`
/// seeds it.
pub(crate) type Planner<const C: usize, const A: usize> =
    mazeswarm_core::Explorer<C, A, AnyMethod<C, A, Xoshiro256PlusPlus>>;

/// Knowledge as the arrays' numbers: 0 unknown, 1 free, 2 wall.
pub(crate) const fn code(k: Knowledge) -> i8 {
    match k {
        Knowledge::Unknown => 0,
        Knowledge::Free => 1,
        Knowledge::Wall => 2,
    }
}

/// An explorer of any tier.
pub(crate) trait Stepper: Send + Sync {
    fn step(&mut self) -> Option<StopReason>;
    fn known(&self) -> Vec<i8>;
    fn positions(&self) -> Vec<(usize, usize)>;
    fn goals(&self) -> Option<Vec<(usize, usize)>>;
    fn stop(&self) -> Option<StopReason>;
    fn metrics(&self) -> (Metrics, usize, u32);
    fn rounds(&self) -> u32;
}

struct Ex<const C: usize, const A: usize> {
    ex: Planner<C, A>,
    truth: Grid<C>,
}

impl<const C: usize, const A: usize> Stepper for Ex<C, A> {
    fn step(&mut self) -> Option<StopReason> {
        let Ok(r) = self.ex.step_round(&mut self.truth);
        r
    }

    fn known(&self) -> Vec<i8> {
        let m = self.ex.map();
        m.dims().cells().map(|c| code(m.knowledge(c))).collect()
    }

    fn positions(&self) -> Vec<(usize, usize)> {
        let d = self.truth.dims();
        self.ex.positions().iter().map(|&c| d.coords(c)).collect()
    }

    fn goals(&self) -> Option<Vec<(usize, usize)>> {
        let d = self.truth.dims();
        self.ex
            .goals()
            .filter(|_| {
                <AnyMethod<C, A, Xoshiro256PlusPlus> as Method<A>>::properties(self.ex.method())
                    .uses_goals
            })
            .map(|g| g.iter().map(|&c| d.coords(c)).collect())
    }

    fn stop(&self) -> Option<StopReason> {
        self.ex.stop_reason()
    }

    fn metrics(&self) -> (Metrics, usize, u32) {
        (
            Metrics::of(&self.ex, &self.truth),
            self.ex.map().unknown_count(),
            self.ex.cycles_broken(),
        )
    }

    fn rounds(&self) -> u32 {
        self.ex.rounds()
    }
}

struct Build<'a> {
    maze: &'a Maze,
    starts: &'a [(usize, usize)],
    kind: MethodKind,
    params: Params,
    config: Config,
}

impl InTier for Build<'_> {
    type Output = Result<Box<dyn Stepper>, String>;

    fn run<const C: usize, const A: usize, const W: usize>(self) -> Self::Output {
        let truth: Grid<C> = grid_of(self.maze).map_err(|e| e.to_string())?;
        let starts = cells_of(truth.dims(), self.starts).map_err(|e| e.to_string())?;
        let method = AnyMethod::<C, A, Xoshiro256PlusPlus>::seeded(self.kind, &self.params)
            .map_err(|e| e.to_string())?;
        let mut ex = Box::new(Ex {
            ex: Planner::<C, A>::new(&truth, &starts, method, self.config)
                .map_err(|e| e.to_string())?,
            truth,
        });
        // The initial sensing and assignment (round 0), as `simulate` begins.
        let Ok(()) = ex.ex.begin(&mut ex.truth);
        Ok(ex)
    }
}

/// A maze from Python: a 2-D bool array, `True` = free.
pub(crate) fn maze_of(maze: &PyReadonlyArray2<'_, bool>) -> PyResult<Maze> {
    let a = maze.as_array();
    let (rows, cols) = a.dim();
    Ok(Maze {
        rows,
        cols,
        free: a.iter().copied().collect(),
    })
}

/// A team exploring `maze` (a 2-D bool array, True = free, with a wall ring) from `starts`
/// (a list of (row, col)) with a built-in method, one round per `step()`.
#[pyclass(module = "mazeswarm._mazeswarm")]
pub struct Explorer {
    inner: Box<dyn Stepper>,
    tier: Tier,
    rows: usize,
    cols: usize,
    method: &'static str,
}

#[pymethods]
impl Explorer {
    #[new]
    #[pyo3(signature = (maze, starts, method = "cu_new", *, view_range = 2, lambda_ = None,
        hedac_alpha = None, hedac_iterations = None, hedac_field = "f64", method_seed = 0,
        round_limit = None))]
    #[allow(
        clippy::too_many_arguments,
        reason = "the keywords of the Python constructor"
    )]
    fn new(
        maze: PyReadonlyArray2<'_, bool>,
        starts: Vec<(usize, usize)>,
        method: &str,
        view_range: i64,
        lambda_: Option<f64>,
        hedac_alpha: Option<f64>,
        hedac_iterations: Option<u32>,
        hedac_field: &str,
        method_seed: u64,
        round_limit: Option<u32>,
    ) -> PyResult<Self> {
        let kind = args::method(method)?;
        let maze = maze_of(&maze)?;
        let params = args::params(
            lambda_,
            hedac_alpha,
            hedac_iterations,
            hedac_field,
            method_seed,
        )?;
        let config = Config::new()
            .with_view_range(args::view_range(view_range)?)
            .with_round_limit(round_limit);
        let tier = Tier::of(maze.rows, maze.cols, starts.len()).map_err(value_error)?;
        let job = Build {
            maze: &maze,
            starts: &starts,
            kind,
            params,
            config,
        };
        let inner = on_stack(tier, || tier.dispatch(job))
            .and_then(|r| r)
            .map_err(value_error)?;
        Ok(Explorer {
            inner,
            tier,
            rows: maze.rows,
            cols: maze.cols,
            method: kind.name(),
        })
    }

    /// Plays one round (every agent in order, then the assignment). Returns the stop reason
    /// once the run is over (`"explored"`, `"stuck"`, ...), else None.
    fn step(&mut self, py: Python<'_>) -> PyResult<Option<&'static str>> {
        let (tier, inner) = (self.tier, &mut self.inner);
        let r = py
            .detach(|| on_stack(tier, || inner.step()))
            .map_err(value_error)?;
        Ok(r.map(StopReason::name))
    }

    /// Steps to the end; returns the stop reason.
    fn run(&mut self, py: Python<'_>) -> PyResult<&'static str> {
        let (tier, inner) = (self.tier, &mut self.inner);
        let r = py
            .detach(|| {
                on_stack(tier, || {
                    loop {
                        if let Some(r) = inner.step() {
                            break r;
                        }
                    }
                })
            })
            .map_err(value_error)?;
        Ok(r.name())
    }

    /// The team's known map, `rows x cols` int8: 0 unknown, 1 free, 2 wall.
    #[getter]
    fn known_map<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<i8>>> {
        numpy::ndarray::Array2::from_shape_vec((self.rows, self.cols), self.inner.known())
            .map(|a| a.into_pyarray(py))
            .map_err(value_error)
    }

    /// Every agent's (row, col), an `agents x 2` int64 array.
    #[getter]
    fn positions<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<i64>>> {
        let p = self.inner.positions();
        let flat: Vec<i64> = p.iter().flat_map(|&(r, c)| [r as i64, c as i64]).collect();
        numpy::ndarray::Array2::from_shape_vec((p.len(), 2), flat)
            .map(|a| a.into_pyarray(py))
            .map_err(value_error)
    }

    /// Every agent's goal (row, col), or None for a method without goals (HEDAC).
    #[getter]
    fn goals(&self) -> Option<Vec<(usize, usize)>> {
        self.inner.goals()
    }

    /// True once the run is over.
    #[getter]
    fn done(&self) -> bool {
        self.inner.stop().is_some()
    }

    /// Rounds started so far.
    #[getter]
    fn rounds(&self) -> u32 {
        self.inner.rounds()
    }

    /// The method's name.
    #[getter]
    fn method(&self) -> &'static str {
        self.method
    }

    /// The metrics so far: rounds, cost, coverage, efficiency, published_efficiency,
    /// map_quality, published_map_quality, unknown_left, cycles_broken, stopped (None while
    /// running).
    #[getter]
    fn metrics<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let (m, unknown, cycles) = self.inner.metrics();
        let d = PyDict::new(py);
        d.set_item("rounds", m.rounds)?;
        d.set_item("cost", m.cost)?;
        d.set_item("coverage", m.coverage())?;
        d.set_item("efficiency", m.efficiency())?;
        d.set_item("published_efficiency", m.published_efficiency())?;
        d.set_item("map_quality", m.map_quality())?;
        d.set_item("published_map_quality", m.published_map_quality)?;
        d.set_item("unknown_left", unknown)?;
        d.set_item("cycles_broken", cycles)?;
        d.set_item("stopped", self.inner.stop().map(StopReason::name))?;
        Ok(d)
    }

    fn __repr__(&self) -> String {
        format!(
            "Explorer(method={:?}, maze {}x{}, round {}, done={})",
            self.method,
            self.rows,
            self.cols,
            self.inner.rounds(),
            self.inner.stop().is_some()
        )
    }
}
