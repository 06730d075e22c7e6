//! A robot as a decentralized run drives it: its planner and its radio link, wherever they
//! run. [`LocalNode`] holds them in this process (core's [`Robot`] and [`Link`]); the
//! hardware-in-the-loop run (`crate::hil`) holds them on an emulated microcontroller behind a
//! serial link. The run's loop (`crate::sim::radio`) sees only this trait, so both decide
//! the same way by construction and differ only in where the code runs.

use mazeswarm_core::robot::{Heard, Link, LinkStats, Report, Robot};
use mazeswarm_core::{Cell, Knowledge, KnownMap, Method, StopReason, World};

/// What a node made of a frame it heard.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Took {
    /// A report, kept for its next turn.
    Report,
    /// Catch-up cells, this many new to it.
    Learned(usize),
    /// A digest or a fragment.
    Nothing,
    /// Dropped by its link (damaged, duplicate, stale, foreign, malformed) or for lack of
    /// room.
    Rejected,
}

/// The figures of a node at the end of a run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct NodeSummary {
    /// Rounds its replica played.
    pub rounds: u32,
    /// Why its planner stopped.
    pub stop: Option<StopReason>,
    /// Livelocks its replica broke.
    pub cycles_broken: u32,
    /// Times a teammate's claims lapsed.
    pub lapses: u32,
    /// Moves the world refused.
    pub bumps: u32,
}

/// A robot's planner and link, driven turn by turn; errors are the node's own failures (a
/// dead or garbled process), never the planner's.
pub trait Node<const C: usize> {
    /// Why a node can fail.
    type Error;

    /// Senses from the start and puts the frames of its first view into `out`.
    fn start<W: World>(&mut self, world: &mut W, out: &mut Vec<Vec<u8>>)
    -> Result<(), Self::Error>;

    /// Takes in what it heard since its last turn; the round its replica has ended and the
    /// goal it follows now.
    fn catch_up(&mut self) -> Result<(u32, Cell), Self::Error>;

    /// Its turn after [`catch_up`](Self::catch_up): plans, moves, senses, and puts the frames
    /// it sends (its report and any catch-up message due) into `out`. True if it worked (sent
    /// a report and is not done).
    fn act<W: World>(&mut self, world: &mut W, out: &mut Vec<Vec<u8>>)
    -> Result<bool, Self::Error>;

    /// Called at the start of every round while the node works: false if it has failed
    /// (its process is gone), from which round on the run treats it as `--fail` does.
    fn alive(&mut self, _round: u32) -> bool {
        true
    }

    /// Hears one frame.
    fn hear(&mut self, frame: &[u8]) -> Result<Took, Self::Error>;

    /// True if a digest or a catch-up answer is due.
    fn pending(&mut self) -> Result<bool, Self::Error>;

    /// True if it knows every cell, counting the reports it has not taken in yet.
    fn knows_all(&mut self) -> Result<bool, Self::Error>;

    /// True once it has stopped for good.
    fn is_done(&self) -> bool;

    /// What it knows of cell `c` (as of its last start or turn).
    fn knowledge(&self, c: Cell) -> Knowledge;

    /// Marks unknown cell `c` of its map as presumed seen by a teammate
    /// ([`Robot::presume_seen`](mazeswarm_core::robot::Robot::presume_seen)); false if the
    /// node cannot be told (a robot on its own microcontroller, whose serial protocol has no
    /// such message) or the mark did not change.
    fn presume_seen(&mut self, _c: Cell) -> bool {
        false
    }

    /// Its link's counters so far.
    fn link_stats(&self) -> LinkStats;

    /// Its figures at the end of the run.
    fn summary(&mut self) -> Result<NodeSummary, Self::Error>;

    /// Seconds that [`start`](Self::start) and [`act`](Self::act) spent so far encoding the
    /// frames they put out, so that a run can count the planner's own time apart; 0 where
    /// the node cannot tell (a robot on its own microcontroller).
    fn link_secs(&self) -> f64 {
        0.0
    }
}

