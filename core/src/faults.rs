//! Faults: a lossy radio link between the robots and the team's planner.
//!
//! The message model: each robot's observations of one turn reach the team with probability
//! `1 - q`; otherwise they arrive one round late, at the start of that robot's next turn.
//! Positions are always known (docs/model.md §1). The team plans on what has reached it, so a
//! robot never moves into a cell the team does not know to be free (docs/model.md §10.5).
//! Failed robots are the other fault: see [`Explorer::fail_agent`](crate::Explorer::fail_agent).

use rand_core::Rng;

use crate::grid::{Cell, Dir};
use crate::sense::{AgentId, World};
use crate::util::unit_f64;

/// A world whose messages are lost with probability `q` per robot and turn (delivered one
/// round late), drawing from the caller's random source.
#[derive(Clone, Debug)]
pub struct LossyLink<W, R> {
    world: W,
    q: f64,
    rng: R,
    lost: u64,
}

impl<W: World, R: Rng> LossyLink<W, R> {
    /// Wraps `world`; `q` is clamped to `[0, 1]` (NaN counts as 0).
    pub fn new(world: W, q: f64, rng: R) -> Self {
        let q = if q.is_nan() { 0.0 } else { q.clamp(0.0, 1.0) };
        LossyLink {
            world,
            q,
            rng,
            lost: 0,
        }
    }

    /// Messages delayed so far.
    pub fn lost(&self) -> u64 {
        self.lost
    }

    /// The wrapped world.
    pub fn world(&self) -> &W {
        &self.world
    }
}

impl<W: World, R: Rng> World for LossyLink<W, R> {
    type Error = W::Error;

    fn look(&mut self, agent: AgentId, from: Cell, dir: Dir, range: u8) -> Result<u8, W::Error> {
        self.world.look(agent, from, dir, range)
    }

    fn drive(&mut self, agent: AgentId, from: Cell, dir: Dir) -> Result<(), W::Error> {
        self.world.drive(agent, from, dir)
    }

    fn delivered(&mut self, agent: AgentId) -> bool {
        if self.q > 0.0 && unit_f64(&mut self.rng) < self.q {
            self.lost += 1;
            false
        } else {
            self.world.delivered(agent)
        }
    }
}
