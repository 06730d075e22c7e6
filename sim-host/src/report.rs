//! The outputs of a sweep: `runs.csv`, `summary.csv`, `copeland.csv`, the plots and
//! `report.md`, all rebuilt from the rows alone (so `mazeswarm report DIR` needs no re-run).

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

use crate::plot;
use crate::stats::{self, CopelandRow, PaperRow, RANKED, SummaryRow, find};
use crate::sweep::{self, Group, RunRow, SweepConfig, Variant, write_atomic};

/// Extra facts for the report's setup section.
#[derive(Clone, Debug, Default)]
pub struct Context {
    /// The command that produced the runs.
    pub command: Option<String>,
    /// Wall time of the sweep, seconds.
    pub wall_s: Option<f64>,
    /// The paper's table, to compare with when the groups match.
    pub paper: Option<PaperTable>,
}

/// A table of the paper's results and where it came from.
#[derive(Clone, Debug)]
pub struct PaperTable {
    /// Where the rows came from, as the report names it.
    pub source: String,
    /// The rows.
    pub rows: Vec<PaperRow>,
}

impl PaperTable {
    /// The table built into the program (`data/reference/paper-15x15.csv`).
    pub fn builtin() -> Self {
        PaperTable {
            source: "data/reference/paper-15x15.csv, built in".into(),
            rows: stats::builtin_paper(),
        }
    }

    /// The built-in table, or the one in `path`; a missing or malformed file is an error.
    pub fn load(path: Option<&Path>) -> Result<Self, String> {
        match path {
            None => Ok(Self::builtin()),
            Some(p) => Ok(PaperTable {
                source: p.display().to_string(),
                rows: stats::read_paper(p)?,
            }),
        }
    }
}

fn csv_bytes<T: serde::Serialize>(rows: &[T]) -> Result<Vec<u8>, String> {
    let mut w = csv::Writer::from_writer(Vec::new());
    for r in rows {
        w.serialize(r).map_err(|e| e.to_string())?;
    }
    w.into_inner().map_err(|e| e.to_string())
}

fn io(path: &Path) -> impl Fn(std::io::Error) -> String + '_ {
    move |e| format!("{}: {e}", path.display())
}

/// Writes `sweep.json` and `runs.csv`, then everything `report` writes.
pub fn write_all(
    dir: &Path,
    cfg: &SweepConfig,
    rows: &[RunRow],
    ctx: &Context,
) -> Result<(), String> {
    std::fs::create_dir_all(dir).map_err(io(dir))?;
    let cfg_path = dir.join("sweep.json");
    let json = serde_json::to_string_pretty(cfg).map_err(|e| e.to_string())?;
    write_atomic(&cfg_path, json.as_bytes()).map_err(io(&cfg_path))?;
    let runs = dir.join("runs.csv");
    write_atomic(&runs, &sweep::runs_csv(rows)?).map_err(io(&runs))?;
    report(dir, cfg, rows, ctx)
}

/// Writes `summary.csv`, `copeland.csv`, the plots and `report.md` into `dir`.
pub fn report(dir: &Path, cfg: &SweepConfig, rows: &[RunRow], ctx: &Context) -> Result<(), String> {
    let summary = stats::summarise(cfg, rows);
    let copeland = stats::copeland_table(cfg, &summary);
    let p = dir.join("summary.csv");
    write_atomic(&p, &csv_bytes(&summary)?).map_err(io(&p))?;
    let p = dir.join("copeland.csv");
    write_atomic(&p, &csv_bytes(&copeland)?).map_err(io(&p))?;
    let plots = dir.join("plots");
    std::fs::create_dir_all(&plots).map_err(io(&plots))?;
    let figures = draw(&plots, cfg, &summary, &copeland, rows)?;
    let mut md = markdown(
        cfg,
        rows,
        &summary,
        &copeland,
        ctx.paper.as_ref(),
        &figures,
        ctx,
    );
    if let Some(section) = crate::lambda::section(&plots, cfg, rows)? {
        md.push_str(&section);
    }
    if let Some(section) = crate::beyond::section(&plots, cfg, rows, &summary)? {
        md.push_str(&section);
    }
    let p = dir.join("report.md");
    write_atomic(&p, md.as_bytes()).map_err(io(&p))
}

