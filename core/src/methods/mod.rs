//! The exploration methods behind one interface, [`Method`].
//!
//! Goal-based methods (every method but HEDAC) assign goals at the end of each round and move
//! each agent one step along a path to its goal; HEDAC computes a field at the start of each
//! round and climbs it. [`AnyMethod`] chooses one at run time by [`MethodKind`].
//!
//! A method plans on views: a [`TeamView`] of up to `AGENTS` agents and a
//! [`BfsView`] of search scratch, both with the map's capacity erased,
//! so a method is compiled once per team size and search width, whatever the map's
//! capacity; only the [`Explorer`](crate::Explorer) knows `CELLS`. Methods with state per
//! cell (HEDAC's field, cu_bso's tables) carry their own capacity and read a map larger
//! than it as having no such cells (never a panic).

use core::fmt;
use core::str::FromStr;

use fixed::types::I16F16;

use crate::stop::StopReason;

pub use crate::error::ParamError;
use crate::grid::Cell;
use crate::search::{BfsView, Blocking, Layout, PathRule, Width};
use crate::sense::AgentId;
use crate::team::TeamView;

pub mod cu_bso;
pub mod cu_jgr;
pub mod cu_mnm;
pub mod cu_new;
pub mod cu_zone;
pub mod flood_fill;
pub mod hedac;
pub mod nf;

pub use cu_bso::CuBso;
pub use cu_jgr::CuJgr;
pub use cu_mnm::CuMnm;
pub use cu_new::CuNew;
pub use cu_zone::{CuZone, ZoneParams};
pub use flood_fill::FloodFill;
pub use hedac::{FieldNum, Hedac, HedacField, UnknownField};
pub use nf::Nf;

/// What a method declares about itself, read once by the explorer and the robot (smoltcp's
/// `DeviceCapabilities` is the model): one plain value the method returns, so that nothing
/// outside a method needs to know which method it is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub struct Properties {
    /// The method's name in outputs.
    pub name: &'static str,
    /// Which of the built-in methods this is; `None` for a method defined elsewhere
    /// (`core/examples/custom_method.rs`).
    pub kind: Option<MethodKind>,
    /// The method's agents follow goals, so the explorer reports them (every built-in method
    /// but HEDAC).
    pub uses_goals: bool,
    /// The method plans a path afresh at every turn from what it knows, so a robot's replica
    /// replans a teammate's reported turn too (cu_mnm's random walk back).
    pub replans_every_turn: bool,
    /// The assignment plans agents in the team's order, each agent's goal depending only on
    /// the team's state and on the goals of the agents before it, and skips an agent that
    /// [`TeamView::is_planned`] rules out, leaving its goal as it is. A robot's replica then
    /// plans only its own goal and takes the goals of the teammates before it from their
    /// reports of the round, and its decisions stay the team planner's
    /// (docs/decentralized.md §4). When false the replica plans the whole team, which is
    /// always exact, only slower.
    pub plans_in_order: bool,
    /// The path rule of a goal-based method: its agents walk the shortest path to their goal
    /// that this rule picks (docs/model.md §3).
    pub path_rule: PathRule,
    /// How the method's runs end besides a complete map and the round limit.
    pub stop_policy: StopPolicy,
    /// The method honours a robot's zone ([`TeamView::in_zone`]): a radio team's
    /// `RobotConfig::zones` changes its decisions.
    pub zones: bool,
    /// The method prefers unknown cells not presumed seen by a teammate
    /// (`KnownMapView::is_presumed_seen`): marks on its map change its decisions.
    pub presumed: bool,
}

impl Properties {
    /// A goal-based method defined outside this crate, called `name`: goals, rule SNEW,
    /// [`StopPolicy::GOALS`], the whole team planned by every replica.
    pub const fn custom(name: &'static str) -> Properties {
        Properties {
            name,
            kind: None,
            uses_goals: true,
            replans_every_turn: false,
            plans_in_order: false,
            path_rule: PathRule::Snew,
            stop_policy: StopPolicy::GOALS,
            zones: false,
            presumed: false,
        }
    }

