//! `mazeswarm sweep`: the flags (or a preset) made into a [`SweepConfig`] and checked, `--out`
//! checked, then run in parallel with a start line, an estimate and progress with the time
//! left, each finished exploration kept in a journal (`--resume` finishes an interrupted
//! sweep), and written with the report.

use std::io::IsTerminal;
use std::path::Path;
use std::process::ExitCode;
use std::sync::OnceLock;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::time::Instant;

use anyhow::Context as _;
use mazeswarm_core::MethodKind;
use mazeswarm_sim::air::Presume;
use mazeswarm_sim::report::{self, Context, PaperTable};
use mazeswarm_sim::sweep::Condition;
use mazeswarm_sim::sweep::eta::{Eta, describe};
use mazeswarm_sim::sweep::journal::{Journal, State};
use mazeswarm_sim::sweep::{
    self, Finished, Plan, Progress, RunRow, SweepConfig, SweepError, Variant, settings,
};

use crate::cli::{Preset, SweepArgs};
use crate::output;

/// The worker threads: `threads` of them (default one per core), with room for the planners.
fn build_pool(threads: Option<u16>) -> anyhow::Result<()> {
    let mut b = rayon::ThreadPoolBuilder::new().stack_size(16 << 20);
    if let Some(t) = threads {
        b = b.num_threads(t.into());
    }
    b.build_global().context("cannot start the worker threads")
}

/// The conditions besides the team planner's fault-free one: the preset's, robot 0 failing
/// at each of `--fail-rounds`, and either the team's late observations at each of
/// `--loss-probs` or, with `--comm-ranges`, each range alone and with each frame loss.
fn conditions(a: &SweepArgs, preset: &[Condition]) -> Vec<Condition> {
    let mut c = preset.to_vec();
    c.extend(a.fail_rounds.iter().map(|&r| Condition {
        fail: Some((0, r)),
        ..Condition::default()
    }));
    if a.comm_ranges.is_empty() {
        c.extend(a.loss_probs.iter().map(|&q| Condition {
            loss: q,
            ..Condition::default()
        }));
    }
    for &range in &a.comm_ranges {
        c.extend(
            std::iter::once(0.0)
                .chain(a.loss_probs.iter().copied())
                .map(|q| Condition {
                    loss: q,
                    range: Some(range),
                    ..Condition::default()
                }),
        );
    }
    c
}

/// Refuses a list that gives a value twice (it would run twice and print twice).
fn once_each(flag: &str, values: impl IntoIterator<Item = String>) -> anyhow::Result<()> {
    let mut seen = Vec::new();
    for v in values {
        if seen.contains(&v) {
            anyhow::bail!("{flag} lists {v} twice");
        }
        seen.push(v);
    }
    Ok(())
}

/// Every list flag with each value once, and sizes that make different mazes.
fn check_lists(a: &SweepArgs) -> anyhow::Result<()> {
    let text = |v: &dyn std::fmt::Display| v.to_string();
    once_each("--methods", a.methods.iter().map(|m| text(m)))?;
    once_each("--sizes", a.sizes.iter().map(|s| text(s)))?;
    for (i, &s) in a.sizes.iter().enumerate() {
        let side = mazeswarm_core::maze::generated_side(s.into());
        if let Some(&t) = a.sizes[..i]
            .iter()
            .find(|&&t| mazeswarm_core::maze::generated_side(t.into()) == side)
        {
            anyhow::bail!("--sizes {t} and {s} both make {side}x{side} mazes: give one of them");
        }
    }
    once_each("--agents", a.agents.iter().map(|n| text(n)))?;
    once_each("--obstacle-probs", a.obstacle_probs.iter().map(|p| text(p)))?;
    once_each("--lambdas", a.lambdas.iter().map(|l| text(l)))?;
    once_each("--fail-rounds", a.fail_rounds.iter().map(|r| text(r)))?;
    once_each("--loss-probs", a.loss_probs.iter().map(|q| text(q)))?;
    if a.loss_probs.contains(&0.0) {
        anyhow::bail!(
            "--loss-probs 0 is the loss-free condition, which every sweep runs (with \
             --comm-ranges, each range's): leave it out"
        );
    }
    once_each("--comm-ranges", a.comm_ranges.iter().map(|r| r.label()))
}

