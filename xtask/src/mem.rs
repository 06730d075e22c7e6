//! `cargo xtask mem`: the memory bounds, measured and checked against
//! `firmware-example/mem-budget.txt`.
//!
//! - `size_of` of the planner (an `Explorer` with each method) for the supported capacities,
//!   as the firmware reports it from the target;
//! - each firmware binary's flash and static RAM per section of the linked ELF;
//! - the stack's high-water mark during the binary's full explorations, measured in QEMU from
//!   the painted stack (cortex-m-rt `paint-stack`);
//! - that no allocator is linked, and how many panic call sites are.
//!
//! A figure above its budget, or above the hard targets (cu_new 15x15 x 10 agents: 4 KiB of
//! RAM; 64x64 x 16 agents: 32 KiB; the `robot` binary: a planner of at most 2 KiB, 4 KiB of
//! RAM in all; no panic call site in cu_new, nf and cu_new_64), fails. `--save` rewrites the budget from the figures.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

use crate::elf;
use crate::qemu::{BINARIES, build_firmware, lines, run_elf};
use crate::util::{Failures, ensure_component, output};

const BUDGET: &str = "firmware-example/mem-budget.txt";

/// The hard targets: static RAM plus measured stack, the planner's part of it (its `size_of`
/// plus the deepest stack of its calls) and the robot planner's `size_of`, bytes.
const TARGETS: [(&str, u64); 5] = [
    ("cu_new.ram_total", 4096),
    ("cu_new.planner_ram", 2048),
    ("cu_new_64.ram_total", 32 * 1024),
    ("robot.planner", 2048),
    ("robot.ram_total", 4096),
];

/// Binaries that must link no panic call site at all (a hard limit of 0, issue 10): the
/// 15x15 and 64x64 cu_new and nf planners, whose every path answers with a value.
const PANIC_FREE: [&str; 3] = ["cu_new", "nf", "cu_new_64"];

fn llvm_objdump() -> Result<PathBuf, String> {
    ensure_component("llvm-tools")?;
    let sysroot = output(Command::new("rustc").args(["--print", "sysroot"]))?;
    let host = crate::util::host_triple()?;
    let p = PathBuf::from(sysroot.trim())
        .join("lib/rustlib")
        .join(host)
        .join("bin/llvm-objdump");
    if p.is_file() {
        Ok(p)
    } else {
        Err(format!("{} is missing", p.display()))
    }
}

/// Call sites of panicking functions in the disassembly.
fn panic_sites(objdump: &Path, elf_path: &Path) -> Result<usize, String> {
    let dis = output(
        Command::new(objdump)
            .args(["-d", "--demangle", "--no-show-raw-insn"])
            .arg(elf_path),
    )?;
    Ok(dis
        .lines()
        .filter(|l| {
            let l = l.trim_start();
            let call = l
                .split_whitespace()
                .nth(1)
                .is_some_and(|op| op == "bl" || op.starts_with("b.") || op == "b" || op == "b.w");
            call && l.contains('<') && {
                let target = &l[l.find('<').unwrap_or(0)..];
                target.contains("panic")
                    || target.contains("unwrap_failed")
                    || target.contains("expect_failed")
                    || target.contains("_fail>")
                    || target.contains("_fail+")
            }
        })
        .count())
}

/// How far a figure may exceed its saved value before the check fails. Code placement varies
/// by a few bytes with the checkout's path (cargo's crate hashes differ, and with them
/// inlining), so flash and stack get a little slack; sizes from `size_of` get none.
fn slack(key: &str, budget: u64) -> u64 {
    if key.ends_with(".flash") {
        (budget / 200).max(128)
    } else if [".stack", ".ram_total", ".planner_stack", ".planner_ram"]
        .iter()
        .any(|s| key.ends_with(s))
    {
        64
    } else if key.ends_with(".panic_sites") {
        2
    } else {
        0
    }
}

