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
//! RAM; 64x64 x 16 agents: 32 KiB, its planner 16 KiB; the `robot` binary: a planner of at
//! most 2 KiB, 4 KiB of RAM in all; no panic call site in cu_new, nf, cu_new_64, hedac and
//! robot), fails. `--save` rewrites the budget from the figures; it never raises a target.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

use crate::elf;
use crate::qemu::{BINARIES, build_firmware, lines, run_elf};
use crate::util::{Failures, ensure_component, output};

const BUDGET: &str = "firmware-example/mem-budget.txt";

/// The hard targets: static RAM plus measured stack, the planner's part of it (its `size_of`
/// plus the deepest stack of its calls) and the robot planner's `size_of`, bytes.
const TARGETS: [(&str, u64); 6] = [
    ("cu_new.ram_total", 4096),
    ("cu_new.planner_ram", 2048),
    ("cu_new_64.ram_total", 32 * 1024),
    // Issue 27: 64x64 with 16 agents, the planner in 16 KiB (its searches Packed).
    ("cu_new_64.planner_ram", 16 * 1024),
    ("robot.planner", 2048),
    ("robot.ram_total", 4096),
];

/// Binaries that must link no panic call site at all (a hard limit of 0, issues 10, 25 and
/// 27): the 15x15 and 64x64 cu_new and nf planners, HEDAC's and the `robot` firmware (its
/// planner, link and serial port), whose every path answers with a value.
const PANIC_FREE: [&str; 5] = ["cu_new", "nf", "cu_new_64", "hedac", "robot"];

/// A binary that links a panic call site on purpose (firmware-example/src/bin/canary.rs):
/// the count must find some there, or the count itself is broken and a 0 elsewhere proves
/// nothing.
const PANICKING: &str = "canary";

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

/// Call sites of panicking functions in the binary's disassembly.
fn panic_sites(objdump: &Path, elf_path: &Path) -> Result<usize, String> {
    let dis = output(
        Command::new(objdump)
            .args(["-d", "--demangle", "--no-show-raw-insn"])
            .arg(elf_path),
    )?;
    count_panic_sites(&dis).map_err(|e| format!("{}: {e}", elf_path.display()))
}

/// Whether a function (by its demangled name) is one of core's panicking functions.
fn is_panic_fn(name: &str) -> bool {
    name.contains("panic")
        || name.contains("unwrap_failed")
        || name.contains("expect_failed")
        || name.ends_with("_fail")
}

/// Whether an instruction is a branch (a call or a jump, conditional or not) to a label:
/// `bl`, `blx`, `b`, `b.w`, `b.n`, `b<cond>` with or without `.w`/`.n` (`bls`, `bhi`,
/// `bne.w`), `cbz`, `cbnz`.
fn is_branch(op: &str) -> bool {
    const CONDS: [&str; 16] = [
        "eq", "ne", "cs", "hs", "cc", "lo", "mi", "pl", "vs", "vc", "hi", "ls", "ge", "lt", "gt",
        "le",
    ];
    let op = op
        .strip_suffix(".w")
        .or_else(|| op.strip_suffix(".n"))
        .unwrap_or(op);
    matches!(op, "b" | "bl" | "blx" | "cbz" | "cbnz")
        || op.strip_prefix('b').is_some_and(|c| CONDS.contains(&c))
}

