//! One run of a generated maze from its settings, as `mazeswarm run` takes them: every flag a
//! field with the CLI's default, checked once ([`RunSettings::check`]) and run through
//! [`simulate`](crate::simulate). The command line and the Python package both fill a
//! [`RunSettings`] and call [`RunSettings::run`], so they print the same numbers for the same
//! settings.
//!
//! ```
//! use mazeswarm_sim::run::RunSettings;
//! let mut s = RunSettings::default();
//! s.agents = 2;
//! s.size = 9;
//! let out = s.run(Default::default()).unwrap();
//! assert_eq!(out.result.stopped, mazeswarm_core::StopReason::Explored);
//! // A radio run: every robot its own planner, a range of 3 cells.
//! s.comm_range = Some(mazeswarm_sim::air::CommRange::Cells(3));
//! let radio = s.run(Default::default()).unwrap();
//! assert!(radio.result.comm.is_some());
//! // A flag that would do nothing is an error, not silence.
//! s.method = mazeswarm_core::MethodKind::Hedac;
//! s.zones = true;
//! assert!(s.check().unwrap_err().to_string().contains("--zones"));
//! ```

use mazeswarm_core::methods::{AnyMethod, Build, HedacField, Method, Params, Properties};
use mazeswarm_core::{MethodKind, robot::MAX_VIEW_RANGE};
use rand_xoshiro::Xoshiro256PlusPlus;
use serde::{Deserialize, Serialize};

use crate::air::{Comm, CommModel, CommRange, Presume, Relay};
use crate::energy::Prices;
use crate::sim::{Faults, Maze, Planner, Record, RunResult, RunSpec, SimError};

/// The settings of one run of a generated maze: `mazeswarm run`'s flags, each with its
/// default. Deserialized from a map of them (unknown keys are refused), as the Python
/// package's keyword arguments are.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
#[non_exhaustive]
pub struct RunSettings {
    /// The model (`--model`; ours): our team or radio planner, or the follow-up paper's
    /// (`p2`, docs/paper2.md §6).
    pub model: Model,
    /// The method (`--method`; default cu_new).
    #[serde(with = "method_name")]
    pub method: MethodKind,
    /// Side of the maze, generated `2 * floor(size / 2) + 1` cells wide (`--size`; 15).
    pub size: usize,
    /// Obstacle probability (`--obstacle-prob`; 0.85).
    pub obstacle_prob: f64,
    /// Seed of the maze and the starts (`--seed`; 1).
    pub seed: u64,
    /// Number of agents (`--agents`; 4).
    pub agents: usize,
    /// View range (`--view-range`; 2).
    pub view_range: u8,
    /// Lambda of cu_new, cu_jgr and cu_zone (`--lambda`; the method's default).
    pub lambda: Option<f64>,
    /// HEDAC's alpha (`--hedac-alpha`; 10).
    pub hedac_alpha: f64,
    /// HEDAC's Jacobi sweeps per round (`--hedac-iterations`; 100).
    pub hedac_iterations: u32,
    /// HEDAC's field type (`--hedac-field`; f64).
    #[serde(with = "field_name")]
    pub hedac_field: HedacField,
    /// Seed of a method's own random source (`--method-seed`; 0).
    pub method_seed: u64,
    /// Robots that fail, `(robot, round)` (`--fail K@R`, repeatable).
    pub fail: Vec<(usize, u32)>,
    /// Loss probability (`--loss-prob`; 0): the team's observations a round late, or on a
    /// radio run frames lost.
    pub loss_prob: f64,
    /// A radio run even with every radio setting at its default (`--decentralized`).
    pub decentralized: bool,
    /// Radio range (`--comm-range R|inf|quarter`; not given: `None`). In a map of settings
    /// a number of cells, or `"inf"` or `"quarter"`.
    #[serde(with = "range_setting")]
    pub comm_range: Option<CommRange>,
    /// Who in range hears (`--comm-model`; manhattan when on the radio).
    pub comm_model: Option<CommModel>,
    /// Largest radio frame, bytes (`--mtu`; 64 when on the radio).
    pub mtu: Option<usize>,
    /// Rounds after which an unheard teammate's claims lapse (`--claim-expiry`; 10).
    pub claim_expiry: Option<u32>,
    /// Zones (`--zones`).
    pub zones: bool,
    /// What robots are told beyond the radio (`--presume`; off).
    pub presume: Option<Presume>,
    /// What robots forward of what they heard (`--relay off|deltas|all`; not given: the
    /// radio's default, [`Comm::PERFECT`]'s).
    pub relay: Option<Relay>,
    /// Energy prices (`--energy`; a TurtleBot3 Burger's).
    pub energy: Prices,
}