fn label(cfg: &SweepConfig, v: &Variant) -> String {
    v.label(cfg.is_lambda_sweep())
}

fn metric_title(m: &str) -> &str {
    match m {
        "rounds" => "Rounds",
        "cost" => "Cost (total moves)",
        "efficiency" => "Efficiency (cells per move)",
        "energy_j" => "Energy (J)",
        "exploration_time_s" => "Exploration time (s)",
        "planning_s" => "Planning time (s)",
        "map_quality" => "Map quality",
        "coverage" => "Coverage",
        other => other,
    }
}

/// Draws the figures; returns `(title, file stem)` of each.
fn draw(
    dir: &Path,
    cfg: &SweepConfig,
    sum: &[SummaryRow],
    cop: &[CopelandRow],
    rows: &[RunRow],
) -> Result<Vec<(String, String)>, String> {
    let mut figs = Vec::new();
    let effects = fault_effects(cfg, rows);
    if !effects.is_empty() {
        for &size in &cfg.sizes {
            for &p in &cfg.obstacle_probs {
                let panels: Vec<plot::Panel> = cfg
                    .conditions()
                    .iter()
                    .skip(1)
                    .map(|f| {
                        let label = f.label();
                        let lines = cfg
                            .variants
                            .iter()
                            .map(|v| {
                                let pts = effects
                                    .iter()
                                    .filter(|e| {
                                        e.0 == label && e.1 == *v && e.2.size == size && e.2.p == p
                                    })
                                    .map(|e| (e.2.agents as f64, e.4, e.4, e.4))
                                    .collect();
                                (label_of(cfg, v), pts)
                            })
                            .collect();
                        (label, lines)
                    })
                    .collect();
                let stem = format!("faults-{size}-p{p}");
                let title =
                    format!("Rounds under faults / fault-free rounds, {size}x{size}, p = {p}");
                plot::lines(
                    &dir.join(&stem),
                    &title,
                    "agents",
                    "rounds ratio",
                    plot::Scale::Linear,
                    &panels,
                )?;
                figs.push((title, stem));
            }
        }
    }
    for &size in &cfg.sizes {
        for metric in RANKED {
            let panels: Vec<plot::Panel> = cfg
                .obstacle_probs
                .iter()
                .map(|&p| {
                    let lines = cfg
                        .variants
                        .iter()
                        .map(|v| {
                            let pts = cfg
                                .agents
                                .iter()
                                .filter_map(|&a| {
                                    find(sum, v, &Group { size, p, agents: a }, metric)
                                        .map(|s| (a as f64, s.mean, s.ci95_low, s.ci95_high))
                                })
                                .collect();
                            (label(cfg, v), pts)
                        })
                        .filter(|l: &plot::Line| !l.1.is_empty())
                        .collect();
                    (format!("p = {p}"), lines)
                })
                .collect();
            if panels.iter().all(|p| p.1.is_empty()) {
                continue;
            }
            let stem = format!("{metric}-{size}");
            let title = format!(
                "{} on {size}x{size} mazes (mean, 95% CI)",
                metric_title(metric)
            );
            // Times span decades (one agent plans far longer than ten): a log axis.
            let scale = if metric.ends_with("_s") {
                plot::Scale::Log
            } else {
                plot::Scale::Linear
            };
            plot::lines(
                &dir.join(&stem),
                &title,
                "agents",
                metric_title(metric),
                scale,
                &panels,
            )?;
            figs.push((title, stem));
        }
        let charts: Vec<(String, Vec<(String, f64)>)> = RANKED
            .iter()
            .map(|&m| {
                let bars = cfg
                    .variants
                    .iter()
                    .filter_map(|v| {
                        cop.iter()
                            .find(|c| {
                                c.metric == m
                                    && c.method == v.method.name()
                                    && c.lambda == v.lambda
                                    && c.size == size
                                    && c.obstacle_prob == "total"
                            })
                            .map(|c| (label(cfg, v), c.points))
                    })
                    .collect();
                (metric_title(m).to_owned(), bars)
            })
            .filter(|c: &(String, Vec<(String, f64)>)| !c.1.is_empty())
            .collect();
        if !charts.is_empty() {
            let stem = format!("copeland-{size}");
            let title = format!("Copeland points, {size}x{size}, both densities");
            plot::bars(&dir.join(&stem), &title, &charts)?;
            figs.push((title, stem));
        }
        // A lambda sweep: rounds against lambda, one line per team size.
        let lambda_variants: Vec<&Variant> = cfg
            .variants
            .iter()
            .filter(|v| cfg.variants.iter().filter(|w| w.method == v.method).count() > 1)
            .collect();
        if !lambda_variants.is_empty() {
            let method = lambda_variants[0].method;
            let panels: Vec<plot::Panel> = cfg
                .obstacle_probs
                .iter()
                .map(|&p| {
                    let lines = cfg
                        .agents
                        .iter()
                        .map(|&a| {
                            let pts = lambda_variants
                                .iter()
                                .filter(|v| v.method == method)
                                .filter_map(|v| {
                                    let l = v.lambda?;
                                    find(sum, v, &Group { size, p, agents: a }, "rounds")
                                        .map(|s| (l, s.mean, s.ci95_low, s.ci95_high))
                                })
                                .collect();
                            (plot::agents_label(a), pts)
                        })
                        .collect();
                    (format!("p = {p}"), lines)
                })
                .collect();
            let stem = format!("lambda-{method}-{size}");
            let title = format!("{method}: rounds against lambda, {size}x{size}");
            plot::lines(
                &dir.join(&stem),
                &title,
                "lambda",
                "rounds",
                plot::Scale::Linear,
                &panels,
            )?;
            figs.push((title, stem));
        }
    }
    Ok(figs)
}

