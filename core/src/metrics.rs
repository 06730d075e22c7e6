//! The metrics of docs/metrics.md §1, read off an explorer and the true maze.

use crate::explorer::{Explorer, StopReason};
use crate::grid::Grid;
use crate::methods::Method;

/// The result of a run (or of a run so far).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Metrics {
    /// Rounds.
    pub rounds: u32,
    /// Total moves of all agents.
    pub cost: u64,
    /// Known interior cells.
    pub known_interior: usize,
    /// Interior cells.
    pub interior: usize,
    /// Known interior cells that match the truth.
    pub matching_interior: usize,
    /// The published code's map quality (unknown read as wall, over all cells).
    pub published_map_quality: f64,
    /// Why the run ended, if it has.
    pub stop: Option<StopReason>,
}

impl Metrics {
    /// Reads the metrics of `ex` on the true maze `truth`.
    pub fn of<const CELLS: usize, const AGENTS: usize, M: Method<AGENTS>>(
        ex: &Explorer<CELLS, AGENTS, M>,
        truth: &Grid<CELLS>,
    ) -> Self {
        let map = ex.map();
        Metrics {
            rounds: ex.rounds(),
            cost: ex.cost(),
            known_interior: map.known_interior(),
            interior: map.dims().interior_len(),
            matching_interior: map.matching_interior(truth),
            published_map_quality: map.published_map_quality(truth),
            stop: ex.stop_reason(),
        }
    }

    /// Coverage: known interior / interior.
    pub fn coverage(&self) -> f64 {
        ratio(self.known_interior, self.interior)
    }

    /// Efficiency: known interior cells / cost (cost 0 counts as 1).
    pub fn efficiency(&self) -> f64 {
        self.known_interior as f64 / self.cost.max(1) as f64
    }

    /// Efficiency as the published code computes it: all interior cells / cost.
    pub fn published_efficiency(&self) -> f64 {
        self.interior as f64 / self.cost.max(1) as f64
    }

    /// Map quality: known interior cells matching the truth / interior cells.
    pub fn map_quality(&self) -> f64 {
        ratio(self.matching_interior, self.interior)
    }
}

fn ratio(a: usize, b: usize) -> f64 {
    if b == 0 { 1.0 } else { a as f64 / b as f64 }
}

/// Exploration time as the paper computes it: (sum of per-round planning time / agents) x
/// rounds.
pub fn exploration_time(total_planning_s: f64, agents: usize, rounds: u32) -> f64 {
    total_planning_s / agents.max(1) as f64 * f64::from(rounds)
}

/// A checksum of a whole trace (every agent's position after every round): 64-bit FNV-1a
/// over `(row, col)` as little-endian `u16`s. The firmware and the host compute the same one,
/// so a run on a microcontroller can be compared with the simulator in 8 bytes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TraceHash(u64);

impl Default for TraceHash {
    fn default() -> Self {
        TraceHash::new()
    }
}

impl TraceHash {
    const OFFSET: u64 = 0xcbf2_9ce4_8422_2325;
    const PRIME: u64 = 0x0000_0100_0000_01b3;

    /// The checksum of an empty trace.
    pub const fn new() -> Self {
        TraceHash(Self::OFFSET)
    }

    /// Adds one round's positions.
    pub fn push(&mut self, dims: &crate::grid::Dims, positions: &[crate::grid::Cell]) {
        for &p in positions {
            let (r, c) = dims.coords(p);
            for b in (r as u16)
                .to_le_bytes()
                .into_iter()
                .chain((c as u16).to_le_bytes())
            {
                self.0 = (self.0 ^ u64::from(b)).wrapping_mul(Self::PRIME);
            }
        }
    }

    /// The checksum so far.
    pub const fn value(&self) -> u64 {
        self.0
    }
}
