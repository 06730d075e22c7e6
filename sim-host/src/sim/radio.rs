//! The round loop of a radio run ([`Planner::Radio`], docs/decentralized.md): every robot
//! plans on its own [`Robot`], and the host is only the world — the true maze, where the
//! robots really are, and the air that carries their reports within a range and may drop
//! them.
//!
//! With infinite range and no loss a run is the team planner's run, decision for decision
//! (`tests/tests/radio.rs` checks it on every golden scenario).
//!
//! [`Planner::Radio`]: super::Planner::Radio

use std::time::Instant;

use mazeswarm_core::energy::{Activity, EnergyModel, Odometry};
use mazeswarm_core::grid::{Dims, Dir, Grid, Terrain};
use mazeswarm_core::methods::{AnyMethod, Build};
use mazeswarm_core::robot::{DEFAULT_EXPIRY, Link, Robot, RobotConfig};
use mazeswarm_core::search::{Bfs, Blocking, INF};
use mazeswarm_core::sense::free_run;
use mazeswarm_core::{
    AgentId, Cell, Config, Knowledge, KnownMap, Method, SetupError, StopReason, World,
};
use rand_xoshiro::Xoshiro256PlusPlus;
use serde::Serialize;

use super::view::{Scene, show_scene};
use super::{Maze, Record, RunResult, RunSpec, SimError};
use crate::air::{Air, Comm, CommModel, Presume, Relay};
use crate::node::{LocalNode, Node};
use crate::tier::{InTier, Tier};

/// What a radio run adds to a [`RunResult`] (its `comm`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CommStats {
    /// The range (`None`: infinite).
    pub comm_range: Option<u32>,
    /// Who in range hears: `manhattan` or `los`.
    pub comm_model: CommModel,
    /// The largest frame, bytes.
    pub mtu: usize,
    /// The loss probability (per frame and receiver).
    pub comm_loss: f64,
    /// Robots chose their goals in their zone first while some teammate was unheard.
    pub zones: bool,
    /// Rounds without a report after which a teammate's claims lapse.
    pub claim_expiry: u32,
    /// What the robots were told beyond the radio (`--presume`); left out when nothing.
    #[serde(skip_serializing_if = "Presume::is_off")]
    pub presume: Presume,
    /// What robots forwarded of what they heard (`--relay`).
    pub relay: Relay,
    /// The first round after which every robot's own map was complete, counting the reports
    /// it has received by then (`None`: some robot stopped without it).
    pub rounds_all_know: Option<u32>,
    /// Rounds simulated: until every robot had stopped and nothing was left to send (rounds
    /// of catch-up messages only, in which no robot moves, are counted here but are not in
    /// the trace).
    pub rounds_simulated: u32,
    /// Moves of all robots over the whole simulation (the result's `cost` counts up to its
    /// `rounds`).
    pub cost_all: u64,
    /// Every byte put on the air (headers, CRCs, positions, digests, catch-up answers,
    /// relays), each broadcast counted once.
    pub comm_bytes: u64,
    /// Bytes received, summed over receivers: a frame heard by three robots counts three
    /// times (frames lost on the way are not received).
    pub comm_bytes_heard: u64,
    /// Bytes of the broadcasts that no working teammate was placed to hear (a robot cannot
    /// know that nobody is in range, so it sends them anyway, docs/decentralized.md §8).
    pub comm_bytes_wasted: u64,
    /// Frames sent (each broadcast once).
    pub comm_frames: u64,
    /// Cells carried by the frames sent: the follow-up paper's unit (which counts a whole
    /// map per pair of robots in range and move, docs/paper2.md §3).
    pub comm_cells: u64,
    /// Frames that reached a robot in range.
    pub frames_received: u64,
    /// Frames lost on the way to a robot in range (counted per receiver).
    pub frames_dropped: u64,
    /// Frames a receiver dropped as duplicate, stale, damaged or malformed.
    pub frames_rejected: u64,
    /// Digests sent: robots heard again after a gap asking what they missed.
    pub digests: u64,
    /// Cells robots learned from catch-up answers and relays.
    pub cells_caught_up: u64,
    /// Relay messages sent (docs/decentralized.md §15).
    pub relays: u64,
    /// Cells carried by the relays (also in `comm_cells`).
    pub cells_relayed: u64,
    /// Teammates' states forwarded in the relays.
    pub states_relayed: u64,
    /// Times a teammate's claims lapsed on some robot.
    pub lapses: u64,
    /// Moves the world refused because a robot was in the way.
    pub bumps: u64,
    /// Each robot's stop reason.
    pub robot_stops: Vec<&'static str>,
}

