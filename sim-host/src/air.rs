//! The simulated radio of decentralized runs (docs/decentralized.md §8): who hears a frame
//! (a range in Manhattan distance, optionally only along a line of sight through free
//! cells) and frames lost on the air. Each robot's own wire link (core's
//! [`Link`](mazeswarm_core::robot::Link), in its [`Node`]) turns its reports into frames of at
//! most the MTU and the frames it hears back into reports.

use mazeswarm_core::Cell;
use mazeswarm_core::grid::Grid;
use mazeswarm_core::robot::{LinkStats, RelayPolicy};
use mazeswarm_core::wire::DEFAULT_MTU;
use rand_core::SeedableRng;
use rand_xoshiro::Xoshiro256PlusPlus;
use serde::Serialize;

use crate::node::{Node, Took};

/// Which pairs of robots within range hear each other.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum CommModel {
    /// Within the range in Manhattan distance, through walls (the follow-up paper's model).
    #[default]
    Manhattan,
    /// Within the range and along a line of sight: every cell the straight segment between
    /// the two robots' cell centres passes through is free (walls block real radios).
    Los,
}

impl std::str::FromStr for CommModel {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "manhattan" => Ok(CommModel::Manhattan),
            "los" => Ok(CommModel::Los),
            _ => Err(format!("{s:?} is not a radio model (manhattan or los)")),
        }
    }
}

impl CommModel {
    /// Its name on the command line and in outputs.
    pub const fn name(self) -> &'static str {
        match self {
            CommModel::Manhattan => "manhattan",
            CommModel::Los => "los",
        }
    }
}

/// A radio range as a sweep gives it: a number of cells, infinite, or the follow-up paper's
/// rule `floor(max(rows, cols) / 4)` (3 on 15x15, 7 on 31x31), which depends on the maze.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum CommRange {
    /// Every robot hears every frame (the model still applies).
    Inf,
    /// Within this Manhattan distance.
    Cells(u32),
    /// `floor(max(rows, cols) / 4)`, as the follow-up paper.
    Quarter,
}

impl CommRange {
    /// The range on a `rows x cols` maze (`None`: infinite).
    pub fn on(self, rows: usize, cols: usize) -> Option<u32> {
        match self {
            CommRange::Inf => None,
            CommRange::Cells(r) => Some(r),
            CommRange::Quarter => Some(u32::try_from(rows.max(cols) / 4).unwrap_or(u32::MAX)),
        }
    }

    /// `inf`, `3` or `quarter`: its name on the command line and in labels.
    pub fn label(self) -> String {
        match self {
            CommRange::Inf => "inf".to_owned(),
            CommRange::Cells(r) => r.to_string(),
            CommRange::Quarter => "quarter".to_owned(),
        }
    }
}

impl std::str::FromStr for CommRange {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "inf" => Ok(CommRange::Inf),
            "quarter" => Ok(CommRange::Quarter),
            _ => s.parse::<u32>().map(CommRange::Cells).map_err(|_| {
                format!("{s:?} is not a radio range (a number of cells, inf or quarter)")
            }),
        }
    }
}

/// The radio of a decentralized run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Comm {
    /// A frame reaches the robots within this Manhattan distance of its sender when it is
    /// sent; `None`: every robot (the model's limit still applies).
    pub range: Option<u32>,
    /// Who in range hears. (How many frames are lost on the way is a fault of the run,
    /// `crate::sim::Faults::loss`: one frame and receiver at a time, drawn from a source
    /// seeded by the run's seed; a message split over several frames is lost with any of
    /// them.)
    pub model: CommModel,
    /// Largest frame, bytes (`mazeswarm_core::wire::MIN_MTU..=MAX_MTU`).
    pub mtu: usize,
    /// Rounds without a report after which a teammate's claims lapse (`None`: the core's
    /// default).
    pub expiry: Option<u32>,
    /// Robots choose their goals in their zone first while some teammate is unheard
    /// (`RobotConfig::zones`, docs/decentralized.md §12).
    pub zones: bool,
    /// What robots are told of the cells their teammates have seen beyond what the radio
    /// carried (docs/decentralized.md §14): nothing, by default.
    pub presume: Presume,
    /// What robots forward of what they heard (`--relay`, docs/decentralized.md §15).
    pub relay: Relay,
}

