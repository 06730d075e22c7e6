//! A robot's radio link (docs/decentralized.md §8): its [`Report`]s as wire frames no larger
//! than the MTU, the frames it hears turned back into reports, and the catch-up exchange
//! with a teammate heard again after a gap.
//!
//! - **Reports** travel as [`Message::Update`] (or [`Message::Final`] for the last one): the
//!   position, the goal and the cells learned in the turn. A turn whose cells do not fit in one
//!   body is sent as several updates of the same round; the receiver plays the first as the
//!   turn and merges the others' cells.
//! - **Catch-up**: a robot that hears a teammate's update of round `r` after having heard
//!   nothing of it since a round before `r - 1` (the two were apart, or frames were lost), or
//!   hears a final report, or sends its own, sends a [`Message::Digest`] of its map with its
//!   next frames if its map is then still incomplete, over as many turns as the map needs. A robot that hears a digest answers, with each of its next sends, with one
//!   [`Message::CatchUp`] of the blocks where it knows something the asker lacks
//!   ([`wire::select`]) until nothing is left; every robot in range merges what a catch-up
//!   carries.
//!
//! Everything is in fixed capacity: `PEERS` teammates at most (the team, this robot
//! included) and a [`DirtySet`] of `WORDS` words ([`wire::dirty_words`] of the map's capacity).
//!
//! ```
//! use mazeswarm_core::robot::{Heard, Link, Robot, RobotConfig};
//! use mazeswarm_core::wire::dirty_words;
//! use mazeswarm_core::{Config, Grid, methods::Nf};
//! let mut world: Grid<49> = Grid::from_ascii(
//!     "#######\n#.....#\n#.###.#\n#.....#\n#.#.#.#\n#.....#\n#######").unwrap();
//! let d = world.dims();
//! let starts = [d.cell(1, 1).unwrap(), d.cell(5, 5).unwrap()];
//! let mut a: Robot<49, 2, Nf> =
//!     Robot::new(d, &starts, 0, Nf, Config::default(), RobotConfig::default()).unwrap();
//! let mut b: Robot<49, 2, Nf> =
//!     Robot::new(d, &starts, 1, Nf, Config::default(), RobotConfig::default()).unwrap();
//! let mut link_a = Link::<2, { dirty_words(49) }>::new(0, 2, 27, d).unwrap();
//! let mut link_b = Link::<2, { dirty_words(49) }>::new(1, 2, 27, d).unwrap();
//! // Robot 0's first view goes out as frames of at most 27 bytes ...
//! let Ok(first) = a.start(&mut world);
//! let mut air = Vec::new();
//! link_a.send(Some(&first), a.map(), |f| air.push(f.to_vec())).unwrap();
//! // ... and robot 1 hears it as the same report.
//! let heard: Vec<_> = air.iter().map(|f| link_b.receive(f, &mut b)).collect();
//! assert!(air.iter().all(|f| f.len() <= 27));
//! assert!(matches!(heard.last(), Some(Heard::Report(r)) if *r == first));
//! ```

use heapless::Vec;

use crate::grid::{Cell, Dims, Terrain};
use crate::map::KnownMapView;
use crate::methods::Method;
use crate::search::Width;
use crate::sense::AgentId;
use crate::wire::{
    self, DecodeError, DirtySet, EncodeError, Encoder, MAX_BATCH, Message, RELAYED_LEN, Receiver,
    RelayedState, State,
};

use super::relay::{MAX_STATES, Relay, RelayPolicy, StateBytes};
use super::{Mate, Patch, Report, Robot};

/// Messages in reassembly at once, per link.
const SLOTS: usize = 2;

/// What [`Link::receive`] made of a frame.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Heard {
    /// A teammate's report, to give to [`Robot::catch_up`] before this robot's next turn.
    Report(Report),
    /// Cells of a catch-up answer, merged into the robot's map (how many were new to it).
    Learned(usize),
    /// A digest (an answer is now due) or a fragment of a message still incomplete.
    Nothing,
    /// The frame was dropped: damaged, duplicated, stale, foreign or malformed.
    Dropped(DecodeError),
}