    /// The built-in method `kind` as the [`custom`](Self::custom) defaults describe it, named
    /// and kinded; each method sets what differs.
    pub const fn builtin(kind: MethodKind) -> Properties {
        Properties {
            name: kind.name(),
            kind: Some(kind),
            ..Properties::custom(kind.name())
        }
    }

    /// With `uses_goals`.
    #[must_use]
    pub const fn with_goals(self, uses_goals: bool) -> Properties {
        Properties { uses_goals, ..self }
    }

    /// With `replans_every_turn`.
    #[must_use]
    pub const fn with_replanning(self, replans_every_turn: bool) -> Properties {
        Properties {
            replans_every_turn,
            ..self
        }
    }

    /// With `plans_in_order`.
    #[must_use]
    pub const fn with_order(self, plans_in_order: bool) -> Properties {
        Properties {
            plans_in_order,
            ..self
        }
    }

    /// With `path_rule`.
    #[must_use]
    pub const fn with_path_rule(self, path_rule: PathRule) -> Properties {
        Properties { path_rule, ..self }
    }

    /// With `zones`.
    #[must_use]
    pub const fn with_zones(self, zones: bool) -> Properties {
        Properties { zones, ..self }
    }

    /// With `presumed`.
    #[must_use]
    pub const fn with_presumed(self, presumed: bool) -> Properties {
        Properties { presumed, ..self }
    }

    /// With `stop_policy`.
    #[must_use]
    pub const fn with_stop_policy(self, stop_policy: StopPolicy) -> Properties {
        Properties {
            stop_policy,
            ..self
        }
    }
}

/// An exploration method: goal assignment and the choice of each agent's next cell, for teams
/// of up to `AGENTS` agents, searching with distances of width `S`.
pub trait Method<const AGENTS: usize, S: Layout = u16> {
    /// What the method is and how it plans ([`Properties`]).
    fn properties(&self) -> Properties;

    /// Called once at the start of every round, before any agent moves.
    fn begin_round(&mut self, team: &TeamView<AGENTS>) {
        let _ = team;
    }

    /// Assigns goals: once with `initial = true` after the first sensing, then at the end of
    /// every round.
    fn assign(&mut self, team: &mut TeamView<AGENTS>, bfs: &mut BfsView<'_, S>, initial: bool);

    /// The cell `agent` moves to now (an orthogonal neighbour), or `None` to stay. By
    /// default, the goal-based move: the first step on the [`Properties::path_rule`] path to
    /// the agent's goal, other agents blocking ([`goal_step`]), so that a goal-based method
    /// is its assignment and its path rule and nothing else.
    fn next_cell(
        &mut self,
        team: &TeamView<AGENTS>,
        agent: AgentId,
        bfs: &mut BfsView<'_, S>,
    ) -> Option<Cell> {
        goal_step(team, agent, bfs, self.properties().path_rule)
    }
}

/// How a method's runs end besides a complete map and the round limit (docs/model.md §9).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub struct StopPolicy {
    /// Rounds without any move (counted over the whole run) that end the run ...
    pub idle_rounds: u32,
    /// ... with this reason.
    pub idle_reason: StopReason,
    /// End the run with [`StopReason::Unreachable`] as soon as no unknown cell can be reached,
    /// for a method whose own rules would never end it (HEDAC: its agents keep moving).
    pub when_unreachable: bool,
}

impl StopPolicy {
    /// Goal-based methods: the first round in which nobody moves ends the run as `Stuck`
    /// (nothing unknown is reachable for anyone, or everyone waits for ever).
    pub const GOALS: StopPolicy = StopPolicy::new(1, StopReason::Stuck, false);