/// `a, b, c`.
fn join<T: std::fmt::Display>(xs: impl Iterator<Item = T>) -> String {
    xs.map(|x| x.to_string()).collect::<Vec<_>>().join(", ")
}

/// The header of a table with a column per team size.
fn agents_header(md: &mut String, agents: &[usize]) {
    md.push_str("| method |");
    for a in agents {
        let _ = write!(md, " {a} agents |");
    }
    md.push_str("\n|---|");
    for _ in agents {
        md.push_str("---:|");
    }
    md.push('\n');
}

fn fmt_num(x: f64) -> String {
    if x == 0.0 {
        "0".into()
    } else if x.abs() >= 100.0 {
        format!("{x:.1}")
    } else if x.abs() >= 1.0 {
        format!("{x:.2}")
    } else if x.abs() >= 0.01 {
        format!("{x:.3}")
    } else {
        format!("{x:.2e}")
    }
}

fn markdown(
    cfg: &SweepConfig,
    rows: &[RunRow],
    sum: &[SummaryRow],
    cop: &[CopelandRow],
    paper: Option<&PaperTable>,
    figs: &[(String, String)],
    ctx: &Context,
) -> String {
    let mut md = String::new();
    let _ = writeln!(md, "# mazeswarm sweep\n");
    let _ = writeln!(md, "## Setup\n");
    if let Some(c) = &ctx.command {
        let _ = writeln!(md, "```sh\n{c}\n```\n");
    }
    let names: Vec<String> = cfg.variants.iter().map(|v| label(cfg, v)).collect();
    let _ = writeln!(md, "| | |\n|---|---|");
    let _ = writeln!(md, "| methods | {} |", names.join(", "));
    let lambdas: Vec<String> = cfg
        .variants
        .iter()
        .filter_map(|v| v.lambda.map(|l| format!("{}: {l}", v.method)))
        .collect();
    let _ = writeln!(md, "| lambda | {} |", lambdas.join(", "));
    let _ = writeln!(
        md,
        "| maze sizes | {} |",
        join(cfg.sizes.iter().map(|s| format!("{s}x{s}")))
    );
    let _ = writeln!(
        md,
        "| obstacle probabilities | {} |",
        join(cfg.obstacle_probs.iter())
    );
    let _ = writeln!(md, "| agents | {} |", join(cfg.agents.iter()));
    let runs = cfg
        .sizes
        .iter()
        .map(|&s| format!("{} ({s}x{s})", cfg.runs_for(s)))
        .collect::<Vec<_>>()
        .join(", ");
    let _ = writeln!(
        md,
        "| runs per group | {runs} (paired: run i of a group is the same maze and starts for every method) |"
    );
    let _ = writeln!(md, "| view range | {} |", cfg.view_range);
    let _ = writeln!(md, "| seed | {} |", cfg.seed);
    let _ = writeln!(md, "| explorations | {} |", rows.len());
    if let Some(w) = ctx.wall_s {
        let _ = writeln!(
            md,
            "| wall time | {w:.1} s on {} threads ({:.0} explorations/s) |",
            rayon::current_num_threads(),
            rows.len() as f64 / w.max(1e-9)
        );
    }
    let explored = rows.iter().filter(|r| r.stopped == "explored").count();
    let _ = writeln!(md, "| fully explored | {explored} of {} |\n", rows.len());

    let _ = writeln!(md, "## Summary (mean ± standard error)\n");
    for &size in &cfg.sizes {
        for metric in RANKED {
            if !sum.iter().any(|s| s.metric == metric && s.size == size) {
                continue;
            }
            for &p in &cfg.obstacle_probs {
                let _ = writeln!(md, "**{}, {size}x{size}, p = {p}**\n", metric_title(metric));
                agents_header(&mut md, &cfg.agents);
                for v in &cfg.variants {
                    let _ = write!(md, "| {} |", label(cfg, v));
                    for &a in &cfg.agents {
                        match find(sum, v, &Group { size, p, agents: a }, metric) {
                            Some(s) => {
                                let _ = write!(md, " {} ± {} |", fmt_num(s.mean), fmt_num(s.sem));
                            }
                            None => md.push_str(" |"),
                        }
                    }
                    md.push('\n');
                }
                md.push('\n');
            }
        }
    }

    let _ = writeln!(md, "## Copeland ranking\n");
    let _ = writeln!(
        md,
        "For one metric and one obstacle probability, each pair of methods is compared on every \
         agent count; the one better on more agent counts gets 1 point, 0.5 each on a draw \
         (equal means go to the method listed first). Totals add both densities.\n"
    );
    for &size in &cfg.sizes {
        let _ = write!(md, "| method ({size}x{size}) |");
        for m in RANKED {
            let _ = write!(md, " {} |", metric_title(m));
        }
        let _ = write!(md, "\n|---|");
        for _ in RANKED {
            let _ = write!(md, "---:|");
        }
        md.push('\n');
        for v in &cfg.variants {
            let _ = write!(md, "| {} |", label(cfg, v));
            for m in RANKED {
                let per_p: Vec<String> = cfg
                    .obstacle_probs
                    .iter()
                    .filter_map(|p| {
                        cop.iter()
                            .find(|c| {
                                c.metric == m
                                    && c.method == v.method.name()
                                    && c.lambda == v.lambda
                                    && c.size == size
                                    && c.obstacle_prob == p.to_string()
                            })
                            .map(|c| c.points.to_string())
                    })
                    .collect();
                let total = cop.iter().find(|c| {
                    c.metric == m
                        && c.method == v.method.name()
                        && c.lambda == v.lambda
                        && c.size == size
                        && c.obstacle_prob == "total"
                });
                match total {
                    Some(t) => {
                        let _ = write!(md, " **{}** ({}) |", t.points, per_p.join(" + "));
                    }
                    None => md.push_str(" |"),
                }
            }
            md.push('\n');
        }
        md.push('\n');
    }

    if !figs.is_empty() {
        let _ = writeln!(md, "## Figures\n");
        for (title, stem) in figs.iter().filter(|f| !f.1.starts_with("faults-")) {
            let _ = writeln!(
                md,
                "### {title}\n\n![{title}](plots/{stem}.png)\n\n([SVG](plots/{stem}.svg))\n"
            );
        }
    }

    if let Some(paper) = paper {
        paper_section(&mut md, cfg, sum, paper);
    }
    paired_section(&mut md, cfg, rows);
    fault_section(&mut md, cfg, rows, figs);
    md
}

