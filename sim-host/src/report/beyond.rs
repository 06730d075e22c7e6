//! The report's section on going beyond the paper: each method's gap to the lower bound
//! (docs/lower-bound.md), with a figure, and the paired comparison of every method with
//! cu_new on rounds and cost, with confidence intervals and sign tests.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

use mazeswarm_core::MethodKind;

use crate::plot;
use crate::stats::{SummaryRow, find};
use crate::sweep::{Group, RunRow, SweepConfig, Variant};

pub use crate::stats::{Paired, paired, sign_test};

type Key = (usize, u64, usize, u32);

fn key(r: &RunRow) -> Key {
    (r.size, r.obstacle_prob.to_bits(), r.agents, r.run)
}

fn metric(r: &RunRow, m: &str) -> f64 {
    if m == "cost" {
        r.cost as f64
    } else {
        f64::from(r.rounds)
    }
}

/// Paired comparisons of `v` with `base` on `m` over the fault-free runs selected by `keep`.
pub fn compare(
    rows: &[RunRow],
    v: &Variant,
    base: &Variant,
    m: &str,
    keep: impl Fn(&RunRow) -> bool,
) -> Paired {
    let of = |x: &Variant| -> BTreeMap<Key, f64> {
        rows.iter()
            .filter(|r| {
                r.fault.is_none() && r.method == x.method.name() && r.lambda == x.lambda && keep(r)
            })
            .map(|r| (key(r), metric(r, m)))
            .collect()
    };
    let b = of(base);
    let pairs: Vec<(f64, f64)> = of(v)
        .into_iter()
        .filter_map(|(k, x)| b.get(&k).map(|&y| (x, y)))
        .collect();
    paired(&pairs)
}

fn label(cfg: &SweepConfig, v: &Variant) -> String {
    v.label(cfg.is_lambda_sweep())
}

fn row(md: &mut String, head: &str, p: &Paired) {
    let _ = writeln!(
        md,
        "| {head} | {} | {:+.3} [{:+.3}, {:+.3}] | {:+.2}% | {} / {} / {} | {} |",
        p.n,
        p.mean_diff,
        p.ci95.0,
        p.ci95.1,
        100.0 * p.mean_rel,
        p.wins,
        p.ties,
        p.losses,
        if p.sign_p < 1e-4 {
            "< 1e-4".to_owned()
        } else {
            format!("{:.4}", p.sign_p)
        }
    );
}

const PAIRED_HEAD: &str =
    "| runs | mean difference [95% CI] | mean relative | fewer / equal / more | sign test p |";

/// The section, with `plots/gap-SIZE` drawn; `None` if no run has a lower bound.
pub fn section(
    plots: &Path,
    cfg: &SweepConfig,
    rows: &[RunRow],
    sum: &[SummaryRow],
) -> Result<Option<String>, crate::sweep::SweepError> {
    if !rows.iter().any(|r| r.gap.is_some()) {
        return Ok(None);
    }
    let mut md = String::new();
    let _ = writeln!(md, "## Gap to the lower bound\n");
    let _ = writeln!(
        md,
        "`gap` = rounds / `rounds_lower_bound`, the fewest rounds any team could need on the \
         run's maze from its starts knowing the maze (docs/lower-bound.md); runs that explored \
         their maze. 1 would be optimal.\n"
    );
    for &size in &cfg.sizes {
        let panels = super::figures::metric_panels(cfg, sum, size, crate::metric::Metric::Gap);
        if panels.iter().all(|p| p.1.is_empty()) {
            continue;
        }
        let stem = format!("gap-{size}");
        let title = format!("Gap to the lower bound (rounds / bound), {size}x{size}");
        plot::lines(
            &plots.join(&stem),
            &title,
            "agents",
            "rounds / lower bound",
            plot::Scale::Linear,
            &panels,
        )
        .map_err(crate::sweep::SweepError::plot(&plots.join(&stem)))?;
        let _ = writeln!(md, "![{title}](plots/{stem}.png)\n");
        let _ = writeln!(md, "Mean gap, {size}x{size}:\n");
        let mut head = "| method | p |".to_owned();
        let mut rule = "|---|---:|".to_owned();
        for a in &cfg.agents {
            let _ = write!(head, " {a} |");
            rule.push_str("---:|");
        }
        let _ = writeln!(md, "{head}\n{rule}");
        for &p in &cfg.obstacle_probs {
            for v in &cfg.variants {
                let mut line = format!("| {} | {p} |", label(cfg, v));
                for &a in &cfg.agents {
                    match find(
                        sum,
                        v,
                        &Group { size, p, agents: a },
                        crate::metric::Metric::Gap,
                    ) {
                        Some(s) => {
                            let _ = write!(line, " {:.3} |", s.mean);
                        }
                        None => line.push_str(" |"),
                    }
                }
                let _ = writeln!(md, "{line}");
            }
        }
        md.push('\n');
    }

    let Some(base) = cfg.variants.iter().find(|v| v.method == MethodKind::CuNew) else {
        return Ok(Some(md));
    };
    let _ = writeln!(md, "## Paired tests against {}\n", label(cfg, base));
    if cfg.variants.iter().all(|v| v == base) {
        // Only the baseline ran: the tables would have a header and no row.
        let _ = writeln!(
            md,
            "{} is the only method of this sweep: there is nothing to pair it with (run \
             `--methods` with two or more).\n",
            label(cfg, base)
        );
        return Ok(Some(md));
    }
    let _ = writeln!(
        md,
        "Run i of a group is the same maze and starts for every method, so each run of a \
         method is compared with {0}'s run on the same scenario: the difference (method - {0}; \
         negative is better) with a 95% t interval, the mean relative difference, the runs \
         where the method needs less, as much and more, and a two-sided sign test (ties \
         dropped). Fault-free runs only.\n",
        label(cfg, base)
    );
    for m in ["rounds", "cost"] {
        let _ = writeln!(md, "### {m}, all agent counts together\n");
        let _ = writeln!(md, "| method | size | p {PAIRED_HEAD}");
        let _ = writeln!(md, "|---|---:|---:|---:|---|---:|---|---:|");
        for v in cfg.variants.iter().filter(|v| *v != base) {
            for &size in &cfg.sizes {
                for &p in &cfg.obstacle_probs {
                    let r = compare(rows, v, base, m, |r| r.size == size && r.obstacle_prob == p);
                    if r.n > 0 {
                        row(&mut md, &format!("{} | {size} | {p}", label(cfg, v)), &r);
                    }
                }
            }
        }
        md.push('\n');
    }
    for v in cfg
        .variants
        .iter()
        .filter(|v| MethodKind::BEYOND.contains(&v.method))
    {
        for m in ["rounds", "cost"] {
            let _ = writeln!(
                md,
                "### {} against {}, {m}, per group\n",
                label(cfg, v),
                label(cfg, base)
            );
            let _ = writeln!(md, "| size | p | agents {PAIRED_HEAD}");
            let _ = writeln!(md, "|---:|---:|---:|---:|---|---:|---|---:|");
            for g in cfg.groups() {
                let r = compare(rows, v, base, m, |r| {
                    r.size == g.size && r.obstacle_prob == g.p && r.agents == g.agents
                });
                if r.n > 0 {
                    row(&mut md, &format!("{} | {} | {}", g.size, g.p, g.agents), &r);
                }
            }
            md.push('\n');
        }
    }
    Ok(Some(md))
}