    /// A policy: `idle_rounds` rounds without any move end the run as `idle_reason`
    /// (at least 1 round); `when_unreachable` as [`StopPolicy::when_unreachable`].
    pub const fn new(idle_rounds: u32, idle_reason: StopReason, when_unreachable: bool) -> Self {
        StopPolicy {
            idle_rounds: if idle_rounds == 0 { 1 } else { idle_rounds },
            idle_reason,
            when_unreachable,
        }
    }
}

/// The first step on the `rule` path from `agent` to its goal, on the planning grid where
/// other agents block (docs/model.md §3).
pub fn goal_step<const AGENTS: usize, L: Layout>(
    team: &TeamView<AGENTS>,
    agent: AgentId,
    bfs: &mut BfsView<'_, L>,
    rule: PathRule,
) -> Option<Cell> {
    let start = team.position(agent);
    let goal = *team.goals().get(agent)?;
    if goal == start {
        return None;
    }
    let d = bfs.run_to(team.map(), start, Blocking::Agents, goal)?;
    bfs.first_step_from(&team.dims(), goal, d, rule)
}

/// The methods by name.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum MethodKind {
    /// The paper's method, New-CU-DIFFGOAL-PATH.
    CuNew,
    /// Nearest frontier (Yamauchi 1998).
    Nf,
    /// Cost-utility of Marjovi et al. 2009.
    CuMnm,
    /// Cost-utility of Julia et al. 2012.
    CuJgr,
    /// Bautin, Simonin, Charpillet 2011.
    CuBso,
    /// Flood-fill baseline.
    FloodFill,
    /// HEDAC (Crnkovic, Ivic, Zovko 2023).
    Hedac,
    /// Beyond the paper: cu_new with zones (docs/methods-beyond.md).
    CuZone,
}

impl MethodKind {
    /// Every method, in the order the paper lists them.
    pub const ALL: [MethodKind; 7] = [
        MethodKind::CuNew,
        MethodKind::Nf,
        MethodKind::CuMnm,
        MethodKind::CuJgr,
        MethodKind::CuBso,
        MethodKind::FloodFill,
        MethodKind::Hedac,
    ];

    /// The methods beyond the paper's seven.
    pub const BEYOND: [MethodKind; 1] = [MethodKind::CuZone];

    /// Every method: the paper's seven ([`ALL`](Self::ALL)), then those beyond it
    /// ([`BEYOND`](Self::BEYOND)).
    #[expect(
        clippy::indexing_slicing,
        reason = "evaluated at compile time: an index out of range fails the build"
    )]
    pub const EVERY: [MethodKind; Self::ALL.len() + Self::BEYOND.len()] = {
        let mut out = [MethodKind::CuNew; Self::ALL.len() + Self::BEYOND.len()];
        let mut i = 0;
        while i < out.len() {
            out[i] = if i < Self::ALL.len() {
                Self::ALL[i]
            } else {
                Self::BEYOND[i - Self::ALL.len()]
            };
            i += 1;
        }
        out
    };

    /// The method's name as scenario files and the CLI write it.
    pub const fn name(self) -> &'static str {
        match self {
            MethodKind::CuNew => "cu_new",
            MethodKind::Nf => "nf",
            MethodKind::CuMnm => "cu_mnm",
            MethodKind::CuJgr => "cu_jgr",
            MethodKind::CuBso => "cu_bso",
            MethodKind::FloodFill => "flood_fill",
            MethodKind::Hedac => "hedac",
            MethodKind::CuZone => "cu_zone",
        }
    }

    /// True for every method but HEDAC.
    pub const fn uses_goals(self) -> bool {
        !matches!(self, MethodKind::Hedac)
    }

    /// The default lambda of a method that has one.
    pub const fn default_lambda(self) -> Option<f64> {
        match self {
            MethodKind::CuNew => Some(cu_new::DEFAULT_LAMBDA),
            MethodKind::CuJgr => Some(cu_jgr::DEFAULT_LAMBDA),
            MethodKind::CuZone => Some(cu_zone::DEFAULT_LAMBDA),
            _ => None,
        }
    }
}