/// Per fault setting, variant, p and agents: (completion rate, rounds ratio, cost ratio)
/// against the fault-free runs of the same scenarios.
pub fn fault_effects(
    cfg: &SweepConfig,
    rows: &[RunRow],
) -> Vec<(String, Variant, Group, f64, f64, f64)> {
    let mut out = Vec::new();
    let base: BTreeMap<_, (u32, u64)> = rows
        .iter()
        .filter(|r| r.fault == "none")
        .map(|r| (r.key(), (r.rounds, r.cost)))
        .collect();
    for f in cfg.conditions().iter().skip(1) {
        let label = f.label();
        for g in cfg.groups() {
            for v in &cfg.variants {
                let (mut n, mut done, mut rf, mut rb, mut cf, mut cb) =
                    (0u32, 0u32, 0.0, 0.0, 0.0, 0.0);
                for r in rows.iter().filter(|r| {
                    r.fault == label
                        && r.method == v.method.name()
                        && r.lambda == v.lambda
                        && r.size == g.size
                        && r.obstacle_prob == g.p
                        && r.agents == g.agents
                }) {
                    let Some(&(br, bc)) = base.get(&r.key()) else {
                        continue;
                    };
                    n += 1;
                    done += u32::from(r.stopped == "explored");
                    rf += f64::from(r.rounds);
                    rb += f64::from(br);
                    cf += r.cost as f64;
                    cb += bc as f64;
                }
                if n > 0 {
                    out.push((
                        label.clone(),
                        *v,
                        g,
                        f64::from(done) / f64::from(n),
                        rf / rb.max(1.0),
                        cf / cb.max(1.0),
                    ));
                }
            }
        }
    }
    out
}

