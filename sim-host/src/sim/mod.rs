//! Running explorations on the host: a maze, its starts and a [`RunSpec`] in, a
//! [`RunResult`] out (metrics, trace, goals, planning time, and for a radio run its
//! communication), optionally shown round by round. Every run, whichever its planner, goes
//! through [`simulate`].
//!
//! - [`Planner`]: the team planner (one plan for the whole team, the published model), the
//!   radio planner (every robot its own planner and map, reports over a radio, [`radio`]), or
//!   the follow-up paper's model ([`crate::p2`], `--model p2`);
//! - `team`: the round loop of a team run;
//! - [`radio`]: the round loop of a radio run, the host being the world and the air;
//! - [`view`]: the per-round hook, the state as data, the map as text.

pub mod radio;
mod team;
pub mod view;

use mazeswarm_core::energy::{Activity, EnergyModel};
use mazeswarm_core::methods::Params;
use mazeswarm_core::{MethodKind, SetupError, StopReason};
use serde::{Deserialize, Serialize};

use crate::air::Comm;
use crate::scenario::Scenario;
use crate::tier::{Tier, on_big_stack};

pub use crate::maze::Maze;
pub use radio::CommStats;
pub use view::{RoundHook, RoundState, RoundView, render};

/// Who plans: the one value that makes a run a team run or a radio run.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum Planner {
    /// One planner for the whole team on the shared map: the published model.
    #[default]
    Team,
    /// Every robot its own planner and map; robots hear each other's reports over a radio
    /// (docs/decentralized.md). With [`Comm::PERFECT`] a run decides exactly as the team's.
    Radio(Comm),
    /// The follow-up paper's limited-communication model as its published code runs it
    /// ([`crate::p2`], docs/paper2.md §6: own maps, a counted broadcast after every move
    /// within `floor(max(rows, cols) / 4)`, Voronoi regions, a central observer): `--model
    /// p2`. Its random source (the initial goals, cu_mnm's ties) is seeded from the spec's
    /// `params.seed`; it takes no faults and records no trace.
    P2,
}

impl Planner {
    /// The radio of a radio run.
    pub fn comm(&self) -> Option<&Comm> {
        match self {
            Planner::Team | Planner::P2 => None,
            Planner::Radio(c) => Some(c),
        }
    }

    /// True for the follow-up paper's model.
    pub fn is_p2(&self) -> bool {
        *self == Planner::P2
    }
}

/// Everything a run needs besides its maze and starts: the method, its parameters, the
/// planner and the faults.
#[derive(Clone, Debug, PartialEq)]
pub struct RunSpec {
    /// The method.
    pub kind: MethodKind,
    /// Its parameters (HEDAC's field type among them).
    pub params: Params,
    /// View range.
    pub view_range: u8,
    /// Round limit (`None`: the core's default).
    pub round_limit: Option<u32>,
    /// Faults to inject.
    pub faults: Faults,
    /// Who plans.
    pub planner: Planner,
}

/// Faults injected into a run (see `mazeswarm_core::faults`).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Faults {
    /// `(agent, round)`: the robot fails before round `round` (1-based) and never acts again;
    /// one entry per failing robot.
    pub fail: Vec<(usize, u32)>,
    /// The loss probability. On the team planner: per robot and turn, its observations reach
    /// the team a round late. On the radio planner: per frame and receiver in range, the
    /// frame is lost.
    pub loss: f64,
}

impl Faults {
    /// True when nothing is injected.
    pub fn is_none(&self) -> bool {
        self.fail.is_empty() && self.loss == 0.0
    }

    /// `none`, `fail0@10`, `loss0.2` or `fail0@10+fail1@5+loss0.2`: the name used in tables.
    pub fn label(&self) -> String {
        let mut parts: Vec<String> = self
            .fail
            .iter()
            .map(|(a, r)| format!("fail{a}@{r}"))
            .collect();
        if self.loss > 0.0 {
            parts.push(format!("loss{}", self.loss));
        }
        if parts.is_empty() {
            "none".to_owned()
        } else {
            parts.join("+")
        }
    }