impl Default for RunSettings {
    fn default() -> Self {
        let p = Params::new();
        RunSettings {
            model: Model::Ours,
            method: MethodKind::CuNew,
            size: 15,
            obstacle_prob: 0.85,
            seed: 1,
            agents: 4,
            view_range: mazeswarm_core::explorer::DEFAULT_VIEW_RANGE,
            lambda: None,
            hedac_alpha: p.hedac_alpha,
            hedac_iterations: p.hedac_iterations,
            hedac_field: HedacField::F64,
            method_seed: 0,
            fail: Vec::new(),
            loss_prob: 0.0,
            decentralized: false,
            comm_range: None,
            comm_model: None,
            mtu: None,
            claim_expiry: None,
            zones: false,
            presume: None,
            relay: None,
            energy: Prices::default(),
        }
    }
}

/// Which model a run uses (`--model`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Model {
    /// mazeswarm's own: the team planner, or the radio planner with a radio setting.
    #[default]
    Ours,
    /// The follow-up paper's limited-communication model ([`Planner::P2`]).
    P2,
}

impl Model {
    /// `ours` or `p2`.
    pub fn name(self) -> &'static str {
        match self {
            Model::Ours => "ours",
            Model::P2 => "p2",
        }
    }
}

impl std::fmt::Display for Model {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Model {
    type Err = String;