/// What a robot forwards of what it heard to teammates that may lack it (`--relay`;
/// core's [`RelayPolicy`], docs/decentralized.md §15). A radio's default is
/// [`Comm::PERFECT`]'s, `deltas`; `Relay::default()`, `off`, is what results written before
/// relays existed read back as.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Relay {
    /// Nothing.
    #[default]
    Off,
    /// Cells learned from teammates.
    Deltas,
    /// Cells, and teammates' positions, goals, claims and final reports.
    All,
}

impl Relay {
    /// The name the CLI and the outputs use.
    pub const fn name(self) -> &'static str {
        self.policy().name()
    }

    /// The core's policy.
    pub const fn policy(self) -> RelayPolicy {
        match self {
            Relay::Off => RelayPolicy::Off,
            Relay::Deltas => RelayPolicy::Deltas,
            Relay::All => RelayPolicy::All,
        }
    }
}

impl std::str::FromStr for Relay {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "off" => Ok(Relay::Off),
            "deltas" => Ok(Relay::Deltas),
            "all" => Ok(Relay::All),
            _ => Err(format!(
                "unknown relay policy {s:?} (expected off, deltas or all)"
            )),
        }
    }
}

/// Which unknown cells a robot is told that a teammate has probably seen, so that cu_new
/// prefers the others (docs/decentralized.md §14).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
#[non_exhaustive]
pub enum Presume {
    /// None: a robot knows what it saw and heard, nothing more.
    #[default]
    Off,
    /// An experiment, not a robot's knowledge: at the start of every round, every cell that
    /// some robot knows, told to every robot that does not. It is the information the
    /// follow-up paper's CU-LVP reads when a robot picks its next region ("cells no robot
    /// knows"), given to cu_new to measure what that information is worth.
    Oracle,
}

impl Presume {
    /// True for [`Presume::Off`].
    pub fn is_off(&self) -> bool {
        *self == Presume::Off
    }

    /// The name the CLI and the sweep's files use.
    pub const fn name(self) -> &'static str {
        match self {
            Presume::Off => "off",
            Presume::Oracle => "oracle",
        }
    }
}

impl std::str::FromStr for Presume {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "off" => Ok(Presume::Off),
            "oracle" => Ok(Presume::Oracle),
            _ => Err(format!(
                "unknown presume mode {s:?} (expected off or oracle)"
            )),
        }
    }
}

impl Comm {
    /// Every frame reaches every robot.
    pub const PERFECT: Comm = Comm {
        range: None,
        model: CommModel::Manhattan,
        mtu: DEFAULT_MTU,
        expiry: None,
        zones: false,
        presume: Presume::Off,
        // Chosen on a pilot (docs/decentralized.md §15); with an infinite range nothing is
        // relayed, so a perfect radio is the team planner whatever the policy.
        relay: Relay::Deltas,
    };

    /// Frames reach robots within `range` (`None`: all), none lost.
    pub const fn range(range: Option<u32>) -> Comm {
        Comm {
            range,
            ..Comm::PERFECT
        }
    }

    /// The robots at `a` and `b` hear each other on `grid`.
    pub fn hears<const C: usize>(&self, grid: &Grid<C>, a: Cell, b: Cell) -> bool {
        let dims = grid.dims();
        if self.range.is_some_and(|r| dims.manhattan(a, b) > r) {
            return false;
        }
        match self.model {
            CommModel::Manhattan => true,
            CommModel::Los => line_of_sight(grid, a, b),
        }
    }
}

impl Default for Comm {
    fn default() -> Self {
        Comm::PERFECT
    }
}

/// True if every cell that the segment between the centres of `a` and `b` passes through
/// is free (a supercover line: where it passes exactly through a corner, both cells beside
/// the corner count). Symmetric in `a` and `b`.
pub fn line_of_sight<const C: usize>(grid: &Grid<C>, a: Cell, b: Cell) -> bool {
    let dims = grid.dims();
    let (r0, c0) = dims.coords(a);
    let (r1, c1) = dims.coords(b);
    let free = |r: i64, c: i64| {
        usize::try_from(r)
            .ok()
            .zip(usize::try_from(c).ok())
            .and_then(|(r, c)| dims.cell(r, c))
            .is_some_and(|x| grid.is_free(x))
    };
    let (mut r, mut c) = (r0 as i64, c0 as i64);
    let (dr, dc) = (r1 as i64 - r, c1 as i64 - c);
    let (nr, nc) = (dr.abs(), dc.abs());
    let (sr, sc) = (dr.signum(), dc.signum());
    if !free(r, c) {
        return false;
    }
    // Walk cell by cell: compare the crossings of the next row and column boundaries,
    // (1 + 2 i) / (2 nr) against (1 + 2 j) / (2 nc), in integers.
    let (mut i, mut j) = (0i64, 0i64);
    while i < nr || j < nc {
        let cmp = (1 + 2 * i) * nc - (1 + 2 * j) * nr;
        if cmp == 0 {
            // Through a corner: both neighbours must be free, then the diagonal cell.
            if !free(r + sr, c) || !free(r, c + sc) {
                return false;
            }
            r += sr;
            c += sc;
            i += 1;
            j += 1;
        } else if cmp < 0 {
            r += sr;
            i += 1;
        } else {
            c += sc;
            j += 1;
        }
        if !free(r, c) {
            return false;
        }
    }
    true
}