impl fmt::Display for MethodKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A method name that is not one of [`MethodKind::EVERY`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct UnknownMethod;

impl fmt::Display for UnknownMethod {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("unknown method (expected one of cu_new, nf, cu_mnm, cu_jgr, cu_bso, flood_fill, hedac, cu_zone)")
    }
}

impl FromStr for MethodKind {
    type Err = UnknownMethod;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        MethodKind::EVERY
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or(UnknownMethod)
    }
}

/// Parameters of the methods (docs/model.md §5 and §6). Built with [`Params::new`] and the
/// `with_*` methods (or by setting the public fields of a default), so a parameter added later
/// does not break a caller.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub struct Params {
    /// Lambda of cu_new, cu_jgr and cu_zone; `None` takes the method's default.
    pub lambda: Option<f64>,
    /// HEDAC's alpha.
    pub hedac_alpha: f64,
    /// HEDAC's Jacobi iterations per round.
    pub hedac_iterations: u32,
    /// The number type of HEDAC's field.
    pub hedac_field: HedacField,
    /// Seed of a method's own random source (cu_mnm's path ties; see
    /// [`AnyMethod::seeded`]).
    pub seed: u64,
}

impl Default for Params {
    fn default() -> Self {
        Params::new()
    }
}

impl Params {
    /// The published parameters: each method's default lambda, HEDAC's alpha and sweeps with
    /// an `f64` field, seed 0.
    pub const fn new() -> Params {
        Params {
            lambda: None,
            hedac_alpha: hedac::DEFAULT_ALPHA,
            hedac_iterations: hedac::DEFAULT_ITERATIONS,
            hedac_field: HedacField::F64,
            seed: 0,
        }
    }

    /// With lambda `lambda` (`None`: the method's default).
    #[must_use]
    pub const fn with_lambda(self, lambda: Option<f64>) -> Params {
        Params { lambda, ..self }
    }

    /// With HEDAC's alpha and sweeps per round.
    #[must_use]
    pub const fn with_hedac(self, alpha: f64, iterations: u32) -> Params {
        Params {
            hedac_alpha: alpha,
            hedac_iterations: iterations,
            ..self
        }
    }

    /// With HEDAC's field of type `field`.
    #[must_use]
    pub const fn with_hedac_field(self, field: HedacField) -> Params {
        Params {
            hedac_field: field,
            ..self
        }
    }

    /// With the seed of a method's own random source.
    #[must_use]
    pub const fn with_seed(self, seed: u64) -> Params {
        Params { seed, ..self }
    }

    /// Checks every parameter's range.
    pub fn validate(&self) -> Result<(), ParamError> {
        if let Some(l) = self.lambda {
            if !l.is_finite() || l < 0.0 {
                return Err(ParamError::Lambda(l));
            }
        }
        if !self.hedac_alpha.is_finite() || self.hedac_alpha <= 0.0 {
            return Err(ParamError::HedacAlpha(self.hedac_alpha));
        }
        if self.hedac_iterations > hedac::MAX_ITERATIONS {
            return Err(ParamError::HedacIterations(self.hedac_iterations));
        }
        Ok(())
    }

    /// Lambda for `kind`: the given one or the method's default (0 for methods without one).
    pub fn lambda_for(&self, kind: MethodKind) -> f64 {
        self.lambda.or(kind.default_lambda()).unwrap_or(0.0)
    }
}

/// Work that needs a method as a concrete type, for [`MethodKind::build`]: the one place a
/// method is built from its kind and parameters. A visitor gets a constructor rather than a
/// method, so a job that needs several (one per robot) builds them alike.
pub trait Build<const CELLS: usize, const AGENTS: usize, R> {
    /// What the work returns.
    type Output;

    /// Does the work with the method that `make` builds.
    fn with<M>(self, make: impl Fn() -> M) -> Self::Output
    where
        M: Method<AGENTS> + Method<AGENTS, u8> + Into<AnyMethod<CELLS, AGENTS, R>>;
}

