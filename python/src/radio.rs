//! The environment's radio: with a comm range every robot's map is what it sensed plus what
//! it decoded from the frames it heard, through the radio planner's own parts — core's
//! [`Link`] turns each robot's turn (its position and the cells its sensing added) into a
//! [`Report`] sent as wire frames of at most the MTU, with the digest and catch-up
//! exchange, and the host's air ([`Channel`], `mazeswarm_sim::air::Air`) decides who hears
//! each frame (range, model) and loses frames with the loss probability.
//!
//! A robot of the environment does not plan (its policy moves it), so it is not core's
//! `Robot`: it is an [`Ear`] (its map and round, which the link merges cells into) with its
//! link. What it hears is merged into its map at once, so the observation after a round
//! holds every frame that reached the robot in that round.

use mazeswarm_core::grid::{Dir, Grid, Terrain};
use mazeswarm_core::map::{KnownMap, KnownMapView};
use mazeswarm_core::patch::Patch;
use mazeswarm_core::robot::{Heard, Link, LinkStats, Listener, Report};
use mazeswarm_core::sense::free_run;
use mazeswarm_core::{Cell, Knowledge, World};
use mazeswarm_sim::air::{AirStats, Channel, Comm};
use mazeswarm_sim::node::{Node, NodeSummary, Took};

/// What a robot sees from `at` with view range `range` on `truth`: the cells core's `sense`
/// learns there (its own cell, the free cells along every ray, the wall that ends a ray), as
/// a patch (a view range of at most `MAX_VIEW_RANGE` fits one).
pub fn view_patch<const C: usize>(truth: &Grid<C>, at: Cell, range: u8) -> Patch {
    let dims = truth.dims();
    let mut p = Patch::around(dims, at);
    p.insert(at, Terrain::Free);
    for dir in Dir::RAYS {
        let free = usize::from(free_run(truth, at, dir, range));
        for k in 1..=free {
            if let Some(c) = dims.offset(at, dir, k) {
                p.insert(c, Terrain::Free);
            }
        }
        if free < usize::from(range) {
            if let Some(c) = dims.offset(at, dir, free + 1) {
                p.insert(c, Terrain::Wall);
            }
        }
    }
    p
}

/// A robot as its link sees it: its map and the round it is in.
pub struct Ear<const C: usize> {
    /// What it sensed and decoded.
    pub map: KnownMap<C>,
    /// The round being played (0: the first views from the starts).
    pub round: u32,
}

impl<const C: usize> Listener for Ear<C> {
    fn round(&self) -> u32 {
        self.round
    }

    fn map(&self) -> &KnownMapView {
        self.map.as_view()
    }

    fn learn_cells(&mut self, cells: &[(Cell, Terrain)]) -> usize {
        cells.iter().filter(|&&(c, t)| self.map.learn(c, t)).count()
    }
}

/// One robot of an environment with a radio: its map and its link, and what it last heard
/// of each teammate.
pub struct Talker<const C: usize, const A: usize, const W: usize> {
    /// Its map and round.
    pub ear: Ear<C>,
    link: Link<A, W>,
    /// `(position, round)` of the latest report heard from each robot (its own: itself).
    pub heard: Vec<Option<(Cell, u32)>>,
}

impl<const C: usize, const A: usize, const W: usize> Talker<C, A, W> {
    /// Robot `me` of `team` on `map` (fresh), frames of at most `mtu` bytes.
    pub fn new(me: usize, team: usize, mtu: usize, map: KnownMap<C>) -> Result<Self, String> {
        let dims = map.dims();
        let link = Link::new(me, team, mtu, dims).ok_or_else(|| {
            format!(
                "no radio link for {team} robots with an MTU of {mtu} on a {}x{} map",
                dims.rows(),
                dims.cols()
            )
        })?;
        Ok(Talker {
            ear: Ear { map, round: 0 },
            link,
            heard: vec![None; team],
        })
    }

    /// Sends `report` (and whatever the catch-up exchange has due) as frames into `out`.
    pub fn send(&mut self, report: &Report, out: &mut Vec<Vec<u8>>) {
        // The encoder fails only on an MTU the link's constructor already refused.
        let _ = self.link.send(Some(report), self.ear.map.as_view(), |f| {
            out.push(f.to_vec())
        });
    }
}