/// Counters of one robot's link.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct LinkStats {
    /// Frames sent (each broadcast once).
    pub frames_sent: u32,
    /// Bytes of the frames sent, headers and CRCs included.
    pub bytes_sent: u32,
    /// Cells carried by the frames sent (updates and catch-up answers).
    pub cells_sent: u32,
    /// Digest messages sent.
    pub digests_sent: u32,
    /// Catch-up answers sent.
    pub catch_ups_sent: u32,
    /// Cells taken from catch-up answers and relays that were new to this robot.
    pub cells_caught_up: u32,
    /// Relay messages sent (docs/decentralized.md §15).
    pub relays_sent: u32,
    /// Cells carried by the relays sent (also in `cells_sent`).
    pub cells_relayed: u32,
    /// Teammates' states forwarded in the relays sent.
    pub states_relayed: u32,
    /// Relayed states taken in: newer than anything this robot had heard of that teammate.
    pub states_taken: u32,
}

/// One robot's radio link: its encoder and receiver and the catch-up state (see the module
/// documentation).
#[derive(Clone, Debug)]
pub struct Link<const PEERS: usize, const WORDS: usize> {
    enc: Encoder,
    rx: Receiver<PEERS, SLOTS>,
    /// Round of the latest update heard from each teammate (0: none since the start).
    heard: [u32; PEERS],
    /// The next block of this robot's digest, while one is due.
    digest: Option<usize>,
    /// A digest is wanted if the map is still incomplete at the next send.
    ask: bool,
    /// Cells to send in answer to teammates' digests.
    answer: DirtySet<WORDS>,
    /// Who asked last.
    answer_to: u8,
    /// Cells of this turn's report still to send.
    dirty: DirtySet<WORDS>,
    /// What this robot forwards of what it heard.
    relay: Relay<PEERS, WORDS>,
    /// Cells of the teammates' updates heard since this robot's last send, which its next
    /// catch-up takes in with their turns: a relay does not merge them earlier (relays on).
    direct: DirtySet<WORDS>,
    me: u8,
    team: u8,
    stats: LinkStats,
}

/// The full round of a frame's 16-bit round, the value closest to `now` (a robot hears
/// frames of its own round or the one before; a stopped robot may lag behind).
fn widen(now: u32, r: u16) -> u32 {
    let ahead = r.wrapping_sub(now as u16);
    if ahead < 0x8000 {
        now.saturating_add(u32::from(ahead))
    } else {
        now.saturating_sub(u32::from((now as u16).wrapping_sub(r)))
    }
}

impl<const PEERS: usize, const WORDS: usize> Link<PEERS, WORDS> {
    /// The link of robot `me` of a team of `team` with frames of at most `mtu` bytes on a map
    /// of `dims`; `None` if `team` exceeds `PEERS` or 256, `me` is not in the team, the MTU is
    /// outside [`wire::MIN_MTU`]`..=`[`wire::MAX_MTU`] or the map has more cells than
    /// `WORDS` words hold.
    pub fn new(me: AgentId, team: usize, mtu: usize, dims: Dims) -> Option<Self> {
        let me = u8::try_from(me).ok()?;
        let team_u8 = u8::try_from(team).ok()?;
        if dims.len() > WORDS * 32 {
            return None;
        }
        Some(Link {
            enc: Encoder::new(me, mtu)?,
            rx: Receiver::new(me, team, dims)?,
            heard: [0; PEERS],
            digest: None,
            ask: false,
            answer: DirtySet::new(),
            answer_to: 0,
            dirty: DirtySet::new(),
            relay: Relay::new(),
            direct: DirtySet::new(),
            me,
            team: team_u8,
            stats: LinkStats::default(),
        })
    }

    /// Sets what this robot forwards of what it heard, and its radio's rated range in
    /// Manhattan cells (`None`: infinite, so nobody can lack anything and nothing is
    /// forwarded); relays are off until set (docs/decentralized.md §15).
    pub fn set_relay(&mut self, policy: RelayPolicy, range: Option<u32>) {
        self.relay.set(policy, range);
    }

