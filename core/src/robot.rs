//! One robot's own planner, for a team without a central planner (docs/decentralized.md).
//!
//! A [`Robot`] holds a *replica* of the team's [`Explorer`] as this robot knows it: its own
//! map, its own position and goal, and its teammates where they last reported themselves. It
//! plays its own turns with the method, and its teammates' turns from their [`Report`]s, in
//! the model's order, so with every report delivered each robot decides exactly as the planner
//! of the whole team would. A roster keeps when each teammate was last heard; one not heard
//! for [`RobotConfig::expiry`] rounds stops blocking cells and holding its goal until it is
//! heard again.
//!
//! ```
//! use mazeswarm_core::robot::{Robot, RobotConfig};
//! use mazeswarm_core::{Config, Grid, methods::Nf};
//! let mut world: Grid<49> = Grid::from_ascii(
//!     "#######\n#.....#\n#.###.#\n#.....#\n#.#.#.#\n#.....#\n#######").unwrap();
//! let d = world.dims();
//! let starts = [d.cell(1, 1).unwrap()];
//! let mut robot: Robot<49, 1, Nf> =
//!     Robot::new(d, &starts, 0, Nf, Config::default(), RobotConfig::default()).unwrap();
//! let Ok(_first) = robot.start(&mut world);
//! while !robot.is_done() {
//!     let Ok(_report) = robot.turn(&[], &mut world);
//! }
//! assert!(robot.map().is_complete());
//! ```

pub mod link;
pub mod message;
pub mod relay;

use core::num::NonZeroUsize;

use heapless::Vec;

pub use crate::patch::Patch;
pub use crate::patch::{MAX_LEARNED, MAX_VIEW_RANGE};
pub use link::{Heard, Link, LinkStats, Listener};
pub use message::Report;
pub use relay::RelayPolicy;

use crate::error::SetupError;
use crate::explorer::{Config, Explorer, Step, StopReason};
use crate::grid::{Cell, Dims, Dir, Terrain};
use crate::map::{Knowledge, KnownMap, KnownMapView};
use crate::methods::Method;
use crate::search::{Blocking, Width};
use crate::sense::{AgentId, World};

/// Turns a robot in its endgame waits behind a cell a teammate holds, or next to the
/// teammate it carries its map to, before it moves on (docs/decentralized.md §16).
const MULE_WAIT: u8 = 3;

/// Turns without a move after which a robot in its endgame gives up the teammate it goes to.
const GIVE_UP: u8 = 8;

/// Turns without a move after which it gives up the unknown cells it goes for.
const GIVE_UP_EXPLORING: u8 = 24;

/// True if a robot standing on `c` blocks no way between its free neighbours: they are
/// connected through the ring of eight cells around it (one run of free cells that holds
/// every free orthogonal neighbour). A dead end, a room's cell or its corner is clear; a
/// corridor, a crossing or a dead end's mouth is not.
fn is_clear(map: &KnownMapView, c: Cell) -> bool {
    let dims = map.dims();
    // The ring, clockwise from north; even positions are the orthogonal neighbours.
    const RING: [Dir; 8] = [
        Dir::N,
        Dir::NE,
        Dir::E,
        Dir::SE,
        Dir::S,
        Dir::SW,
        Dir::W,
        Dir::NW,
    ];
    let free = |d: Dir| {
        dims.step(c, d)
            .is_some_and(|x| map.knowledge(x) == Knowledge::Free)
    };
    let f = RING.map(free);
    // Walk the ring from a cell that is not free, closing each run of free cells at the
    // next one that is not; a ring all free is one run.
    let Some(s) = f.iter().position(|&x| !x) else {
        return true;
    };
    let (mut runs, mut orth) = (0u8, false);
    for k in 1..=8 {
        let i = (s + k) % 8;
        if f.get(i).copied().unwrap_or(false) {
            orth |= i % 2 == 0;
        } else {
            runs += u8::from(orth);
            orth = false;
        }
    }
    runs <= 1
}

/// Rounds without a report after which a teammate's claims lapse, by default.
pub const DEFAULT_EXPIRY: u32 = 10;

/// Settings of a robot's planner beyond the explorer's [`Config`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub struct RobotConfig {
    /// A teammate not heard from for this many rounds (its last report is `expiry` or more
    /// rounds older than the turn at hand) no longer blocks cells and no longer holds its
    /// goal, until it is heard again. At least 1.
    pub expiry: u32,
    /// Zones (docs/decentralized.md §12): the robot chooses its own goals among the cells
    /// nearest to its start or to the start of a robot whose first view (round 0) it heard,
    /// as long as it has such cells to choose, then anywhere. With perfect communication
    /// every robot hears every first view before the first assignment, so zones change
    /// nothing. Off by default. A robot uses zones only while they pay for its team's
    /// density ([`zones_pay`]): not in large teams, whose zones are a few cells each
    /// (docs/decentralized.md §17).
    pub zones: bool,
    /// The robot goes on after a stop of its replica that the team planner would make with
    /// the same news (`stuck`, `stalled` or `no_progress` with an exact view, for example two
    /// robots in range that block each other's only way): it keeps exploring the unknown
    /// cells it can reach, and the lower index yields (docs/decentralized.md §17). On by
    /// default; a perfect radio turns it off, so that the robots decide exactly as the team
    /// planner, stops included.
    pub finish: bool,
}