/// Branches to a panicking function from outside the panicking functions, in the text of
/// `llvm-objdump -d --demangle --no-show-raw-insn`. A disassembly without function labels
/// (a stripped binary) or without `main` is an error, not 0 sites.
fn count_panic_sites(dis: &str) -> Result<usize, String> {
    let mut current: Option<&str> = None;
    let (mut functions, mut main, mut sites) = (0, false, 0);
    for line in dis.lines() {
        // A function label: `00000400 <name>:`.
        if let Some(label) = line
            .split_once(' ')
            .filter(|(addr, _)| !addr.is_empty() && addr.chars().all(|c| c.is_ascii_hexdigit()))
            .and_then(|(_, rest)| rest.strip_prefix('<')?.strip_suffix(">:"))
        {
            functions += 1;
            main |= label == "main";
            current = Some(label);
            continue;
        }
        let mut words = line.split_whitespace();
        let (Some(_addr), Some(op)) = (words.next(), words.next()) else {
            continue;
        };
        if !is_branch(op) || current.is_some_and(is_panic_fn) {
            continue;
        }
        // `bl 0x3498 <core::panicking::panic_bounds_check> @ imm = #0x25e0`: the name runs
        // from the first `<` to the last `>` (names have `<`, `>` of their own).
        let Some(target) = line
            .find('<')
            .zip(line.rfind('>'))
            .and_then(|(a, b)| line.get(a + 1..b))
        else {
            continue;
        };
        // `<name+0x1c>`: a place inside the function `name`.
        let name = match target.rsplit_once('+') {
            Some((n, off)) if off.starts_with("0x") => n,
            _ => target,
        };
        sites += usize::from(is_panic_fn(name));
    }
    if functions == 0 {
        return Err("the disassembly has no function labels (a stripped binary?)".into());
    }
    if !main {
        return Err("the disassembly has no `main`: the symbols are missing".into());
    }
    Ok(sites)
}