    /// What this robot forwards.
    pub const fn relay_policy(&self) -> RelayPolicy {
        self.relay.policy()
    }

    /// The counters.
    pub const fn stats(&self) -> &LinkStats {
        &self.stats
    }

    /// What the receiver dropped and why.
    pub const fn receiver_stats(&self) -> &wire::Stats {
        self.rx.stats()
    }

    /// True if a digest or a catch-up answer waits to be sent for a robot whose map is `map`
    /// (a digest asked for is only due while the map is incomplete).
    pub fn has_pending(&self, map: &KnownMapView) -> bool {
        (self.ask && !map.is_complete())
            || self.digest.is_some()
            || !self.answer.is_empty()
            || self.relay.has_pending()
    }

    /// Sends one [`Message::Relay`] if anything is due (docs/decentralized.md §15): the
    /// latest states of the teammates `robot` has heard that some teammate in contact may
    /// lack (with [`RelayPolicy::All`]), and the cells learned from teammates marked when they
    /// were heard, as many as fit in one body. Call it after [`send`](Self::send).
    #[inline(never)]
    pub fn send_relay(
        &mut self,
        robot: &dyn Listener,
        mut emit: impl FnMut(&[u8]),
    ) -> Result<(), EncodeError> {
        if self.relay.policy() == RelayPolicy::Off {
            return Ok(());
        }
        let (me, team) = (usize::from(self.me), usize::from(self.team));
        let now = robot.round();
        // Nothing before the robot's first catch-up: the updates it heard before its start are
        // not on its map yet (their cells wait for the next send).
        if now < 2 {
            return Ok(());
        }
        let dims = robot.map().dims();
        let mut states: StateBytes = [0; MAX_STATES * RELAYED_LEN];
        let mut n = 0;
        for j in (0..team).filter(|&j| j != me) {
            if n == MAX_STATES {
                break;
            }
            let Some(m) = robot.mate(j) else { continue };
            let mut mates = (0..team).filter_map(|k| robot.mate(k).map(|m| (k, m)));
            if m.heard == 0
                || !self
                    .relay
                    .someone_lacks(self.me.into(), j, m.pos, now, dims, &mut mates)
                || !self.relay.take_state(j, m.heard)
            {
                continue;
            }
            let st = RelayedState {
                about: j as u8,
                round: m.heard as u16,
                state: State {
                    pos: m.pos,
                    goal: m.goal,
                },
                done: m.standing == super::Standing::Done,
            };
            let Some(slot) = states
                .get_mut(n * RELAYED_LEN..(n + 1) * RELAYED_LEN)
                .and_then(|s| <&mut [u8; RELAYED_LEN]>::try_from(s).ok())
            else {
                break;
            };
            st.write(slot)?;
            n += 1;
        }
        if n == 0 && self.relay.cells.is_empty() {
            return Ok(());
        }
        let before = self.relay.cells.len();
        let mut out = [0u8; MAX_BATCH];
        let round = now.saturating_sub(1) as u16;
        let frames = self.enc.encode_relay(
            round,
            states.get(..n * RELAYED_LEN).unwrap_or(&[]),
            robot.map(),
            &mut self.relay.cells,
            &mut out,
        )?;
        let cells = before.saturating_sub(self.relay.cells.len());
        self.stats.relays_sent = sat(self.stats.relays_sent, 1);
        self.stats.states_relayed = sat(self.stats.states_relayed, n);
        self.stats.cells_relayed = sat(self.stats.cells_relayed, cells);
        self.stats.cells_sent = sat(self.stats.cells_sent, cells);
        count_and_emit(&mut self.stats, frames, &mut emit);
        Ok(())
    }