    /// The robot that fails first at `agent`, if any: the round before which it fails.
    pub fn fail_round(&self, agent: usize) -> Option<u32> {
        self.fail
            .iter()
            .filter(|&&(a, _)| a == agent)
            .map(|&(_, r)| r)
            .min()
    }
}

/// Serde of core's [`StopReason`] (core has no serde) by its name: `explored`, `stuck`,
/// `stalled`, `round_limit`, `no_progress` or `unreachable`, as [`StopReason::name`] spells it
/// (`#[serde(with = "StopReasonDef")]`). Written against [`StopReason::ALL`], so a reason core
/// adds (the enum is `#[non_exhaustive]`) is serialized without a change here.
#[derive(Debug)]
pub enum StopReasonDef {}

impl StopReasonDef {
    /// Serializes `r` as its name.
    pub fn serialize<S: serde::Serializer>(r: &StopReason, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(r.name())
    }

    /// Reads a reason from its name.
    pub fn deserialize<'de, D: serde::Deserializer<'de>>(d: D) -> Result<StopReason, D::Error> {
        let name = <std::borrow::Cow<'de, str>>::deserialize(d)?;
        StopReason::ALL
            .into_iter()
            .find(|r| r.name() == name)
            .ok_or_else(|| serde::de::Error::custom(format!("{name:?} is not a stop reason")))
    }
}

impl RunSpec {
    /// `kind` with the default parameters, view range 2, the core's round limit, no faults,
    /// on the team planner.
    pub fn new(kind: MethodKind) -> RunSpec {
        RunSpec {
            kind,
            params: Params::default(),
            view_range: mazeswarm_core::explorer::DEFAULT_VIEW_RANGE,
            round_limit: None,
            faults: Faults::default(),
            planner: Planner::Team,
        }
    }

    /// The same spec with HEDAC's field of type `field`.
    pub fn with_field(mut self, field: mazeswarm_core::methods::HedacField) -> RunSpec {
        self.params.hedac_field = field;
        self
    }

    /// The same spec on `planner`.
    pub fn with_planner(self, planner: Planner) -> RunSpec {
        RunSpec { planner, ..self }
    }

    /// The spec of a scenario file, on `planner`.
    pub fn of(s: &Scenario, planner: Planner) -> RunSpec {
        RunSpec {
            kind: s.method,
            params: s.params,
            view_range: s.view_range,
            round_limit: None,
            faults: Faults::default(),
            planner,
        }
    }
}

/// What to record besides the metrics.
#[derive(Default)]
pub struct Record<'a> {
    /// Positions after every round (and goals, for goal-based methods).
    pub trace: bool,
    /// Called after the initial sensing (round 0) and after every round.
    pub on_round: Option<&'a mut RoundHook<'a>>,
    /// On a radio run, what `on_round` sees: robot `K`'s own map and the goals it follows
    /// (`Some(K)`), or what the robots know together, the union of their maps (`None`).
    pub view_of: Option<usize>,
}

impl std::fmt::Debug for Record<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Record")
            .field("trace", &self.trace)
            .field("on_round", &self.on_round.is_some())
            .field("view_of", &self.view_of)
            .finish()
    }
}