/// The methods of `variants` that `reads` says ignore a setting, or `None` if one reads it.
fn none_reads(variants: &[Variant], reads: fn(MethodKind) -> bool) -> Option<String> {
    (!variants.iter().any(|v| reads(v.method))).then(|| {
        let mut names: Vec<&str> = variants.iter().map(|v| v.method.name()).collect();
        names.dedup();
        names.join(", ")
    })
}

/// A setting as the CLI names it in a message: `--methods`.
fn flag(k: &str) -> String {
    format!("--{k}")
}

/// The sweep the flags describe, every flag checked: one with no effect is an error.
fn config(a: &SweepArgs) -> anyhow::Result<SweepConfig> {
    check_lists(a)?;
    let defaults = SweepConfig::paper();
    let methods: Vec<MethodKind> = if a.methods.is_empty() {
        defaults.variants.iter().map(|v| v.method).collect()
    } else {
        a.methods.clone()
    };
    let mut variants = Vec::new();
    for &m in &methods {
        match m {
            MethodKind::CuNew => variants.extend(a.lambdas.iter().map(|&l| Variant {
                method: m,
                lambda: Some(l),
            })),
            MethodKind::CuJgr => variants.push(Variant {
                method: m,
                lambda: Some(a.jgr_lambda),
            }),
            _ => variants.push(Variant {
                method: m,
                lambda: None,
            }),
        }
    }
    let sizes: Vec<usize> = if a.sizes.is_empty() {
        defaults.sizes.clone()
    } else {
        a.sizes.iter().map(|&s| usize::from(s)).collect()
    };
    let mut protocol = match a.preset {
        None => SweepConfig {
            variants,
            sizes,
            agents: a.agents.iter().map(|&s| usize::from(s)).collect(),
            obstacle_probs: a.obstacle_probs.clone(),
            runs: a.runs.unwrap_or(defaults.runs),
            ..SweepConfig::paper()
        },
        Some(preset) => {
            let given = [
                ("--agents", a.agents != [1, 2, 4, 6, 8, 10]),
                (
                    "--obstacle-probs",
                    a.obstacle_probs != defaults.obstacle_probs,
                ),
                ("--lambdas", a.lambdas != [0.2]),
                ("--jgr-lambda", a.jgr_lambda != 0.8),
                ("--comm-ranges", !a.comm_ranges.is_empty()),
            ];
            if let Some((flag, _)) = given.iter().find(|g| g.1) {
                anyhow::bail!("--preset fixes the protocol: leave out {flag}");
            }
            let p = match preset {
                Preset::Paper => defaults.clone(),
                Preset::LambdaStudy => SweepConfig::lambda_study(),
                Preset::Paper2 => SweepConfig::paper2(),
            };
            // --methods and --sizes choose some of the preset's; --runs replaces its runs.
            let sizes: Vec<usize> = a.sizes.iter().map(|&s| usize::from(s)).collect();
            settings::narrow_preset(p, &a.methods, &sizes, a.runs, &flag)
                .map_err(anyhow::Error::msg)?
        }
    };
    // The p2 model: the preset's (paper2), or --model's choice.
    settings::apply_model(&mut protocol, a.model.map(Into::into), &flag)
        .map_err(anyhow::Error::msg)?;
    let cfg = SweepConfig {
        variants: protocol.variants,
        sizes: protocol.sizes,
        agents: protocol.agents,
        obstacle_probs: protocol.obstacle_probs,
        runs: protocol.runs,
        runs_by_size: protocol.runs_by_size,
        view_range: a.view_range,
        seed: a.seed,
        timing: a.timing == "on",
        shard: a.shard,
        faults: conditions(a, &protocol.faults),
        energy: a.energy.energy,
        agents_by_size: protocol.agents_by_size,
        comm_model: a.comm_model.unwrap_or(defaults.comm_model),
        mtu: a.mtu.unwrap_or(defaults.mtu),
        claim_expiry: a.claim_expiry,
        // The preset's zones (paper2) or the flags'.
        zones: (a.zones || protocol.zones) && !a.no_zones,
        presume: a.presume.unwrap_or(defaults.presume),
        relay: a.relay.unwrap_or(protocol.relay),
    };
    // The radio flags set the decentralized conditions: without one they would do nothing.
    if !cfg.conditions().iter().any(|c| c.range.is_some()) {
        let radio = [
            ("--comm-model", a.comm_model.is_some()),
            ("--mtu", a.mtu.is_some()),
            ("--claim-expiry", a.claim_expiry.is_some()),
            ("--zones", a.zones),
            ("--no-zones", a.no_zones),
            ("--presume", a.presume.is_some()),
            ("--relay", a.relay.is_some()),
        ];
        if let Some((flag, _)) = radio.iter().find(|r| r.1) {
            anyhow::bail!(
                "{flag} sets the radio of the decentralized conditions, and this sweep has none: \
                 add --comm-ranges R,... (or leave {flag} out)"
            );
        }
    }
    // Zones and presumed cells asked for where no method reads them (a preset's get a note
    // in the report instead).
    if a.zones
        && let Some(m) = none_reads(&cfg.variants, sweep::reads_zones)
    {
        anyhow::bail!(
            "--zones has no effect on {m}: only {} choose their goals by zone",
            sweep::ZONE_READERS
        );
    }
    if cfg.presume != Presume::Off
        && let Some(m) = none_reads(&cfg.variants, sweep::reads_presumed)
    {
        anyhow::bail!(
            "--presume {} has no effect on {m}: only {} reads the cells presumed seen",
            cfg.presume.name(),
            sweep::PRESUMED_READERS
        );
    }
    let smallest = cfg
        .sizes
        .iter()
        .map(|&s| mazeswarm_core::maze::generated_side(s))
        .min()
        .unwrap_or(0);
    if usize::from(cfg.view_range) > smallest {
        anyhow::bail!(
            "--view-range {} is larger than the smallest maze side {smallest}",
            cfg.view_range
        );
    }
    // What the lists cannot show: two settings that make the same condition.
    let conds = cfg.conditions();
    if let Some(c) = conds
        .iter()
        .enumerate()
        .find_map(|(i, c)| conds[..i].contains(c).then_some(c))
    {
        anyhow::bail!("the fault settings make the condition {} twice", c.label());
    }
    Ok(cfg)
}