/// A robot in this process: core's planner and link, and the reports it has heard.
#[derive(Debug)]
pub struct LocalNode<const C: usize, const A: usize, const WORDS: usize, M> {
    robot: Robot<C, A, M>,
    link: Link<A, WORDS>,
    inbox: Vec<Report>,
    link_secs: f64,
}

impl<const C: usize, const A: usize, const WORDS: usize, M: Method<A>> LocalNode<C, A, WORDS, M> {
    /// A node of `robot` and `link`.
    pub fn new(robot: Robot<C, A, M>, link: Link<A, WORDS>) -> Self {
        LocalNode {
            robot,
            link,
            inbox: Vec::new(),
            link_secs: 0.0,
        }
    }

    /// The planner.
    pub fn robot(&self) -> &Robot<C, A, M> {
        &self.robot
    }

    /// Its known map.
    pub fn map(&self) -> &KnownMap<C> {
        self.robot.map()
    }

    fn send(&mut self, report: Option<&Report>, out: &mut Vec<Vec<u8>>) {
        let t = std::time::Instant::now();
        // The encoder fails only on an MTU the link's constructor already refused.
        let _ = self
            .link
            .send(report, self.robot.map(), |f| out.push(f.to_vec()));
        // Then what it forwards of what it heard (relays on, docs/decentralized.md §15).
        let _ = self.link.send_relay(&self.robot, |f| out.push(f.to_vec()));
        self.link_secs += t.elapsed().as_secs_f64();
    }
}

impl<const C: usize, const A: usize, const WORDS: usize, M: Method<A>> Node<C>
    for LocalNode<C, A, WORDS, M>
{
    type Error = core::convert::Infallible;

    fn start<Wd: World>(
        &mut self,
        world: &mut Wd,
        out: &mut Vec<Vec<u8>>,
    ) -> Result<(), Self::Error> {
        if let Ok(rep) = self.robot.start(world) {
            self.send(Some(&rep), out);
        }
        Ok(())
    }

    fn catch_up(&mut self) -> Result<(u32, Cell), Self::Error> {
        let heard = std::mem::take(&mut self.inbox);
        self.robot.catch_up(&heard);
        Ok((self.robot.ended_round(), self.robot.goal()))
    }

    fn act<Wd: World>(
        &mut self,
        world: &mut Wd,
        out: &mut Vec<Vec<u8>>,
    ) -> Result<bool, Self::Error> {
        // A refused move is the robot's own business; `act` fails only with the world.
        let rep = self.robot.act(world).unwrap_or_default();
        if rep.is_some() || self.link.has_pending(self.robot.map()) {
            self.send(rep.as_ref(), out);
        }
        Ok(rep.is_some_and(|r| !r.done))
    }

    fn hear(&mut self, frame: &[u8]) -> Result<Took, Self::Error> {
        Ok(match self.link.receive(frame, &mut self.robot) {
            Heard::Report(r) => {
                self.inbox.push(r);
                Took::Report
            }
            Heard::Learned(n) => Took::Learned(n),
            Heard::Nothing => Took::Nothing,
            Heard::Dropped(_) => Took::Rejected,
        })
    }

    fn pending(&mut self) -> Result<bool, Self::Error> {
        Ok(self.link.has_pending(self.robot.map()))
    }

    fn knows_all(&mut self) -> Result<bool, Self::Error> {
        Ok(self.robot.knows_all(&self.inbox))
    }

    fn is_done(&self) -> bool {
        self.robot.is_done()
    }

    fn knowledge(&self, c: Cell) -> Knowledge {
        self.robot.map().knowledge(c)
    }

    fn presume_seen(&mut self, c: Cell) -> bool {
        self.robot.presume_seen(c)
    }

    fn link_stats(&self) -> LinkStats {
        *self.link.stats()
    }

    fn link_secs(&self) -> f64 {
        self.link_secs
    }

    fn summary(&mut self) -> Result<NodeSummary, Self::Error> {
        let s = self.robot.stats();
        Ok(NodeSummary {
            rounds: self.robot.replica().rounds(),
            stop: self.robot.stop_reason(),
            cycles_broken: self.robot.replica().cycles_broken(),
            lapses: s.lapses,
            bumps: s.bumps,
        })
    }
}
