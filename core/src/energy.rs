//! Energy: what a team's exploration costs a real robot's battery.
//!
//! [`Odometry`] counts, per run, the moves, the turns a differential-drive robot makes to
//! follow its path (90 and 180 degrees, from its heading along the path), the rounds an
//! active robot stands still, and the radio bytes sent and received. [`EnergyModel`] prices
//! each unit in joules; its default is a ROBOTIS TurtleBot3 Burger on 0.3 m cells with a
//! 1 Mbit/s low-power radio (the figures and their sources are in `docs/metrics.md`).
//!
//! ```
//! use mazeswarm_core::energy::{EnergyModel, Odometry};
//! use mazeswarm_core::Dims;
//! let d = Dims::new(5, 5).unwrap();
//! let c = |r, c| d.cell(r, c).unwrap();
//! let mut odo = Odometry::<1>::new(1);
//! odo.round(&d, &[c(1, 1)], &[c(1, 2)], |_| true); // east: no turn for the first move
//! odo.round(&d, &[c(1, 2)], &[c(2, 2)], |_| true); // south: a 90 degree turn
//! odo.round(&d, &[c(2, 2)], &[c(2, 2)], |_| true); // stays: an idle round
//! let a = odo.activity();
//! assert_eq!((a.moves, a.turns_90, a.idle_rounds), (2, 1, 1));
//! let j = EnergyModel::default().joules(&a);
//! assert!(j > 0.0);
//! ```

use heapless::Vec;

use crate::grid::{Cell, Dims, Dir};
use crate::sense::AgentId;

/// Joules per unit of each activity.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[non_exhaustive]
pub struct EnergyModel {
    /// Driving one cell.
    pub move_j: f64,
    /// Turning on the spot by 90 degrees.
    pub turn90_j: f64,
    /// Turning on the spot by 180 degrees.
    pub turn180_j: f64,
    /// One round of an active robot standing still (its electronics stay on).
    pub idle_j: f64,
    /// Sending one byte over the radio.
    pub tx_byte_j: f64,
    /// Receiving one byte over the radio.
    pub rx_byte_j: f64,
}

impl EnergyModel {
    /// A TurtleBot3 Burger on 0.3 m cells with an nRF52840-class radio:
    ///
    /// - whole-robot power while driving: 19.98 Wh battery / 2.5 h operating time = 7.99 W;
    /// - a move: 0.3 m at 0.22 m/s = 1.36 s, so 10.9 J;
    /// - a 90 degree turn at 2.84 rad/s = 0.553 s, 4.42 J (180 degrees: 8.84 J);
    /// - an idle round (1.36 s) with the Raspberry Pi 3 B+ (2.5 W) and the LDS-01 lidar (2 W)
    ///   on: 6.14 J;
    /// - radio at 1 Mbit/s, 3 V: sending 4.8 mA, 0.115 µJ a byte; receiving 4.6 mA, 0.110 µJ.
    pub const TURTLEBOT3_BURGER: EnergyModel = EnergyModel {
        move_j: 10.9,
        turn90_j: 4.42,
        turn180_j: 8.84,
        idle_j: 6.14,
        tx_byte_j: 0.115e-6,
        rx_byte_j: 0.110e-6,
    };

    /// Builds a model from its six prices (joules).
    pub const fn new(
        move_j: f64,
        turn90_j: f64,
        turn180_j: f64,
        idle_j: f64,
        tx_byte_j: f64,
        rx_byte_j: f64,
    ) -> Self {
        EnergyModel {
            move_j,
            turn90_j,
            turn180_j,
            idle_j,
            tx_byte_j,
            rx_byte_j,
        }
    }

    /// The energy of `a`, in joules.
    pub fn joules(&self, a: &Activity) -> f64 {
        self.move_j * a.moves as f64
            + self.turn90_j * a.turns_90 as f64
            + self.turn180_j * a.turns_180 as f64
            + self.idle_j * a.idle_rounds as f64
            + self.tx_byte_j * a.radio_tx_bytes as f64
            + self.rx_byte_j * a.radio_rx_bytes as f64
    }
}

impl Default for EnergyModel {
    fn default() -> Self {
        Self::TURTLEBOT3_BURGER
    }
}

/// What a team did over a run: the units an [`EnergyModel`] prices.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct Activity {
    /// Cells driven (the cost).
    pub moves: u64,
    /// 90 degree turns, from each robot's heading along its path.
    pub turns_90: u64,
    /// 180 degree turns.
    pub turns_180: u64,
    /// Rounds an active robot stood still, summed over robots.
    pub idle_rounds: u64,
    /// Radio bytes sent (0 under the team model, where knowledge is shared for free).
    pub radio_tx_bytes: u64,
    /// Radio bytes received.
    pub radio_rx_bytes: u64,
}

/// Counts a team's [`Activity`] over a run. A robot's first move needs no turn (it can start
/// facing its first move); afterwards a move at right angles to the last one is a 90 degree
/// turn, a move back the way it came a 180 degree turn. Standing still keeps the heading.
#[derive(Clone, Debug)]
pub struct Odometry<const AGENTS: usize> {
    heading: Vec<Option<Dir>, AGENTS>,
    a: Activity,
}