    /// Sends `report` (if any) and what the catch-up exchange has due — the next part of this
    /// robot's digest, then one answer to teammates' digests — calling `emit` with each frame.
    /// `map` is the robot's map after its turn (the report's cells are read from it).
    // Not inlined: a firmware holds the robot, its link and its inbox in one frame, which
    // would otherwise also hold the locals of every turn's step at once (robot.ram_total).
    #[inline(never)]
    pub fn send(
        &mut self,
        report: Option<&Report>,
        map: &KnownMapView,
        mut emit: impl FnMut(&[u8]),
    ) -> Result<(), EncodeError> {
        let mut out = [0u8; MAX_BATCH];
        // The robot's catch-up before this send took in every update heard before it.
        self.direct.clear();
        if let Some(rep) = report {
            let round = rep.round as u16;
            let state = State {
                pos: rep.pos,
                goal: rep.goal,
            };
            self.dirty.clear();
            for (c, _) in &rep.learned {
                self.dirty.mark(c);
            }
            // One update, or several of the same round when the cells do not fit in one.
            loop {
                let before = self.dirty.len();
                let frames = if rep.done {
                    self.enc
                        .encode_final(round, state, map, &mut self.dirty, &mut out)?
                } else {
                    self.enc
                        .encode_update(round, state, map, &mut self.dirty, &mut out)?
                };
                self.stats.cells_sent = sat(
                    self.stats.cells_sent,
                    before.saturating_sub(self.dirty.len()),
                );
                count_and_emit(&mut self.stats, frames, &mut emit);
                if self.dirty.is_empty() || self.dirty.len() == before {
                    break;
                }
            }
        }
        // Asked for by a gap or a final report heard since the last send (or this robot's
        // own final one, the send before): a digest, if the map is still incomplete now that
        // what was heard is merged.
        if core::mem::take(&mut self.ask) && !map.is_complete() && self.digest.is_none() {
            self.digest = Some(0);
        }
        // A robot that stops still listens: at its next send it asks for what it lacks.
        self.ask |= report.is_some_and(|r| r.done);
        let round = report.map_or(0, |r| r.round as u16);
        if let Some(first) = self.digest {
            let state = report.map_or(
                State {
                    pos: Cell(0),
                    goal: Cell(0),
                },
                |r| State {
                    pos: r.pos,
                    goal: r.goal,
                },
            );
            let (frames, next) = self.enc.encode_digest(round, state, map, first, &mut out)?;
            self.stats.digests_sent = sat(self.stats.digests_sent, 1);
            count_and_emit(&mut self.stats, frames, &mut emit);
            self.digest = next;
        }
        if !self.answer.is_empty() {
            let before = self.answer.len();
            let to = self.answer_to;
            let frames = self
                .enc
                .encode_catch_up(round, to, map, &mut self.answer, &mut out)?;
            self.stats.catch_ups_sent = sat(self.stats.catch_ups_sent, 1);
            self.stats.cells_sent = sat(
                self.stats.cells_sent,
                before.saturating_sub(self.answer.len()),
            );
            count_and_emit(&mut self.stats, frames, &mut emit);
        }
        Ok(())
    }

