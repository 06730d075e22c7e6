//! The energy prices of a run (`--energy`), as the command line and `sweep.json` carry them.
//!
//! The model itself is core's [`EnergyModel`]; its default is a TurtleBot3 Burger (see
//! `docs/metrics.md` for the figures and their sources).

use std::fmt;
use std::str::FromStr;

use mazeswarm_core::energy::EnergyModel;
use serde::{Deserialize, Serialize};

/// Joules per move, turn, idle round and radio byte.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Prices {
    /// Driving one cell.
    pub move_j: f64,
    /// A 90 degree turn.
    pub turn90_j: f64,
    /// A 180 degree turn.
    pub turn180_j: f64,
    /// One round of an active robot standing still.
    pub idle_j: f64,
    /// One radio byte sent.
    pub tx_byte_j: f64,
    /// One radio byte received.
    pub rx_byte_j: f64,
}

impl Default for Prices {
    fn default() -> Self {
        let m = EnergyModel::default();
        Prices {
            move_j: m.move_j,
            turn90_j: m.turn90_j,
            turn180_j: m.turn180_j,
            idle_j: m.idle_j,
            tx_byte_j: m.tx_byte_j,
            rx_byte_j: m.rx_byte_j,
        }
    }
}

impl Prices {
    /// Core's model with these prices.
    pub fn model(&self) -> EnergyModel {
        EnergyModel::new(
            self.move_j,
            self.turn90_j,
            self.turn180_j,
            self.idle_j,
            self.tx_byte_j,
            self.rx_byte_j,
        )
    }
}

impl fmt::Display for Prices {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "move={},turn90={},turn180={},idle={},tx={},rx={}",
            self.move_j, self.turn90_j, self.turn180_j, self.idle_j, self.tx_byte_j, self.rx_byte_j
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
            let slot = match k.trim() {
                "move" => &mut p.move_j,
                "turn90" => &mut p.turn90_j,
                "turn180" => &mut p.turn180_j,
                "idle" => &mut p.idle_j,
                "tx" => &mut p.tx_byte_j,
                "rx" => &mut p.rx_byte_j,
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
        assert_eq!(p.move_j, 1.0);
        assert_eq!(p.idle_j, 0.0);
        assert_eq!(p.turn90_j, Prices::default().turn90_j);
        assert_eq!("default".parse::<Prices>().unwrap(), Prices::default());
        let round: Prices = p.to_string().parse().unwrap();
        assert_eq!(round, p);
        for bad in ["move", "move=x", "move=-1", "speed=2", "move=inf"] {
            assert!(bad.parse::<Prices>().is_err(), "{bad}");
        }
    }
}
