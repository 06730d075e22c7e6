//! A turn decided outside the method: an agent moved by a policy (the Python package's
//! environments), told to a team planner so that its goals, occupancy, rounds and cost follow
//! the team as the policy moves it, and the method can say what it would do next.

use crate::grid::Cell;
use crate::methods::Method;
use crate::patch::Patch;
use crate::search::Layout;

use super::{Explorer, Step};

impl<const CELLS: usize, const AGENTS: usize, M: Method<AGENTS, S>, S: Layout>
    Explorer<CELLS, AGENTS, M, S>
{
    /// The next agent's turn was decided elsewhere (by a policy): the agent is now at `to`
    /// (its own cell: it stayed) and saw `seen` there. Everything else is
    /// [`step_agent`](Self::step_agent)'s bookkeeping — the checks at the start of a round,
    /// rounds, cost, occupancy, and after the last agent the assignment and the idle rule —
    /// so a clone stepped with [`step_round`](Self::step_round) gives the moves the method
    /// would make from here. A method that draws from a random source at every turn
    /// (cu_mnm) is asked for its move and its answer ignored, so that the source advances
    /// as on a run the method plans itself.
    pub fn step_decided(&mut self, to: Cell, seen: &Patch) -> Step {
        let replan = self.method.properties().replans_every_turn;
        self.step_reported(Some((to, seen)), replan)
    }
}
