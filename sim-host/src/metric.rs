//! The metrics of a run that a sweep summarises, ranks and plots, as a type: their names in
//! `summary.csv` and `copeland.csv`, their titles in the report, which way is better, and
//! their value in a row of `runs.csv`.

use std::fmt;
use std::str::FromStr;

use mazeswarm_core::StopReason;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

use crate::sweep::RunRow;

/// A metric of a run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Metric {
    /// Rounds.
    Rounds,
    /// Total moves.
    Cost,
    /// Known interior cells per move.
    Efficiency,
    /// Energy under the sweep's prices, joules.
    EnergyJ,
    /// Exploration time as the paper computes it, seconds (not measured with `--timing off`).
    ExplorationTimeS,
    /// Measured planning time, seconds (not measured with `--timing off`).
    PlanningS,
    /// Known interior cells matching the truth / interior cells.
    MapQuality,
    /// Known interior / interior cells.
    Coverage,
    /// Fewest rounds any team could need on the run's maze and starts (docs/lower-bound.md).
    RoundsLowerBound,
    /// Rounds / the lower bound, for runs that explored their maze.
    Gap,
    /// 1 for a run that ended explored, else 0: its mean is the completion rate.
    Explored,
}

impl Metric {
    /// Every metric, in the order of `summary.csv`.
    pub const ALL: [Metric; 11] = [
        Metric::Rounds,
        Metric::Cost,
        Metric::Efficiency,
        Metric::EnergyJ,
        Metric::ExplorationTimeS,
        Metric::PlanningS,
        Metric::MapQuality,
        Metric::Coverage,
        Metric::RoundsLowerBound,
        Metric::Gap,
        Metric::Explored,
    ];

    /// The metrics Copeland ranks, in the order of `copeland.csv` and the report.
    pub const RANKED: [Metric; 5] = [
        Metric::Rounds,
        Metric::Cost,
        Metric::Efficiency,
        Metric::EnergyJ,
        Metric::ExplorationTimeS,
    ];

    /// The metrics Copeland ranks ([`Metric::RANKED`]).
    pub fn ranked() -> &'static [Metric] {
        &Self::RANKED
    }

    /// The name in `summary.csv`, `copeland.csv` and figure file names.
    pub const fn name(self) -> &'static str {
        match self {
            Metric::Rounds => "rounds",
            Metric::Cost => "cost",
            Metric::Efficiency => "efficiency",
            Metric::EnergyJ => "energy_j",
            Metric::ExplorationTimeS => "exploration_time_s",
            Metric::PlanningS => "planning_s",
            Metric::MapQuality => "map_quality",
            Metric::Coverage => "coverage",
            Metric::RoundsLowerBound => "rounds_lower_bound",
            Metric::Gap => "gap",
            Metric::Explored => "explored",
        }
    }

    /// The title in the report's tables and figures.
    pub const fn title(self) -> &'static str {
        match self {
            Metric::Rounds => "Rounds",
            Metric::Cost => "Cost (total moves)",
            Metric::Efficiency => "Efficiency (cells per move)",
            Metric::EnergyJ => "Energy (J)",
            Metric::ExplorationTimeS => "Exploration time (s)",
            Metric::PlanningS => "Planning time (s)",
            Metric::MapQuality => "Map quality",
            Metric::Coverage => "Coverage",
            Metric::RoundsLowerBound => "Lower bound on rounds",
            Metric::Gap => "Gap to the lower bound (rounds / bound)",
            Metric::Explored => "Completion rate",
        }
    }

    /// True when a larger value is better.
    pub const fn larger_is_better(self) -> bool {
        matches!(
            self,
            Metric::Efficiency | Metric::MapQuality | Metric::Coverage | Metric::Explored
        )
    }

    /// True for a time, which spans decades (a log axis in figures).
    pub const fn is_time(self) -> bool {
        matches!(self, Metric::ExplorationTimeS | Metric::PlanningS)
    }

    /// The metric's value in a row (`None` for a timing not measured).
    pub fn value(self, r: &RunRow) -> Option<f64> {
        match self {
            Metric::Rounds => Some(f64::from(r.rounds)),
            Metric::Cost => Some(r.cost as f64),
            Metric::Efficiency => Some(r.efficiency),
            Metric::EnergyJ => r.energy_j,
            Metric::ExplorationTimeS => r.exploration_time_s,
            Metric::PlanningS => r.planning_s,
            Metric::MapQuality => Some(r.map_quality),
            Metric::Coverage => Some(r.coverage),
            Metric::RoundsLowerBound => r.rounds_lower_bound.map(f64::from),
            Metric::Gap => r.gap.filter(|g| g.is_finite()),
            Metric::Explored => Some(f64::from(u8::from(r.stopped == StopReason::Explored))),
        }
    }
}

impl fmt::Display for Metric {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A name that is not a metric's.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct UnknownMetric(pub String);

impl fmt::Display for UnknownMetric {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{:?} is not a metric (one of ", self.0)?;
        for (i, m) in Metric::ALL.iter().enumerate() {
            write!(f, "{}{m}", if i > 0 { ", " } else { "" })?;
        }
        f.write_str(")")
    }
}

impl std::error::Error for UnknownMetric {}

impl FromStr for Metric {
    type Err = UnknownMetric;

    fn from_str(s: &str) -> Result<Metric, UnknownMetric> {
        Metric::ALL
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or_else(|| UnknownMetric(s.to_owned()))
    }
}

impl Serialize for Metric {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

impl<'de> Deserialize<'de> for Metric {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Metric, D::Error> {
        String::deserialize(d)?
            .parse()
            .map_err(serde::de::Error::custom)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_read_back_and_ranked_are_summarised() {
        for m in Metric::ALL {
            assert_eq!(m.name().parse::<Metric>(), Ok(m));
        }
        assert!(Metric::ranked().iter().all(|m| Metric::ALL.contains(m)));
        assert!("speed".parse::<Metric>().is_err());
    }
}