fn fault_section(md: &mut String, cfg: &SweepConfig, rows: &[RunRow], figs: &[(String, String)]) {
    let effects = fault_effects(cfg, rows);
    if effects.is_empty() {
        return;
    }
    let _ = writeln!(
        md,
        "## Faults
"
    );
    let _ = writeln!(
        md,
        "Each fault setting ran on the same scenarios as the fault-free runs. `failN@R`: robot N \
         fails before round R and stays as an obstacle; `lossQ`: with probability Q per robot and \
         turn its observations reach the team a round late. Each cell: completion rate (runs \
         ending explored), then mean rounds and mean cost as multiples of the fault-free runs' on \
         the same scenarios.\n"
    );
    for f in cfg.conditions().iter().skip(1) {
        let label = f.label();
        for &size in &cfg.sizes {
            for &p in &cfg.obstacle_probs {
                let _ = writeln!(md, "**{label}, {size}x{size}, p = {p}**\n");
                agents_header(md, &cfg.agents);
                for v in &cfg.variants {
                    let _ = write!(md, "| {} |", label_of(cfg, v));
                    for &a in &cfg.agents {
                        match effects.iter().find(|e| {
                            e.0 == label
                                && e.1 == *v
                                && e.2.size == size
                                && e.2.p == p
                                && e.2.agents == a
                        }) {
                            Some(e) => {
                                let _ = write!(
                                    md,
                                    " {:.0}% · {:.2}x · {:.2}x |",
                                    100.0 * e.3,
                                    e.4,
                                    e.5
                                );
                            }
                            None => md.push_str(" |"),
                        }
                    }
                    md.push('\n');
                }
                md.push('\n');
            }
        }
    }
    for (title, stem) in figs.iter().filter(|f| f.1.starts_with("faults-")) {
        let _ = writeln!(md, "![{title}](plots/{stem}.png)\n");
    }
}

fn label_of(cfg: &SweepConfig, v: &Variant) -> String {
    label(cfg, v)
}