/// The robots are moved by the environment, which calls only [`Node::hear`] (through the
/// air) and the link's counters; the run loop's turn methods do nothing here.
impl<const C: usize, const A: usize, const W: usize> Node<C> for Talker<C, A, W> {
    type Error = core::convert::Infallible;

    fn start<Wd: World>(&mut self, _: &mut Wd, _: &mut Vec<Vec<u8>>) -> Result<(), Self::Error> {
        Ok(())
    }

    fn catch_up(&mut self) -> Result<(u32, Cell), Self::Error> {
        Ok((self.ear.round, Cell::default()))
    }

    fn act<Wd: World>(&mut self, _: &mut Wd, _: &mut Vec<Vec<u8>>) -> Result<bool, Self::Error> {
        Ok(false)
    }

    fn hear(&mut self, frame: &[u8]) -> Result<Took, Self::Error> {
        Ok(match self.link.receive(frame, &mut self.ear) {
            Heard::Report(r) => {
                for (c, t) in r.learned.iter() {
                    self.ear.map.learn(c, t);
                }
                if let Some(h) = self.heard.get_mut(r.sender) {
                    if h.is_none_or(|(_, round)| round <= r.round) {
                        *h = Some((r.pos, r.round));
                    }
                }
                Took::Report
            }
            Heard::Learned(n) => Took::Learned(n),
            Heard::Nothing => Took::Nothing,
            Heard::Dropped(_) => Took::Rejected,
        })
    }

    fn pending(&mut self) -> Result<bool, Self::Error> {
        Ok(self.link.has_pending(self.ear.map.as_view()))
    }

    fn knows_all(&mut self) -> Result<bool, Self::Error> {
        Ok(self.ear.map.is_complete())
    }

    fn is_done(&self) -> bool {
        false
    }

    fn knowledge(&self, c: Cell) -> Knowledge {
        self.ear.map.knowledge(c)
    }

    fn link_stats(&self) -> LinkStats {
        *self.link.stats()
    }

    fn summary(&mut self) -> Result<NodeSummary, Self::Error> {
        Ok(NodeSummary::default())
    }
}

/// The robots' links and the air of one episode.
pub struct Radio<const C: usize, const A: usize, const W: usize> {
    /// Robot i's map and link.
    pub robots: Vec<Talker<C, A, W>>,
    air: Channel,
    frames: Vec<Vec<u8>>,
    deaf: Vec<bool>,
}

impl<const C: usize, const A: usize, const W: usize> Radio<C, A, W> {
    /// The radio of an episode of `team` robots on maps like `fresh`, seeded by `seed`.
    pub fn new(
        comm: Comm,
        loss: f64,
        seed: u64,
        team: usize,
        fresh: &KnownMap<C>,
    ) -> Result<Self, String> {
        let robots = (0..team)
            .map(|i| Talker::new(i, team, comm.mtu, fresh.clone()))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Radio {
            robots,
            air: Channel::new(comm, loss, seed),
            frames: Vec::new(),
            deaf: vec![false; team],
        })
    }

    /// Every robot is now in round `round`.
    pub fn begin_round(&mut self, round: u32) {
        for r in &mut self.robots {
            r.ear.round = round;
        }
    }

    /// Robot `i`, at `pos[i]`, has just sensed `learned` in its turn of the current round:
    /// its report goes out as frames, and every robot that hears them takes them in.
    pub fn report(&mut self, truth: &Grid<C>, i: usize, learned: Patch, pos: &[Cell]) {
        let Some(me) = self.robots.get_mut(i) else {
            return;
        };
        let at = pos[i];
        let report = Report {
            sender: i,
            round: me.ear.round,
            pos: at,
            // The environment's robots have no goals: their own cell, as HEDAC's.
            goal: at,
            done: false,
            learned,
        };
        me.heard[i] = Some((at, me.ear.round));
        self.frames.clear();
        let before = *me.link.stats();
        me.send(&report, &mut self.frames);
        let after = *me.link.stats();
        let Ok(()) = self.air.carry(
            truth,
            i,
            &self.frames,
            (before, after),
            &mut self.robots,
            pos,
            &self.deaf,
        );
    }

    /// What the air carried in this episode.
    pub fn stats(&self) -> AirStats {
        self.air.stats()
    }
}