impl Default for RobotConfig {
    fn default() -> Self {
        RobotConfig {
            expiry: DEFAULT_EXPIRY,
            zones: false,
            finish: true,
        }
    }
}

impl RobotConfig {
    /// The default settings with claims lapsing after `expiry` rounds (at least 1).
    pub const fn with_expiry(expiry: u32) -> Self {
        RobotConfig {
            expiry: if expiry == 0 { 1 } else { expiry },
            zones: false,
            finish: true,
        }
    }

    /// These settings with zones on or off.
    pub const fn with_zones(self, zones: bool) -> Self {
        RobotConfig { zones, ..self }
    }

    /// These settings with [`finish`](Self::finish) on or off.
    pub const fn with_finish(self, finish: bool) -> Self {
        RobotConfig { finish, ..self }
    }
}

/// Teams larger than this use no zones ([`RobotConfig::zones`], [`zones_pay`]).
pub const ZONES_MAX_AGENTS: usize = 8;

/// True if zones pay for a team of `agents` robots on a maze of `dims`: what a robot knows
/// before it starts (docs/decentralized.md §17, chosen on pilot seeds).
pub const fn zones_pay(_dims: Dims, agents: usize) -> bool {
    agents <= ZONES_MAX_AGENTS
}

/// What a robot makes of a teammate.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Standing {
    /// Heard recently enough: it works, blocks its cell and holds its goal.
    Heard,
    /// Not heard for the expiry: treated like a failed robot that does not block, until it
    /// is heard again.
    Lapsed,
    /// It said it stopped for good: a robot that stays where it is as an obstacle.
    Done,
}

/// A teammate as last heard.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Mate {
    /// The round of its latest report (0: its start, known from the setup).
    pub heard: u32,
    /// Where it said it was.
    pub pos: Cell,
    /// The goal it said it followed.
    pub goal: Cell,
    /// What this robot makes of it.
    pub standing: Standing,
}

/// Counters of one robot's radio and turns.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RobotStats {
    /// Reports sent (one per turn, the first view and the final one included).
    pub reports_sent: u32,
    /// Cells carried by the reports sent.
    pub cells_sent: u32,
    /// Reports taken in (from teammates; duplicates and its own ignored).
    pub reports_heard: u32,
    /// Turns in which a teammate's turn went unheard.
    pub turns_unheard: u32,
    /// Times a teammate's claims lapsed.
    pub lapses: u32,
    /// Own moves the world refused (a robot in the way that this one did not know of).
    pub bumps: u32,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Phase {
    /// Not started: [`Robot::start`] first.
    New,
    /// Its first view is sent; the first catch-up makes the initial assignment.
    Started,
    /// Playing rounds.
    Running,
    /// Its replica has stopped, but the robot still acts (docs/decentralized.md §16): it
    /// explores what it can still reach, carries its map to teammates it believes behind,
    /// and leaves corridors before it parks.
    Endgame,
    /// Its final report is sent: it only listens.
    Silent,
}

/// One robot's planner: robot `me` of a team of at most `AGENTS` on a maze of at most `CELLS`
/// cells, with method `M`, its searches at width `S` (as its replica's, an `Explorer`: `u8`
/// on maps of at most 255 cells halves the search scratch).
#[derive(Clone, Debug)]
pub struct Robot<const CELLS: usize, const AGENTS: usize, M, S: Width = u16> {
    me: AgentId,
    replica: Explorer<CELLS, AGENTS, M, S>,
    roster: Vec<Mate, AGENTS>,
    expiry: u32,
    replan: bool,
    /// The round of this robot's next own turn.
    round: u32,
    phase: Phase,
    stats: RobotStats,
    /// The endgame's state (§16).
    end: End,
}

/// What a robot's endgame (docs/decentralized.md §16, §17) keeps: 16 bytes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct End {
    /// Teammates whose last reported cell it has gone to (bit `j`), given up as targets.
    visited: u64,
    /// Turns in a row it waited behind a cell held by a teammate, or stood next to its target.
    waits: u8,
    /// Its final report is sent: its reports are final ones from now on.
    final_sent: bool,
    /// It has nothing left to do: it stays where it is, only listens and answers.
    parked: bool,
    /// It no longer goes for cells it does not know (blocked for too long).
    gave_up: bool,
    /// What it goes for: a teammate's index, [`EXPLORE`] or [`PARK`].
    aim: u8,
    /// Turns spent on that aim (without learning a cell).
    turns: u16,
    /// [`RobotConfig::finish`].
    finish: bool,
}

/// [`End::aim`]: unknown cells.
const EXPLORE: u8 = 254;
/// [`End::aim`]: a clear cell to park on.
const PARK: u8 = 255;

/// A robot's world seen through its own turn: the link of a central planner does not exist
/// (every reading is the robot's own), and a refused move is remembered.
struct Own<'a, W> {
    inner: &'a mut W,
    /// The cell a refused move went for.
    refused: Option<Cell>,
    dims: Dims,
}