impl MethodKind {
    /// Builds this method with `params` (checked) and hands its constructor to `job`;
    /// cu_mnm's random source of type `R` is seeded from `params.seed`, so the parameters
    /// alone give the same run everywhere.
    pub fn build<const CELLS: usize, const AGENTS: usize, R, B>(
        self,
        params: &Params,
        job: B,
    ) -> Result<B::Output, ParamError>
    where
        R: rand_core::Rng + rand_core::SeedableRng,
        B: Build<CELLS, AGENTS, R>,
    {
        params.validate()?;
        let lambda = params.lambda_for(self);
        let (alpha, sweeps) = (params.hedac_alpha, params.hedac_iterations);
        let seed = params.seed;
        Ok(match (self, params.hedac_field) {
            (MethodKind::CuNew, _) => job.with(|| CuNew::new(lambda)),
            (MethodKind::Nf, _) => job.with(|| Nf),
            (MethodKind::CuMnm, _) => job.with(|| CuMnm::new(R::seed_from_u64(seed))),
            (MethodKind::CuJgr, _) => job.with(|| CuJgr::new(lambda)),
            (MethodKind::CuBso, _) => job.with(CuBso::<CELLS, AGENTS>::new),
            (MethodKind::FloodFill, _) => job.with(|| FloodFill),
            (MethodKind::Hedac, HedacField::F64) => {
                job.with(|| Hedac::<f64, CELLS>::new(alpha, sweeps))
            }
            (MethodKind::Hedac, HedacField::F32) => {
                job.with(|| Hedac::<f32, CELLS>::new(alpha, sweeps))
            }
            (MethodKind::Hedac, HedacField::Fixed) => {
                job.with(|| Hedac::<I16F16, CELLS>::new(alpha, sweeps))
            }
            (MethodKind::CuZone, _) => job.with(|| CuZone::<CELLS, AGENTS>::with_lambda(lambda)),
        })
    }
}

/// Any of the methods, chosen at run time.
#[derive(Clone, Debug)]
#[allow(
    clippy::large_enum_variant,
    reason = "one method per explorer; no moves of the enum"
)]
pub enum AnyMethod<const CELLS: usize, const AGENTS: usize, R> {
    /// cu_new
    CuNew(CuNew),
    /// nf
    Nf(Nf),
    /// cu_mnm
    CuMnm(CuMnm<R>),
    /// cu_jgr
    CuJgr(CuJgr),
    /// cu_bso
    CuBso(CuBso<CELLS, AGENTS>),
    /// flood_fill
    FloodFill(FloodFill),
    /// hedac, `f64` field
    Hedac(Hedac<f64, CELLS>),
    /// hedac, `f32` field
    HedacF32(Hedac<f32, CELLS>),
    /// hedac, 16.16 fixed-point field
    HedacFixed(Hedac<I16F16, CELLS>),
    /// cu_zone
    CuZone(CuZone<CELLS, AGENTS>),
}

macro_rules! any_from {
    ($($variant:ident($t:ty)),* $(,)?) => {$(
        impl<const CELLS: usize, const AGENTS: usize, R> From<$t> for AnyMethod<CELLS, AGENTS, R> {
            fn from(m: $t) -> Self {
                AnyMethod::$variant(m)
            }
        }
    )*};
}

any_from!(
    CuNew(CuNew),
    Nf(Nf),
    CuMnm(CuMnm<R>),
    CuJgr(CuJgr),
    CuBso(CuBso<CELLS, AGENTS>),
    FloodFill(FloodFill),
    Hedac(Hedac<f64, CELLS>),
    HedacF32(Hedac<f32, CELLS>),
    HedacFixed(Hedac<I16F16, CELLS>),
    CuZone(CuZone<CELLS, AGENTS>),
);

/// [`MethodKind::build`]'s job that makes an [`AnyMethod`].
struct MakeAny;

impl<const CELLS: usize, const AGENTS: usize, R> Build<CELLS, AGENTS, R> for MakeAny {
    type Output = AnyMethod<CELLS, AGENTS, R>;