impl<const AGENTS: usize> Odometry<AGENTS> {
    /// Counters for `agents` robots (at most `AGENTS`; more are not tracked).
    pub fn new(agents: usize) -> Self {
        let mut heading = Vec::new();
        for _ in 0..agents.min(AGENTS) {
            let _ = heading.push(None);
        }
        Odometry {
            heading,
            a: Activity::default(),
        }
    }

    /// One agent's turn: it went from `from` to `to` (the same cell if it stayed). A jump of
    /// more than one cell is not a move and is ignored.
    pub fn step(&mut self, dims: &Dims, agent: AgentId, from: Cell, to: Cell) {
        let Some(h) = self.heading.get_mut(agent) else {
            return;
        };
        if from == to {
            self.a.idle_rounds += 1;
            return;
        }
        let Some(d) = Dir::between(dims, from, to) else {
            return;
        };
        self.a.moves += 1;
        if let Some(prev) = *h {
            let ((pr, pc), (dr, dc)) = (prev.delta(), d.delta());
            if (pr, pc) == (-dr, -dc) {
                self.a.turns_180 += 1;
            } else if prev != d {
                self.a.turns_90 += 1;
            }
        }
        *h = Some(d);
    }

    /// One round of the team: positions `before` and `after` it; `active(agent)` says
    /// whether the agent works (a failed robot neither moves nor idles).
    pub fn round(
        &mut self,
        dims: &Dims,
        before: &[Cell],
        after: &[Cell],
        active: impl Fn(AgentId) -> bool,
    ) {
        for (agent, (&b, &a)) in before.iter().zip(after).enumerate() {
            if active(agent) {
                self.step(dims, agent, b, a);
            }
        }
    }

    /// Radio traffic: `tx` bytes sent and `rx` bytes received.
    pub fn radio(&mut self, tx: u64, rx: u64) {
        self.a.radio_tx_bytes = self.a.radio_tx_bytes.saturating_add(tx);
        self.a.radio_rx_bytes = self.a.radio_rx_bytes.saturating_add(rx);
    }

    /// What was counted so far.
    pub fn activity(&self) -> Activity {
        self.a
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn turns_follow_the_heading_along_the_path() {
        let d = Dims::new(7, 7).unwrap();
        let c = |r, c| d.cell(r, c).unwrap();
        let mut o = Odometry::<2>::new(2);
        // Agent 0: E, E, S (90), N (180), W (90); agent 1 stays twice.
        let path = [c(1, 1), c(1, 2), c(1, 3), c(2, 3), c(1, 3), c(1, 2)];
        for w in path.windows(2) {
            o.step(&d, 0, w[0], w[1]);
        }
        o.step(&d, 1, c(5, 5), c(5, 5));
        o.step(&d, 1, c(5, 5), c(5, 5));
        let a = o.activity();
        assert_eq!(
            (a.moves, a.turns_90, a.turns_180, a.idle_rounds),
            (5, 2, 1, 2)
        );
        // Standing still keeps the heading: W after a pause is no turn.
        o.step(&d, 0, c(1, 2), c(1, 2));
        o.step(&d, 0, c(1, 2), c(1, 1));
        let a = o.activity();
        assert_eq!((a.moves, a.turns_90, a.turns_180), (6, 2, 1));
        // An agent beyond the capacity, or a jump, counts nothing.
        o.step(&d, 5, c(1, 1), c(1, 2));
        o.step(&d, 1, c(5, 5), c(3, 3));
        assert_eq!(o.activity().moves, 6);
    }

    #[test]
    fn failed_agents_neither_move_nor_idle() {
        let d = Dims::new(5, 5).unwrap();
        let c = |r, c| d.cell(r, c).unwrap();
        let mut o = Odometry::<2>::new(2);
        o.round(&d, &[c(1, 1), c(3, 3)], &[c(1, 1), c(3, 3)], |a| a == 0);
        assert_eq!(o.activity().idle_rounds, 1);
    }

    #[test]
    fn joules_add_up_each_unit() {
        let d = Dims::new(5, 5).unwrap();
        let c = |r, c| d.cell(r, c).unwrap();
        let mut o = Odometry::<1>::new(1);
        o.step(&d, 0, c(1, 1), c(1, 2));
        o.step(&d, 0, c(1, 2), c(2, 2));
        o.step(&d, 0, c(2, 2), c(1, 2));
        o.step(&d, 0, c(1, 2), c(1, 2));
        o.radio(1000, 2000);
        let m = EnergyModel::new(1.0, 10.0, 100.0, 1000.0, 0.01, 0.001);
        // 3 moves, one 90, one 180, one idle, 1000 bytes out, 2000 in.
        assert!(
            (m.joules(&o.activity()) - (3.0 + 10.0 + 100.0 + 1000.0 + 10.0 + 2.0)).abs() < 1e-9
        );
    }
}