fn paper_section(md: &mut String, cfg: &SweepConfig, sum: &[SummaryRow], table: &PaperTable) {
    let paper = &table.rows;
    let mut any = false;
    let mut section = String::new();
    let mut within = BTreeMap::<&str, (usize, usize, usize)>::new();
    for metric in ["rounds", "cost", "efficiency"] {
        let mut table = String::new();
        let _ = writeln!(table, "**{}**\n", metric_title(metric));
        let _ = writeln!(
            table,
            "| method | p | agents | ours | paper | difference / combined SE |\n|---|---:|---:|---:|---:|---:|"
        );
        let mut rows = 0;
        for v in &cfg.variants {
            if v.lambda != v.method.default_lambda() {
                continue;
            }
            for pr in paper.iter().filter(|r| r.method == v.method.name()) {
                let g = Group {
                    size: 15,
                    p: pr.obstacle_prob,
                    agents: pr.agents,
                };
                let (Some(ours), Some((pm, ps))) = (find(sum, v, &g, metric), pr.metric(metric))
                else {
                    continue;
                };
                let psem = ps / (pr.runs as f64).sqrt();
                let z = (ours.mean - pm) / (ours.sem.powi(2) + psem.powi(2)).sqrt();
                let e = within.entry(metric).or_default();
                e.0 += 1;
                e.1 += usize::from(z.abs() <= 2.0);
                e.2 += usize::from(z.abs() <= 4.0);
                let _ = writeln!(
                    table,
                    "| {} | {} | {} | {} ± {} | {} ± {} | {:+.2} |",
                    v.method,
                    pr.obstacle_prob,
                    pr.agents,
                    fmt_num(ours.mean),
                    fmt_num(ours.sem),
                    fmt_num(pm),
                    fmt_num(psem),
                    z
                );
                rows += 1;
            }
        }
        if rows > 0 {
            any = true;
            section.push_str(&table);
            section.push('\n');
        }
    }
    if !any {
        return;
    }
    let _ = writeln!(md, "## Comparison with the paper\n");
    let _ = writeln!(
        md,
        "Our mean and standard error beside the paper's (`{}`, 1000 runs \
         per row, standard error = std / sqrt(1000)), and their difference in combined standard \
         errors.\n",
        table.source
    );
    for (metric, (n, two, four)) in &within {
        let _ = writeln!(
            md,
            "- {}: {two} of {n} groups within 2 combined SE, {four} within 4.",
            metric_title(metric)
        );
    }
    md.push('\n');
    md.push_str(&section);
}

fn paired_section(md: &mut String, cfg: &SweepConfig, rows: &[RunRow]) {
    let Some(base) = cfg
        .variants
        .iter()
        .find(|v| v.method == mazeswarm_core::MethodKind::CuNew)
    else {
        return;
    };
    // (group, run) -> cu_new's rounds.
    let key = |r: &RunRow| (r.size, r.obstacle_prob.to_bits(), r.agents, r.run);
    let base_rounds: BTreeMap<_, u32> = rows
        .iter()
        .filter(|r| r.fault == "none" && r.method == base.method.name() && r.lambda == base.lambda)
        .map(|r| (key(r), r.rounds))
        .collect();
    let mut lines = String::new();
    for v in cfg.variants.iter().filter(|v| *v != base) {
        for &p in &cfg.obstacle_probs {
            let (mut win, mut tie, mut loss) = (0, 0, 0);
            for r in rows.iter().filter(|r| {
                r.fault == "none"
                    && r.method == v.method.name()
                    && r.lambda == v.lambda
                    && r.obstacle_prob == p
            }) {
                if let Some(&b) = base_rounds.get(&key(r)) {
                    match r.rounds.cmp(&b) {
                        std::cmp::Ordering::Less => win += 1,
                        std::cmp::Ordering::Equal => tie += 1,
                        std::cmp::Ordering::Greater => loss += 1,
                    }
                }
            }
            let n = win + tie + loss;
            if n > 0 {
                let _ = writeln!(
                    lines,
                    "| {} | {p} | {win} ({:.1}%) | {tie} ({:.1}%) | {loss} ({:.1}%) |",
                    label(cfg, v),
                    100.0 * f64::from(win) / f64::from(n),
                    100.0 * f64::from(tie) / f64::from(n),
                    100.0 * f64::from(loss) / f64::from(n)
                );
            }
        }
    }
    if lines.is_empty() {
        return;
    }
    let _ = writeln!(md, "## Paired comparison with {}\n", label(cfg, base));
    let _ = writeln!(
        md,
        "On the same maze and starts (all agent counts together): in how many runs each method \
         needs fewer rounds than {0} (beats it), as many, or more.\n",
        label(cfg, base)
    );
    let _ = writeln!(
        md,
        "| method | p | beats | ties | loses |\n|---|---:|---:|---:|---:|"
    );
    md.push_str(&lines);
    md.push('\n');
}
