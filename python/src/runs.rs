//! `run`, `replay` and `sweep`: the host's one run entry (`mazeswarm_sim::run::RunSettings`,
//! which the CLI's `run` fills from its flags, and `simulate` behind it), the sweep's, and
//! their results as the JSON the CLI prints (the Python layer turns it into dicts).

use mazeswarm_core::MethodKind;
use mazeswarm_sim::Scenario;
use mazeswarm_sim::air::{CommModel, CommRange, Presume, Relay};
use mazeswarm_sim::energy::Prices;
use mazeswarm_sim::run::{Model, RunSettings};
use mazeswarm_sim::sim::Record;
use mazeswarm_sim::sweep::{self, Condition, SweepConfig, Variant};
use pyo3::prelude::*;

use crate::{args, value_error};

/// serde_json's message without its " at line 1 column N" (the settings are one keyword
/// dict, not a file).
fn settings_error(e: &serde_json::Error) -> PyErr {
    let msg = e.to_string();
    let msg = msg.split(" at line ").next().unwrap_or(&msg);
    value_error(msg)
}

/// One run of a generated maze: `settings` is the JSON of a map of `mazeswarm run`'s flags
/// with `_` for `-` (`RunSettings`); the result is the line `mazeswarm run --json` prints.
/// `model` is `run --model`: `ours` (the team planner, or the radio planner with the radio
/// settings) or `p2`, the follow-up paper's model on the same maze and starts.
#[pyfunction]
#[pyo3(signature = (settings, model = "ours"))]
fn run_json(py: Python<'_>, settings: &str, model: &str) -> PyResult<String> {
    let mut s: RunSettings = serde_json::from_str(settings).map_err(|e| settings_error(&e))?;
    // `--model p2` is one more planner of the one run entry, as the CLI runs it.
    match model {
        "ours" => {}
        "p2" => s.model = Model::P2,
        _ => {
            return Err(value_error(format!(
                "model: {model:?} is not a model (ours or p2)"
            )));
        }
    }
    let out = py
        .detach(|| s.run(Record::default()).map_err(|e| e.to_string()))
        .map_err(value_error)?;
    serde_json::to_string(&out.result).map_err(value_error)
}

/// Replays a scenario (the JSON of a scenario file, docs/scenario-format.md): the line
/// `mazeswarm replay` prints for it.
#[pyfunction]
#[pyo3(signature = (text, name = "scenario"))]
fn replay_json(py: Python<'_>, text: &str, name: &str) -> PyResult<String> {
    let s = Scenario::from_json(text, name).map_err(value_error)?;
    py.detach(|| {
        let r =
            mazeswarm_sim::replay(&s, mazeswarm_sim::Planner::Team).map_err(|e| e.to_string())?;
        let mut line = serde_json::Map::new();
        line.insert("name".into(), s.name.clone().into());
        if let serde_json::Value::Object(o) = serde_json::to_value(&r).map_err(|e| e.to_string())? {
            line.extend(o);
        }
        serde_json::to_string(&line).map_err(|e| e.to_string())
    })
    .map_err(value_error)
}

/// Refuses a list that gives a value twice (`mazeswarm sweep`'s `once_each`).
fn once_each<T: std::fmt::Display>(key: &str, values: &[T]) -> PyResult<()> {
    let texts: Vec<String> = values.iter().map(ToString::to_string).collect();
    for (i, v) in texts.iter().enumerate() {
        if texts[..i].contains(v) {
            return Err(value_error(format!("{key}: lists {v} twice")));
        }
    }
    Ok(())
}