/// A robot bumped into another.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Blocked;

/// The true maze and where the robots really are: what each robot's sensors and wheels meet.
struct Truth<const C: usize> {
    grid: Grid<C>,
    pos: Vec<Cell>,
}

impl<const C: usize> World for Truth<C> {
    type Error = Blocked;

    fn look(&mut self, _: AgentId, from: Cell, dir: Dir, range: u8) -> Result<u8, Blocked> {
        Ok(free_run(&self.grid, from, dir, range))
    }

    fn drive(&mut self, agent: AgentId, from: Cell, dir: Dir) -> Result<(), Blocked> {
        let to = self.grid.dims().step(from, dir).ok_or(Blocked)?;
        if !self.grid.is_free(to) || self.pos.contains(&to) {
            return Err(Blocked);
        }
        let p = self.pos.get_mut(agent).ok_or(Blocked)?;
        *p = to;
        Ok(())
    }
}

/// A radio run of `spec` with radio `comm` in `tier` (on the caller's thread). Of the faults
/// of `spec`, a failed robot neither acts nor hears from the round it fails, and stays where
/// it is; the loss probability is the air's, per frame and receiver.
pub(super) fn simulate_in(
    tier: Tier,
    maze: &Maze,
    starts: &[(usize, usize)],
    spec: &RunSpec,
    record: Record<'_>,
    comm: Comm,
) -> Result<RunResult, SimError> {
    tier.dispatch(InRadio {
        maze,
        starts,
        spec,
        record,
        comm,
    })
}

/// [`simulate_in`] in one tier.
struct InRadio<'m, 'r> {
    maze: &'m Maze,
    starts: &'m [(usize, usize)],
    spec: &'m RunSpec,
    record: Record<'r>,
    comm: Comm,
}

impl InTier for InRadio<'_, '_> {
    type Output = Result<RunResult, SimError>;

    fn run<const C: usize, const A: usize, const WORDS: usize>(self) -> Self::Output {
        let mut cells = Vec::new();
        let run = Run::<C>::prepare::<A>(self.maze, self.starts, self.spec, self.comm, &mut cells)?;
        let job = Robots::<'_, '_, C, WORDS> {
            run,
            record: self.record,
        };
        self.spec
            .kind
            .build::<C, A, Xoshiro256PlusPlus, _>(&self.spec.params, job)
            .map_err(SetupError::Param)?
    }
}

/// A run's parts and what to record, handed to the method's constructor ([`Build`]): every
/// robot gets its own method from it.
struct Robots<'a, 'r, const C: usize, const WORDS: usize> {
    run: Run<'a, C>,
    record: Record<'r>,
}

impl<const C: usize, const A: usize, const WORDS: usize> Build<C, A, Xoshiro256PlusPlus>
    for Robots<'_, '_, C, WORDS>
{
    type Output = Result<RunResult, SimError>;

    fn with<M>(self, make: impl Fn() -> M) -> Self::Output
    where
        M: Method<A> + Method<A, u8> + Into<AnyMethod<C, A, Xoshiro256PlusPlus>>,
    {
        self.run.go::<A, WORDS, M>(make, self.record)
    }
}

/// The parts of one run, passed once.
pub(crate) struct Run<'a, const C: usize> {
    grid: Grid<C>,
    starts: &'a [Cell],
    config: Config,
    comm: Comm,
    /// The air's loss probability, per frame and receiver.
    loss: f64,
    seed: u64,
    /// `(robot, round)`: the robot fails before that round (`--fail`).
    fail: Vec<(usize, u32)>,
}

/// Which cells some robot that has not failed knows.
fn union_map<const C: usize, N: Node<C>>(dims: Dims, nodes: &[N], dead: &[bool]) -> KnownMap<C> {
    let mut u = KnownMap::<C>::empty();
    u.reset(dims);
    for c in dims.cells() {
        let known = nodes
            .iter()
            .zip(dead)
            .filter(|&(_, &d)| !d)
            .map(|(n, _)| n.knowledge(c))
            .find(|&k| k != Knowledge::Unknown);
        match known {
            Some(Knowledge::Free) => {
                u.learn(c, Terrain::Free);
            }
            Some(Knowledge::Wall) => {
                u.learn(c, Terrain::Wall);
            }
            _ => {}
        }
    }
    u
}