    /// Takes one frame heard on the radio for `robot` (this link's robot): an update becomes
    /// a [`Report`] for its next [`Robot::catch_up`], a digest schedules an answer, a catch-up
    /// answer is merged into the robot's map at once. Any bytes are accepted; a bad frame is
    /// dropped and counted.
    // Not inlined: a firmware holds the robot, its link and its inbox in one frame, which
    // would otherwise also hold the locals of every turn's step at once (robot.ram_total).
    #[inline(never)]
    pub fn receive(&mut self, frame: &[u8], robot: &mut dyn Listener) -> Heard {
        let header = match wire::read_frame(frame) {
            Ok(f) => f.header,
            Err(e) => {
                // Counted by the receiver, which reads the frame again.
                let _ = self.rx.receive(frame);
                return Heard::Dropped(e);
            }
        };
        let sender = header.sender;
        let round = widen(robot.round(), header.round);
        let msg = match self.rx.receive(frame) {
            Ok(Some(m)) => m,
            Ok(None) => return Heard::Nothing,
            Err(e) => return Heard::Dropped(e),
        };
        match msg {
            Message::Update { state, delta } | Message::Final { state, delta } => {
                let done = matches!(msg, Message::Final { .. });
                let j = usize::from(sender);
                if let Some(h) = self.heard.get_mut(j) {
                    // Heard after a gap, or stopping for good: time to compare maps.
                    self.ask |= round > h.saturating_add(1) || done;
                    *h = (*h).max(round);
                }
                // Cells new to this robot that a teammate in contact may not have heard are
                // forwarded (relays on).
                if self.relay.policy() != RelayPolicy::Off {
                    let lack = lacks(&self.relay, (self.me, self.team), robot, j, state.pos);
                    for (c, _) in delta.cells() {
                        if robot.map().is_unknown(c) {
                            self.direct.mark(c);
                            if lack {
                                self.relay.cells.mark(c);
                            }
                        }
                    }
                }
                // A turn's cells span at most a patch's square; any others (no robot of
                // this protocol sends them) are merged at once.
                let mut learned = Patch::spanning(robot.map().dims(), delta.cells());
                for (c, t) in delta.cells() {
                    if !learned.insert(c, t) {
                        robot.learn_cells(&[(c, t)]);
                    }
                }
                Heard::Report(Report {
                    sender: j,
                    round,
                    pos: state.pos,
                    goal: if done { state.pos } else { state.goal },
                    done,
                    learned,
                })
            }
            Message::Digest { digest, .. } => {
                wire::select(robot.map(), &digest, &mut self.answer);
                self.answer_to = sender;
                Heard::Nothing
            }
            Message::CatchUp { delta, .. } => {
                let s = usize::from(sender);
                let at = robot.mate(s).map(|m| m.pos);
                let who = (self.me, self.team);
                let relay = at.is_some_and(|at| lacks(&self.relay, who, robot, s, at));
                let mark = relay.then_some(&mut self.relay.cells);
                let new = merge(robot, delta.cells(), mark, &self.direct);
                self.stats.cells_caught_up = sat(self.stats.cells_caught_up, new);
                Heard::Learned(new)
            }
            Message::Relay { states, delta } => {
                let s = usize::from(sender);
                let at = robot.mate(s).map(|m| m.pos);
                let who = (self.me, self.team);
                let relay = at.is_some_and(|at| lacks(&self.relay, who, robot, s, at));
                let mark = relay.then_some(&mut self.relay.cells);
                let new = merge(robot, delta.cells(), mark, &self.direct);
                self.stats.cells_caught_up = sat(self.stats.cells_caught_up, new);
                for st in states.iter() {
                    let j = usize::from(st.about);
                    let r = widen(robot.round(), st.round);
                    // Newer than anything heard from `j` directly (taken in or not yet).
                    let newer = self.heard.get(j).is_some_and(|&h| r > h);
                    if j == usize::from(self.me) || j >= usize::from(self.team) || !newer {
                        continue;
                    }
                    let rep = Report {
                        sender: j,
                        round: r,
                        pos: st.state.pos,
                        goal: if st.done { st.state.pos } else { st.state.goal },
                        done: st.done,
                        learned: Patch::EMPTY,
                    };
                    if robot.take_relayed(&rep) {
                        self.stats.states_taken = sat(self.stats.states_taken, 1);
                    }
                }
                Heard::Learned(new)
            }
        }
    }
}

/// True if some teammate in contact with `robot` may not have heard teammate `from`, who
/// stood at `at` (relays on; docs/decentralized.md §15).
fn lacks<const PEERS: usize, const WORDS: usize>(
    relay: &Relay<PEERS, WORDS>,
    (me, team): (u8, u8),
    robot: &dyn Listener,
    from: usize,
    at: Cell,
) -> bool {
    if relay.policy() == RelayPolicy::Off {
        return false;
    }
    let mut mates = (0..usize::from(team)).filter_map(|k| robot.mate(k).map(|m| (k, m)));
    relay.someone_lacks(
        usize::from(me),
        from,
        at,
        robot.round(),
        robot.map().dims(),
        &mut mates,
    )
}