/// A radio range of a sweep: a whole number of cells, `"inf"` or `"quarter"` (`--comm-ranges`).
fn comm_range_of(r: &Bound<'_, PyAny>) -> PyResult<CommRange> {
    if let Ok(n) = r.extract::<i64>() {
        return u32::try_from(n).map(CommRange::Cells).map_err(|_| {
            value_error(format!(
                "comm_ranges: {n} is negative: give a whole number of cells (0 or more), inf or quarter"
            ))
        });
    }
    let t = r.extract::<String>().map_err(|_| {
        value_error(format!(
            "comm_ranges: {r} is not a radio range: give a whole number of cells, inf or quarter"
        ))
    })?;
    let t = t.trim();
    if t.starts_with('-') {
        return Err(value_error(format!(
            "comm_ranges: {t} is negative: give a whole number of cells (0 or more), inf or quarter"
        )));
    }
    t.parse().map_err(|_| {
        value_error(format!(
            "comm_ranges: {t:?} is not a radio range: give a whole number of cells, inf or quarter"
        ))
    })
}

/// `--shard K/N`: `"K/N"` or `(K, N)`.
fn shard_of(s: &Bound<'_, PyAny>) -> PyResult<(u32, u32)> {
    let (k, n) = if let Ok((k, n)) = s.extract::<(i64, i64)>() {
        (k, n)
    } else {
        let t: String = s
            .extract()
            .map_err(|_| value_error("shard: expected K/N, such as 2/4, or (K, N)"))?;
        let (k, n) = t
            .split_once('/')
            .ok_or_else(|| value_error("shard: expected K/N, such as 2/4"))?;
        let num = |x: &str| {
            x.trim()
                .parse::<i64>()
                .map_err(|_| value_error(format!("shard: {x:?} is not a number")))
        };
        (num(k)?, num(n)?)
    };
    match (u32::try_from(k), u32::try_from(n)) {
        (Ok(k), Ok(n)) if n > 0 && k > 0 && k <= n => Ok((k, n)),
        _ => Err(value_error(format!(
            "shard: shard {k}/{n}: K must be in 1..=N"
        ))),
    }
}

/// The paired sweep of `mazeswarm sweep` with its flags' defaults (the paper's protocol) and
/// its keywords (the flags with `_` for `-`, lists as lists), checked as the CLI checks them
/// (sim-host/src/bin/mazeswarm/sweep.rs: a setting that would change nothing is an error):
/// its runs (the rows of `runs.csv`) as a JSON list.
#[pyfunction]
#[pyo3(signature = (methods = None, sizes = None, agents = None, obstacle_probs = None,
    runs = None, lambdas = None, jgr_lambda = None, view_range = 2, seed = 1, timing = true,
    preset = None, shard = None, energy = None, fail_rounds = None, loss_probs = None,
    comm_ranges = None, comm_model = None, mtu = None, claim_expiry = None, zones = false,
    no_zones = false, presume = None, relay = None, model = None))]
