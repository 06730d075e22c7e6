//! The energy prices of a run (`--energy`), as the command line and `sweep.json` carry them.
//!
//! The model itself is core's [`EnergyModel`]; its default is a TurtleBot3 Burger (see
//! `docs/metrics.md` for the figures and their sources).

use std::fmt;
use std::str::FromStr;

use mazeswarm_core::energy::EnergyModel;
use serde::{Deserialize, Serialize};

/// Core's [`EnergyModel`] as the command line and `sweep.json` carry it (`sweep.json` holds
/// its six fields; `--energy` parses the `KEY=J,...` form).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(transparent)]
pub struct Prices(pub EnergyModel);

impl Prices {
    /// Core's model with these prices.
    pub fn model(&self) -> EnergyModel {
        self.0
    }
}

impl fmt::Display for Prices {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let m = &self.0;
        write!(
            f,
            "move={},turn90={},turn180={},idle={},tx={},rx={}",
            m.move_j, m.turn90_j, m.turn180_j, m.idle_j, m.tx_byte_j, m.rx_byte_j
        )
    }
}

/// `KEY=JOULES,...` with keys `move`, `turn90`, `turn180`, `idle`, `tx`, `rx` (per byte); the
/// keys not given keep the default. `default` alone is the default model.
impl FromStr for Prices {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        let mut p = Prices::default();
        if s.trim() == "default" {
            return Ok(p);
        }
        for part in s.split(',').map(str::trim).filter(|x| !x.is_empty()) {
            let (k, v) = part
                .split_once('=')
                .ok_or_else(|| format!("{part:?}: expected KEY=JOULES, such as move=10.9"))?;
            let v: f64 = v
                .trim()
                .parse()
                .map_err(|_| format!("{k}: {v:?} is not a number"))?;
            if !v.is_finite() || v < 0.0 {
                return Err(format!("{k}: {v} must be a finite number >= 0"));
            }
            let m = &mut p.0;
            let slot = match k.trim() {
                "move" => &mut m.move_j,
                "turn90" => &mut m.turn90_j,
                "turn180" => &mut m.turn180_j,
                "idle" => &mut m.idle_j,
                "tx" => &mut m.tx_byte_j,
                "rx" => &mut m.rx_byte_j,
                other => {
                    return Err(format!(
                        "unknown key {other:?} (move, turn90, turn180, idle, tx, rx)"
                    ));
                }
            };
            *slot = v;
        }
        Ok(p)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_keys_and_keeps_the_rest() {
        let p: Prices = "move=1, idle=0".parse().unwrap();
        assert_eq!(p.0.move_j, 1.0);
        assert_eq!(p.0.idle_j, 0.0);
        assert_eq!(p.0.turn90_j, Prices::default().0.turn90_j);
        assert_eq!("default".parse::<Prices>().unwrap(), Prices::default());
        let round: Prices = p.to_string().parse().unwrap();
        assert_eq!(round, p);
        for bad in ["move", "move=x", "move=-1", "speed=2", "move=inf"] {
            assert!(bad.parse::<Prices>().is_err(), "{bad}");
        }
    }
}