    fn with<M>(self, make: impl Fn() -> M) -> Self::Output
    where
        M: Method<AGENTS> + Method<AGENTS, u8> + Into<AnyMethod<CELLS, AGENTS, R>>,
    {
        make().into()
    }
}

impl<const CELLS: usize, const AGENTS: usize, R: rand_core::Rng + rand_core::SeedableRng>
    AnyMethod<CELLS, AGENTS, R>
{
    /// Builds `kind` with `params`, cu_mnm's random source seeded from `params.seed` (as the
    /// simulator seeds it), so that the parameters alone give the same run everywhere.
    pub fn seeded(kind: MethodKind, params: &Params) -> Result<Self, ParamError> {
        kind.build::<CELLS, AGENTS, R, _>(params, MakeAny)
    }

    /// Builds `kind` with `params`; `rng` is the random source of cu_mnm (ignored by others).
    pub fn new(kind: MethodKind, params: &Params, rng: R) -> Result<Self, ParamError> {
        Ok(match Self::seeded(kind, params)? {
            AnyMethod::CuMnm(_) => AnyMethod::CuMnm(CuMnm::new(rng)),
            m => m,
        })
    }
}

macro_rules! dispatch {
    ($self:ident, $m:ident => $e:expr) => {
        match $self {
            AnyMethod::CuNew($m) => $e,
            AnyMethod::Nf($m) => $e,
            AnyMethod::CuMnm($m) => $e,
            AnyMethod::CuJgr($m) => $e,
            AnyMethod::CuBso($m) => $e,
            AnyMethod::FloodFill($m) => $e,
            AnyMethod::Hedac($m) => $e,
            AnyMethod::HedacF32($m) => $e,
            AnyMethod::HedacFixed($m) => $e,
            AnyMethod::CuZone($m) => $e,
        }
    };
}

impl<const CELLS: usize, const AGENTS: usize, R: rand_core::Rng, S: Width> Method<AGENTS, S>
    for AnyMethod<CELLS, AGENTS, R>
{
    fn properties(&self) -> Properties {
        dispatch!(self, m => Method::<AGENTS, S>::properties(m))
    }

    fn begin_round(&mut self, team: &TeamView<AGENTS>) {
        dispatch!(self, m => Method::<AGENTS, S>::begin_round(m, team))
    }

    fn assign(&mut self, team: &mut TeamView<AGENTS>, bfs: &mut BfsView<'_, S>, initial: bool) {
        dispatch!(self, m => m.assign(team, bfs, initial))
    }

    fn next_cell(
        &mut self,
        team: &TeamView<AGENTS>,
        agent: AgentId,
        bfs: &mut BfsView<'_, S>,
    ) -> Option<Cell> {
        dispatch!(self, m => m.next_cell(team, agent, bfs))
    }
}

#[cfg(test)]
mod tests {
    use super::{AnyMethod, Method, MethodKind, Params};
    use crate::search::Bfs;
    use crate::team::{Team, team_from_ascii};
    use rand_xoshiro::Xoshiro256PlusPlus;

    type Any = AnyMethod<128, 4, Xoshiro256PlusPlus>;