/// What robot `k` knows.
fn map_of<const C: usize, N: Node<C>>(dims: Dims, nodes: &[N], k: usize) -> KnownMap<C> {
    let mut m = KnownMap::<C>::empty();
    m.reset(dims);
    if let Some(node) = nodes.get(k) {
        for c in dims.cells() {
            match node.knowledge(c) {
                Knowledge::Free => {
                    m.learn(c, Terrain::Free);
                }
                Knowledge::Wall => {
                    m.learn(c, Terrain::Wall);
                }
                Knowledge::Unknown => {}
            }
        }
    }
    m
}

/// [`Presume::Oracle`]: marks, on every working robot's map, each cell it does not know and
/// some other working robot does.
fn presume_from_union<const C: usize, N: Node<C>>(dims: Dims, nodes: &mut [N], dead: &[bool]) {
    let union = union_map(dims, nodes, dead);
    for c in dims.cells().filter(|&c| !union.is_unknown(c)) {
        for (node, &d) in nodes.iter_mut().zip(dead) {
            if !d && node.knowledge(c) == Knowledge::Unknown {
                node.presume_seen(c);
            }
        }
    }
}

impl<'a, const C: usize> Run<'a, C> {
    /// Checks a run's setup (as the team planner does) and gathers its parts; `cells`
    /// receives the starts as cells.
    pub(crate) fn prepare<const A: usize>(
        maze: &Maze,
        starts: &[(usize, usize)],
        spec: &RunSpec,
        comm: Comm,
        cells: &'a mut Vec<Cell>,
    ) -> Result<Self, SimError> {
        let grid: Grid<C> = maze.to_grid()?;
        let dims = grid.dims();
        cells.clear();
        for (agent, &(r, c)) in starts.iter().enumerate() {
            cells.push(dims.cell(r, c).ok_or(SetupError::StartOutside { agent })?);
        }
        if cells.len() > A {
            return Err(SetupError::TooManyAgents {
                agents: cells.len(),
                capacity: A,
            }
            .into());
        }
        // The rest (dimensions, distinct starts inside) each robot's planner checks itself;
        // the parameters, the method's constructor (and here for a run on other hardware).
        mazeswarm_core::explorer::check_world(&grid, cells)?;
        spec.params.validate().map_err(SetupError::Param)?;
        if let Some(&(agent, _)) = spec.faults.fail.iter().find(|&&(a, _)| a >= cells.len()) {
            return Err(SetupError::StartOutside { agent }.into());
        }
        let config = Config::new()
            .with_view_range(spec.view_range)
            .with_round_limit(spec.round_limit);
        Ok(Run {
            grid,
            starts: cells,
            config,
            comm,
            loss: spec.faults.loss,
            seed: spec.params.seed,
            fail: spec.faults.fail.clone(),
        })
    }

    /// The starts.
    pub(crate) fn starts(&self) -> &[Cell] {
        self.starts
    }

    /// The maze.
    pub(crate) fn grid(&self) -> &Grid<C> {
        &self.grid
    }

    /// The explorer's settings.
    pub(crate) fn config(&self) -> Config {
        self.config
    }
}