/// One run's result. In JSON (its `Serialize`) every field in order, a radio run's `comm`
/// and a p2 run's `p2` flattened after the others; a p2 run leaves out what its model does
/// not measure: `trace_checksum`, the energy's units and `energy_j` (docs/metrics.md §3).
#[derive(Clone, Debug, PartialEq)]
pub struct RunResult {
    /// Method name.
    pub method: &'static str,
    /// Rounds.
    pub rounds: u32,
    /// Total moves.
    pub cost: u64,
    /// Why the run ended (`explored`, `stuck`, `stalled`, `round_limit`, `no_progress` or
    /// `unreachable` in JSON).
    pub stopped: StopReason,
    /// Known interior / interior cells.
    pub coverage: f64,
    /// Known interior cells / cost (docs/metrics.md §1).
    pub efficiency: f64,
    /// All interior cells / cost (the published code's efficiency).
    pub published_efficiency: f64,
    /// Known interior cells matching the truth / interior cells.
    pub map_quality: f64,
    /// The published code's map quality.
    pub published_map_quality: f64,
    /// Sum of the measured time of every round, in seconds.
    pub planning_s: f64,
    /// (planning time / agents) x rounds, as the paper computes exploration time.
    pub exploration_time_s: f64,
    /// Interior cells still unknown at the end.
    pub unknown_left: usize,
    /// Interior cells still unknown that no working agent can reach.
    pub unreachable_left: usize,
    /// Observations the lossy link delayed by a round.
    pub messages_delayed: u64,
    /// Livelocks broken: a repeated state on an unchanged map made an agent give way.
    pub cycles_broken: u32,
    /// Checksum of the whole trace (core's `TraceHash`), as the firmware reports it.
    pub trace_checksum: String,
    /// What the robots did: the units of the energy figure.
    pub activity: Activity,
    /// The energy of `activity` under the default model (`EnergyModel::TURTLEBOT3_BURGER`;
    /// [`RunResult::priced`] re-prices it), joules.
    pub energy_j: f64,
    /// Fewest rounds any team could need on this maze from these starts (docs/lower-bound.md);
    /// `null` if not computed or the maze cannot be explored completely.
    pub rounds_lower_bound: Option<u32>,
    /// Fewest moves any team could need.
    pub cost_lower_bound: Option<u64>,
    /// `rounds / rounds_lower_bound` of a run that explored its maze.
    pub gap: Option<f64>,
    /// `trace[r]` = positions after round `r + 1`.
    pub trace: Option<Vec<Vec<[usize; 2]>>>,
    /// `goals[0]` = initial goals, `goals[r]` = goals after round `r`.
    pub goals: Option<Vec<Vec<[usize; 2]>>>,
    /// A radio run's communication and the rest of its simulation (`None` on the team
    /// planner); in JSON its fields follow the others.
    pub comm: Option<CommStats>,
    /// A p2 run's counts, as the published code counts them (`None` on our planners); in
    /// JSON its fields follow the others. On a p2 run `trace_checksum` is empty, `activity`
    /// holds only its moves and `energy_j` is not priced: the p2 model records no trace.
    pub p2: Option<P2Stats>,
}

/// What a p2 run adds to a [`RunResult`] (its `p2`): the follow-up paper's counts.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct P2Stats {
    /// `p2`.
    pub model: &'static str,
    /// The broadcast range, Manhattan: `floor(max(rows, cols) / 4)`.
    pub broadcast_range: usize,
    /// The published count: `2 x rows x cols` cells per ordered pair of robots in range per
    /// broadcast (after every move, and once before round 1).
    pub comm_cost: u64,
    /// The same exchanges priced at 2 bits a cell: `2 x ceil(rows x cols / 4)` bytes per
    /// ordered pair.
    pub comm_bytes_2bit: u64,
    /// Ordered pairs that exchanged, over the run.
    pub comm_pairs: u64,
}

