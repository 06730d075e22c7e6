//! `cargo xtask hil`: hardware in the loop. Builds the `robot` firmware and the host
//! simulator, runs `mazeswarm hil` (every robot on its own QEMU lm3s6965evb, over its UART)
//! and checks that each run equals `mazeswarm run --comm-range ...` with the same flags in
//! every field but the timings: rounds, cost, stop reason, trace checksum, communication.
//!
//! Without case flags it runs the CI suite: cu_new and nf with 3 and 4 robots on two 15x15
//! mazes of each density, runs with limited range (one with loss, one line-of-sight), and
//! the two faults through the real path — one robot's emulator killed mid-run (compared
//! with `run --fail`), and garbage on one robot's serial line (compared with the run
//! without it; the firmware must have dropped every burst). The runs with a limited range
//! relay (docs/decentralized.md §15) with the default policy (`deltas`), one with `all` and
//! one with `--relay off`; a run that relays must have relayed something, or its equality
//! would not test the relays. With `--robots`, `--method`, `--size`, `--obstacle-prob`,
//! `--seed`, `--comm-range`, `--comm-model`, `--loss-prob`, `--mtu`, `--relay`: that one
//! case. `--bench` prints each robot's figures as a Markdown table.

use std::path::Path;
use std::process::Command;

use serde_json::Value;

use crate::qemu::{ROBOT, prepare};
use crate::util::{Failures, output};