/// What the radio carried in one run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct AirStats {
    /// Frames put on the air (each broadcast once).
    pub frames: u64,
    /// Bytes of the frames put on the air, every byte counted (headers, CRCs, digests,
    /// catch-up answers, relays), each broadcast once.
    pub bytes: u64,
    /// Of those, the bytes of broadcasts that no working teammate was placed to hear (out of
    /// range or out of sight of every one of them): sent for nobody.
    pub bytes_wasted: u64,
    /// Cells carried by the frames sent (the follow-up paper's unit).
    pub cells: u64,
    /// Digests sent (the catch-up exchange's first step).
    pub digests: u64,
    /// Cells robots took from catch-up answers and relays that they did not know.
    pub cells_caught_up: u64,
    /// Relay messages sent.
    pub relays: u64,
    /// Cells carried by the relays sent (also in `cells`).
    pub cells_relayed: u64,
    /// Teammates' states forwarded in the relays sent.
    pub states_relayed: u64,
    /// Frames that reached a robot that would hear them.
    pub received: u64,
    /// Bytes of the frames received, summed over receivers (a frame heard by three robots
    /// counts three times).
    pub bytes_received: u64,
    /// Frames lost on the way to a robot that would have heard them (per receiver).
    pub dropped: u64,
    /// Frames a receiver dropped: duplicates, stale, damaged or malformed.
    pub rejected: u64,
}

/// The air: who hears a frame, and frames lost on the way.
pub(crate) struct Air {
    comm: Comm,
    loss: f64,
    rng: Xoshiro256PlusPlus,
    stats: AirStats,
}

impl Air {
    /// The radio of a run seeded by `seed`, losing each frame on its way to each receiver
    /// with probability `loss`.
    pub(crate) fn new(comm: Comm, loss: f64, seed: u64) -> Self {
        Air {
            comm,
            loss,
            rng: Xoshiro256PlusPlus::seed_from_u64(seed ^ 0x7261_6469_6f6c_6f73),
            stats: AirStats::default(),
        }
    }

    /// What was carried so far.
    pub(crate) fn stats(&self) -> AirStats {
        self.stats
    }

    /// Robot `sender` has just sent `frames` (its link counted them from `before` to
    /// `after`) from where the robots are now (`pos`): every robot that hears a frame, and is
    /// not `deaf`, takes it in.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn carry<const C: usize, N: Node<C>>(
        &mut self,
        grid: &Grid<C>,
        sender: usize,
        frames: &[Vec<u8>],
        (before, after): (LinkStats, LinkStats),
        nodes: &mut [N],
        pos: &[Cell],
        deaf: &[bool],
    ) -> Result<(), N::Error> {
        // What is on the air is counted from the frames themselves, not from the sender's
        // word; the link's own count must agree (a test checks it on every golden).
        let bytes: u64 = frames.iter().map(|f| f.len() as u64).sum();
        self.stats.frames += frames.len() as u64;
        self.stats.bytes += bytes;
        debug_assert_eq!(
            (frames.len() as u64, bytes),
            (
                u64::from(after.frames_sent - before.frames_sent),
                u64::from(after.bytes_sent - before.bytes_sent)
            ),
            "robot {sender}'s link counted other frames than it emitted"
        );
        self.stats.cells += u64::from(after.cells_sent - before.cells_sent);
        self.stats.digests += u64::from(after.digests_sent - before.digests_sent);
        self.stats.relays += u64::from(after.relays_sent - before.relays_sent);
        self.stats.cells_relayed += u64::from(after.cells_relayed - before.cells_relayed);
        self.stats.states_relayed += u64::from(after.states_relayed - before.states_relayed);
        let Some(&from) = pos.get(sender) else {
            return Ok(());
        };
        let comm = self.comm;
        let in_reach = |j: usize, at: Cell| {
            j != sender && deaf.get(j) != Some(&true) && comm.hears(grid, from, at)
        };
        if !pos.iter().enumerate().any(|(j, &at)| in_reach(j, at)) {
            self.stats.bytes_wasted += bytes;
        }
        for (j, &at) in pos.iter().enumerate() {
            if !in_reach(j, at) {
                continue;
            }
            let Some(node) = nodes.get_mut(j) else {
                continue;
            };
            for f in frames {
                if self.loss > 0.0 && mazeswarm_core::unit_f64(&mut self.rng) < self.loss {
                    self.stats.dropped += 1;
                    continue;
                }
                self.stats.received += 1;
                self.stats.bytes_received += f.len() as u64;
                match node.hear(f)? {
                    Took::Report | Took::Nothing => {}
                    Took::Learned(n) => self.stats.cells_caught_up += n as u64,
                    Took::Rejected => self.stats.rejected += 1,
                }
            }
        }
        Ok(())
    }
}

