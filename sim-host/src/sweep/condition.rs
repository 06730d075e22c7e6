//! A sweep's conditions: fault settings and the planner, one value each, named in tables.

use serde::Serialize;

use crate::air::{Comm, CommRange};
use crate::sim::{Faults, Planner};

/// A sweep's condition: a fault setting and the planner it runs on, the team's or a radio
/// team's with a range (`--fail-rounds`, `--loss-probs`, `--comm-ranges`); the `fault` column
/// of `runs.csv` names it ([`Condition::label`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, serde::Deserialize)]
pub struct Condition {
    /// `(agent, round)`: the robot fails before round `round` (1-based) and never acts again.
    pub fail: Option<(usize, u32)>,
    /// Probability per robot and turn that its observations reach the team a round late;
    /// in a decentralized run (`range`), that a frame is lost on the way to a receiver.
    pub loss: f64,
    /// Run decentralized, every robot its own planner, with this radio range (a sweep's
    /// `--comm-ranges`); `None`: the team planner.
    #[serde(default)]
    pub range: Option<CommRange>,
    /// Run the follow-up paper's model instead of ours ([`Planner::P2`], `sweep --model p2`
    /// and `--preset paper2`): no fault, no range. Its label is `p2`.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub p2: bool,
}

impl Condition {
    /// True when nothing is injected and the team planner runs.
    pub fn is_none(&self) -> bool {
        self.fail.is_none() && self.loss == 0.0 && self.range.is_none() && !self.p2
    }

    /// The follow-up paper's model on the same mazes and starts (label `p2`).
    pub const P2: Condition = Condition {
        fail: None,
        loss: 0.0,
        range: None,
        p2: true,
    };

    /// `none`, `fail0@10`, `loss0.2`, `range3`, `rangequarter+loss0.1`, `fail0@10+loss0.2`
    /// or `p2`: the name used in tables.
    pub fn label(&self) -> String {
        if self.p2 {
            return "p2".to_owned();
        }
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

impl std::str::FromStr for Condition {
    type Err = String;

    /// Reads a [`Condition::label`] back.
    fn from_str(s: &str) -> Result<Condition, String> {
        let mut f = Condition::default();
        if s == "none" {
            return Ok(f);
        }
        if s == "p2" {
            return Ok(Condition::P2);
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

/// Serde of a [`Condition`] as its [`label`](Condition::label) (the `fault` column of
/// `runs.csv`).
pub mod fault_label {
    use serde::{Deserialize, Deserializer, Serializer};

    use super::Condition;

    /// Writes the label.
    pub fn serialize<S: Serializer>(f: &Condition, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&f.label())
    }

    /// Reads a label.
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Condition, D::Error> {
        let s = String::deserialize(d)?;
        s.parse().map_err(serde::de::Error::custom)
    }
}

impl Condition {
    /// The faults of a run in this condition.
    pub fn faults(&self) -> Faults {
        Faults {
            fail: self.fail.into_iter().collect(),
            loss: self.loss,
        }
    }

    /// The planner of a run in this condition on a `rows x cols` maze: the team planner, or
    /// with a range the radio planner on `radio` (its range set from this condition's).
    pub fn planner(&self, radio: Comm, rows: usize, cols: usize) -> Planner {
        if self.p2 {
            return Planner::P2;
        }
        match self.range {
            None => Planner::Team,
            Some(r) => Planner::Radio(Comm {
                range: r.on(rows, cols),
                ..radio
            }),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fault_labels_read_back() {
        for f in [
            Condition::default(),
            Condition {
                fail: Some((0, 10)),
                ..Condition::default()
            },
            Condition {
                loss: 0.2,
                ..Condition::default()
            },
            Condition {
                fail: Some((3, 7)),
                loss: 0.05,
                range: None,
                p2: false,
            },
            Condition::P2,
            Condition {
                range: Some(CommRange::Quarter),
                ..Condition::default()
            },
            Condition {
                loss: 0.1,
                range: Some(CommRange::Cells(3)),
                ..Condition::default()
            },
            Condition {
                range: Some(CommRange::Inf),
                ..Condition::default()
            },
        ] {
            assert_eq!(f.label().parse::<Condition>(), Ok(f), "{}", f.label());
        }
        assert!("fail0".parse::<Condition>().is_err());
        assert!("lost0.2".parse::<Condition>().is_err());
        assert!("range-3".parse::<Condition>().is_err());
        assert!("p2+loss0.1".parse::<Condition>().is_err());
        assert!(!Condition::P2.is_none());
        assert_eq!(
            Condition {
                loss: 0.1,
                range: Some(CommRange::Cells(3)),
                ..Condition::default()
            }
            .label(),
            "range3+loss0.1"
        );
    }
}
