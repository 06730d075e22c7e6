//! `mazeswarm._mazeswarm`: the Python extension of mazeswarm, a thin layer over
//! `mazeswarm-core` (the planner) and `mazeswarm-sim` (mazes, runs, sweeps).
//!
//! - [`args`]: the checks of the CLI's flags, with the CLI's messages, as `ValueError`s;
//! - [`explorer`]: the stepping `Explorer`, one round a call;
//! - [`env`]: the world of the PettingZoo environment (moves from outside, sensing, and
//!   with a comm range every robot's own map), single and batched, and the planners as
//!   policies;
//! - [`radio`]: the environment's robots' turns as the radio planner's frames (core's
//!   `Link`, the host's air);
//! - [`runs`]: `run`, `replay` and `sweep` over the host's run entry.
//!
//! The Python package `mazeswarm` (beside this crate) wraps it; its `.pyi` stubs are the
//! typed interface.

#![forbid(unsafe_code)]

pub mod args;
pub mod env;
pub mod explorer;
pub mod radio;
pub mod runs;
pub mod tiered;

use numpy::{IntoPyArray, PyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use mazeswarm_sim::sim::Maze;

/// A `ValueError` with `e`'s one-line message.
pub(crate) fn value_error(e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// The maze as a `rows x cols` bool array, `True` where free.
pub(crate) fn maze_array<'py>(
    py: Python<'py>,
    maze: &Maze,
) -> PyResult<Bound<'py, PyArray2<bool>>> {
    numpy::ndarray::Array2::from_shape_vec((maze.rows, maze.cols), maze.free.clone())
        .map(|a| a.into_pyarray(py))
        .map_err(value_error)
}

/// The maze `mazeswarm maze --size SIZE --obstacle-prob P --seed SEED` prints, as a bool
/// array (`True` = free), `2 * (size // 2) + 1` cells on a side.
#[pyfunction]
#[pyo3(signature = (size = 15, obstacle_prob = 0.85, seed = 1))]
fn generate_maze(
    py: Python<'_>,
    size: i64,
    obstacle_prob: f64,
    seed: i128,
) -> PyResult<Bound<'_, PyArray2<bool>>> {
    let size = args::size(size)?;
    let p = args::prob("obstacle_prob", obstacle_prob)?;
    let seed = args::seed(seed)?;
    let (maze, _) = Maze::generate(size, p, 1, seed).map_err(value_error)?;
    maze_array(py, &maze)
}

/// The scenario `mazeswarm maze --agents AGENTS ...` prints, as a JSON string (the Python
/// layer returns it as a dict).
#[pyfunction]
#[pyo3(signature = (size = 15, obstacle_prob = 0.85, agents = 4, seed = 1, method = "cu_new"))]
fn generate_scenario(
    size: i64,
    obstacle_prob: f64,
    agents: i64,
    seed: i128,
    method: &str,
) -> PyResult<String> {
    let size = args::size(size)?;
    let p = args::prob("obstacle_prob", obstacle_prob)?;
    let seed = args::seed(seed)?;
    let agents = args::agents(agents)?;
    let kind = args::method(method)?;
    let (maze, starts) = Maze::generate(size, p, agents, seed).map_err(value_error)?;
    // As `mazeswarm maze --agents` names and writes it (sim-host/src/bin/mazeswarm/maze.rs).
    let name = format!(
        "{}-{}x{}-p{}-a{}-seed{}",
        kind.name(),
        maze.rows,
        maze.cols,
        p,
        agents,
        seed
    );
    let scenario = serde_json::json!({
        "name": name,
        "method": kind.name(),
        "params": { "view_range": 2 },
        "maze": maze.to_rows(),
        "starts": starts.iter().map(|&(r, c)| [r, c]).collect::<Vec<_>>(),
    });
    serde_json::to_string(&scenario).map_err(value_error)
}

/// The names of the built-in methods.
#[pyfunction]
fn methods() -> Vec<&'static str> {
    mazeswarm_core::MethodKind::EVERY
        .into_iter()
        .map(mazeswarm_core::MethodKind::name)
        .collect()
}

/// The extension module.
#[pymodule]
fn _mazeswarm(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(generate_maze, m)?)?;
    m.add_function(wrap_pyfunction!(generate_scenario, m)?)?;
    m.add_function(wrap_pyfunction!(methods, m)?)?;
    m.add_class::<explorer::Explorer>()?;
    m.add_class::<env::Env>()?;
    m.add_class::<env::BatchEnv>()?;
    m.add_class::<env::Planner>()?;
    runs::register(m)?;
    Ok(())
}