/// `--out`, before any work: a directory, or a place one can be made, and writable.
fn start_journal(out: &Path, state: &State) -> anyhow::Result<Journal> {
    if out.exists() && !out.is_dir() {
        anyhow::bail!("--out {}: is a file, not a directory", out.display());
    }
    std::fs::create_dir_all(out)
        .map_err(|e| anyhow::anyhow!("--out {}: cannot create it: {e}", out.display()))?;
    Journal::start(out, state).map_err(|e| match e {
        SweepError::Interrupted { .. } => anyhow::Error::new(e),
        e => anyhow::anyhow!("--out {}: cannot write there: {e}", out.display()),
    })
}

/// `mazeswarm sweep`.
pub(crate) fn sweep(a: SweepArgs) -> anyhow::Result<ExitCode> {
    if let Some(dir) = &a.resume {
        return resume(dir, a.threads);
    }
    // Read the paper's table before hours of work, not after.
    let paper = a.paper.load()?;
    let cfg = config(&a)?;
    let state = State {
        command: output::command_line(),
        paper: a.paper.paper.clone(),
        paper_file: a
            .paper
            .paper
            .as_deref()
            .map(|p| std::fs::canonicalize(p).unwrap_or_else(|_| p.to_path_buf())),
        config: cfg,
    };
    let journal = start_journal(&a.out, &state)?;
    build_pool(a.threads)?;
    finish(&a.out, &state, paper, Vec::new(), journal, false)
}

