//! `mazeswarm hil`: one generated maze explored with every robot's planner on its own
//! emulated Cortex-M (docs/hil.md), printed as `run --comm-range ...` prints it, with each
//! robot firmware's figures.

use std::process::ExitCode;

use anyhow::Context;
use mazeswarm_sim::decentral::Comm;
use mazeswarm_sim::hil::{HilFaults, default_qemu, run_hil};

use crate::cli::HilArgs;

/// `mazeswarm hil`.
pub(crate) fn hil(a: &HilArgs) -> anyhow::Result<ExitCode> {
    let r = &a.run;
    if r.render || r.gif.gif.is_some() {
        anyhow::bail!("--render and --gif do not work with a hardware-in-the-loop run");
    }
    if !a.firmware.is_file() {
        anyhow::bail!(
            "--firmware {}: no such file (build it with `cargo xtask hil`, or from firmware-example/ with `cargo build --release --bin robot`)",
            a.firmware.display()
        );
    }
    let head = std::fs::read(&a.firmware)
        .with_context(|| format!("--firmware {}", a.firmware.display()))?;
    if !head.starts_with(b"\x7fELF") {
        anyhow::bail!(
            "--firmware {}: not an ELF file (the robot binary is firmware-example/target/thumbv7m-none-eabi/release/robot)",
            a.firmware.display()
        );
    }
    let (maze, starts, spec) = crate::run::setup(r)?;
    if let Some(k) = a.garbage {
        if k >= starts.len() {
            anyhow::bail!(
                "--garbage names robot {k}, but there are {} robots",
                starts.len()
            );
        }
    }
    // Always decentralized: every robot is its own planner.
    let comm = r.comm.comm(r.faults.loss_prob).unwrap_or(Comm {
        loss: r.faults.loss_prob,
        ..Comm::PERFECT
    });
    let qemu = a.qemu.clone().unwrap_or_else(default_qemu);
    let faults = HilFaults {
        kill: a.kill,
        garbage: a.garbage,
    };
    let mut out = run_hil(&maze, &starts, &spec, comm, &a.firmware, &qemu, faults)
        .context("hardware-in-the-loop run")?;
    out.result.run = out
        .result
        .run
        .priced(&r.energy.energy.model())
        .bounded(mazeswarm_sim::bound::of(&maze, &starts, spec.view_range));
    if r.json {
        println!("{}", serde_json::to_string(&out)?);
        return Ok(ExitCode::SUCCESS);
    }
    let (run, c) = (&out.result.run, &out.result.comm);
    let range = c.comm_range.map_or("inf".to_owned(), |r| r.to_string());
    println!(
        "method {}  maze {}x{}  robots {} on their own emulated LM3S6965, radio range {range} ({})",
        r.method,
        maze.rows,
        maze.cols,
        starts.len(),
        c.comm_model.name()
    );
    println!("stopped          {}", run.stopped);
    println!("rounds           {}", run.rounds);
    match c.rounds_all_know {
        Some(n) => println!("rounds_all_know  {n}"),
        None => println!("rounds_all_know  -"),
    }
    println!("cost             {}", run.cost);
    println!("trace checksum   {}", run.trace_checksum);
    println!(
        "radio            {} frames ({} bytes) sent, {} lost, {} rejected",
        c.comm_frames, c.comm_bytes, c.frames_dropped, c.frames_rejected
    );
    println!(
        "robot  turns  instructions/turn (max)  radio bytes/round  stack  planner  link  inbox  serial dropped"
    );
    for h in &out.hil {
        println!(
            "{:>5}  {:>5}  {:>17} ({:>7})  {:>17.1}  {:>5}  {:>7}  {:>4}  {:>5}  {:>6}{}",
            h.robot,
            h.turns,
            h.instructions_per_turn
                .map_or("-".to_owned(), |v| format!("{v:.0}")),
            h.instructions_max.map_or("-".to_owned(), |v| v.to_string()),
            h.bytes_per_round,
            h.stack_used,
            h.planner_bytes,
            h.link_bytes,
            h.inbox_bytes,
            h.serial_dropped,
            if h.killed { "  (killed)" } else { "" }
        );
    }
    Ok(ExitCode::SUCCESS)
}