impl<W: World> World for Own<'_, W> {
    type Error = W::Error;

    fn look(&mut self, agent: AgentId, from: Cell, dir: Dir, range: u8) -> Result<u8, W::Error> {
        self.inner.look(agent, from, dir, range)
    }

    fn drive(&mut self, agent: AgentId, from: Cell, dir: Dir) -> Result<(), W::Error> {
        let r = self.inner.drive(agent, from, dir);
        if r.is_err() {
            self.refused = self.dims.step(from, dir);
        }
        r
    }
}

/// Which cells of a small square around a robot were unknown before its turn: what it newly
/// learns in the turn is the difference (sensing reaches at most `R` cells from a cell at
/// most one step away).
struct Unknowns {
    top: usize,
    left: usize,
    side: NonZeroUsize,
    bits: u128,
}

impl Unknowns {
    fn around(map: &KnownMapView, at: Cell, radius: usize) -> Self {
        let dims = map.dims();
        let (r, c) = dims.coords(at);
        let (top, left) = (r.saturating_sub(radius), c.saturating_sub(radius));
        let side = NonZeroUsize::MIN.saturating_add(2 * radius);
        let mut bits = 0u128;
        let mut k = 0;
        for row in top..top + side.get() {
            for col in left..left + side.get() {
                if dims.cell(row, col).is_some_and(|cell| map.is_unknown(cell)) {
                    bits |= 1 << k;
                }
                k += 1;
            }
        }
        Unknowns {
            top,
            left,
            side,
            bits,
        }
    }

    /// The cells of the square that were unknown and are known now, with their value.
    fn learned(&self, map: &KnownMapView) -> Patch {
        let dims = map.dims();
        let mut out = Patch::at(dims, self.top, self.left);
        let mut rest = self.bits;
        while rest != 0 {
            let k = rest.trailing_zeros() as usize;
            rest &= rest - 1;
            // Divisions by a `NonZeroUsize`: no division-by-zero check.
            let Some(cell) = dims.cell(self.top + k / self.side, self.left + k % self.side) else {
                continue;
            };
            let t = match map.knowledge(cell) {
                Knowledge::Unknown => continue,
                Knowledge::Free => Terrain::Free,
                Knowledge::Wall => Terrain::Wall,
            };
            // The square has a side of at most 2 * (MAX_VIEW_RANGE + 1) + 1: the patch's.
            let _ = out.insert(cell, t);
        }
        out
    }
}