/// `mazeswarm sweep --resume DIR`.
fn resume(dir: &Path, threads: Option<u16>) -> anyhow::Result<ExitCode> {
    let (state, done, journal) = Journal::resume(dir)?;
    let paper = match (&state.paper, &state.paper_file) {
        (Some(given), Some(file)) => PaperTable {
            source: given.display().to_string(),
            rows: PaperTable::load(Some(file)).context("--paper")?.rows,
        },
        _ => PaperTable::builtin(),
    };
    build_pool(threads)?;
    finish(dir, &state, paper, done, journal, true)
}

/// Runs what is left of the sweep, writes its outputs and retires its journal.
fn finish(
    out: &Path,
    state: &State,
    paper: PaperTable,
    done: Vec<RunRow>,
    journal: Journal,
    resumed: bool,
) -> anyhow::Result<ExitCode> {
    let cfg = &state.config;
    let total = cfg.len();
    let threads = rayon::current_num_threads();
    let plural = |n: usize, one: &str| format!("{n} {one}{}", if n == 1 { "" } else { "s" });
    if resumed {
        eprintln!(
            "mazeswarm: resuming {}: {} of {total} explorations done, {} to run on {}",
            out.display(),
            done.len(),
            total - done.len().min(total),
            plural(threads, "thread")
        );
    } else {
        let mut runs: Vec<usize> = cfg
            .sizes
            .iter()
            .map(|&s| cfg.run_indices(s).len())
            .collect();
        runs.dedup();
        let each = if runs == [1] { "run" } else { "runs" };
        let runs: Vec<String> = runs.iter().map(usize::to_string).collect();
        eprintln!(
            "mazeswarm: {total} explorations ({}, {}, {}, {} {each} each) on {} into {}; \
             if interrupted, `mazeswarm sweep --resume {}` finishes it",
            plural(cfg.variants.len(), "method"),
            plural(cfg.conditions().len(), "condition"),
            plural(cfg.groups().len(), "group"),
            runs.join("/"),
            plural(threads, "thread"),
            out.display(),
            out.display()
        );
    }
    if let (0, Some((k, n))) = (total, cfg.shard) {
        let most = cfg
            .sizes
            .iter()
            .map(|&s| cfg.runs_for(s))
            .max()
            .unwrap_or(0);
        eprintln!(
            "mazeswarm: warning: shard {k}/{n} holds no runs: with {most} runs per group, shard \
             K of N takes the runs i with i % N == K - 1, and no i below {most} has i % {n} == \
             {}; its outputs are written all the same (merge takes them), but fewer shards \
             would do",
            k - 1
        );
    }
    let ui = Ui::new(&journal, total as u64, threads);
    let had = done.len();
    let rows = match sweep::run_with(cfg, done, &ui) {
        Ok(rows) => rows,
        Err(e) => {
            // Nothing done to keep (a maze that cannot be made, say): no sweep to resume
            // either, or the next try in this folder would be refused.
            if had == 0 && ui.ran.load(Ordering::Relaxed) == 0 {
                let _ = journal.finish();
            }
            return Err(e.into());
        }
    };
    let wall = ui.t.elapsed().as_secs_f64();
    let ran = ui.ran.load(Ordering::Relaxed);
    ui.bar.finish_and_clear();
    let mut command = state.command.clone();
    if resumed {
        command = format!("{command}\n{}", output::command_line());
    }
    let ctx = Context {
        command: Some(command),
        // A resumed sweep's wall time is not one run's.
        wall_s: (!resumed).then_some(wall),
        paper: Some(paper),
    };
    report::write_all(out, cfg, &rows, &ctx)?;
    journal.finish()?;
    eprintln!(
        "mazeswarm: {ran} explorations in {wall:.1} s{}; wrote {}",
        if resumed {
            format!(" ({} of {total} done before)", total as u64 - ran)
        } else {
            String::new()
        },
        out.join("report.md").display()
    );
    Ok(ExitCode::SUCCESS)
}