/// One run to compare.
#[derive(Clone, Debug)]
struct Case {
    name: String,
    /// Flags for both `run` and `hil`.
    flags: Vec<String>,
    /// Flags for `hil` only.
    hil: Vec<String>,
    /// Flags for `run` only.
    run: Vec<String>,
    check: Check,
    /// The run must have relayed something (`relays` > 0 in both lines).
    relays: bool,
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Check {
    Plain,
    /// Robot 1 killed: it must be reported failed and killed, the others explore.
    Killed,
    /// Garbage on robot 0's line: every burst dropped.
    Garbage,
}

fn flags(s: &str) -> Vec<String> {
    s.split_whitespace().map(str::to_owned).collect()
}

fn suite() -> Vec<Case> {
    let plain = |name: &str, f: &str| Case {
        name: name.to_owned(),
        flags: flags(f),
        hil: Vec::new(),
        run: Vec::new(),
        check: Check::Plain,
        relays: false,
    };
    // A run with a limited range that must relay.
    let relaying = |name: &str, f: &str| Case {
        relays: true,
        ..plain(name, f)
    };
    let mut cases = vec![
        plain(
            "cu_new p0.85 seed1 3 robots",
            "--method cu_new --obstacle-prob 0.85 --seed 1 --agents 3 --decentralized",
        ),
        plain(
            "cu_new p0.85 seed2 4 robots",
            "--method cu_new --obstacle-prob 0.85 --seed 2 --agents 4 --decentralized",
        ),
        plain(
            "nf p0.15 seed1 3 robots",
            "--method nf --obstacle-prob 0.15 --seed 1 --agents 3 --decentralized",
        ),
        plain(
            "cu_new p0.15 seed2 4 robots",
            "--method cu_new --obstacle-prob 0.15 --seed 2 --agents 4 --decentralized",
        ),
        relaying(
            "cu_new p0.85 seed3 4 robots range 3 loss 0.1 (relay deltas)",
            "--method cu_new --obstacle-prob 0.85 --seed 3 --agents 4 --comm-range 3 --loss-prob 0.1",
        ),
        relaying(
            "nf p0.15 seed3 3 robots range 4 los mtu 27 (relay all)",
            "--method nf --obstacle-prob 0.15 --seed 3 --agents 3 --comm-range 4 --comm-model los --mtu 27 --relay all",
        ),
        plain(
            "cu_new p0.85 seed3 4 robots range 3 loss 0.1 (relay off)",
            "--method cu_new --obstacle-prob 0.85 --seed 3 --agents 4 --comm-range 3 --loss-prob 0.1 --relay off",
        ),
    ];
    cases.push(Case {
        name: "kill robot 1 at round 8 (range 4)".to_owned(),
        flags: flags("--method cu_new --obstacle-prob 0.85 --seed 1 --agents 3 --comm-range 4"),
        hil: flags("--kill 1@8"),
        run: flags("--fail 1@8"),
        check: Check::Killed,
        relays: false,
    });
    cases.push(Case {
        name: "garbage on robot 0's line (range 3)".to_owned(),
        flags: flags("--method cu_new --obstacle-prob 0.15 --seed 1 --agents 3 --comm-range 3"),
        hil: flags("--garbage 0"),
        run: Vec::new(),
        check: Check::Garbage,
        relays: false,
    });
    cases
}

/// The case the command line names, if it names one.
fn custom(args: &[String]) -> Result<Option<Case>, String> {
    let known = [
        ("--robots", "--agents"),
        ("--method", "--method"),
        ("--size", "--size"),
        ("--obstacle-prob", "--obstacle-prob"),
        ("--seed", "--seed"),
        ("--comm-range", "--comm-range"),
        ("--comm-model", "--comm-model"),
        ("--loss-prob", "--loss-prob"),
        ("--mtu", "--mtu"),
        ("--relay", "--relay"),
    ];
    let mut f = vec!["--decentralized".to_owned()];
    let mut any = false;
    let mut it = args.iter();
    while let Some(a) = it.next() {
        if a == "--bench" || a == "--here" {
            continue;
        }
        let Some(&(_, to)) = known.iter().find(|(k, _)| k == a) else {
            return Err(format!(
                "unknown flag {a:?} (hil takes --robots, --method, --size, --obstacle-prob, --seed, --comm-range, --comm-model, --loss-prob, --mtu, --relay, --bench)"
            ));
        };
        let v = it.next().ok_or_else(|| format!("{a} needs a value"))?;
        f.push(to.to_owned());
        f.push(v.clone());
        any = true;
    }
    Ok(any.then(|| Case {
        name: f[1..].join(" "),
        flags: f,
        hil: Vec::new(),
        run: Vec::new(),
        check: Check::Plain,
        relays: false,
    }))
}

fn json(host: &Path, cmd: &str, args: &[String]) -> Result<Value, String> {
    let out = output(Command::new(host).arg(cmd).arg("--json").args(args))?;
    serde_json::from_str(out.trim()).map_err(|e| format!("{cmd} printed no JSON line: {e}"))
}

/// Fields of `run`'s line that differ in `hil`'s (timings are not compared).
fn differences(run: &Value, hil: &Value) -> Vec<String> {
    let (Some(r), Some(h)) = (run.as_object(), hil.as_object()) else {
        return vec!["not JSON objects".to_owned()];
    };
    // The fields the comparison is about must be there: missing from both, they would
    // compare equal by their absence.
    let missing = ["rounds", "cost", "stopped", "trace_checksum"]
        .into_iter()
        .filter(|k| !r.contains_key(*k) || !h.contains_key(*k))
        .map(|k| format!("{k}: missing (run {:?}, hil {:?})", r.get(k), h.get(k)));
    r.iter()
        .filter(|(k, _)| !matches!(k.as_str(), "planning_s" | "exploration_time_s"))
        .filter(|(k, v)| h.get(k.as_str()) != Some(v))
        .map(|(k, v)| {
            format!(
                "{k}: run {v}, hil {}",
                h.get(k.as_str()).unwrap_or(&Value::Null)
            )
        })
        .chain(missing)
        .collect()
}

pub fn run(args: &[String]) -> Result<(), Failures> {
    let bench = args.iter().any(|a| a == "--bench");
    let cases = match custom(args) {
        Ok(Some(c)) => vec![c],
        Ok(None) => suite(),
        Err(e) => return Err(vec![e]),
    };
    let (dir, host) = prepare()?;
    let elf = dir.join(ROBOT);
    let mut failures = Failures::new();
    let mut rows = Vec::new();
    for case in &cases {
        eprintln!("==> hil {}", case.name);
        let started = std::time::Instant::now();
        // Both sides with the case's relay policy (the radio's default, `deltas`, unless the
        // case names one).
        let flags = case.flags.clone();
        let mut hil_args = flags.clone();
        hil_args.extend(case.hil.iter().cloned());
        hil_args.push("--firmware".to_owned());
        hil_args.push(elf.display().to_string());
        let mut run_args = flags;
        run_args.extend(case.run.iter().cloned());
        let (h, r) = match (json(&host, "hil", &hil_args), json(&host, "run", &run_args)) {
            (Ok(h), Ok(r)) => (h, r),
            (Err(e), _) | (_, Err(e)) => {
                failures.push(format!("{}: {e}", case.name));
                continue;
            }
        };
        let diff = differences(&r, &h);
        if !diff.is_empty() {
            failures.push(format!(
                "{}: differs from run: {}",
                case.name,
                diff.join("; ")
            ));
        }
        if case.relays && h["relays"].as_u64().is_none_or(|n| n == 0) {
            failures.push(format!(
                "{}: no relay was sent ({}), so the run does not test the firmware's relays",
                case.name, h["relays"]
            ));
        }
        let robots = h["hil"].as_array().cloned().unwrap_or_default();
        match case.check {
            Check::Plain => {}
            Check::Killed => {
                if h["robot_stops"][1] != "failed"
                    || robots.get(1).is_none_or(|x| x["killed"] != true)
                {
                    failures.push(format!(
                        "{}: robot 1 is not reported killed and failed",
                        case.name
                    ));
                }
                if h["stopped"] != "explored" {
                    failures.push(format!(
                        "{}: the others did not complete the maze ({})",
                        case.name, h["stopped"]
                    ));
                }
            }
            Check::Garbage => {
                let g = robots.first().cloned().unwrap_or_default();
                let (sent, dropped) = (g["garbage_sent"].as_u64(), g["serial_dropped"].as_u64());
                if sent.is_none_or(|s| s == 0) || sent != dropped {
                    failures.push(format!(
                        "{}: {sent:?} garbage bursts sent, {dropped:?} dropped by the firmware",
                        case.name
                    ));
                }
            }
        }
        eprintln!(
            "    rounds {} cost {} stopped {} checksum {} frames {} relays {}: {} ({:.1} s)",
            h["rounds"],
            h["cost"],
            h["stopped"],
            h["trace_checksum"],
            h["comm_frames"],
            h["relays"],
            if diff.is_empty() {
                "equal to run"
            } else {
                "DIFFERENT"
            },
            started.elapsed().as_secs_f64()
        );
        rows.push((case.name.clone(), robots));
    }
    if bench {
        println!(
            "| case | robot | turns | instructions / turn | max | radio bytes / round | stack | planner | link | inbox |"
        );
        println!("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
        for (name, robots) in &rows {
            for x in robots {
                if x["killed"] == true {
                    println!(
                        "| {name} | {} | {} | killed | | | | | | |",
                        x["robot"], x["turns"]
                    );
                    continue;
                }
                println!(
                    "| {name} | {} | {} | {:.0} | {} | {:.1} | {} | {} | {} | {} |",
                    x["robot"],
                    x["turns"],
                    x["instructions_per_turn"].as_f64().unwrap_or(f64::NAN),
                    x["instructions_max"],
                    x["bytes_per_round"].as_f64().unwrap_or(f64::NAN),
                    x["stack_used"],
                    x["planner_bytes"],
                    x["link_bytes"],
                    x["inbox_bytes"]
                );
            }
        }
    }
    eprintln!("xtask hil: {} runs compared with the host", rows.len());
    if failures.is_empty() {
        Ok(())
    } else {
        Err(failures)
    }
}
