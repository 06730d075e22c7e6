//! The checks of `mazeswarm run`'s flags, each with the message the CLI prints after the
//! flag's name (sim-host/src/bin/mazeswarm/parse.rs and clap's ranges), as a `ValueError`
//! that names the keyword: `size: 3 is too small: ...`.

use mazeswarm_core::MethodKind;
use mazeswarm_core::methods::{HedacField, Params};
use pyo3::PyResult;

use crate::value_error;

/// The smallest maze side: a generated 5x5 maze always has free cells, a 3x3 one none.
const MIN_SIZE: i64 = 5;

fn bad(name: &str, msg: impl std::fmt::Display) -> pyo3::PyErr {
    value_error(format!("{name}: {msg}"))
}

/// `--size`: 5..=255.
pub fn size(n: i64) -> PyResult<usize> {
    let side = |n: i64| 2 * (n / 2) + 1;
    match n {
        5..=255 => Ok(n as usize),
        ..0 => Err(bad(
            "size",
            format!("{n} is negative; the smallest size is {MIN_SIZE}"),
        )),
        0..=3 => Err(bad(
            "size",
            format!(
                "{n} is too small: a {0}x{0} maze has no free cell; the smallest size is {MIN_SIZE}",
                side(n)
            ),
        )),
        4 => Err(bad(
            "size",
            format!(
                "4 would make the same 5x5 maze as 5 (sides are odd); the smallest size is {MIN_SIZE}"
            ),
        )),
        _ => Err(bad("size", format!("{n} is not in {MIN_SIZE}..=255"))),
    }
}

/// A probability in [0, 1] (`--obstacle-prob`, `--loss-prob`).
pub fn prob(name: &str, p: f64) -> PyResult<f64> {
    if (0.0..=1.0).contains(&p) {
        Ok(p)
    } else {
        Err(bad(name, format!("{p} is outside [0, 1]")))
    }
}

/// `--seed`: 0..=u64::MAX.
pub fn seed(s: i128) -> PyResult<u64> {
    u64::try_from(s).map_err(|_| {
        if s < 0 {
            bad(
                "seed",
                format!(
                    "{s} is negative: seeds are whole numbers in 0..={}",
                    u64::MAX
                ),
            )
        } else {
            bad(
                "seed",
                format!("{s} is not a whole number in 0..={}", u64::MAX),
            )
        }
    })
}

/// `--agents`: 1..=64.
pub fn agents(n: i64) -> PyResult<usize> {
    match n {
        1..=64 => Ok(n as usize),
        _ => Err(bad("agents", format!("{n} is not in 1..=64"))),
    }
}

/// `--view-range`: 1..=255 (and at most the maze's side, checked with the maze).
pub fn view_range(n: i64) -> PyResult<u8> {
    match u8::try_from(n) {
        Ok(r) if r >= 1 => Ok(r),
        _ => Err(bad("view_range", format!("{n} is not in 1..=255"))),
    }
}

/// `--method`.
pub fn method(s: &str) -> PyResult<MethodKind> {
    s.parse::<MethodKind>().map_err(|e| bad("method", e))
}

/// `--lambda`: finite and >= 0.
pub fn lambda(l: Option<f64>) -> PyResult<Option<f64>> {
    match l {
        Some(l) if !(l.is_finite() && l >= 0.0) => {
            Err(bad("lambda", format!("{l} must be a finite number >= 0")))
        }
        _ => Ok(l),
    }
}

/// `--comm-range`: cells (a whole number >= 0), or `None` for no radio limit.
pub fn comm_range(r: Option<i64>) -> PyResult<Option<u32>> {
    r.map(|r| {
        u32::try_from(r).map_err(|_| {
            bad(
                "comm_range",
                format!("{r:?} is not a range: give a whole number of cells or inf"),
            )
        })
    })
    .transpose()
}

/// `--mtu`: a frame size the wire format takes.
pub fn mtu(m: i64) -> PyResult<usize> {
    let (lo, hi) = (mazeswarm_core::wire::MIN_MTU, mazeswarm_core::wire::MAX_MTU);
    usize::try_from(m)
        .ok()
        .filter(|m| (lo..=hi).contains(m))
        .ok_or_else(|| {
            bad(
                "mtu",
                format!("\"{m}\" is not an MTU: give a frame size of {lo} to {hi} bytes"),
            )
        })
}

/// `--hedac-field`: f64, f32 or fixed.
pub fn hedac_field(s: &str) -> PyResult<HedacField> {
    s.trim()
        .parse()
        .map_err(|e: mazeswarm_core::methods::UnknownField| bad("hedac_field", e))
}

/// A method's parameters from the keywords of `Explorer` and `policy`, checked as `run`
/// checks them (`--lambda`, `--hedac-alpha`, `--hedac-iterations`, `--hedac-field`,
/// `--method-seed`).
pub fn params(
    lambda_: Option<f64>,
    hedac_alpha: Option<f64>,
    hedac_iterations: Option<u32>,
    hedac_field: &str,
    method_seed: u64,
) -> PyResult<Params> {
    let d = Params::new();
    if let Some(a) = hedac_alpha {
        if !(a.is_finite() && a > 0.0) {
            return Err(bad(
                "hedac_alpha",
                format!("{a} must be a finite number > 0"),
            ));
        }
    }
    let params = Params::new()
        .with_lambda(lambda(lambda_)?)
        .with_hedac(
            hedac_alpha.unwrap_or(d.hedac_alpha),
            hedac_iterations.unwrap_or(d.hedac_iterations),
        )
        .with_hedac_field(self::hedac_field(hedac_field)?)
        .with_seed(method_seed);
    params
        .validate()
        .map_err(|e| value_error(format!("method parameters: {e}")))?;
    Ok(params)
}