fn read_budget(path: &Path) -> BTreeMap<String, u64> {
    std::fs::read_to_string(path)
        .unwrap_or_default()
        .lines()
        .filter(|l| !l.trim_start().starts_with('#'))
        .filter_map(|l| {
            let (k, v) = l.split_once('=')?;
            Some((k.trim().to_owned(), v.trim().parse().ok()?))
        })
        .collect()
}

pub fn run(args: &[String]) -> Result<(), Failures> {
    let save = args.iter().any(|a| a == "--save");
    let mut failures = Failures::new();
    let dir = match build_firmware() {
        Ok(d) => d,
        Err(e) => return Err(vec![format!("firmware build: {e}")]),
    };
    let objdump = llvm_objdump();
    if let Err(e) = &objdump {
        failures.push(format!("llvm-objdump: {e}"));
    }
    let mut figures: BTreeMap<String, u64> = BTreeMap::new();
    let mut size_lines = Vec::new();
    println!(
        "\n| binary | flash (text + rodata + data) | static RAM (data + bss) | stack high-water | RAM total | planner (size_of) | planner's calls (stack) | planner part | panic sites | allocator |"
    );
    println!("|---|---:|---:|---:|---:|---:|---:|---:|---:|---|");
    for bin in BINARIES {
        let path = dir.join(bin);
        let bytes = match std::fs::read(&path) {
            Ok(b) => b,
            Err(e) => {
                failures.push(format!("{}: {e}", path.display()));
                continue;
            }
        };
        let (sections, symbols) = match (elf::sections(&bytes), elf::symbols(&bytes)) {
            (Ok(s), Ok(y)) => (s, y),
            (Err(e), _) | (_, Err(e)) => {
                failures.push(format!("{bin}: {e}"));
                continue;
            }
        };
        let (flash, ram) = flash_and_ram(&sections);
        let alloc = |s: &&elf::Section| s.flags & elf::SHF_ALLOC != 0;
        let section_list: Vec<String> = sections
            .iter()
            .filter(alloc)
            .filter(|s| s.size > 0)
            .map(|s| format!("{} {}", s.name, s.size))
            .collect();
        let allocator: Vec<&String> = symbols
            .iter()
            .filter(|s| {
                s.contains("__rust_alloc") || s.contains("__rdl_alloc") || s.contains("__rg_alloc")
            })
            .collect();
        if !allocator.is_empty() {
            failures.push(format!("{bin} links an allocator: {allocator:?}"));
        }
        let panics = objdump
            .as_ref()
            .ok()
            .and_then(|o| panic_sites(o, &path).ok());
        let out = match run_elf(&path) {
            Ok(o) => o,
            Err(e) => {
                failures.push(e);
                continue;
            }
        };
        size_lines.extend(lines(&out, "size"));
        let Some(m) = lines(&out, "mem").into_iter().next() else {
            failures.push(format!("{bin}: the firmware printed no `mem` line"));
            continue;
        };
        let num = |k: &str| m.get(k).and_then(|v| v.parse::<u64>().ok()).unwrap_or(0);
        let stack = num("stack_used");
        let explorer = num("explorer_bytes");
        let calls = num("planner_stack");
        println!(
            "| {bin} ({} cells, {} agents) | {flash} | {ram} | {stack} | **{}** | {explorer} | {calls} | **{}** | {} | {} |",
            num("cells"),
            num("agents"),
            ram + stack,
            explorer + calls,
            panics.map_or("?".to_owned(), |p| p.to_string()),
            if allocator.is_empty() {
                "none"
            } else {
                "LINKED"
            }
        );
        eprintln!("    {bin} sections: {}", section_list.join(", "));
        figures.insert(format!("{bin}.flash"), flash);
        figures.insert(format!("{bin}.static_ram"), ram);
        figures.insert(format!("{bin}.stack"), stack);
        figures.insert(format!("{bin}.ram_total"), ram + stack);
        figures.insert(format!("{bin}.explorer"), explorer);
        figures.insert(format!("{bin}.planner_stack"), calls);
        figures.insert(format!("{bin}.planner_ram"), explorer + calls);
        if let Some(p) = panics {
            figures.insert(format!("{bin}.panic_sites"), p as u64);
        }
    }
    match measure_robot(&dir, objdump.as_ref().ok()) {
        Ok(fig) => {
            let g = |k: &str| fig.get(k).copied().unwrap_or(0);
            println!(
                "| robot (225 cells, 10 robots; its own planner, link and inbox, served over UART0) | {} | {} | {} | **{}** | {} (+ link {}, inbox {}) | | | {} | none |",
                g("robot.flash"),
                g("robot.static_ram"),
                g("robot.stack"),
                g("robot.ram_total"),
                g("robot.planner"),
                g("robot.link"),
                g("robot.inbox"),
                fig.get("robot.panic_sites")
                    .map_or("?".to_owned(), u64::to_string),
            );
            figures.extend(fig);
        }
        Err(e) => failures.push(format!("robot: {e}")),
    }
    if !size_lines.is_empty() {
        println!(
            "\nPlanner size (`size_of::<Explorer<CELLS, AGENTS, M>>()` on thumbv7m, bytes):\n"
        );
        println!(
            "| capacity | cu_new | nf | cu_mnm | cu_jgr | cu_bso | flood_fill | hedac f32 | hedac f64 | hedac I16F16 | maze (Grid) |"
        );
        println!("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
        for s in &size_lines {
            let g = |k: &str| s.get(k).cloned().unwrap_or_default();
            println!(
                "| {} cells x {} agents | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
                g("cells"),
                g("agents"),
                g("cu_new"),
                g("nf"),
                g("cu_mnm"),
                g("cu_jgr"),
                g("cu_bso"),
                g("flood_fill"),
                g("hedac_f32"),
                g("hedac_f64"),
                g("hedac_fixed"),
                g("grid")
            );
            for k in ["cu_new", "nf", "hedac_f32"] {
                if let Ok(v) = g(k).parse::<u64>() {
                    figures.insert(format!("planner.{}x{}.{k}", g("cells"), g("agents")), v);
                }
            }
        }
    }
    for (k, limit) in TARGETS {
        match figures.get(k) {
            Some(&v) if v > limit => {
                failures.push(format!("{k} = {v} bytes exceeds the target of {limit}"))
            }
            Some(_) => {}
            None => failures.push(format!("{k} was not measured")),
        }
    }
    for bin in PANIC_FREE {
        let k = format!("{bin}.panic_sites");
        match figures.get(&k) {
            Some(0) => {}
            Some(&v) => failures.push(format!("{k} = {v}: this binary must link no panic site")),
            None => failures.push(format!("{k} was not measured")),
        }
    }
    println!();
    for (k, limit) in TARGETS {
        if let Some(&v) = figures.get(k) {
            let spare = limit.saturating_sub(v);
            println!("target {k} <= {limit} bytes: {v} bytes ({spare} to spare)");
        }
    }
    let budget_path = crate::util::root().join(BUDGET);
    if save {
        let mut text = String::from(
            "# Memory budget of the firmware example, checked by `cargo xtask mem`.\n\
             # Rewritten from the measured figures by `cargo xtask mem --save`; bytes.\n\
             # Checked with a little slack for flash (0.5%, at least 128 B), stack and RAM (64 B)\n\
             # and panic sites (2): code placement varies slightly with the checkout's path.\n\
             # Hard targets (never raised by --save): cu_new.ram_total <= 4096, cu_new.planner_ram <= 2048,\n\
             # cu_new_64.ram_total <= 32768, robot.planner <= 2048, robot.ram_total <= 4096;\n\
             # cu_new, nf and cu_new_64 link no panic site.\n\
             # planner_ram is the planner's part of RAM: its size_of plus the deepest stack of its calls.\n\
             # robot.stack is the deepest stack of ten robots in one hardware-in-the-loop run.\n",
        );
        for (k, v) in &figures {
            text.push_str(&format!("{k} = {v}\n"));
        }
        if let Err(e) = std::fs::write(&budget_path, text) {
            failures.push(format!("{}: {e}", budget_path.display()));
        } else {
            eprintln!("xtask mem: wrote {}", budget_path.display());
        }
    } else {
        let budget = read_budget(&budget_path);
        if budget.is_empty() {
            failures.push(format!(
                "{} is missing or empty: run `cargo xtask mem --save`",
                budget_path.display()
            ));
        }
        for (k, v) in &figures {
            match budget.get(k) {
                Some(b) if *v > b + slack(k, *b) => {
                    failures.push(format!(
                        "{k} = {v} exceeds its budget of {b} (+{} slack)",
                        slack(k, *b)
                    ));
                }
                Some(_) => {}
                None => failures.push(format!(
                    "{k} = {v} has no budget in {BUDGET} (run `cargo xtask mem --save`)"
                )),
            }
        }
    }
    if failures.is_empty() {
        Ok(())
    } else {
        Err(failures)
    }
}

/// The robot binary's figures: flash, static RAM and panic sites from its ELF, and the
/// deepest stack and the `size_of` of its parts from a hardware-in-the-loop run of ten robots
/// (a full roster and inbox) through `mazeswarm hil`.
fn measure_robot(dir: &Path, objdump: Option<&PathBuf>) -> Result<BTreeMap<String, u64>, String> {
    let path = dir.join(crate::qemu::ROBOT);
    let bytes = std::fs::read(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    let (flash, ram) = flash_and_ram(&elf::sections(&bytes)?);
    let host = crate::qemu::host_binary()?;
    let out = output(
        Command::new(host)
            .args(["hil", "--json", "--method", "cu_new", "--agents", "10"])
            .args(["--obstacle-prob", "0.15", "--comm-range", "4", "--firmware"])
            .arg(&path),
    )?;
    let v: serde_json::Value =
        serde_json::from_str(out.trim()).map_err(|e| format!("hil printed no JSON: {e}"))?;
    let robots = v["hil"].as_array().cloned().unwrap_or_default();
    let max = |k: &str| {
        robots
            .iter()
            .filter_map(|r| r[k].as_u64())
            .max()
            .unwrap_or(0)
    };
    let stack = max("stack_used");
    let mut fig = BTreeMap::new();
    fig.insert("robot.flash".to_owned(), flash);
    fig.insert("robot.static_ram".to_owned(), ram);
    fig.insert("robot.stack".to_owned(), stack);
    fig.insert("robot.ram_total".to_owned(), ram + stack);
    fig.insert("robot.planner".to_owned(), max("planner_bytes"));
    fig.insert("robot.link".to_owned(), max("link_bytes"));
    fig.insert("robot.inbox".to_owned(), max("inbox_bytes"));
    if let Some(o) = objdump {
        fig.insert(
            "robot.panic_sites".to_owned(),
            panic_sites(o, &path)? as u64,
        );
    }
    Ok(fig)
}

/// Flash (loaded sections with contents: text, rodata, data) and static RAM (writable loaded
/// sections: data, bss) of a linked ELF's sections.
fn flash_and_ram(sections: &[elf::Section]) -> (u64, u64) {
    let alloc = |s: &&elf::Section| s.flags & elf::SHF_ALLOC != 0;
    let flash = sections
        .iter()
        .filter(alloc)
        .filter(|s| s.kind != elf::SHT_NOBITS)
        .map(|s| u64::from(s.size))
        .sum();
    let ram = sections
        .iter()
        .filter(alloc)
        .filter(|s| s.flags & elf::SHF_WRITE != 0)
        .map(|s| u64::from(s.size))
        .sum();
    (flash, ram)
}