/// The allocator's symbols among a binary's `symbols`. A list without the entry `main` is
/// not the binary's symbol table, and "no allocator" could not be told from "no symbols".
fn allocator_symbols(symbols: &[String]) -> Result<Vec<&String>, String> {
    if !symbols.iter().any(|s| s == "main") {
        return Err(
            "its symbol table has no `main`: cannot tell whether an allocator is linked".into(),
        );
    }
    Ok(symbols
        .iter()
        .filter(|s| {
            s.contains("__rust_alloc") || s.contains("__rdl_alloc") || s.contains("__rg_alloc")
        })
        .collect())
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
    let mut canary_sites: Option<usize> = None;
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
        let allocator = match allocator_symbols(&symbols) {
            Ok(a) => a,
            Err(e) => {
                failures.push(format!("{bin}: {e}"));
                continue;
            }
        };
        if !allocator.is_empty() {
            failures.push(format!("{bin} links an allocator: {allocator:?}"));
        }
        let panics = match objdump.as_ref().map(|o| panic_sites(o, &path)) {
            Ok(Ok(p)) => Some(p),
            Ok(Err(e)) => {
                failures.push(format!("{bin}: panic sites: {e}"));
                None
            }
            Err(_) => None,
        };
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
        let read = |k: &str| figure(&m, k).map_err(|e| format!("{bin}: the `mem` line: {e}"));
        let (stack, explorer, calls, cells, agents) = match (
            read("stack_used"),
            read("explorer_bytes"),
            read("planner_stack"),
            read("cells"),
            read("agents"),
        ) {
            (Ok(s), Ok(e), Ok(p), Ok(c), Ok(a)) => (s, e, p, c, a),
            (a, b, c, d, e) => {
                failures.extend([a, b, c, d, e].into_iter().filter_map(Result::err));
                continue;
            }
        };
        // The painted stack is measured, so it is never 0: a 0 means the paint was not read.
        if stack == 0 || calls == 0 {
            failures.push(format!(
                "{bin}: the stack was not measured (stack_used={stack}, planner_stack={calls})"
            ));
            continue;
        }
        println!(
            "| {bin} ({cells} cells, {agents} agents) | {flash} | {ram} | {stack} | **{}** | {explorer} | {calls} | **{}** | {} | {} |",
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
    // The canary is only counted (it runs nothing): its count must not be 0.
    let canary = dir.join(PANICKING);
    if let Ok(o) = objdump.as_ref() {
        match panic_sites(o, &canary) {
            Ok(p) => {
                println!("| {PANICKING} (links a panic site on purpose) | | | | | | | | {p} | |");
                canary_sites = Some(p);
            }
            Err(e) => failures.push(format!("{PANICKING}: panic sites: {e}")),
        }
    }
    match measure_robot(&dir, objdump.as_ref().ok()) {
        Ok(fig) => {
            let g = |k: &str| fig.get(k).copied().unwrap_or(0);
            println!(
                "| robot (225 cells, up to 10 robots; its own planner, link and inbox, served over UART0; worst of {} runs) | {} | {} | {} | **{}** | {} (+ link {}, inbox {}) | | | {} | none |",
                ROBOT_RUNS.len(),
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
    match canary_sites {
        Some(v) if v > 0 => {}
        Some(_) => failures.push(format!(
            "{PANICKING} links 0 panic sites, though it panics on purpose: the count is broken"
        )),
        None => failures.push(format!("{PANICKING}'s panic sites were not counted")),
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
             # cu_new_64.ram_total <= 32768, cu_new_64.planner_ram <= 16384, robot.planner <= 2048,\n\
             # robot.ram_total <= 4096; cu_new, nf, cu_new_64, hedac and robot link no panic site.\n\
             # planner_ram is the planner's part of RAM: its size_of plus the deepest stack of its calls.\n\
             # robot.stack is the deepest stack of any robot in eight hardware-in-the-loop runs\n\
             # (2, 6 and 10 robots at p 0.15 and 0.85 relaying deltas, 10 at both relaying all).\n",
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
        // And the other way: a budget nobody measures any more checks nothing.
        for k in budget.keys().filter(|k| !figures.contains_key(*k)) {
            failures.push(format!("{k} has a budget in {BUDGET} but was not measured"));
        }
    }
    if failures.is_empty() {
        Ok(())
    } else {
        Err(failures)
    }
}

/// The hardware-in-the-loop runs the robot's RAM is measured in (robots, obstacle
/// probability, relay policy; cu_new, radio range 4): few and many robots (ten is a full
/// roster and inbox) on both densities with the default relays (`deltas`), and ten robots
/// forwarding everything (`all`: the teammates' states too).
const ROBOT_RUNS: [(usize, &str, &str); 8] = [
    (2, "0.15", "deltas"),
    (6, "0.15", "deltas"),
    (10, "0.15", "deltas"),
    (2, "0.85", "deltas"),
    (6, "0.85", "deltas"),
    (10, "0.85", "deltas"),
    (10, "0.15", "all"),
    (10, "0.85", "all"),
];

/// The robot binary's figures: flash, static RAM and panic sites from its ELF, and the
/// deepest stack and the `size_of` of its parts, the worst of the hardware-in-the-loop runs
/// [`ROBOT_RUNS`] through `mazeswarm hil`.
fn measure_robot(dir: &Path, objdump: Option<&PathBuf>) -> Result<BTreeMap<String, u64>, String> {
    let path = dir.join(crate::qemu::ROBOT);
    let bytes = std::fs::read(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    let (flash, ram) = flash_and_ram(&elf::sections(&bytes)?);
    let symbols = elf::symbols(&bytes)?;
    let allocator = allocator_symbols(&symbols)?;
    if !allocator.is_empty() {
        return Err(format!("it links an allocator: {allocator:?}"));
    }
    let host = crate::qemu::host_binary()?;
    // The worst of every configuration: each figure's largest over all of them.
    let mut worst = [0u64; 4];
    for (robots, p, relay) in ROBOT_RUNS {
        let started = std::time::Instant::now();
        let out = output(
            Command::new(&host)
                .args(["hil", "--json", "--method", "cu_new"])
                .args(["--agents", &robots.to_string(), "--obstacle-prob", p])
                .args(["--comm-range", "4", "--relay", relay, "--firmware"])
                .arg(&path),
        )?;
        let run = format!("{robots} robots, p {p}, relay {relay}");
        let v: serde_json::Value = serde_json::from_str(out.trim())
            .map_err(|e| format!("hil ({run}) printed no JSON: {e}"))?;
        let fig = robot_figures(&v, robots).map_err(|e| format!("hil ({run}): {e}"))?;
        eprintln!(
            "    robot, {run}: stack {} B, {} relays ({:.1} s)",
            fig[0],
            v["relays"],
            started.elapsed().as_secs_f64()
        );
        for (w, x) in worst.iter_mut().zip(fig) {
            *w = (*w).max(x);
        }
    }
    let [stack, planner, link, inbox] = worst;
    let mut fig = BTreeMap::new();
    fig.insert("robot.flash".to_owned(), flash);
    fig.insert("robot.static_ram".to_owned(), ram);
    fig.insert("robot.stack".to_owned(), stack);
    fig.insert("robot.ram_total".to_owned(), ram + stack);
    fig.insert("robot.planner".to_owned(), planner);
    fig.insert("robot.link".to_owned(), link);
    fig.insert("robot.inbox".to_owned(), inbox);
    if let Some(o) = objdump {
        fig.insert(
            "robot.panic_sites".to_owned(),
            panic_sites(o, &path)? as u64,
        );
    }
    Ok(fig)
}

/// One figure of a firmware output line: a missing or unparsable one is an error, never 0.
fn figure(line: &crate::qemu::Fields, key: &str) -> Result<u64, String> {
    let v = line.get(key).ok_or_else(|| format!("{key} is missing"))?;
    v.parse()
        .map_err(|_| format!("{key}={v} is not a number of bytes"))
}

/// The deepest stack and the largest planner, link and inbox of a `mazeswarm hil --json`
/// result, which must hold an entry for each of its `robots` robots with every figure (and
/// a measured stack, never 0): a robot that reported nothing fails, it does not read as 0.
fn robot_figures(v: &serde_json::Value, robots: usize) -> Result<[u64; 4], String> {
    let entries = v["hil"]
        .as_array()
        .ok_or("the hil result has no `hil` array of robots")?;
    if entries.len() != robots {
        return Err(format!(
            "the hil result has {} robots' figures, not {robots}",
            entries.len()
        ));
    }
    let mut max = [0u64; 4];
    for (i, r) in entries.iter().enumerate() {
        for (m, k) in
            max.iter_mut()
                .zip(["stack_used", "planner_bytes", "link_bytes", "inbox_bytes"])
        {
            let x = r[k]
                .as_u64()
                .ok_or_else(|| format!("robot {i} reported no {k}"))?;
            if x == 0 {
                return Err(format!("robot {i} reported {k} = 0: it was not measured"));
            }
            *m = (*m).max(x);
        }
    }
    Ok(max)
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

#[cfg(test)]
mod tests {
    use super::count_panic_sites;

    /// A disassembly as llvm-objdump prints it: calls, a tail call, conditional branches to
    /// a panic function, and branches inside the panic functions (not call sites).
    const DIS: &str = "\
00002df4 <main>:
    2df4:      \tpush\t{r7, lr}
    2df6:      \tbl\t0x3498 <core::panicking::panic_bounds_check> @ imm = #0x25e0
    2dfa:      \tbls\t0x3498 <core::panicking::panic_bounds_check> @ imm = #0x69a
    2dfc:      \tbne.w\t0x3600 <core::slice::index::slice_index_fail> @ imm = #0x800
    2e00:      \tb.w\t0x2e10 <core::panicking::panic_fmt> @ imm = #0x10
    2e04:      \tbl\t0x3000 <mazeswarm_core::search::Bfs::run> @ imm = #0x1fc
    2e08:      \tbhi\t0x2e0c <main+0x18> @ imm = #0x0

00002e10 <core::panicking::panic_fmt>:
    2e10:      \tbl\t0x2e10 <core::panicking::panic_fmt> @ imm = #-0x4

00003600 <core::slice::index::slice_index_fail>:
    3600:      \tbhi\t0x3610 <core::slice::index::slice_index_fail+0x10> @ imm = #0xc
    3604:      \tbl\t0x2e10 <core::panicking::panic_fmt> @ imm = #-0x7f8
";

    #[test]
    fn counts_calls_and_conditional_branches_outside_the_panic_functions() {
        assert_eq!(count_panic_sites(DIS), Ok(4));
    }

    #[test]
    fn a_stripped_or_unlabelled_disassembly_is_an_error() {
        let stripped: String = DIS.lines().filter(|l| !l.ends_with(">:")).collect();
        assert!(count_panic_sites(&stripped).is_err());
        let no_main = DIS.replace("<main>:", "<start>:");
        assert!(count_panic_sites(&no_main).is_err());
    }
}
