//! Running explorations on the host: a maze and a [`MethodSpec`] in, a [`RunResult`] out
//! (metrics, trace, goals, planning time), optionally shown round by round.
//!
//! - [`maze`]: the maze as owned data and the generator;
//! - [`tier`]: the capacity tiers and the one place a method is built from its kind;
//! - `drive`: the round loop of a run;
//! - [`view`]: the per-round hook, the team's state as data, the map as text.

mod drive;
pub mod maze;
pub mod tier;
pub mod view;

use mazeswarm_core::energy::{Activity, EnergyModel};
use mazeswarm_core::methods::Params;
use mazeswarm_core::{MethodKind, SetupError, StopReason};
use serde::{Deserialize, Serialize};

use crate::scenario::Scenario;

pub use maze::Maze;
pub use tier::{Tier, simulate};
pub use view::{RoundHook, RoundState, RoundView, render};

/// The number type of HEDAC's field.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum FieldType {
    /// 64-bit float, as published.
    #[default]
    F64,
    /// 32-bit float.
    F32,
    /// 16.16 fixed point (`fixed::types::I16F16`).
    Fixed,
}

/// Which method to run and how.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MethodSpec {
    /// The method.
    pub kind: MethodKind,
    /// Its parameters.
    pub params: Params,
    /// HEDAC's number type.
    pub field: FieldType,
    /// View range.
    pub view_range: u8,
    /// Round limit (`None`: the core's default).
    pub round_limit: Option<u32>,
    /// Faults to inject.
    pub faults: Faults,
}

/// Faults injected into a run (see `mazeswarm_core::faults`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, serde::Deserialize)]
pub struct Faults {
    /// `(agent, round)`: the robot fails before round `round` (1-based) and never acts again.
    pub fail: Option<(usize, u32)>,
    /// Probability per robot and turn that its observations reach the team a round late;
    /// in a decentralized run (`range`), that a frame is lost on the way to a receiver.
    pub loss: f64,
    /// Run decentralized, every robot its own planner, with this radio range (a sweep's
    /// `--comm-ranges`); `None`: the team planner.
    #[serde(default)]
    pub range: Option<crate::radio::CommRange>,
}

impl Faults {
    /// True when nothing is injected and the team planner runs.
    pub fn is_none(&self) -> bool {
        self.fail.is_none() && self.loss == 0.0 && self.range.is_none()
    }

    /// `none`, `fail0@10`, `loss0.2`, `range3`, `rangequarter+loss0.1` or
    /// `fail0@10+loss0.2`: the name used in tables.
    pub fn label(&self) -> String {
        let mut parts = Vec::new();
        if let Some(r) = self.range {
            parts.push(format!("range{}", r.label()));
        }
        if let Some((a, r)) = self.fail {
            parts.push(format!("fail{a}@{r}"));
        }
        if self.loss > 0.0 {
            parts.push(format!("loss{}", self.loss));
        }
        if parts.is_empty() {
            "none".to_owned()
        } else {
            parts.join("+")
        }
    }
}

impl std::str::FromStr for Faults {
    type Err = String;

    /// Reads a [`Faults::label`] back.
    fn from_str(s: &str) -> Result<Faults, String> {
        let mut f = Faults::default();
        if s == "none" {
            return Ok(f);
        }
        let bad =
            || format!("{s:?} is not a fault setting (none, fail0@10, loss0.2, range3, rangeinf)");
        for part in s.split('+') {
            if let Some(r) = part.strip_prefix("range") {
                f.range = Some(r.parse().map_err(|_| bad())?);
            } else if let Some(rest) = part.strip_prefix("fail") {
                let (a, r) = rest.split_once('@').ok_or_else(bad)?;
                f.fail = Some((a.parse().map_err(|_| bad())?, r.parse().map_err(|_| bad())?));
            } else if let Some(q) = part.strip_prefix("loss") {
                f.loss = q.parse().map_err(|_| bad())?;
            } else {
                return Err(bad());
            }
        }
        Ok(f)
    }
}

/// Serde of [`Faults`] as its [`label`](Faults::label) (the `fault` column of `runs.csv`).
pub mod fault_label {
    use serde::{Deserialize, Deserializer, Serializer};

    use super::Faults;