/// The air of a radio run (`Air`) for code outside this crate: the Python package's
/// environment, whose robots are moved by a policy but talk through the radio planner's
/// links, puts their frames on this channel so that the same range, model and losses decide
/// who hears them. It only forwards to `Air`.
pub struct Channel(Air);

impl std::fmt::Debug for Channel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Channel")
            .field("comm", &self.0.comm)
            .field("loss", &self.0.loss)
            .field("stats", &self.0.stats)
            .finish_non_exhaustive()
    }
}

impl Channel {
    /// `Air::new`: frames lost with probability `loss` per frame and receiver, drawn from
    /// a source seeded by `seed`.
    pub fn new(comm: Comm, loss: f64, seed: u64) -> Self {
        Channel(Air::new(comm, loss, seed))
    }

    /// `Air::stats`: what was carried so far.
    pub fn stats(&self) -> AirStats {
        self.0.stats()
    }

    /// `Air::carry`: robot `sender` has just sent `frames` (its link counted them from
    /// `sent.0` to `sent.1`) from where the robots are now (`pos`); every robot that hears a
    /// frame, and is not `deaf`, takes it in.
    #[allow(clippy::too_many_arguments)]
    pub fn carry<const C: usize, N: Node<C>>(
        &mut self,
        grid: &Grid<C>,
        sender: usize,
        frames: &[Vec<u8>],
        sent: (LinkStats, LinkStats),
        nodes: &mut [N],
        pos: &[Cell],
        deaf: &[bool],
    ) -> Result<(), N::Error> {
        self.0.carry(grid, sender, frames, sent, nodes, pos, deaf)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid() -> Grid<49> {
        Grid::from_ascii("#######\n#.....#\n#.#...#\n#.....#\n#...#.#\n#.....#\n#######").unwrap()
    }

    #[test]
    fn sight_is_blocked_by_walls_and_symmetric() {
        let g = grid();
        let d = g.dims();
        let c = |r, k| d.cell(r, k).unwrap();
        // Along row 1: clear.
        assert!(line_of_sight(&g, c(1, 1), c(1, 5)));
        // Through the wall at (2, 2).
        assert!(!line_of_sight(&g, c(1, 1), c(3, 3)));
        assert!(!line_of_sight(&g, c(3, 3), c(1, 1)));
        // (3, 1) to (1, 3) passes through (2, 2), a wall.
        assert!(!line_of_sight(&g, c(3, 1), c(1, 3)));
        // A diagonal beside the walls.
        assert!(line_of_sight(&g, c(1, 3), c(3, 5)));
        for a in d.cells().filter(|&x| g.is_free(x)) {
            for b in d.cells().filter(|&x| g.is_free(x)) {
                assert_eq!(line_of_sight(&g, a, b), line_of_sight(&g, b, a));
            }
        }
    }

    #[test]
    fn range_and_model_decide_who_hears() {
        let g = grid();
        let d = g.dims();
        let c = |r, k| d.cell(r, k).unwrap();
        let near = Comm::range(Some(3));
        assert!(near.hears(&g, c(1, 1), c(3, 2)));
        assert!(!near.hears(&g, c(1, 1), c(5, 5)));
        let los = Comm {
            model: CommModel::Los,
            ..Comm::PERFECT
        };
        assert!(!los.hears(&g, c(1, 1), c(3, 3)));
        assert!(Comm::PERFECT.hears(&g, c(1, 1), c(3, 3)));
    }
}