/// The JSON of a [`RunResult`]: its fields in order, without those a p2 run does not measure.
#[derive(Serialize)]
struct ResultJson<'a> {
    method: &'a str,
    rounds: u32,
    cost: u64,
    #[serde(serialize_with = "StopReasonDef::serialize")]
    stopped: StopReason,
    coverage: f64,
    efficiency: f64,
    published_efficiency: f64,
    map_quality: f64,
    published_map_quality: f64,
    planning_s: f64,
    exploration_time_s: f64,
    unknown_left: usize,
    unreachable_left: usize,
    messages_delayed: u64,
    cycles_broken: u32,
    #[serde(skip_serializing_if = "Option::is_none")]
    trace_checksum: Option<&'a str>,
    #[serde(flatten)]
    activity: Option<&'a Activity>,
    #[serde(skip_serializing_if = "Option::is_none")]
    energy_j: Option<f64>,
    rounds_lower_bound: Option<u32>,
    cost_lower_bound: Option<u64>,
    gap: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    trace: Option<&'a Vec<Vec<[usize; 2]>>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    goals: Option<&'a Vec<Vec<[usize; 2]>>>,
    #[serde(flatten)]
    comm: Option<&'a CommStats>,
    #[serde(flatten)]
    p2: Option<&'a P2Stats>,
}

impl Serialize for RunResult {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let ours = self.p2.is_none();
        ResultJson {
            method: self.method,
            rounds: self.rounds,
            cost: self.cost,
            stopped: self.stopped,
            coverage: self.coverage,
            efficiency: self.efficiency,
            published_efficiency: self.published_efficiency,
            map_quality: self.map_quality,
            published_map_quality: self.published_map_quality,
            planning_s: self.planning_s,
            exploration_time_s: self.exploration_time_s,
            unknown_left: self.unknown_left,
            unreachable_left: self.unreachable_left,
            messages_delayed: self.messages_delayed,
            cycles_broken: self.cycles_broken,
            trace_checksum: ours.then_some(self.trace_checksum.as_str()),
            activity: ours.then_some(&self.activity),
            energy_j: ours.then_some(self.energy_j),
            rounds_lower_bound: self.rounds_lower_bound,
            cost_lower_bound: self.cost_lower_bound,
            gap: self.gap,
            trace: self.trace.as_ref(),
            goals: self.goals.as_ref(),
            comm: self.comm.as_ref(),
            p2: self.p2.as_ref(),
        }
        .serialize(s)
    }
}

impl RunResult {
    /// The result with the lower bound of its maze and starts and its gap to it.
    pub fn bounded(mut self, bound: Option<crate::bound::Bound>) -> Self {
        self.rounds_lower_bound = bound.map(|b| b.rounds);
        self.cost_lower_bound = bound.map(|b| b.cost);
        self.gap =
            crate::bound::Bound::gap(bound, self.rounds, self.stopped == StopReason::Explored);
        self
    }

    /// The result with its energy priced by `model` (a p2 run's is not measured).
    pub fn priced(mut self, model: &EnergyModel) -> Self {
        if self.p2.is_none() {
            self.energy_j = model.joules(&self.activity);
        }
        self
    }

    /// What the robots did, the units of the energy figure: `None` on a p2 run, whose model
    /// records no trace.
    pub fn measured_activity(&self) -> Option<&Activity> {
        self.p2.is_none().then_some(&self.activity)
    }

    /// The energy, joules: `None` on a p2 run.
    pub fn measured_energy_j(&self) -> Option<f64> {
        self.p2.is_none().then_some(self.energy_j)
    }
}

/// Why a run could not be made.
#[derive(Debug)]
pub enum SimError {
    /// Invalid setup.
    Setup(SetupError),
    /// The worker thread for a large planner could not be started.
    Thread(String),
    /// The radio of a decentralized run could not be set up or could not send.
    Radio(String),
    /// A p2 run (`Planner::P2`) that cannot start, or a setting it does not take.
    P2(String),
}

impl std::fmt::Display for SimError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SimError::Setup(e) => e.fmt(f),
            SimError::Thread(e) => write!(f, "cannot start a thread for a large planner: {e}"),
            SimError::Radio(e) => write!(f, "radio: {e}"),
            SimError::P2(e) => write!(f, "--model p2: {e}"),
        }
    }
}

impl std::error::Error for SimError {}

impl From<mazeswarm_core::wire::EncodeError> for SimError {
    fn from(e: mazeswarm_core::wire::EncodeError) -> Self {
        SimError::Radio(e.to_string())
    }
}

