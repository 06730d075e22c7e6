//! The replica's door into the round loop: what a robot's [`Robot`](crate::robot::Robot)
//! does to its copy of the team that a team planner never needs. A replica learns its
//! teammates' turns from their reports instead of planning them, so it is told of turns
//! ([`Explorer::step_reported`]), cells, positions, goals and zones that happened elsewhere
//! (docs/decentralized.md §4). Crate-private: only the robot opens this door.

use crate::grid::{Cell, Dir, Terrain};
use crate::map::KnownMapView;
use crate::methods::Method;
use crate::methods::nf::nearest;
use crate::patch::Patch;
use crate::search::{Blocking, Layout, PathRule};
use crate::sense::{AgentId, World, sense};

use super::{Explorer, NoWorld, Step, Turn};

impl<const CELLS: usize, const AGENTS: usize, M: Method<AGENTS, S>, S: Layout>
    Explorer<CELLS, AGENTS, M, S>
{
    /// The initial goal assignment without the initial sensing: what [`begin`](Self::begin)
    /// does once every agent has sensed. For a robot's replica of its team
    /// ([`crate::robot::Robot`]), whose map holds its own first view
    /// ([`sense_agent`](Self::sense_agent)) and its teammates' reported ones
    /// ([`learn_reported`](Self::learn_reported)). Does nothing once begun.
    pub(crate) fn begin_known(&mut self) {
        if self.begun {
            return;
        }
        self.method
            .assign(&mut self.team, &mut self.bfs.view(), true);
        self.begun = true;
    }

    /// The next agent's turn ([`next_agent`](Self::next_agent)) happened elsewhere: the agent
    /// planned it itself and reported it. `Some((to, learned))`: it is now at `to` (its cell:
    /// it stayed) and learned `learned`; `None`: nothing was heard of this turn, so the agent
    /// stayed and learned nothing as far as this explorer knows, and the round is not idle
    /// (docs/decentralized.md). Everything else is [`step_agent`](Self::step_agent)'s own
    /// bookkeeping: the checks and the method's `begin_round` at the start of a round, rounds,
    /// cost, occupancy, the give-way rule of a broken cycle, and after the last agent the
    /// assignment, the idle rule and the cycle watch. `replan`: also call the method's
    /// `next_cell` for the agent and ignore its answer, for a method that draws from a random
    /// source there (cu_mnm), so that the source advances as on the planner of the whole team.
    pub(crate) fn step_reported(&mut self, report: Option<(Cell, &Patch)>, replan: bool) -> Step {
        let turn = match report {
            Some((to, learned)) => Turn::Reported {
                to: Some(to),
                learned,
                replan,
            },
            None => Turn::Reported {
                to: None,
                learned: &Patch::EMPTY,
                replan,
            },
        };
        match self.turn(&mut NoWorld, turn) {
            Ok(step) => step,
            Err(never) => match never {},
        }
    }

    /// Agent `agent` senses from where it stands and the map takes what it sees, outside any
    /// turn: a robot's own first view, before [`begin_known`](Self::begin_known).
    pub(crate) fn sense_agent<W: World>(
        &mut self,
        world: &mut W,
        agent: AgentId,
    ) -> Result<(), W::Error> {
        match self.team.pos.get(agent) {
            Some(&at) => sense(&mut self.team.map, world, agent, at, self.team.range),
            None => Ok(()),
        }
    }

    /// Merges cells learned elsewhere (a teammate's report that came late, or was relayed)
    /// outside any turn; returns how many were unknown. A round in which this teaches
    /// something is not idle.
    pub(crate) fn learn_reported(
        &mut self,
        learned: impl IntoIterator<Item = (Cell, Terrain)>,
    ) -> usize {
        let mut new = 0;
        for (c, t) in learned {
            // Only unknown cells are filled: known ones (and the ring) keep their values.
            if self.team.map.is_unknown(c) {
                new += usize::from(self.team.map.learn(c, t));
            }
        }
        self.merged_in_round |= new > 0;
        new
    }

    /// Gives robot `me` of this replica a zone (docs/decentralized.md §12): from now on its
    /// own goals are chosen among the cells nearest to the start of a robot it has heard
    /// ([`zone_hear`](Self::zone_hear)), its own to begin with, while such cells remain
    /// reachable. Call it before the first assignment, while every agent is at its start.
    pub(crate) fn set_zone(&mut self, me: AgentId) {
        self.team.zone = u8::try_from(me)
            .ok()
            .filter(|&m| m < 64)
            .map(|m| crate::team::Zone {
                heard: 1u64 << m,
                starts: self.team.pos.clone(),
                me: m,
            });
    }

    /// Adds robot `j`'s region to the zone: it has been heard.
    pub(crate) fn zone_hear(&mut self, j: AgentId) {
        if let Some(z) = &mut self.team.zone {
            if j < 64 {
                z.heard |= 1u64 << j;
            }
        }
    }

    /// Overwrites what this explorer holds of `agent`: its position, goal and whether it
    /// works (a robot's roster: a teammate heard again, or given up). Occupancy is left to
    /// the caller ([`mark_occupied`](Self::mark_occupied)). A round in which this changes
    /// anything is not idle. False, and nothing changed, for an agent the team does not have
    /// or a cell outside the maze.
    pub(crate) fn place_agent(
        &mut self,
        agent: AgentId,
        pos: Cell,
        goal: Cell,
        active: bool,
    ) -> bool {
        let len = self.team.dims().len();
        if pos.index() >= len || goal.index() >= len {
            return false;
        }
        let team = &mut self.team;
        let (Some(p), Some(g), Some(a)) = (
            team.pos.get_mut(agent),
            team.goals.get_mut(agent),
            team.active.get_mut(agent),
        ) else {
            return false;
        };
        self.merged_in_round |= *p != pos || *g != goal || *a != active;
        (*p, *g, *a) = (pos, goal, active);
        if !active {
            self.set_pending(agent, None);
        }
        true
    }

    /// Which agents the coming assignments plan, bit `i` for agent `i` (agents from 64 on
    /// are always planned): `u64::MAX`, every agent, on the team planner and by default. A
    /// robot's replica plans only itself and the teammates before it whose goals it has not
    /// heard ([`TeamView::is_planned`](crate::team::TeamView::is_planned)); the others keep the goals they have, and their
    /// reports bring the goals they chose. Only a method that
    /// [`plans_in_order`](crate::methods::Properties::plans_in_order) honours it.
    pub(crate) fn set_planned(&mut self, mask: u64) {
        self.team.planned = mask;
    }

    /// Whether the round's end (the assignment, the idle rule, the cycle watch) waits for the
    /// first turn of the next round, or [`end_deferred_round`](Self::end_deferred_round),
    /// instead of following the last agent's turn at once; off by default and after a reset.
    /// For a robot's replica with a method that plans in order: deferred, the round ends in
    /// the robot's catch-up, once the goals its teammates before it chose there have been
    /// heard (see [`set_planned`](Self::set_planned)). The decisions are the same either way.
    pub(crate) fn defer_round_end(&mut self, defer: bool) {
        self.defer_round_end = defer;
        if !defer {
            self.end_deferred_round();
        }
    }

    /// Ends the round now if its last agent has played and its end was deferred.
    pub(crate) fn end_deferred_round(&mut self) {
        self.end_deferred_round_with(core::iter::empty());
    }

    /// [`end_deferred_round`](Self::end_deferred_round), with `goals` that agents chose
    /// elsewhere at this round's end, as [`set_reported_goal`](Self::set_reported_goal)
    /// sets them: after the cycle watch has taken the state the round ended in, before the
    /// assignment, so that it plans the agents `set_planned` leaves to it around them. A
    /// robot's replica takes the goals its teammates before it reported with their next
    /// turns this way.
    pub(crate) fn end_deferred_round_with(
        &mut self,
        goals: impl IntoIterator<Item = (AgentId, Cell)>,
    ) {
        if self.stop.is_none() && self.in_round && self.next_agent >= self.team.len() {
            self.end_round(goals);
        }
    }

    /// Sets `agent`'s goal to the one it reported, without marking the round as changed: a
    /// goal is the agent's own choice, which the team planner's idle rule does not count
    /// either. Also how a robot's replica takes, before the assignment at the end of a round,
    /// the goals the teammates before it chose there (see [`set_planned`](Self::set_planned)).
    /// False, and nothing changes, for an agent the team does not have, a goal outside the
    /// map, or an agent that does not work.
    pub(crate) fn set_reported_goal(&mut self, agent: AgentId, goal: Cell) -> bool {
        if goal.index() >= self.team.dims().len() || !self.team.is_active(agent) {
            return false;
        }
        self.team.set_goal(agent, goal);
        true
    }

    /// Marks or clears an agent on `cell` of the map (see [`place_agent`](Self::place_agent)).
    pub(crate) fn mark_occupied(&mut self, cell: Cell, occupied: bool) {
        self.team.map.set_occupied(cell, occupied);
    }

    /// A robot's endgame (docs/decentralized.md §16), once this replica has stopped: the
    /// first step of `agent` toward the nearest cell that `accept` takes on the map (the
    /// smallest in row-major order among the nearest), or toward `target` if given, on the
    /// grid where `blocking` says whether agents block; `(step, goal)`, `None` if no such cell
    /// is reachable or the agent stands on it.
    pub(crate) fn endgame_step(
        &mut self,
        agent: AgentId,
        blocking: Blocking,
        target: Option<Cell>,
        accept: impl Fn(&KnownMapView, Cell) -> bool,
    ) -> Option<(Cell, Cell)> {
        let at = *self.team.pos.get(agent)?;
        let map: &KnownMapView = &self.team.map;
        let mut bfs = self.bfs.view();
        let (goal, d) = match target {
            Some(t) => (t, bfs.run_to(map, at, blocking, t)?),
            None => {
                let near = nearest(map, &mut bfs, at, blocking, |c| accept(map, c))?;
                (near.first, near.distance)
            }
        };
        let step = bfs.first_step_from(&map.dims(), goal, d, PathRule::Snew)?;
        Some((step, goal))
    }

    /// Agent `agent` drives to its neighbour `to` through `world` outside any turn (a
    /// robot's endgame, after its replica has stopped) and senses there; a move the world
    /// refuses is its error, and the agent stays.
    pub(crate) fn drive_agent<W: World>(
        &mut self,
        world: &mut W,
        agent: AgentId,
        to: Cell,
    ) -> Result<(), W::Error> {
        let dims = self.team.dims();
        let Some(&from) = self.team.pos.get(agent) else {
            return Ok(());
        };
        let Some(dir) = Dir::between(&dims, from, to) else {
            return Ok(());
        };
        world.drive(agent, from, dir)?;
        self.team.map.set_occupied(from, false);
        self.team.map.set_occupied(to, true);
        if let Some(p) = self.team.pos.get_mut(agent) {
            *p = to;
        }
        self.cost += 1;
        sense(&mut self.team.map, world, agent, to, self.team.range)
    }

    /// Marks or clears an unknown `cell` of the map as presumed seen by a teammate
    /// ([`set_presumed_seen`](crate::map::KnownMapView::set_presumed_seen)); true if the mark
    /// changed. Decisions change only where the method reads the mark (cu_new prefers the
    /// other unknown cells).
    pub(crate) fn presume_seen(&mut self, cell: Cell, seen: bool) -> bool {
        self.team.map.set_presumed_seen(cell, seen)
    }
}

#[cfg(test)]
mod tests {
    use crate::grid::Grid;
    use crate::methods::CuNew;
    use crate::{Config, Explorer};

    #[test]
    fn agents_the_team_does_not_have_are_not_placed() {
        let world: Grid<64> =
            Grid::from_ascii("#######\n#.....#\n#.###.#\n#.....#\n#######").unwrap();
        let d = world.dims();
        let starts = [d.cell(1, 1).unwrap(), d.cell(3, 5).unwrap()];
        let mut ex: Explorer<64, 2, CuNew> =
            Explorer::new(&world, &starts, CuNew::default(), Config::default()).unwrap();
        let c = d.cell(1, 2).unwrap();
        for agent in [2, 3, usize::MAX] {
            assert!(!ex.place_agent(agent, c, c, true));
            assert!(!ex.set_reported_goal(agent, c));
        }
        assert_eq!(ex.positions(), &starts);
        assert!(ex.place_agent(1, c, c, true));
        assert_eq!(ex.positions()[1], c);
    }
}