impl<const C: usize> Run<'_, C> {
    fn go<const A: usize, const WORDS: usize, M: Method<A>>(
        self,
        make: impl Fn() -> M,
        record: Record<'_>,
    ) -> Result<RunResult, SimError> {
        let dims = self.grid.dims();
        let n = self.starts.len();
        let expiry = self.comm.expiry.unwrap_or(DEFAULT_EXPIRY);
        let mut nodes: Vec<LocalNode<C, A, WORDS, M>> = Vec::with_capacity(n);
        for i in 0..n {
            let robot = Robot::new(
                dims,
                self.starts,
                i,
                make(),
                self.config,
                // A perfect radio (no range, no loss) decides exactly as the team planner,
                // stops included; any other goes on past the team planner's own stops
                // (docs/decentralized.md §17).
                RobotConfig::with_expiry(expiry)
                    .with_zones(self.comm.zones)
                    .with_finish(self.comm.range.is_some() || self.loss > 0.0),
            )?;
            let mut link = Link::new(i, n, self.comm.mtu, dims).ok_or_else(|| {
                SimError::Radio(format!(
                    "no radio link for {n} robots with an MTU of {} on a {}x{} map",
                    self.comm.mtu,
                    dims.rows(),
                    dims.cols()
                ))
            })?;
            link.set_relay(self.comm.relay.policy(), self.comm.range);
            nodes.push(LocalNode::new(robot, link));
        }
        // What the method says of itself, asked of a robot's own (not of one more built).
        let props = nodes
            .first()
            .map(|n| Method::<A>::properties(n.robot().replica().method()));
        let (name, uses_goals) = props.map_or(("nf", true), |p| (p.name, p.uses_goals));
        match self.drive(&mut nodes, name, uses_goals, record) {
            Ok(r) => Ok(r),
            Err(e) => match e {},
        }
    }

    /// Plays a decentralized run with `nodes`, robot `i` being `nodes[i]`, wherever they run:
    /// the host is the world and the radio.
    pub(crate) fn drive<N: Node<C>>(
        self,
        nodes: &mut [N],
        method_name: &'static str,
        uses_goals: bool,
        mut record: Record<'_>,
    ) -> Result<RunResult, N::Error> {
        let dims = self.grid.dims();
        let n = self.starts.len();
        let limit = self
            .config
            .round_limit
            .unwrap_or(Config::default_round_limit(dims));
        let truth_grid = self.grid.clone();
        let mut truth = Truth {
            grid: self.grid,
            pos: self.starts.to_vec(),
        };
        let mut air = Air::new(self.comm, self.loss, self.seed);
        let trace = record.trace;
        let mut frames: Vec<Vec<u8>> = Vec::new();
        // Robots that failed (`--fail`): they neither act nor hear, and stay where they are.
        let mut dead = vec![false; n];
        let coords = |cs: &[Cell]| -> Vec<[usize; 2]> {
            cs.iter().map(|&c| [dims.row(c), dims.col(c)]).collect()
        };
        let mut planning = 0.0f64;
        for i in 0..n {
            frames.clear();
            let before = nodes[i].link_stats();
            let t = Instant::now();
            nodes[i].start(&mut truth, &mut frames)?;
            planning += t.elapsed().as_secs_f64();
            let sent = (before, nodes[i].link_stats());
            air.carry(&truth_grid, i, &frames, sent, nodes, &truth.pos, &dead)?;
        }
        let complete = |nodes: &[N], dead: &[bool]| union_map(dims, nodes, dead).is_complete();
        let knows_all = |nodes: &mut [N], dead: &[bool]| -> Result<bool, N::Error> {
            for (node, &d) in nodes.iter_mut().zip(dead) {
                if !d && !node.knows_all()? {
                    return Ok(false);
                }
            }
            Ok(true)
        };
        let any_pending = |nodes: &mut [N], dead: &[bool]| -> Result<bool, N::Error> {
            for (node, &d) in nodes.iter_mut().zip(dead) {
                if !d && node.pending()? {
                    return Ok(true);
                }
            }
            Ok(false)
        };
        let mut union_round = complete(nodes, &dead).then_some(0);
        let mut all_know = knows_all(nodes, &dead)?.then_some(0);
        let mut goal_log: Vec<Vec<(u32, Cell)>> = vec![Vec::new(); n];
        let starts = self.starts;
        let view_of = record.view_of;
        // What `--render` and `--gif` see after a round: the union of the robots' maps (or
        // one robot's own), where the robots are and the goals they follow.
        let mut show = |round: u32,
                        cost: u64,
                        nodes: &[N],
                        dead: &[bool],
                        pos: &[Cell],
                        log: &[Vec<(u32, Cell)>]| {
            let Some(hook) = record.on_round.as_mut() else {
                return;
            };
            let map = match view_of {
                Some(k) => map_of(dims, nodes, k),
                None => union_map(dims, nodes, dead),
            };
            let goals: Vec<Cell> = log
                .iter()
                .zip(starts)
                .map(|(l, &s)| l.last().map_or(s, |&(_, g)| g))
                .collect();
            let scene = Scene {
                map: &map,
                truth: &truth_grid,
                positions: pos,
                goals: uses_goals.then_some(&goals[..]),
                round,
                cost,
            };
            show_scene(&mut **hook, method_name, &scene);
        };
        show(0, 0, nodes, &dead, &truth.pos, &goal_log);
        let mut positions: Vec<Vec<Cell>> = Vec::new();
        let mut hash = mazeswarm_core::metrics::TraceHash::new();
        let mut odo = Odometry::<{ crate::scenario::MAX_AGENTS }>::new(n);
        let (mut cost, mut cost_at_union) = (0u64, 0u64);
        let mut round = 0u32;
        let mut capped = false;
        let mut talk_rounds = 0u32;
        // Stopped robots still listen and answer digests: the simulation goes on while any
        // robot works or has a catch-up message to send.
        while nodes.iter().zip(&dead).any(|(r, &d)| !d && !r.is_done())
            || any_pending(nodes, &dead)?
        {
            if round > limit {
                capped = true;
                break;
            }
            round += 1;
            for (i, (node, d)) in nodes.iter_mut().zip(dead.iter_mut()).enumerate() {
                let failed = self.fail.iter().any(|&(a, r)| a == i && r <= round);
                if !*d && (failed || !node.alive(round)) {
                    *d = true;
                }
            }
            if self.comm.presume == Presume::Oracle {
                presume_from_union(dims, nodes, &dead);
            }
            let before = truth.pos.clone();
            let mut acted = vec![false; n];
            // Whether any frame went on the air this round.
            let mut sent = false;
            for i in 0..n {
                if dead[i] {
                    continue;
                }
                let t = Instant::now();
                let (ended, goal) = nodes[i].catch_up()?;
                if goal_log[i].last().is_none_or(|&(r, _)| r < ended) {
                    goal_log[i].push((ended, goal));
                }
                frames.clear();
                let sent_before = nodes[i].link_stats();
                // A robot in its endgame moves with final reports (docs/decentralized.md §16).
                acted[i] = nodes[i].act(&mut truth, &mut frames)? || truth.pos[i] != before[i];
                sent |= !frames.is_empty();
                planning += t.elapsed().as_secs_f64();
                let sent = (sent_before, nodes[i].link_stats());
                air.carry(&truth_grid, i, &frames, sent, nodes, &truth.pos, &dead)?;
            }
            if !acted.iter().any(|&a| a) {
                if all_know.is_none() && knows_all(nodes, &dead)? {
                    all_know = Some(round);
                }
                // A round in which nobody moved and nothing went on the air leaves every
                // robot as it was: a message still pending then is one its link will never
                // send (relayed cells heard before a robot's first catch-up, by a robot done
                // at the start), and waiting for it would only run to the round limit.
                if sent && any_pending(nodes, &dead)? {
                    // A round of messages only: the robots stand still, off the trace.
                    talk_rounds += 1;
                    continue;
                }
                if all_know == Some(round) {
                    // The last frames of this round completed some robot's map: the round
                    // was simulated, though nobody moved in it.
                    talk_rounds += 1;
                }
                break;
            }
            let moved = before
                .iter()
                .zip(&truth.pos)
                .filter(|(a, b)| a != b)
                .count();
            cost += moved as u64;
            odo.round(&dims, &before, &truth.pos, |a| acted[a]);
            hash.push(&dims, &truth.pos);
            positions.push(truth.pos.clone());
            if union_round.is_none() {
                cost_at_union = cost;
                if complete(nodes, &dead) {
                    union_round = Some(round);
                }
            }
            if all_know.is_none() && knows_all(nodes, &dead)? {
                all_know = Some(round);
            }
            show(round, cost, nodes, &dead, &truth.pos, &goal_log);
        }
        if union_round.is_none() {
            cost_at_union = cost;
        }
        let sim_rounds = positions.len() as u32;
        let rounds_simulated = sim_rounds + talk_rounds;
        // Failed robots report nothing.
        let mut summaries = Vec::with_capacity(n);
        for (node, &d) in nodes.iter_mut().zip(&dead) {
            summaries.push(if d { None } else { Some(node.summary()?) });
        }
        let live = || summaries.iter().flatten();
        // Rounds as the team planner counts them: the union's completion, or when the last
        // robot's planner stopped.
        let last = live().map(|s| s.rounds).max().unwrap_or(0);
        let rounds = union_round.unwrap_or(last);
        let stopped = if union_round.is_some() {
            StopReason::Explored
        } else if capped {
            StopReason::RoundLimit
        } else {
            live()
                .filter(|s| s.rounds == last)
                .find_map(|s| s.stop)
                .unwrap_or(StopReason::RoundLimit)
        };
        let union = union_map(dims, nodes, &dead);
        let known_interior = union.known_interior();
        let interior = dims.interior_len();
        let ratio = |a: usize| {
            if interior == 0 {
                1.0
            } else {
                a as f64 / interior as f64
            }
        };
        let mut bfs: Box<Bfs<C>> = Box::new(Bfs::new());
        bfs.run_multi(&union, &truth.pos, Blocking::NoAgents);
        let unreachable_left = union
            .unknown_cells()
            .filter(|c| bfs.dist().get(c.index()).is_none_or(|&d| d == INF))
            .count();
        let goals = (trace && uses_goals).then(|| {
            (0..=sim_rounds)
                .map(|r| {
                    let row: Vec<Cell> = goal_log
                        .iter()
                        .enumerate()
                        .map(|(i, log)| {
                            log.iter()
                                .rev()
                                .find(|&&(e, _)| e <= r)
                                .map_or(self.starts[i], |&(_, g)| g)
                        })
                        .collect();
                    coords(&row)
                })
                .collect()
        });
        let (lapses, bumps) = live().fold((0u64, 0u64), |(l, b), s| {
            (l + u64::from(s.lapses), b + u64::from(s.bumps))
        });
        let on_air = air.stats();
        let activity = Activity {
            radio_tx_bytes: on_air.bytes,
            radio_rx_bytes: on_air.bytes_received,
            ..odo.activity()
        };
        // The robots' planner calls, without the encoding of their frames (as the team
        // planner's `planning_s` is its own calls).
        let link_secs: f64 = nodes.iter().map(|n| n.link_secs()).sum();
        let planning = (planning - link_secs).max(0.0);
        let mut run = RunResult {
            method: method_name,
            rounds,
            cost: cost_at_union,
            stopped,
            coverage: ratio(known_interior),
            efficiency: known_interior as f64 / cost_at_union.max(1) as f64,
            published_efficiency: interior as f64 / cost_at_union.max(1) as f64,
            map_quality: ratio(union.matching_interior(&truth_grid)),
            published_map_quality: union.published_map_quality(&truth_grid),
            planning_s: planning,
            exploration_time_s: mazeswarm_core::metrics::exploration_time(planning, n, rounds),
            unknown_left: union.unknown_count(),
            unreachable_left,
            messages_delayed: 0,
            cycles_broken: live().map(|s| s.cycles_broken).max().unwrap_or(0),
            trace_checksum: format!("{:#018x}", hash.value()),
            activity,
            energy_j: EnergyModel::default().joules(&activity),
            trace: trace.then(|| positions.iter().map(|p| coords(p)).collect()),
            goals,
            rounds_lower_bound: None,
            cost_lower_bound: None,
            gap: None,
            comm: None,
            p2: None,
        };
        run.comm = Some(CommStats {
            comm_range: self.comm.range,
            comm_model: self.comm.model,
            mtu: self.comm.mtu,
            comm_loss: self.loss,
            zones: self.comm.zones,
            claim_expiry: self.comm.expiry.unwrap_or(DEFAULT_EXPIRY),
            presume: self.comm.presume,
            relay: self.comm.relay,
            rounds_all_know: all_know,
            rounds_simulated,
            cost_all: cost,
            comm_bytes: on_air.bytes,
            comm_bytes_heard: on_air.bytes_received,
            comm_bytes_wasted: on_air.bytes_wasted,
            comm_frames: on_air.frames,
            comm_cells: on_air.cells,
            frames_received: on_air.received,
            frames_dropped: on_air.dropped,
            frames_rejected: on_air.rejected,
            digests: on_air.digests,
            cells_caught_up: on_air.cells_caught_up,
            relays: on_air.relays,
            cells_relayed: on_air.cells_relayed,
            states_relayed: on_air.states_relayed,
            lapses,
            bumps,
            robot_stops: summaries
                .iter()
                .map(|s| match s {
                    None => "failed",
                    Some(s) => s.stop.map_or("none", StopReason::name),
                })
                .collect(),
        });
        Ok(run)
    }
}