impl From<SetupError> for SimError {
    fn from(e: SetupError) -> Self {
        SimError::Setup(e)
    }
}

/// Runs one exploration of `maze` from `starts` as `spec` says, on its planner: the one entry
/// of every run on the host (`run`, `replay`, `sweep`, `bench`, and `hil` for its world).
pub fn simulate(
    maze: &Maze,
    starts: &[(usize, usize)],
    spec: &RunSpec,
    record: Record<'_>,
) -> Result<RunResult, SimError> {
    let tier = Tier::of(maze.rows, maze.cols, starts.len())?;
    if spec.planner.is_p2() {
        return simulate_p2(maze, starts, spec, &record);
    }
    let go = || match spec.planner {
        Planner::Team => team::simulate_in(tier, maze, starts, spec, record),
        Planner::Radio(comm) => radio::simulate_in(tier, maze, starts, spec, record, comm),
        Planner::P2 => simulate_p2(maze, starts, spec, &Record::default()),
    };
    match tier.planner_stack() {
        None => go(),
        // Build the planners of the larger tiers on a thread with room for them.
        Some(bytes) => on_big_stack(bytes, go).map_err(|e| SimError::Thread(e.to_string()))?,
    }
}

/// A run of `spec` under the follow-up paper's model ([`crate::p2`]), as a [`RunResult`].
fn simulate_p2(
    maze: &Maze,
    starts: &[(usize, usize)],
    spec: &RunSpec,
    record: &Record<'_>,
) -> Result<RunResult, SimError> {
    let refuse = |what: &str| Err(SimError::P2(format!("the p2 model takes no {what}")));
    if !spec.faults.is_none() {
        return refuse("faults (its published code has none)");
    }
    if record.on_round.is_some() || record.view_of.is_some() {
        return refuse("round-by-round view (it records no trace)");
    }
    if spec.params.hedac_field != mazeswarm_core::methods::HedacField::F64 {
        return refuse("HEDAC field type but f64 (the published code's)");
    }
    let p = crate::p2::P2Spec {
        view_range: spec.view_range,
        lambda: spec.params.lambda,
        hedac_alpha: spec.params.hedac_alpha,
        hedac_iterations: spec.params.hedac_iterations,
        round_limit: spec.round_limit,
        ..crate::p2::P2Spec::new(spec.kind, spec.params.seed)
    };
    let t0 = std::time::Instant::now();
    let r = crate::p2::simulate(maze, starts, &p).map_err(|e| SimError::P2(e.to_string()))?;
    let planning = t0.elapsed().as_secs_f64();
    let interior = (r.rows.saturating_sub(2) * r.cols.saturating_sub(2)) as f64;
    let known = interior - r.unknown_left as f64;
    let stopped = match r.stopped {
        crate::p2::P2Stop::Complete => StopReason::Explored,
        crate::p2::P2Stop::Stuck => StopReason::Stuck,
        crate::p2::P2Stop::Stalled => StopReason::Stalled,
        crate::p2::P2Stop::RoundLimit => StopReason::RoundLimit,
    };
    Ok(RunResult {
        method: r.method,
        rounds: r.rounds,
        cost: r.cost,
        stopped,
        coverage: r.coverage,
        efficiency: known / r.cost.max(1) as f64,
        published_efficiency: interior / r.cost.max(1) as f64,
        map_quality: r.map_quality,
        published_map_quality: r.published_map_quality,
        planning_s: planning,
        exploration_time_s: mazeswarm_core::metrics::exploration_time(planning, r.agents, r.rounds),
        unknown_left: r.unknown_left,
        unreachable_left: r.unreachable_left,
        messages_delayed: 0,
        cycles_broken: 0,
        trace_checksum: String::new(),
        activity: Activity {
            moves: r.cost,
            ..Activity::default()
        },
        energy_j: 0.0,
        rounds_lower_bound: None,
        cost_lower_bound: None,
        gap: None,
        trace: None,
        goals: None,
        comm: None,
        p2: Some(P2Stats {
            model: "p2",
            broadcast_range: r.range,
            comm_cost: r.comm_cost,
            comm_bytes_2bit: r.comm_bytes_2bit,
            comm_pairs: r.comm_pairs,
        }),
    })
}