/// What the user sees while the sweep runs, and the journal it keeps.
struct Ui<'a> {
    journal: &'a Journal,
    /// A bar on a terminal, hidden otherwise.
    bar: indicatif::ProgressBar,
    terminal: bool,
    /// Explorations of the whole sweep, and those finished (a resumed sweep's included).
    total: u64,
    count: AtomicU64,
    /// Explorations run by this process.
    ran: AtomicU64,
    threads: usize,
    t: Instant,
    /// The estimate, and the number of explorations it is first made from.
    eta: OnceLock<(Eta, usize)>,
    estimated: AtomicBool,
}

impl<'a> Ui<'a> {
    fn new(journal: &'a Journal, total: u64, threads: usize) -> Self {
        let terminal = std::io::stderr().is_terminal();
        let bar = if terminal {
            indicatif::ProgressBar::new(total)
        } else {
            indicatif::ProgressBar::hidden()
        };
        if let Ok(style) = indicatif::ProgressStyle::with_template(
            "{elapsed_precise} [{wide_bar}] {pos}/{len} explorations, {per_sec}, {msg}",
        ) {
            bar.set_style(style);
        }
        bar.set_message("estimating the time");
        Ui {
            journal,
            bar,
            terminal,
            total,
            count: AtomicU64::new(0),
            ran: AtomicU64::new(0),
            threads,
            t: Instant::now(),
            eta: OnceLock::new(),
            estimated: AtomicBool::new(false),
        }
    }

    /// A line above the bar, or on stderr.
    fn say(&self, line: &str) {
        if self.terminal {
            self.bar.println(line);
        } else {
            eprintln!("{line}");
        }
    }
}

impl Progress for Ui<'_> {
    fn planned(&self, plan: &Plan) {
        let _ = self.eta.set((Eta::new(plan, self.threads), plan.sample));
        self.count.store(plan.done as u64, Ordering::Relaxed);
        self.bar.set_position(plan.done as u64);
    }

    fn finished(&self, f: &Finished<'_>) -> Result<(), SweepError> {
        self.journal.append(f.row)?;
        self.ran.fetch_add(1, Ordering::Relaxed);
        let n = self.count.fetch_add(1, Ordering::Relaxed) + 1;
        let left = self.eta.get().and_then(|(eta, sample)| {
            eta.record(f.stratum, f.took);
            let left = eta.left()?;
            if n < self.total && !self.estimated.swap(true, Ordering::Relaxed) {
                self.say(&format!(
                    "mazeswarm: estimated time: about {} (timed on one exploration of each of \
                     the {sample} combinations of group, method and condition)",
                    describe(left)
                ));
            }
            Some(left)
        });
        let left = left.map_or("estimating the time".to_owned(), |l| {
            format!("about {} left", describe(l))
        });
        if self.terminal {
            self.bar.set_message(left.clone());
            self.bar.inc(1);
        } else if self.total > 0 && n * 10 / self.total > (n - 1) * 10 / self.total {
            // Where stderr is not a terminal (a log file, CI), a plain line at every tenth
            // instead of the bar, so that a long sweep still shows it is moving.
            let tail = if n < self.total {
                format!(", {left}")
            } else {
                String::new()
            };
            eprintln!(
                "mazeswarm: {}% ({n}/{} explorations, {:.1} s{tail})",
                n * 100 / self.total,
                self.total,
                self.t.elapsed().as_secs_f64()
            );
        }
        Ok(())
    }
}