impl<const CELLS: usize, const AGENTS: usize, M: Method<AGENTS, S>, S: Width>
    Robot<CELLS, AGENTS, M, S>
{
    /// The planner of robot `me` of a team starting at `starts` on a maze of `dims` (what a
    /// robot knows before it starts: the maze's size and where everyone starts).
    pub fn new(
        dims: Dims,
        starts: &[Cell],
        me: AgentId,
        method: M,
        config: Config,
        robot: RobotConfig,
    ) -> Result<Self, SetupError> {
        let mut r = Self::idle(method);
        r.reset(dims, starts, me, config, robot)?;
        Ok(r)
    }

    /// A planner with no exploration yet: [`reset`](Self::reset) it before it starts.
    /// `const`, so that a firmware can build it in place (as [`Explorer::idle`]) instead of
    /// moving a `Result` of it around.
    pub const fn idle(method: M) -> Self {
        Robot {
            me: 0,
            replica: Explorer::idle(method),
            roster: Vec::new(),
            expiry: DEFAULT_EXPIRY,
            replan: false,
            round: 0,
            phase: Phase::New,
            stats: RobotStats {
                reports_sent: 0,
                cells_sent: 0,
                reports_heard: 0,
                turns_unheard: 0,
                lapses: 0,
                bumps: 0,
            },
            end: End {
                visited: 0,
                waits: 0,
                final_sent: false,
                parked: false,
                gave_up: false,
                aim: PARK,
                turns: 0,
                finish: true,
            },
        }
    }

    /// Makes this the planner of robot `me` of a team starting at `starts` on a maze of
    /// `dims`, in place, keeping its method; as [`new`](Self::new).
    pub fn reset(
        &mut self,
        dims: Dims,
        starts: &[Cell],
        me: AgentId,
        config: Config,
        robot: RobotConfig,
    ) -> Result<(), SetupError> {
        if config.view_range > MAX_VIEW_RANGE {
            return Err(SetupError::ViewRange {
                range: config.view_range,
                max: usize::from(MAX_VIEW_RANGE),
            });
        }
        self.replan = self.replica.method().properties().replans_every_turn;
        self.replica.reset_blind(dims, starts, config)?;
        if robot.zones && zones_pay(dims, starts.len()) {
            self.replica.set_zone(me);
        }
        if me >= starts.len() {
            return Err(SetupError::NoSuchRobot {
                robot: me,
                agents: starts.len(),
            });
        }
        self.roster.clear();
        for &c in starts {
            // Capacity was checked by the explorer.
            let _ = self.roster.push(Mate {
                heard: 0,
                pos: c,
                goal: c,
                standing: Standing::Heard,
            });
        }
        // With a method that plans in order, the replica ends each round in the robot's
        // catch-up, once the goals its teammates before it chose there have come with their
        // reports (docs/decentralized.md §4).
        self.replica
            .defer_round_end(self.replica.method().properties().plans_in_order);
        self.me = me;
        self.expiry = robot.expiry.max(1);
        self.round = 0;
        self.phase = Phase::New;
        self.stats = RobotStats::default();
        self.end = End {
            visited: 0,
            waits: 0,
            final_sent: false,
            parked: false,
            gave_up: false,
            aim: PARK,
            turns: 0,
            finish: robot.finish,
        };
        Ok(())
    }

    /// The robot's first view: it senses from its start and returns the report of round 0
    /// to broadcast. Every robot starts before any robot takes its first turn. Nothing
    /// (an empty report) if called again.
    // Not inlined: a firmware holds the robot, its link and its inbox in one frame, which
    // would otherwise also hold the locals of every turn's step at once (robot.ram_total).
    #[inline(never)]
    pub fn start<W: World>(&mut self, world: &mut W) -> Result<Report, W::Error> {
        let at = self.position();
        if self.phase != Phase::New {
            return Ok(self.report(at, Patch::EMPTY, false));
        }
        let before = Unknowns::around(self.replica.map(), at, usize::from(self.view_range()));
        self.replica.sense_agent(world, self.me)?;
        let learned = before.learned(self.replica.map());
        let report = self.report(at, learned, false);
        self.phase = Phase::Started;
        self.round = 1;
        Ok(report)
    }

    /// Processes what this robot has heard since its last turn, in the model's order
    /// (docs/decentralized.md §3): late reports first (their cells and positions), then its
    /// teammates' turns since its own last one — those after it of the previous round, which
    /// ends that round on the replica (the method's assignment), then those before it of this
    /// round — each from its report, or as "stayed, learned nothing" if none came. Once the
    /// robot is done it still takes in what it hears.
    // Not inlined: a firmware holds the robot, its link and its inbox in one frame, which
    // would otherwise also hold the locals of every turn's step at once (robot.ram_total).
    #[inline(never)]
    pub fn catch_up(&mut self, inbox: &[Report]) {
        if self.phase == Phase::New {
            return;
        }
        // Reports that are not one of the turns to play now, in canonical order.
        let mut last: Option<(u32, AgentId, usize)> = None;
        while let Some((k, rep)) = inbox
            .iter()
            .enumerate()
            .filter(|&(k, r)| self.is_teammate(r.sender) && !self.plays(r, inbox, k))
            .filter(|&(k, r)| last.is_none_or(|l| (r.round, r.sender, k) > l))
            .min_by_key(|&(k, r)| (r.round, r.sender, k))
        {
            last = Some((rep.round, rep.sender, k));
            self.absorb(rep);
        }
        // With a method that plans in order, the replica takes the goals that the teammates
        // before this robot chose at the end of the last round (or in the initial
        // assignment) and plans only its own.
        self.plan_alone(inbox);
        if self.phase == Phase::Started {
            for (j, goal) in self.chosen_before(inbox) {
                let _ = self.replica.set_reported_goal(j, goal);
            }
            self.replica.begin_known();
            self.phase = Phase::Running;
        }
        if self.phase != Phase::Running {
            return;
        }
        let (me, round, agents) = (self.me, self.round, self.roster.len());
        for j in me + 1..agents {
            match round.checked_sub(1).filter(|&r| r >= 1) {
                Some(r) => self.play(inbox, r, j),
                None => break,
            }
        }
        // The last round ends here on a replica that defers it (every robot's, with a method
        // that plans in order): after the teammates' turns, with the goals those before this
        // robot chose.
        let chosen = self.chosen_before(inbox);
        self.replica.end_deferred_round_with(chosen);
        for j in 0..me {
            self.play(inbox, round, j);
        }
        self.replica.set_planned(u64::MAX);
    }

    /// Teammate `j`'s turn of `round`: from its report if it came, else unheard.
    fn play(&mut self, inbox: &[Report], round: u32, j: AgentId) {
        let rep = inbox.iter().find(|r| r.sender == j && r.round == round);
        if self.replica.stop_reason().is_some() {
            if let Some(rep) = rep {
                self.absorb(rep);
            }
            return;
        }
        match rep {
            Some(rep) => self.heard_turn(rep),
            None => self.unheard_turn(round, j),
        }
    }

    /// The robot's own turn, after [`catch_up`](Self::catch_up): it plans with the method on
    /// what it knows, moves through `world`, senses, and returns its report to broadcast. A
    /// move the world refuses is a turn spent in place. The turn in which the robot finds its
    /// planner stopped returns its final report (`done`); after that, `None`.
    // Not inlined: a firmware holds the robot, its link and its inbox in one frame, which
    // would otherwise also hold the locals of every turn's step at once (robot.ram_total).
    #[inline(never)]
    pub fn act<W: World>(&mut self, world: &mut W) -> Result<Option<Report>, W::Error> {
        if self.phase == Phase::Endgame {
            return self.endgame(world);
        }
        if self.phase != Phase::Running {
            return Ok(None);
        }
        let at = self.position();
        let goal = self.goal();
        let radius = usize::from(self.view_range()) + 1;
        let before = Unknowns::around(self.replica.map(), at, radius);
        let mut own = Own {
            inner: world,
            refused: None,
            dims: self.replica.map().dims(),
        };
        let step = match self.replica.step_agent(&mut own) {
            Ok(step) => step,
            Err(e) => {
                let Some(cell) = own.refused else {
                    return Err(e);
                };
                // Something this robot did not know of is in the way: it stays, and takes
                // the cell as held until a report says otherwise. The round is not idle.
                self.stats.bumps += 1;
                self.replica.mark_occupied(cell, true);
                self.replica.step_reported(None, false)
            }
        };
        match step {
            Step::Finished(reason) => {
                let idle = matches!(
                    reason,
                    StopReason::Stuck | StopReason::Stalled | StopReason::NoProgress
                );
                if idle && (self.end.finish || !self.view_exact()) && self.unknown_reachable() {
                    // Stuck on what may be stale news of its teammates, or on teammates in
                    // its way that it hears (the team planner's own stop): it plans again.
                    self.phase = Phase::Endgame;
                    return self.endgame(world);
                }
                let goes_on = idle || reason == StopReason::Explored;
                self.phase = if goes_on && self.open_mate() {
                    Phase::Endgame
                } else {
                    Phase::Silent
                };
                self.end.final_sent = true;
                let report = self.report(at, Patch::EMPTY, true);
                if self.phase == Phase::Endgame {
                    self.round += 1;
                }
                return Ok(Some(report));
            }
            Step::Moved { from, to, .. } => {
                self.refresh(from);
                self.refresh(to);
            }
            Step::Stayed { .. } => {}
        }
        let learned = before.learned(self.replica.map());
        let report = Report {
            goal,
            ..self.report(self.position(), learned, false)
        };
        self.round += 1;
        Ok(Some(report))
    }

    /// [`catch_up`](Self::catch_up) with `inbox`, then [`act`](Self::act).
    pub fn turn<W: World>(
        &mut self,
        inbox: &[Report],
        world: &mut W,
    ) -> Result<Option<Report>, W::Error> {
        self.catch_up(inbox);
        self.act(world)
    }

    /// True if this robot's news of every teammate is as fresh as perfect communication
    /// would make it: each was heard at its latest turn (or said it stopped, this round), none
    /// lapsed, no move of its own refused. Then a stop is the team planner's own.
    fn view_exact(&self) -> bool {
        let round = self.round;
        self.stats.bumps == 0
            && self.roster.iter().enumerate().all(|(j, m)| {
                j == self.me
                    || match m.standing {
                        Standing::Heard => m.heard.saturating_add(1) >= round,
                        Standing::Done => m.heard >= round,
                        Standing::Lapsed => false,
                    }
            })
    }

    /// Makes `aim` the endgame's aim (a teammate's index, [`EXPLORE`] or [`PARK`]),
    /// counting its turns from 0 if it is a new one; true if it was already the aim.
    fn aim(&mut self, aim: u8) -> bool {
        if self.end.aim == aim {
            return true;
        }
        self.end.aim = aim;
        self.end.turns = 0;
        false
    }

    /// True if some teammate has not said it stopped.
    fn open_mate(&self) -> bool {
        self.roster
            .iter()
            .enumerate()
            .any(|(j, m)| j != self.me && m.standing != Standing::Done)
    }

    /// True if an unknown cell is reachable from this robot on its map (walls block,
    /// robots do not).
    fn unknown_reachable(&mut self) -> bool {
        let me = self.me;
        self.replica
            .endgame_step(me, Blocking::NoAgents, None, |m, c| m.is_unknown(c))
            .is_some()
    }

    /// The teammate this robot carries its map to: the one it goes to already, or the
    /// nearest (Manhattan, then lowest index) that has not said it stopped and whose last
    /// reported cell it has not yet gone to.
    fn mule_target(&self) -> Option<(AgentId, Mate)> {
        let dims = self.replica.map().dims();
        let at = self.position();
        let open = |&(j, m): &(AgentId, Mate)| {
            j != self.me
                && m.standing != Standing::Done
                && self.end.visited & (1u64.checked_shl(j as u32).unwrap_or(0)) == 0
        };
        let aim = usize::from(self.end.aim);
        self.roster
            .get(aim)
            .map(|&m| (aim, m))
            .filter(open)
            .or_else(|| {
                self.roster
                    .iter()
                    .copied()
                    .enumerate()
                    .filter(open)
                    .min_by_key(|&(j, m)| (dims.manhattan(at, m.pos), j))
            })
    }

    /// One endgame turn (docs/decentralized.md §16): explore an unknown cell it can reach;
    /// else carry its map to a teammate it believes behind; else leave a corridor or a
    /// dead end's mouth; else park. Its reports are final ones once it has nothing of its
    /// own left to explore.
    fn endgame<W: World>(&mut self, world: &mut W) -> Result<Option<Report>, W::Error> {
        let me = self.me;
        let at = self.position();
        let dims = self.replica.map().dims();
        let unknown = |m: &KnownMapView, c: Cell| m.is_unknown(c);
        // Turns for one aim (an unknown cell, a teammate, a clear cell) before it gives it
        // up: twice the way across the maze.
        let budget = u16::try_from(2 * (dims.rows() + dims.cols())).unwrap_or(u16::MAX);
        if self.end.waits >= GIVE_UP_EXPLORING
            || (self.end.aim == EXPLORE && self.end.turns >= budget)
        {
            // Blocked for long on its way to what it does not know: what it lacks is out of
            // its reach while the robots in the way stay; it carries what it has instead.
            self.end.gave_up = true;
            self.end.waits = 0;
        }
        let mut plan = None;
        if !self.end.gave_up {
            plan = self
                .replica
                .endgame_step(me, Blocking::Agents, None, unknown)
                .or_else(|| {
                    self.replica
                        .endgame_step(me, Blocking::NoAgents, None, unknown)
                });
            if plan.is_some() {
                self.aim(EXPLORE);
            }
        }
        let exploring = plan.is_some();
        let mut near = false;
        while plan.is_none() {
            let Some((j, mate)) = self.mule_target() else {
                break;
            };
            self.aim(j as u8);
            let step = self
                .replica
                .endgame_step(me, Blocking::NoAgents, Some(mate.pos), |_, _| false);
            near = dims.manhattan(at, mate.pos) <= 1;
            if step.is_none()
                || (near && self.end.waits >= MULE_WAIT)
                || self.end.waits >= GIVE_UP
                || self.end.turns >= budget
            {
                // Reached (or out of reach) and not found: the next one.
                self.end.visited |= 1u64.checked_shl(j as u32).unwrap_or(0);
                self.end.waits = 0;
                continue;
            }
            plan = step;
        }
        if plan.is_none() && self.open_mate() && !is_clear(self.replica.map(), at) {
            self.aim(PARK);
            if self.end.turns < budget {
                plan = self
                    .replica
                    .endgame_step(me, Blocking::Agents, None, |m, c| {
                        is_clear(m, c) && !m.is_occupied(c)
                    });
            }
        }
        self.end.turns = self.end.turns.saturating_add(1);
        let done = self.end.final_sent || !exploring;
        let Some((step, goal)) = plan else {
            // Nothing left to do: it parks, after one final report if it has sent none.
            self.end.parked = true;
            if !self.open_mate() {
                self.phase = Phase::Silent;
            }
            if self.end.final_sent {
                return Ok(None);
            }
            self.end.final_sent = true;
            let report = self.report(at, Patch::EMPTY, true);
            self.round += 1;
            return Ok(Some(report));
        };
        self.end.parked = false;
        // Two robots in each other's way, each hearing where the other stands: the one with
        // the lower index yields, a step to a free side cell away from the other, once it
        // has waited a turn (docs/decentralized.md §17).
        let step = match self.yield_to(at, step, goal) {
            Some(side) => side,
            None => step,
        };
        let radius = usize::from(self.view_range()) + 1;
        let before = Unknowns::around(self.replica.map(), at, radius);
        let held = self.replica.map().is_occupied(step) || step == goal && near;
        if held && self.end.waits % (MULE_WAIT + 1) < MULE_WAIT {
            self.end.waits += 1;
        } else {
            let mut own = Own {
                inner: world,
                refused: None,
                dims,
            };
            if let Err(e) = self.replica.drive_agent(&mut own, me, step) {
                let Some(cell) = own.refused else {
                    return Err(e);
                };
                self.stats.bumps += 1;
                self.replica.mark_occupied(cell, true);
                self.end.waits = self.end.waits.saturating_add(1);
            } else {
                self.end.waits = 0;
            }
        }
        self.end.final_sent |= done;
        let learned = before.learned(self.replica.map());
        if !learned.is_empty() {
            self.end.turns = 0;
        }
        let report = Report {
            goal,
            ..self.report(self.position(), learned, done)
        };
        self.round += 1;
        Ok(Some(report))
    }

    /// The side cell this robot steps to when its `step` toward `goal` is the cell of a
    /// teammate with a higher index that it hears and it has waited behind it a turn: a free
    /// neighbour no robot holds, not `step`, the farthest from that teammate (Manhattan, then
    /// N, S, W, E). `None`: it does not yield (no such teammate, or no such cell).
    fn yield_to(&self, at: Cell, step: Cell, goal: Cell) -> Option<Cell> {
        if !self.end.finish || step == goal || self.end.waits == 0 {
            return None;
        }
        let map = self.replica.map();
        let dims = map.dims();
        let me = self.me;
        let (_, mate) = self
            .roster
            .iter()
            .enumerate()
            .find(|&(j, m)| j > me && m.standing != Standing::Lapsed && m.pos == step)?;
        let mut best: Option<(u32, Cell)> = None;
        for d in Dir::NSWE {
            let Some(x) = dims.step(at, d) else { continue };
            if x == step || map.knowledge(x) != Knowledge::Free || map.is_occupied(x) {
                continue;
            }
            let far = dims.manhattan(x, mate.pos);
            if best.is_none_or(|(f, _)| far > f) {
                best = Some((far, x));
            }
        }
        best.map(|(_, x)| x)
    }

    fn report(&mut self, pos: Cell, learned: Patch, done: bool) -> Report {
        self.stats.reports_sent += 1;
        self.stats.cells_sent += learned.len() as u32;
        Report {
            sender: self.me,
            round: self.round,
            pos,
            goal: if done { pos } else { self.goal() },
            done,
            learned,
        }
    }

    fn is_teammate(&self, j: AgentId) -> bool {
        j != self.me && j < self.roster.len()
    }

    /// The round of teammate `j`'s turn that this robot plays at its coming turn.
    fn slot(&self, j: AgentId) -> Option<u32> {
        match self.phase {
            Phase::Started | Phase::Running if j < self.me => Some(self.round),
            Phase::Running if j > self.me => self.round.checked_sub(1).filter(|&r| r >= 1),
            _ => None,
        }
    }

    /// True if `inbox[k]` is the first report of a turn this catch-up plays.
    fn plays(&self, rep: &Report, inbox: &[Report], k: usize) -> bool {
        self.slot(rep.sender) == Some(rep.round)
            && inbox
                .iter()
                .position(|r| r.sender == rep.sender && r.round == rep.round)
                == Some(k)
    }

    /// The goals that the teammates before this robot chose at the end of the last round (or
    /// in the initial assignment) and reported with this round's turns; none for a method
    /// that does not plan in order.
    fn chosen_before<'a>(
        &self,
        inbox: &'a [Report],
    ) -> impl Iterator<Item = (AgentId, Cell)> + use<'a, CELLS, AGENTS, M, S> {
        let (me, round) = (self.me, self.round);
        let in_order = self.replica.method().properties().plans_in_order;
        inbox
            .iter()
            .filter(move |r| in_order && r.sender < me && r.round == round && !r.done)
            .map(|r| (r.sender, r.goal))
    }

    /// Sets the replica up for an assignment at the end of the last round: the teammates
    /// before this robot chose their goals there and report them with this round's turns,
    /// so with a method that plans in order ([`Properties::plans_in_order`](crate::methods::Properties::plans_in_order)) the replica plans
    /// only its own goal and those of the teammates before it it has not heard, and takes
    /// the others' from their reports ([`chosen_before`](Self::chosen_before);
    /// docs/decentralized.md §4). [`catch_up`](Self::catch_up) plans every agent again when
    /// it is done.
    fn plan_alone(&mut self, inbox: &[Report]) {
        if !matches!(self.phase, Phase::Started | Phase::Running)
            || !self.replica.method().properties().plans_in_order
        {
            return;
        }
        // This robot and every teammate before it, less those whose goals came.
        let upto = self.me.saturating_add(1).min(64) as u32;
        let mut mask = u64::MAX.checked_shr(64 - upto).unwrap_or(0);
        for (j, _) in self.chosen_before(inbox) {
            mask &= !(1u64.checked_shl(j as u32).unwrap_or(0));
        }
        self.replica.set_planned(mask);
    }

    /// A teammate's turn, as it reported it.
    fn heard_turn(&mut self, rep: &Report) {
        let j = rep.sender;
        let Some(mate) = self.roster.get(j).copied() else {
            return;
        };
        if mate.standing == Standing::Done {
            self.absorb(rep);
            return;
        }
        self.stats.reports_heard += 1;
        let from = self.replica.team().position(j);
        // Heard again, it works and holds the goal it follows. The goal is its own choice:
        // a goal that differs from the one on the replica (which did not plan it) does not
        // make the round a changed one; coming back to work does.
        self.replica.set_reported_goal(j, rep.goal);
        self.replica.place_agent(j, from, rep.goal, true);
        if let Some(m) = self.roster.get_mut(j) {
            m.standing = Standing::Heard;
        }
        // Occupancy: the turn moves the agent on the replica's map; `from` and `rep.pos` are
        // set from the roster after it.
        match self
            .replica
            .step_reported(Some((rep.pos, &rep.learned)), self.replan)
        {
            Step::Finished(_) => {
                // The replica's run is over: only the knowledge counts now.
                self.stats.reports_heard -= 1;
                self.absorb(rep);
                return;
            }
            Step::Moved { .. } | Step::Stayed { .. } => {}
        }
        self.refresh(from);
        if rep.pos != from {
            self.refresh(rep.pos);
        }
        self.note(rep);
    }

    /// A teammate's turn of which nothing was heard.
    fn unheard_turn(&mut self, round: u32, j: AgentId) {
        self.stats.turns_unheard += 1;
        if let Some(mate) = self.roster.get(j).copied() {
            if mate.standing == Standing::Heard && round.saturating_sub(mate.heard) >= self.expiry {
                self.lapse(j);
            }
        }
        self.replica.step_reported(None, self.replan);
    }

    /// Teammate `j`'s claims lapse: it no longer blocks its cell or holds its goal.
    fn lapse(&mut self, j: AgentId) {
        let at = self.replica.team().position(j);
        self.replica.place_agent(j, at, at, false);
        if let Some(m) = self.roster.get_mut(j) {
            m.standing = Standing::Lapsed;
        }
        self.stats.lapses += 1;
        self.refresh(at);
    }

    /// A report that is not a turn to play now: its cells are merged, and if it is the newest
    /// from its sender, its position and goal overwrite the roster's.
    fn absorb(&mut self, rep: &Report) {
        let j = rep.sender;
        let Some(mate) = self.roster.get(j).copied() else {
            return;
        };
        self.stats.reports_heard += 1;
        self.replica.learn_reported(&rep.learned);
        if rep.round < mate.heard || (mate.standing == Standing::Done && !rep.done) {
            return;
        }
        let from = self.replica.team().position(j);
        let goal = if rep.done { rep.pos } else { rep.goal };
        self.replica.place_agent(j, rep.pos, goal, !rep.done);
        if let Some(m) = self.roster.get_mut(j) {
            m.standing = Standing::Heard;
        }
        self.refresh(from);
        self.refresh(rep.pos);
        self.note(rep);
    }

    /// Records `rep` in the roster; a final report makes its sender an obstacle for good.
    fn note(&mut self, rep: &Report) {
        let j = rep.sender;
        // Robots that start within range share their regions (docs/decentralized.md §12).
        if rep.round == 0 {
            self.replica.zone_hear(j);
        }
        if rep.done {
            self.replica.place_agent(j, rep.pos, rep.pos, false);
        }
        if let Some(m) = self.roster.get_mut(j) {
            m.heard = m.heard.max(rep.round);
            m.pos = rep.pos;
            m.goal = rep.goal;
            m.standing = if rep.done {
                Standing::Done
            } else {
                Standing::Heard
            };
        }
        // No refresh of `rep.pos`: both callers have refreshed it, and a sender that is
        // done blocks its cell as one that is heard does.
    }

    /// Sets the occupancy of `cell` on the replica: held by this robot or by a teammate that
    /// blocks (heard, or done), not by a lapsed one.
    fn refresh(&mut self, cell: Cell) {
        let team = self.replica.team();
        let held = (0..team.len()).any(|a| {
            team.position(a) == cell
                && (a == self.me
                    || self
                        .roster
                        .get(a)
                        .is_some_and(|m| m.standing != Standing::Lapsed))
        });
        self.replica.mark_occupied(cell, held);
    }

    /// Marks an unknown cell of this robot's map as presumed seen by a teammate, so that its
    /// method (cu_new) prefers the other unknown cells while it can reach any
    /// (docs/decentralized.md §14); learning the cell clears the mark. True if it changed.
    pub fn presume_seen(&mut self, cell: Cell) -> bool {
        self.replica.presume_seen(cell, true)
    }

    /// Takes in teammate `rep.sender`'s state that another teammate relayed
    /// (docs/decentralized.md §15), as a late report, if it is newer than the latest this
    /// robot holds of that teammate (and the teammate has not said it is done); true if it
    /// did. The caller checks it is newer than any direct report not yet taken in.
    pub fn hear_relayed(&mut self, rep: &Report) -> bool {
        let fresh = self
            .roster
            .get(rep.sender)
            .is_some_and(|m| rep.round > m.heard && m.standing != Standing::Done);
        if self.phase == Phase::New || !self.is_teammate(rep.sender) || !fresh {
            return false;
        }
        self.absorb(rep);
        true
    }

    /// Merges cells a teammate sent outside its turns (a catch-up answer): knowledge only,
    /// a cell already known keeps its value. Returns how many were new.
    pub fn learn_cells(&mut self, cells: &[(Cell, Terrain)]) -> usize {
        self.replica.learn_reported(cells.iter().copied())
    }

    /// True if this robot knows every cell, counting the reports in `inbox` that it has not
    /// taken in yet (it does at its next [`catch_up`](Self::catch_up)).
    // Not inlined: a firmware holds the robot, its link and its inbox in one frame, which
    // would otherwise also hold the locals of every turn's step at once (robot.ram_total).
    #[inline(never)]
    pub fn knows_all(&self, inbox: &[Report]) -> bool {
        let map = self.map();
        let carried: usize = inbox.iter().map(|r| r.learned.len()).sum();
        if carried < map.unknown_count() {
            return false;
        }
        // Every unknown cell is in some report (stops at the first that is not).
        map.unknown_cells()
            .all(|c| inbox.iter().any(|r| r.learned.contains(c)))
    }

    /// This robot's index in the team.
    pub fn me(&self) -> AgentId {
        self.me
    }

    /// The team as this robot knows it: its map, everyone's last known position and goal.
    pub fn replica(&self) -> &Explorer<CELLS, AGENTS, M, S> {
        &self.replica
    }

    /// This robot's known map.
    pub fn map(&self) -> &KnownMap<CELLS> {
        self.replica.map()
    }

    /// Where this robot is.
    pub fn position(&self) -> Cell {
        self.replica.team().position(self.me)
    }

    /// This robot's goal (its own cell for HEDAC).
    pub fn goal(&self) -> Cell {
        self.replica
            .team()
            .goals()
            .get(self.me)
            .copied()
            .unwrap_or_default()
    }

    /// Every teammate as last heard (this robot's own entry is its start).
    pub fn roster(&self) -> &[Mate] {
        &self.roster
    }

    /// The round of this robot's next own turn (0 before it starts).
    pub fn round(&self) -> u32 {
        self.round
    }

    /// The last round the replica has ended (its goals are those assigned after it).
    pub fn ended_round(&self) -> u32 {
        self.replica.rounds() - u32::from(self.replica.in_round())
    }

    /// True once the robot has nothing left to do: it has sent its final report and stays
    /// where it is (for good, or, in its endgame, until a teammate it believes behind is
    /// heard of; docs/decentralized.md §16).
    pub fn is_done(&self) -> bool {
        self.phase == Phase::Silent || (self.phase == Phase::Endgame && self.end.parked)
    }

    /// Why this robot's planner stopped, once it has.
    pub fn stop_reason(&self) -> Option<StopReason> {
        self.replica.stop_reason()
    }

    /// The robot's counters.
    pub fn stats(&self) -> RobotStats {
        self.stats
    }

    fn view_range(&self) -> u8 {
        self.replica.team().view_range()
    }
}

#[cfg(test)]
mod tests;