/// Runs a scenario on `planner` with its trace and its lower bound.
pub fn replay(s: &Scenario, planner: Planner) -> Result<RunResult, SimError> {
    replay_with(s, planner, None)
}

/// [`replay`], showing every round to `on_round`.
pub fn replay_with<'a>(
    s: &Scenario,
    planner: Planner,
    on_round: Option<&'a mut RoundHook<'a>>,
) -> Result<RunResult, SimError> {
    let maze = Maze::from_rows(&s.maze);
    simulate(
        &maze,
        &s.starts,
        &RunSpec::of(s, planner),
        Record {
            trace: true,
            on_round,
            ..Record::default()
        },
    )
    .map(|r| r.bounded(crate::bound::of(&maze, &s.starts, s.view_range)))
}

/// Why a scenario file could not be replayed.
#[derive(Debug)]
pub enum ReplayError {
    /// The file is not a valid scenario.
    Scenario(crate::ScenarioError),
    /// The run could not be made.
    Sim(SimError),
    /// The result could not be written as JSON.
    Json(serde_json::Error),
}

impl std::fmt::Display for ReplayError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ReplayError::Scenario(e) => e.fmt(f),
            ReplayError::Sim(e) => e.fmt(f),
            ReplayError::Json(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for ReplayError {}

/// Reads and replays one scenario file on `planner`: the JSON line `mazeswarm replay` prints
/// for it, with the scenario's `name` first, or what is wrong with the file.
pub fn replay_line(path: &std::path::Path, planner: Planner) -> Result<String, ReplayError> {
    replay_line_with(path, planner, None)
}

/// [`replay_line`], showing every round to `on_round`.
pub fn replay_line_with<'a>(
    path: &std::path::Path,
    planner: Planner,
    on_round: Option<&'a mut RoundHook<'a>>,
) -> Result<String, ReplayError> {
    let s = Scenario::from_file(path).map_err(ReplayError::Scenario)?;
    let r = replay_with(&s, planner, on_round).map_err(ReplayError::Sim)?;
    let mut line = serde_json::Map::new();
    line.insert("name".into(), s.name.into());
    if let serde_json::Value::Object(o) = serde_json::to_value(&r).map_err(ReplayError::Json)? {
        line.extend(o);
    }
    serde_json::to_string(&line).map_err(ReplayError::Json)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stop_reasons_serialize_as_core_names_them() {
        for r in StopReason::ALL {
            let mut json = Vec::new();
            StopReasonDef::serialize(&r, &mut serde_json::Serializer::new(&mut json)).unwrap();
            assert_eq!(
                String::from_utf8(json).unwrap(),
                format!("\"{}\"", r.name())
            );
            let back = StopReasonDef::deserialize(&mut serde_json::Deserializer::from_str(
                &format!("\"{}\"", r.name()),
            ))
            .unwrap();
            assert_eq!(back, r);
        }
        let bogus =
            StopReasonDef::deserialize(&mut serde_json::Deserializer::from_str("\"bogus\""));
        assert!(bogus.is_err());
    }

    #[test]
    fn fault_labels_name_every_fault() {
        assert_eq!(Faults::default().label(), "none");
        let f = Faults {
            fail: vec![(0, 10), (3, 7)],
            loss: 0.05,
        };
        assert_eq!(f.label(), "fail0@10+fail3@7+loss0.05");
        assert_eq!(f.fail_round(3), Some(7));
        assert_eq!(f.fail_round(1), None);
    }
}