    /// Writes the label.
    pub fn serialize<S: Serializer>(f: &Faults, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&f.label())
    }

    /// Reads a label.
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Faults, D::Error> {
        let s = String::deserialize(d)?;
        s.parse().map_err(serde::de::Error::custom)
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

impl MethodSpec {
    /// `kind` with the default parameters, f64 field, view range 2, the core's round limit and
    /// no faults.
    pub fn new(kind: MethodKind) -> MethodSpec {
        MethodSpec {
            kind,
            params: Params::default(),
            field: FieldType::F64,
            view_range: mazeswarm_core::explorer::DEFAULT_VIEW_RANGE,
            round_limit: None,
            faults: Faults::default(),
        }
    }

    /// The same spec with HEDAC's field of type `field`.
    pub fn with_field(self, field: FieldType) -> MethodSpec {
        MethodSpec { field, ..self }
    }

    /// The spec of a scenario file.
    pub fn of(s: &Scenario) -> MethodSpec {
        MethodSpec {
            kind: s.method,
            params: s.params,
            field: FieldType::F64,
            view_range: s.view_range,
            round_limit: None,
            faults: Faults::default(),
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
}

impl std::fmt::Debug for Record<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Record")
            .field("trace", &self.trace)
            .field("on_round", &self.on_round.is_some())
            .finish()
    }
}

/// One run's result.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RunResult {
    /// Method name.
    pub method: &'static str,
    /// Rounds.
    pub rounds: u32,
    /// Total moves.
    pub cost: u64,
    /// Why the run ended (`explored`, `stuck`, `stalled`, `round_limit`, `no_progress` or
    /// `unreachable` in JSON).
    #[serde(with = "StopReasonDef")]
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
    #[serde(flatten)]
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
    #[serde(skip_serializing_if = "Option::is_none")]
    pub trace: Option<Vec<Vec<[usize; 2]>>>,
    /// `goals[0]` = initial goals, `goals[r]` = goals after round `r`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub goals: Option<Vec<Vec<[usize; 2]>>>,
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

    /// The result with its energy priced by `model`.
    pub fn priced(mut self, model: &EnergyModel) -> Self {
        self.energy_j = model.joules(&self.activity);
        self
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
}

impl std::fmt::Display for SimError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SimError::Setup(e) => e.fmt(f),
            SimError::Thread(e) => write!(f, "cannot start a thread for a large planner: {e}"),
            SimError::Radio(e) => write!(f, "radio: {e}"),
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

/// Runs a scenario with its trace.
pub fn replay(s: &Scenario) -> Result<RunResult, SimError> {
    replay_with(s, None)
}

/// Runs a scenario with its trace, showing every round to `on_round`.
pub fn replay_with<'a>(
    s: &Scenario,
    on_round: Option<&'a mut RoundHook<'a>>,
) -> Result<RunResult, SimError> {
    let maze = Maze::from_rows(&s.maze);
    simulate(
        &maze,
        &s.starts,
        &MethodSpec::of(s),
        Record {
            trace: true,
            on_round,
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

/// Reads and replays one scenario file: the JSON line `mazeswarm replay` prints for it, with
/// the scenario's `name` first, or what is wrong with the file.
pub fn replay_line(path: &std::path::Path) -> Result<String, ReplayError> {
    replay_line_with(path, None)
}

/// [`replay_line`], showing every round to `on_round`.
pub fn replay_line_with<'a>(
    path: &std::path::Path,
    on_round: Option<&'a mut RoundHook<'a>>,
) -> Result<String, ReplayError> {
    let s = Scenario::from_file(path).map_err(ReplayError::Scenario)?;
    let r = replay_with(&s, on_round).map_err(ReplayError::Sim)?;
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
    fn fault_labels_read_back() {
        for f in [
            Faults::default(),
            Faults {
                fail: Some((0, 10)),
                ..Faults::default()
            },
            Faults {
                loss: 0.2,
                ..Faults::default()
            },
            Faults {
                fail: Some((3, 7)),
                loss: 0.05,
                range: None,
            },
            Faults {
                range: Some(crate::radio::CommRange::Quarter),
                ..Faults::default()
            },
            Faults {
                loss: 0.1,
                range: Some(crate::radio::CommRange::Cells(3)),
                ..Faults::default()
            },
            Faults {
                range: Some(crate::radio::CommRange::Inf),
                ..Faults::default()
            },
        ] {
            assert_eq!(f.label().parse::<Faults>(), Ok(f), "{}", f.label());
        }
        assert!("fail0".parse::<Faults>().is_err());
        assert!("lost0.2".parse::<Faults>().is_err());
        assert!("range-3".parse::<Faults>().is_err());
        assert_eq!(
            Faults {
                loss: 0.1,
                range: Some(crate::radio::CommRange::Cells(3)),
                ..Faults::default()
            }
            .label(),
            "range3+loss0.1"
        );
    }
}
