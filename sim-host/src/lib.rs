//! # mazeswarm-sim
//!
//! The host side of mazeswarm: scenario files, runs of the core planner on generated or
//! given mazes, and (in the `mazeswarm` binary) the command line.

pub mod bench;
pub mod scenario;
pub mod sim;

pub use scenario::{Scenario, ScenarioError};
pub use sim::{
    FieldType, Maze, MethodSpec, Record, RunResult, SimError, replay, replay_line, simulate,
};
pub mod plot;
pub mod report;
pub mod stats;
pub mod sweep;