#[allow(
    clippy::too_many_arguments,
    clippy::too_many_lines,
    reason = "the keywords of the Python function, checked in the CLI's order"
)]
fn sweep_json(
    py: Python<'_>,
    methods: Option<Vec<String>>,
    sizes: Option<Vec<i64>>,
    agents: Option<Vec<i64>>,
    obstacle_probs: Option<Vec<f64>>,
    runs: Option<i64>,
    lambdas: Option<Vec<f64>>,
    jgr_lambda: Option<f64>,
    view_range: i64,
    seed: i128,
    timing: bool,
    preset: Option<&str>,
    shard: Option<&Bound<'_, PyAny>>,
    energy: Option<&str>,
    fail_rounds: Option<Vec<i64>>,
    loss_probs: Option<Vec<f64>>,
    comm_ranges: Option<Vec<Bound<'_, PyAny>>>,
    comm_model: Option<&str>,
    mtu: Option<i64>,
    claim_expiry: Option<i64>,
    zones: bool,
    no_zones: bool,
    presume: Option<&str>,
    relay: Option<&str>,
    model: Option<&str>,
) -> PyResult<String> {
    let paper = SweepConfig::paper();
    // Each value as the CLI's parser takes it.
    let method_kinds: Vec<MethodKind> = match &methods {
        Some(ms) => ms
            .iter()
            .map(|m| args::method(m))
            .collect::<PyResult<_>>()?,
        None => paper
            .variants
            .iter()
            .map(|v| v.method)
            .fold(Vec::new(), |mut v, m| {
                if !v.contains(&m) {
                    v.push(m);
                }
                v
            }),
    };
    let size_list: Vec<usize> = match &sizes {
        Some(s) => s.iter().map(|&n| args::size(n)).collect::<PyResult<_>>()?,
        None => paper.sizes.clone(),
    };
    let agent_list: Vec<usize> = match &agents {
        Some(a) => a
            .iter()
            .map(|&n| {
                args::agents(n).map_err(|_| value_error(format!("agents: {n} is not in 1..=64")))
            })
            .collect::<PyResult<_>>()?,
        None => paper.agents.clone(),
    };
    let prob_list: Vec<f64> = match &obstacle_probs {
        Some(p) => p
            .iter()
            .map(|&p| args::prob("obstacle_probs", p))
            .collect::<PyResult<_>>()?,
        None => paper.obstacle_probs.clone(),
    };
    let run_count = match runs {
        None => paper.runs,
        Some(r) => u32::try_from(r)
            .ok()
            .filter(|r| (1..=10_000_000).contains(r))
            .ok_or_else(|| value_error(format!("runs: {r} is not in 1..=10000000")))?,
    };
    let lambda_list: Vec<f64> = match &lambdas {
        Some(l) => l
            .iter()
            .map(|&l| {
                args::lambda(Some(l))
                    .map(|l| l.unwrap_or(0.2))
                    .map_err(|_| value_error(format!("lambdas: {l} must be a finite number >= 0")))
            })
            .collect::<PyResult<_>>()?,
        None => vec![MethodKind::CuNew.default_lambda().unwrap_or(0.2)],
    };
    let jgr = match jgr_lambda {
        Some(l) => args::lambda(Some(l))
            .map_err(|_| value_error(format!("jgr_lambda: {l} must be a finite number >= 0")))?
            .unwrap_or(0.8),
        None => 0.8,
    };
    let view_range = args::view_range(view_range)?;
    let seed = args::seed(seed)?;
    let preset = match preset {
        None => None,
        Some("paper") => Some(SweepConfig::paper()),
        Some("lambda-study" | "lambda_study") => Some(SweepConfig::lambda_study()),
        Some("paper2") => Some(SweepConfig::paper2()),
        Some(p) => {
            return Err(value_error(format!(
                "preset: {p:?} is not a preset (paper, lambda-study or paper2)"
            )));
        }
    };
    let shard = shard.map(shard_of).transpose()?;
    let energy: Prices = match energy {
        None => Prices::default(),
        Some(e) => e.parse().map_err(|m| value_error(format!("energy: {m}")))?,
    };
    let fail_rounds: Vec<u32> = fail_rounds
        .unwrap_or_default()
        .into_iter()
        .map(|r| {
            u32::try_from(r)
                .ok()
                .filter(|&r| r >= 1)
                .ok_or_else(|| value_error(format!("fail_rounds: {r} is not in 1..")))
        })
        .collect::<PyResult<_>>()?;
    let loss_probs: Vec<f64> = loss_probs
        .unwrap_or_default()
        .into_iter()
        .map(|q| args::prob("loss_probs", q))
        .collect::<PyResult<_>>()?;
    let comm_ranges: Vec<CommRange> = comm_ranges
        .unwrap_or_default()
        .iter()
        .map(comm_range_of)
        .collect::<PyResult<_>>()?;
    let comm_model: Option<CommModel> = comm_model
        .map(|m| {
            m.trim()
                .parse()
                .map_err(|e| value_error(format!("comm_model: {e}")))
        })
        .transpose()?;
    let mtu = mtu.map(args::mtu).transpose()?;
    let claim_expiry = claim_expiry
        .map(|r| {
            u32::try_from(r)
                .ok()
                .filter(|&r| r >= 1)
                .ok_or_else(|| value_error(format!("claim_expiry: {r} is not in 1..")))
        })
        .transpose()?;
    if zones && no_zones {
        return Err(value_error("zones: cannot be given with no_zones"));
    }
    let presume: Option<Presume> = presume
        .map(|p| {
            p.trim()
                .parse()
                .map_err(|e| value_error(format!("presume: {e}")))
        })
        .transpose()?;
    let relay: Option<Relay> = relay
        .map(|p| {
            p.trim()
                .parse()
                .map_err(|e| value_error(format!("relay: {e}")))
        })
        .transpose()?;

    // check_lists: every list with each value once, sizes that make different mazes.
    once_each("methods", &method_kinds)?;
    once_each("sizes", &size_list)?;
    for (i, &s) in size_list.iter().enumerate() {
        let side = mazeswarm_core::maze::generated_side(s);
        if let Some(&t) = size_list[..i]
            .iter()
            .find(|&&t| mazeswarm_core::maze::generated_side(t) == side)
        {
            return Err(value_error(format!(
                "sizes: {t} and {s} both make {side}x{side} mazes: give one of them"
            )));
        }
    }
    once_each("agents", &agent_list)?;
    once_each("obstacle_probs", &prob_list)?;
    once_each("lambdas", &lambda_list)?;
    once_each("fail_rounds", &fail_rounds)?;
    once_each("loss_probs", &loss_probs)?;
    if loss_probs.contains(&0.0) {
        return Err(value_error(
            "loss_probs: 0 is the loss-free condition, which every sweep runs (with comm_ranges, each range's): leave it out",
        ));
    }
    let labels: Vec<String> = comm_ranges.iter().map(|r| r.label()).collect();
    once_each("comm_ranges", &labels)?;

    // As `mazeswarm sweep` makes its variants.
    let mut variants: Vec<Variant> = Vec::new();
    for &m in &method_kinds {
        match m {
            MethodKind::CuNew => variants.extend(lambda_list.iter().map(|&l| Variant {
                method: m,
                lambda: Some(l),
            })),
            MethodKind::CuJgr => variants.push(Variant {
                method: m,
                lambda: Some(jgr),
            }),
            _ => variants.push(Variant {
                method: m,
                lambda: None,
            }),
        }
    }
    let protocol = match preset {
        None => SweepConfig {
            variants,
            sizes: size_list,
            agents: agent_list,
            obstacle_probs: prob_list,
            runs: run_count,
            ..SweepConfig::paper()
        },
        Some(p) => {
            // As the CLI: a value other than the default is given (the lambdas are part of
            // the methods' variants); methods, sizes and runs choose part of the preset.
            let d = SweepConfig::paper();
            let given = [
                ("agents", agent_list != d.agents),
                ("obstacle_probs", prob_list != d.obstacle_probs),
                ("lambdas", lambda_list != [0.2]),
                ("jgr_lambda", jgr != 0.8),
                ("comm_ranges", !comm_ranges.is_empty()),
            ];
            if let Some((key, _)) = given.iter().find(|g| g.1) {
                return Err(value_error(format!(
                    "preset: fixes the protocol: leave out {key}"
                )));
            }
            let chosen: &[MethodKind] = if methods.is_some() {
                &method_kinds
            } else {
                &[]
            };
            let sizes: &[usize] = if sizes.is_some() { &size_list } else { &[] };
            sweep::settings::narrow_preset(p, chosen, sizes, runs.map(|_| run_count), &key)
                .map_err(value_error)?
        }
    };
    let mut protocol = protocol;
    let model = match model {
        None => None,
        Some("ours") => Some(Model::Ours),
        Some("p2") => Some(Model::P2),
        Some(m) => {
            return Err(value_error(format!(
                "model: {m:?} is not a model (ours or p2)"
            )));
        }
    };
    sweep::settings::apply_model(&mut protocol, model, &key).map_err(value_error)?;
    // The conditions besides the team planner's fault-free one (the CLI's `conditions`).
    let mut faults = protocol.faults.clone();
    faults.extend(fail_rounds.iter().map(|&r| Condition {
        fail: Some((0, r)),
        ..Condition::default()
    }));
    if comm_ranges.is_empty() {
        faults.extend(loss_probs.iter().map(|&q| Condition {
            loss: q,
            ..Condition::default()
        }));
    }
    for &range in &comm_ranges {
        faults.extend(
            std::iter::once(0.0)
                .chain(loss_probs.iter().copied())
                .map(|q| Condition {
                    loss: q,
                    range: Some(range),
                    ..Condition::default()
                }),
        );
    }
    let defaults = SweepConfig::paper();
    let cfg = SweepConfig {
        variants: protocol.variants,
        sizes: protocol.sizes,
        agents: protocol.agents,
        obstacle_probs: protocol.obstacle_probs,
        runs: protocol.runs,
        runs_by_size: protocol.runs_by_size,
        view_range,
        seed,
        timing,
        shard,
        faults,
        energy,
        agents_by_size: protocol.agents_by_size,
        comm_model: comm_model.unwrap_or(defaults.comm_model),
        mtu: mtu.unwrap_or(defaults.mtu),
        claim_expiry,
        zones: (zones || protocol.zones) && !no_zones,
        presume: presume.unwrap_or(defaults.presume),
        relay: relay.unwrap_or(protocol.relay),
    };
    // The radio settings set the decentralized conditions: without one they would do nothing.
    if !cfg.conditions().iter().any(|c| c.range.is_some()) {
        let radio = [
            ("comm_model", comm_model.is_some()),
            ("mtu", mtu.is_some()),
            ("claim_expiry", claim_expiry.is_some()),
            ("zones", zones),
            ("no_zones", no_zones),
            ("presume", presume.is_some()),
            ("relay", relay.is_some()),
        ];
        if let Some((key, _)) = radio.iter().find(|r| r.1) {
            return Err(value_error(format!(
                "{key}: sets the radio of the decentralized conditions, and this sweep has none: add comm_ranges=[R, ...] (or leave {key} out)"
            )));
        }
    }
    let none_reads = |reads: fn(MethodKind) -> bool| {
        (!cfg.variants.iter().any(|v| reads(v.method))).then(|| {
            let mut names: Vec<&str> = cfg.variants.iter().map(|v| v.method.name()).collect();
            names.dedup();
            names.join(", ")
        })
    };
    if zones {
        if let Some(m) = none_reads(sweep::reads_zones) {
            return Err(value_error(format!(
                "zones: has no effect on {m}: only {} choose their goals by zone",
                sweep::ZONE_READERS
            )));
        }
    }
    if cfg.presume != Presume::Off {
        if let Some(m) = none_reads(sweep::reads_presumed) {
            return Err(value_error(format!(
                "presume: {} has no effect on {m}: only {} reads the cells presumed seen",
                cfg.presume.name(),
                sweep::PRESUMED_READERS
            )));
        }
    }
    let smallest = cfg
        .sizes
        .iter()
        .map(|&s| mazeswarm_core::maze::generated_side(s))
        .min()
        .unwrap_or(0);
    if usize::from(cfg.view_range) > smallest {
        return Err(value_error(format!(
            "view_range: {} is larger than the smallest maze side {smallest}",
            cfg.view_range
        )));
    }
    let conds = cfg.conditions();
    if let Some(c) = conds
        .iter()
        .enumerate()
        .find_map(|(i, c)| conds[..i].contains(c).then_some(c))
    {
        return Err(value_error(format!(
            "the fault settings make the condition {} twice",
            c.label()
        )));
    }
    let rows = py
        .detach(|| sweep::run(&cfg, &|| {}).map_err(|e| e.to_string()))
        .map_err(value_error)?;
    serde_json::to_string(&rows).map_err(value_error)
}

/// A setting as the Python keywords name it in a message: `methods`.
fn key(k: &str) -> String {
    k.replace('-', "_")
}

/// Adds the functions of this module to `m`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(run_json, m)?)?;
    m.add_function(wrap_pyfunction!(replay_json, m)?)?;
    m.add_function(wrap_pyfunction!(sweep_json, m)?)?;
    Ok(())
}