    fn from_str(s: &str) -> Result<Model, String> {
        match s {
            "ours" => Ok(Model::Ours),
            "p2" => Ok(Model::P2),
            _ => Err(format!("{s:?} is not a model (ours or p2)")),
        }
    }
}

/// The settings that mean nothing under `--model p2` (its published code has no faults, no
/// radio of ours and no trace to price), or `None` if none is given. `radio` says whether a
/// radio setting is given.
pub fn refused_under_p2(
    method: MethodKind,
    radio: bool,
    faults: bool,
    hedac_field: HedacField,
) -> Option<String> {
    if !MethodKind::ALL.contains(&method) {
        return Some(format!(
            "--method {method} is not one of the paper's seven, which the p2 model runs"
        ));
    }
    if radio {
        return Some(
            "--decentralized / --comm-range and the radio flags do not work with --model p2 (its broadcast range is the paper's, floor(max(rows, cols) / 4))".into(),
        );
    }
    if faults {
        return Some(
            "--fail and --loss-prob do not work with --model p2 (its published code has no faults)"
                .into(),
        );
    }
    if hedac_field != HedacField::F64 {
        return Some(
            "--hedac-field does not work with --model p2 (its HEDAC is the published code's, f64)"
                .into(),
        );
    }
    None
}

/// A setting that cannot be run, with the flag it came from: one line, as the CLI prints it.
#[derive(Debug, Clone, PartialEq)]
pub struct SettingsError(pub String);

impl std::fmt::Display for SettingsError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for SettingsError {}

/// Why a run could not be made: its settings, or the run itself.
#[derive(Debug)]
pub enum RunError {
    /// The settings.
    Settings(SettingsError),
    /// The run.
    Sim(SimError),
}

impl std::fmt::Display for RunError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RunError::Settings(e) => e.fmt(f),
            RunError::Sim(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for RunError {}

impl From<SettingsError> for RunError {
    fn from(e: SettingsError) -> Self {
        RunError::Settings(e)
    }
}

impl From<SimError> for RunError {
    fn from(e: SimError) -> Self {
        RunError::Sim(e)
    }
}

/// A checked run: its maze, its starts and its spec.
#[derive(Clone, Debug, PartialEq)]
pub struct Setup {
    /// The generated maze.
    pub maze: Maze,
    /// The starts, `(row, col)`.
    pub starts: Vec<(usize, usize)>,
    /// The run's spec (planner included).
    pub spec: RunSpec,
}

/// A finished run: its result (priced with the settings' energy prices, with the lower bound
/// of its maze) and the settings' maze figures, for a printer.
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome {
    /// The result.
    pub result: RunResult,
    /// Rows of the maze.
    pub rows: usize,
    /// Columns of the maze.
    pub cols: usize,
}

fn bad(msg: String) -> SettingsError {
    SettingsError(msg)
}

/// What `kind` declares about itself (built once with the default parameters to ask it).
pub fn properties_of(kind: MethodKind) -> Properties {
    struct Ask;
    impl Build<1, 1, Xoshiro256PlusPlus> for Ask {
        type Output = Properties;
        fn with<M>(self, make: impl Fn() -> M) -> Properties
        where
            M: Method<1> + Method<1, u8> + Into<AnyMethod<1, 1, Xoshiro256PlusPlus>>,
        {
            Method::<1>::properties(&make())
        }
    }
    kind.build::<1, 1, Xoshiro256PlusPlus, _>(&Params::new(), Ask)
        .unwrap_or(Properties::builtin(kind))
}

/// Refuses radio settings that would change nothing with method `m`: zones with a method
/// that does not choose goals by zone, presumed-seen marks with one that does not read them.
pub fn check_method_flags(
    m: MethodKind,
    zones: bool,
    presume: Presume,
) -> Result<(), SettingsError> {
    let props = properties_of(m);
    if zones && !props.zones {
        return Err(bad(format!(
            "--zones changes nothing with {m}: only cu_new and nf choose goals by zone"
        )));
    }
    if presume == Presume::Oracle && !props.presumed {
        return Err(bad(format!(
            "--presume oracle changes nothing with {m}: only cu_new prefers cells no teammate is presumed to have seen"
        )));
    }
    Ok(())
}

impl RunSettings {
    /// True if any radio setting is given: the run is then a radio run.
    pub fn is_radio(&self) -> bool {
        self.decentralized
            || self.comm_range.is_some()
            || self.comm_model.is_some()
            || self.mtu.is_some()
            || self.claim_expiry.is_some()
            || self.zones
            || self.presume.is_some()
            || self.relay.is_some()
    }

    /// The method's parameters.
    pub fn params(&self) -> Params {
        Params::new()
            .with_lambda(self.lambda)
            .with_hedac(self.hedac_alpha, self.hedac_iterations)
            .with_hedac_field(self.hedac_field)
            .with_seed(self.method_seed)
    }

    /// The planner on a `rows x cols` maze.
    pub fn planner(&self, rows: usize, cols: usize) -> Planner {
        if self.model == Model::P2 {
            return Planner::P2;
        }
        if !self.is_radio() {
            return Planner::Team;
        }
        let d = Comm::PERFECT;
        Planner::Radio(Comm {
            range: self.comm_range.and_then(|r| r.on(rows, cols)),
            model: self.comm_model.unwrap_or(d.model),
            mtu: self.mtu.unwrap_or(d.mtu),
            expiry: self.claim_expiry,
            zones: self.zones,
            presume: self.presume.unwrap_or(d.presume),
            relay: self.relay.unwrap_or(d.relay),
        })
    }

    /// Checks every setting against the others (a flag that would change nothing is an
    /// error naming it), generates the maze and makes the run's spec.
    pub fn check(&self) -> Result<Setup, SettingsError> {
        let m = self.method;
        if !(0.0..=1.0).contains(&self.obstacle_prob) {
            return Err(bad(format!(
                "--obstacle-prob {} is outside [0, 1]",
                self.obstacle_prob
            )));
        }
        if !(0.0..=1.0).contains(&self.loss_prob) {
            return Err(bad(format!(
                "--loss-prob {} is outside [0, 1]",
                self.loss_prob
            )));
        }
        if self.model == Model::P2 {
            let faults = !self.fail.is_empty() || self.loss_prob > 0.0;
            if let Some(e) = refused_under_p2(m, self.is_radio(), faults, self.hedac_field) {
                return Err(bad(e));
            }
            if self.method_seed != 0 {
                return Err(bad("--method-seed does not work with --model p2 (its random source, the initial goals and cu_mnm's ties, is seeded from --seed, as a sweep seeds it)".into()));
            }
            if self.energy != Prices::default() {
                return Err(bad(
                    "--energy does not work with --model p2 (it records no trace, so no energy)"
                        .into(),
                ));
            }
        }
        check_method_flags(m, self.zones, self.presume.unwrap_or_default())?;
        for (i, &(k, _)) in self.fail.iter().enumerate() {
            if self.fail[..i].iter().any(|&(j, _)| j == k) {
                return Err(bad(format!("--fail names robot {k} twice")));
            }
        }
        if self.agents == 0 || self.agents > crate::scenario::MAX_AGENTS {
            return Err(bad(format!(
                "--agents {} is not in 1..={}",
                self.agents,
                crate::scenario::MAX_AGENTS
            )));
        }
        if let Some(&(k, _)) = self.fail.iter().find(|&&(k, _)| k >= self.agents) {
            return Err(bad(format!(
                "--fail names robot {k}, but there are {} robots (0..{})",
                self.agents, self.agents
            )));
        }
        if self.fail.iter().any(|&(_, r)| r == 0) {
            return Err(bad("--fail: rounds count from 1".into()));
        }
        let (maze, starts) = Maze::generate(self.size, self.obstacle_prob, self.agents, self.seed)
            .map_err(|e| bad(e.to_string()))?;
        let planner = self.planner(maze.rows, maze.cols);
        if let Planner::Radio(c) = planner {
            if self.view_range > MAX_VIEW_RANGE {
                return Err(bad(format!(
                    "--view-range {} is larger than a radio robot's limit {MAX_VIEW_RANGE} (a turn's news must fit one report; the team planner takes up to the maze's side)",
                    self.view_range
                )));
            }
            let (lo, hi) = (mazeswarm_core::wire::MIN_MTU, mazeswarm_core::wire::MAX_MTU);
            if !(lo..=hi).contains(&c.mtu) {
                return Err(bad(format!("--mtu {} is not in {lo}..={hi} bytes", c.mtu)));
            }
            if c.expiry == Some(0) {
                return Err(bad("--claim-expiry must be at least 1 round".into()));
            }
        }
        let mut params = self.params();
        if self.model == Model::P2 {
            // The p2 model's own random source, from the maze's seed as a sweep seeds it.
            params = params.with_seed(self.seed);
        }
        params
            .validate()
            .map_err(|e| bad(format!("method parameters: {e}")))?;
        let side = maze.rows.max(maze.cols);
        if self.view_range == 0 || usize::from(self.view_range) > side {
            return Err(bad(format!(
                "--view-range {} is not in 1..={side} (the maze's side)",
                self.view_range
            )));
        }
        Ok(Setup {
            maze,
            starts,
            spec: RunSpec {
                kind: self.method,
                params,
                view_range: self.view_range,
                round_limit: None,
                faults: Faults {
                    fail: self.fail.clone(),
                    loss: self.loss_prob,
                },
                planner,
            },
        })
    }

    /// Checks the settings and runs them: the result priced with the settings' energy
    /// prices and bounded by its maze's lower bound, as `mazeswarm run` prints it.
    pub fn run(&self, record: Record<'_>) -> Result<Outcome, RunError> {
        let setup = self.check()?;
        Ok(self.run_checked(&setup, record)?)
    }

    /// Runs `setup`, the result of [`check`](Self::check) on these settings, as
    /// [`run`](Self::run) does (for a caller that needed the setup first: the maze is not
    /// generated twice).
    pub fn run_checked(&self, setup: &Setup, record: Record<'_>) -> Result<Outcome, SimError> {
        let r = crate::sim::simulate(&setup.maze, &setup.starts, &setup.spec, record)?;
        Ok(Outcome {
            result: r.priced(&self.energy.model()).bounded(crate::bound::of(
                &setup.maze,
                &setup.starts,
                setup.spec.view_range,
            )),
            rows: setup.maze.rows,
            cols: setup.maze.cols,
        })
    }
}

/// Serde of a [`MethodKind`] by its name.
mod method_name {
    use mazeswarm_core::MethodKind;
    use serde::{Deserialize, Deserializer, Serializer};

    pub(super) fn serialize<S: Serializer>(m: &MethodKind, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(m.name())
    }

    pub(super) fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<MethodKind, D::Error> {
        let name = String::deserialize(d)?;
        name.parse()
            .map_err(|e| serde::de::Error::custom(format!("{name:?}: {e}")))
    }
}

/// Serde of a radio range setting: a number of cells, `"inf"`, `"quarter"` or a number as
/// text; `null` or absent, not given.
mod range_setting {
    use serde::{Deserialize, Deserializer, Serializer};

    use crate::air::CommRange;

    pub(super) fn serialize<S: Serializer>(r: &Option<CommRange>, s: S) -> Result<S::Ok, S::Error> {
        match r {
            None => s.serialize_none(),
            Some(CommRange::Cells(n)) => s.serialize_u32(*n),
            Some(r) => s.serialize_str(&r.label()),
        }
    }

    #[derive(Deserialize)]
    #[serde(untagged)]
    enum Given {
        Number(i64),
        Name(String),
    }

    pub(super) fn deserialize<'de, D: Deserializer<'de>>(
        d: D,
    ) -> Result<Option<CommRange>, D::Error> {
        match Option::<Given>::deserialize(d)? {
            None => Ok(None),
            Some(Given::Number(n)) => {
                u32::try_from(n)
                    .map(|n| Some(CommRange::Cells(n)))
                    .map_err(|_| {
                        serde::de::Error::custom(format!(
                            "{n} is not a radio range (a number of cells, inf or quarter)"
                        ))
                    })
            }
            Some(Given::Name(n)) => n.parse().map(Some).map_err(serde::de::Error::custom),
        }
    }
}

/// Serde of a [`HedacField`] by its name.
mod field_name {
    use mazeswarm_core::methods::HedacField;
    use serde::{Deserialize, Deserializer, Serializer};

    pub(super) fn serialize<S: Serializer>(f: &HedacField, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(f.name())
    }

    pub(super) fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<HedacField, D::Error> {
        let name = String::deserialize(d)?;
        name.parse()
            .map_err(|e| serde::de::Error::custom(format!("{name:?}: {e}")))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn settings_read_from_a_map_refuse_unknown_keys() {
        let s: RunSettings =
            serde_json::from_str(r#"{"method": "nf", "agents": 2, "comm_range": 3}"#).unwrap();
        assert_eq!(s.method, MethodKind::Nf);
        assert_eq!(s.comm_range, Some(CommRange::Cells(3)));
        let q: RunSettings = serde_json::from_str(r#"{"comm_range": "quarter"}"#).unwrap();
        assert_eq!(q.comm_range, Some(CommRange::Quarter));
        let e = serde_json::from_str::<RunSettings>(r#"{"comm_range": -1}"#).unwrap_err();
        assert!(e.to_string().contains("not a radio range"), "{e}");
        assert!(s.is_radio());
        let e = serde_json::from_str::<RunSettings>(r#"{"agent": 2}"#).unwrap_err();
        assert!(e.to_string().contains("unknown field `agent`"), "{e}");
        let e = serde_json::from_str::<RunSettings>(r#"{"method": "cu_old"}"#).unwrap_err();
        assert!(e.to_string().contains("unknown method"), "{e}");
    }

    #[test]
    fn flags_that_would_do_nothing_are_refused() {
        let with = |f: &dyn Fn(&mut RunSettings)| {
            let mut s = RunSettings::default();
            f(&mut s);
            s.check().map(|_| ()).map_err(|e| e.0)
        };
        for m in [MethodKind::Hedac, MethodKind::CuBso, MethodKind::CuJgr] {
            let e = with(&|s| {
                s.method = m;
                s.zones = true;
            });
            assert!(e.unwrap_err().contains("--zones changes nothing"), "{m}");
        }
        for m in [MethodKind::Nf, MethodKind::Hedac, MethodKind::CuBso] {
            let e = with(&|s| {
                s.method = m;
                s.presume = Some(Presume::Oracle);
            });
            assert!(e.unwrap_err().contains("--presume oracle"), "{m}");
        }
        assert!(with(&|s| s.zones = true).is_ok());
        assert!(
            with(&|s| {
                s.method = MethodKind::Nf;
                s.zones = true;
            })
            .is_ok()
        );
        assert!(with(&|s| s.presume = Some(Presume::Oracle)).is_ok());
        // The radio robot's view range limit is named as such, not as `1..=4` of no flag.
        let e = with(&|s| {
            s.view_range = 5;
            s.comm_range = Some(CommRange::Cells(3));
        })
        .unwrap_err();
        assert!(e.contains("--view-range 5") && e.contains("radio"), "{e}");
        assert!(with(&|s| s.view_range = 5).is_ok());
        let e = with(&|s| s.fail = vec![(1, 3), (1, 5)]).unwrap_err();
        assert!(e.contains("twice"), "{e}");
        let e = with(&|s| s.fail = vec![(4, 3)]).unwrap_err();
        assert!(e.contains("robot 4"), "{e}");
    }

    #[test]
    fn a_radio_run_has_every_team_field_and_its_own() {
        let mut s = RunSettings::default();
        let team = s.run(Record::default()).unwrap().result;
        s.comm_range = Some(CommRange::Inf);
        let radio = s.run(Record::default()).unwrap().result;
        // With a perfect radio the robots decide as the team.
        assert_eq!(team.trace_checksum, radio.trace_checksum);
        assert_eq!((team.rounds, team.cost), (radio.rounds, radio.cost));
        let keys = |r: &RunResult| -> Vec<String> {
            match serde_json::to_value(r).unwrap() {
                serde_json::Value::Object(o) => o.keys().cloned().collect(),
                _ => Vec::new(),
            }
        };
        let (t, r) = (keys(&team), keys(&radio));
        assert!(t.iter().all(|k| r.contains(k)), "{t:?} / {r:?}");
        for k in [
            "comm_range",
            "zones",
            "claim_expiry",
            "rounds_all_know",
            "comm_bytes",
        ] {
            assert!(
                r.contains(&k.to_owned()) && !t.contains(&k.to_owned()),
                "{k}"
            );
        }
        // Moves are the energy's unit: every move of the run, on either planner.
        let c = radio.comm.unwrap();
        assert_eq!(team.activity.moves, team.cost);
        assert_eq!(radio.activity.moves, c.cost_all);
        assert!(c.rounds_all_know.is_none_or(|a| a <= c.rounds_simulated));
    }
}