    #[test]
    fn an_agent_planned_alone_after_the_goals_before_it_gets_the_teams_goal() {
        // What a robot's replica does (docs/decentralized.md §4): the goals of the agents
        // before it set, only it planned. For every method that plans in order, its goal is
        // the one the whole team's assignment gives it, and the agents after it keep theirs.
        let text = "###########\n#?.1..?..?#\n#.#.#.#.#.#\n#0..?..2.?#\n#?.3.?#..?#\n###########";
        let mut in_order = 0;
        for kind in MethodKind::EVERY {
            let method = || Any::seeded(kind, &Params::default()).unwrap();
            if !Method::<4>::properties(&method()).plans_in_order {
                continue;
            }
            in_order += 1;
            for initial in [true, false] {
                // Later on, agent 3 keeps an unknown goal (and cu_new reserves it).
                let team = || {
                    let mut t: Team<128, 4> = team_from_ascii(text, 1);
                    if !initial {
                        let g = t.dims().cell(4, 1).unwrap();
                        t.set_goal(3, g);
                    }
                    t
                };
                let mut whole = team();
                let before = whole.goals().to_vec();
                Method::<4>::assign(
                    &mut method(),
                    &mut whole,
                    &mut Bfs::<128>::new().view(),
                    initial,
                );
                for me in 0..4 {
                    let mut alone = team();
                    for j in 0..me {
                        alone.set_goal(j, whole.goal(j));
                    }
                    alone.planned = 1 << me;
                    let mut bfs = Bfs::<128>::new();
                    Method::<4>::assign(&mut method(), &mut alone, &mut bfs.view(), initial);
                    assert_eq!(
                        alone.goal(me),
                        whole.goal(me),
                        "{kind}, agent {me}, initial {initial}"
                    );
                    assert_eq!(&alone.goals()[me + 1..], &before[me + 1..], "{kind}");
                }
            }
        }
        assert_eq!(
            in_order, 6,
            "nf, cu_mnm, cu_jgr, cu_new, flood_fill, cu_zone"
        );
    }

    #[test]
    fn any_method_says_what_the_method_it_holds_says() {
        // AnyMethod forwards the properties of the concrete method in one call: nothing is
        // left to a default that would have to ask which method it is.
        for kind in MethodKind::EVERY {
            for field in super::HedacField::ALL {
                let params = Params::new().with_hedac_field(field);
                let any = Any::seeded(kind, &params).unwrap();
                let p = Method::<4>::properties(&any);
                assert_eq!(p.kind, Some(kind));
                assert_eq!(p.name, kind.name());
                assert_eq!(p.uses_goals, kind.uses_goals(), "{kind}");
                assert_eq!(p.replans_every_turn, kind == MethodKind::CuMnm, "{kind}");
                let rule = match kind {
                    MethodKind::Nf | MethodKind::CuJgr => super::PathRule::Lex,
                    MethodKind::FloodFill => super::PathRule::Nswe,
                    _ => super::PathRule::Snew,
                };
                assert_eq!(p.path_rule, rule, "{kind}");
                assert_eq!(
                    p.stop_policy.when_unreachable,
                    kind == MethodKind::Hedac,
                    "{kind}"
                );
                assert_eq!(
                    p.zones,
                    matches!(kind, MethodKind::CuNew | MethodKind::Nf),
                    "{kind}"
                );
                assert_eq!(p.presumed, kind == MethodKind::CuNew, "{kind}");
                let held = match (&any, field) {
                    (AnyMethod::Hedac(_), super::HedacField::F64)
                    | (AnyMethod::HedacF32(_), super::HedacField::F32)
                    | (AnyMethod::HedacFixed(_), super::HedacField::Fixed) => true,
                    (
                        AnyMethod::Hedac(_) | AnyMethod::HedacF32(_) | AnyMethod::HedacFixed(_),
                        _,
                    ) => false,
                    _ => kind != MethodKind::Hedac,
                };
                assert!(held, "{kind} with a {field} field");
            }
        }
        assert_eq!("fixed".parse(), Ok(super::HedacField::Fixed));
        assert!("f16".parse::<super::HedacField>().is_err());
    }

    #[test]
    fn every_is_the_papers_seven_then_the_rest_each_once() {
        let (all, beyond) = MethodKind::EVERY.split_at(MethodKind::ALL.len());
        assert_eq!(all, MethodKind::ALL);
        assert_eq!(beyond, MethodKind::BEYOND);
        for (i, a) in MethodKind::EVERY.iter().enumerate() {
            assert!(
                MethodKind::EVERY[i + 1..]
                    .iter()
                    .all(|b| b.name() != a.name())
            );
            assert_eq!(a.name().parse::<MethodKind>(), Ok(*a));
        }
    }
}