/// Merges `cells` into `robot`'s map like a catch-up answer, marking those new to it in
/// `mark` if given; returns how many were new. Cells in `later` are left out: an update the
/// robot has heard and not yet taken in carries them, and its turn merges them (so that a
/// perfect radio's relays change nothing of what the robot knows when).
fn merge<const WORDS: usize>(
    robot: &mut dyn Listener,
    cells: wire::delta::DeltaCells<'_>,
    mut mark: Option<&mut DirtySet<WORDS>>,
    later: &DirtySet<WORDS>,
) -> usize {
    let mut new = 0;
    let mut chunk: Vec<(Cell, Terrain), 16> = Vec::new();
    for cell in cells.filter(|&(c, _)| !later.contains(c)) {
        if let Some(m) = mark.as_deref_mut() {
            if robot.map().is_unknown(cell.0) {
                m.mark(cell.0);
            }
        }
        if chunk.push(cell).is_err() {
            new += robot.learn_cells(&chunk);
            chunk.clear();
            let _ = chunk.push(cell);
        }
    }
    new + robot.learn_cells(&chunk)
}

/// What a [`Link`] needs of the robot it serves to take a frame in: the robot's round, its
/// map, and a way to merge cells into it. [`Robot`] is one; the link knows nothing else of
/// it (not its method, capacity or search width), so a firmware compiles the link once.
pub trait Listener {
    /// Rounds the robot has started.
    fn round(&self) -> u32;
    /// The robot's map.
    fn map(&self) -> &KnownMapView;
    /// Merges cells learned outside any turn; returns how many were unknown.
    fn learn_cells(&mut self, cells: &[(Cell, Terrain)]) -> usize;
    /// Teammate `j` as the robot last heard it (for relays; `None`: not known).
    fn mate(&self, _j: AgentId) -> Option<Mate> {
        None
    }
    /// Takes in a teammate's state that another teammate relayed, as a late report, if it is
    /// newer than what the robot holds; true if it did.
    fn take_relayed(&mut self, _rep: &Report) -> bool {
        false
    }
}

impl<const CELLS: usize, const AGENTS: usize, M: Method<AGENTS, S>, S: Width> Listener
    for Robot<CELLS, AGENTS, M, S>
{
    fn round(&self) -> u32 {
        Robot::round(self)
    }

    fn map(&self) -> &KnownMapView {
        Robot::map(self)
    }

    fn learn_cells(&mut self, cells: &[(Cell, Terrain)]) -> usize {
        Robot::learn_cells(self, cells)
    }

    fn mate(&self, j: AgentId) -> Option<Mate> {
        self.roster().get(j).copied()
    }

    fn take_relayed(&mut self, rep: &Report) -> bool {
        self.hear_relayed(rep)
    }
}

/// `counter + n`, saturating: counters never wrap or panic, however long a robot runs.
fn sat(counter: u32, n: usize) -> u32 {
    counter.saturating_add(u32::try_from(n).unwrap_or(u32::MAX))
}

fn count_and_emit(stats: &mut LinkStats, frames: wire::Frames<'_>, emit: &mut impl FnMut(&[u8])) {
    for f in frames {
        stats.frames_sent = sat(stats.frames_sent, 1);
        stats.bytes_sent = sat(stats.bytes_sent, f.len());
        emit(f);
    }
}

#[cfg(test)]
mod tests {
    use super::widen;

    #[test]
    fn rounds_widen_to_the_nearest() {
        assert_eq!(widen(5, 5), 5);
        assert_eq!(widen(5, 4), 4);
        assert_eq!(widen(5, 6), 6);
        assert_eq!(widen(70_000, (70_000u32 - 1) as u16), 69_999);
        assert_eq!(widen(65_536, 65_535), 65_535);
        assert_eq!(widen(65_535, 0), 65_536);
        assert_eq!(widen(0, 65_535), 0);
    }
}
