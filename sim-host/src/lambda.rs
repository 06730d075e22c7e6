//! The lambda study's analysis: for every (size, p, agents) cell of a lambda sweep of one
//! method, the lambda with the fewest mean rounds, its 95% interval, and whether it is
//! distinguishable from the paper's lambda (0.2) on the same mazes (paired), as a table and a
//! heat map.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

use crate::plot;
use crate::stats::Summary;
use crate::sweep::{Group, RunRow, SweepConfig, SweepError, Variant};

/// The lambda the paper uses for cu_new, which every other lambda is compared with.
pub const PAPER_LAMBDA: f64 = 0.2;

/// One cell of the study.
#[derive(Clone, Debug, PartialEq)]
pub struct Cell {
    /// The group.
    pub group: Group,
    /// Runs (paired across lambdas).
    pub runs: usize,
    /// The lambda with the fewest mean rounds.
    pub best: f64,
    /// Its rounds.
    pub best_rounds: Summary,
    /// Rounds at the paper's lambda.
    pub paper_rounds: Summary,
    /// Best minus paper lambda's rounds, run by run on the same maze.
    pub diff: Summary,
    /// Whether the paired difference excludes 0 after a Bonferroni correction for the
    /// lambdas that could have been best (the winner is picked from the same data).
    pub distinguishable: bool,
}

/// The two-sided normal quantile for 95% split over `k` comparisons (Bonferroni), for the
/// run counts of the study (60 and more pairs, where the t and normal quantiles agree to
/// within 2%).
fn z_bonferroni(k: usize) -> f64 {
    // Quantiles of 1 - 0.025/k for k = 1..=8.
    const Z: [f64; 8] = [1.960, 2.241, 2.394, 2.498, 2.576, 2.638, 2.690, 2.734];
    Z.get(k.saturating_sub(1)).copied().unwrap_or(2.8)
}

/// The lambda variants of the sweep's first method that has several, in order.
fn lambda_variants(cfg: &SweepConfig) -> Vec<Variant> {
    let Some(m) = cfg
        .variants
        .iter()
        .find(|v| cfg.variants.iter().filter(|w| w.method == v.method).count() > 1)
        .map(|v| v.method)
    else {
        return Vec::new();
    };
    cfg.variants
        .iter()
        .filter(|v| v.method == m && v.lambda.is_some())
        .copied()
        .collect()
}

/// The study's cells, or nothing if the sweep is not a lambda sweep including lambda 0.2.
pub fn cells(cfg: &SweepConfig, rows: &[RunRow]) -> Vec<Cell> {
    let vars = lambda_variants(cfg);
    if !vars.iter().any(|v| v.lambda == Some(PAPER_LAMBDA)) {
        return Vec::new();
    }
    // (group key, lambda bits) -> run -> rounds.
    let mut by: BTreeMap<(usize, u64, usize, u64), BTreeMap<u32, f64>> = BTreeMap::new();
    for r in rows.iter().filter(|r| r.fault.is_none()) {
        if let Some(l) = r.lambda {
            if vars
                .iter()
                .any(|v| v.method.name() == r.method && v.lambda == Some(l))
            {
                by.entry((r.size, r.obstacle_prob.to_bits(), r.agents, l.to_bits()))
                    .or_default()
                    .insert(r.run, f64::from(r.rounds));
            }
        }
    }
    let z = z_bonferroni(vars.len().saturating_sub(1));
    let mut out = Vec::new();
    for g in cfg.groups() {
        let runs_of = |l: f64| by.get(&(g.size, g.p.to_bits(), g.agents, l.to_bits()));
        let Some(paper) = runs_of(PAPER_LAMBDA) else {
            continue;
        };
        let mut best: Option<(f64, Summary)> = None;
        for l in vars.iter().filter_map(|v| v.lambda) {
            let Some(rs) = runs_of(l) else { continue };
            let s = Summary::of(&rs.values().copied().collect::<Vec<_>>());
            // Strictly fewer rounds, so ties keep the earlier (smaller) lambda.
            if best.as_ref().is_none_or(|(_, b)| s.mean < b.mean) {
                best = Some((l, s));
            }
        }
        let Some((best_l, best_s)) = best else {
            continue;
        };
        let best_runs = runs_of(best_l).cloned().unwrap_or_default();
        let diffs: Vec<f64> = paper
            .iter()
            .filter_map(|(run, &p)| best_runs.get(run).map(|&b| b - p))
            .collect();
        let diff = Summary::of(&diffs);
        let distinguishable =
            best_l != PAPER_LAMBDA && diff.sem > 0.0 && diff.mean.abs() > z * diff.sem;
        out.push(Cell {
            group: g,
            runs: diffs.len(),
            best: best_l,
            best_rounds: best_s,
            paper_rounds: Summary::of(&paper.values().copied().collect::<Vec<_>>()),
            diff,
            distinguishable,
        });
    }
    out
}

/// The study's section of `report.md`, with its heat map drawn into `plots/`.
pub fn section(
    plots: &Path,
    cfg: &SweepConfig,
    rows: &[RunRow],
) -> Result<Option<String>, SweepError> {
    let cells = cells(cfg, rows);
    if cells.is_empty() {
        return Ok(None);
    }
    let mut md = String::new();
    let _ = writeln!(md, "## The best lambda\n");
    let narrow = cells
        .iter()
        .filter(|c| c.best_rounds.ci95_high - c.best_rounds.ci95_low < 0.02 * c.best_rounds.mean)
        .count();
    let diff_count = cells.iter().filter(|c| c.distinguishable).count();
    let _ = writeln!(
        md,
        "For each cell, the lambda with the fewest mean rounds, its mean and 95% interval, and \
         its paired difference from lambda {PAPER_LAMBDA} on the same mazes (best minus \
         {PAPER_LAMBDA}; negative is fewer rounds). *Distinguishable*: the paired difference \
         excludes 0 at 95% after a Bonferroni correction for the {} lambdas that could have \
         been best. The 95% interval of the best lambda's mean rounds is narrower than 2% of the \
         mean in {narrow} of {} cells; the best lambda is distinguishable from \
         {PAPER_LAMBDA} in {diff_count} of {} cells.\n",
        lambda_variants(cfg).len().saturating_sub(1),
        cells.len(),
        cells.len()
    );
    let _ = writeln!(
        md,
        "| size | p | agents | runs | best lambda | its rounds (95% CI) | CI width / mean | rounds at {PAPER_LAMBDA} | best - {PAPER_LAMBDA} (95% CI) | distinguishable |\n|---:|---:|---:|---:|---:|---:|---:|---:|---:|:---:|"
    );
    for c in &cells {
        let b = &c.best_rounds;
        let _ = writeln!(
            md,
            "| {0} | {1} | {2} | {3} | {4} | {5:.2} ({6:.2} .. {7:.2}) | {8:.2}% | {9:.2} | {10:+.2} ({11:+.2} .. {12:+.2}) | {13} |",
            c.group.size,
            c.group.p,
            c.group.agents,
            c.runs,
            c.best,
            b.mean,
            b.ci95_low,
            b.ci95_high,
            100.0 * (b.ci95_high - b.ci95_low) / b.mean,
            c.paper_rounds.mean,
            c.diff.mean,
            c.diff.ci95_low,
            c.diff.ci95_high,
            if c.distinguishable { "yes" } else { "no" }
        );
    }
    md.push('\n');

    // Heat map: a row per (size, p), a column per team size.
    let mut row_keys: Vec<(usize, f64)> = Vec::new();
    for c in &cells {
        if !row_keys.contains(&(c.group.size, c.group.p)) {
            row_keys.push((c.group.size, c.group.p));
        }
    }
    let row_labels: Vec<String> = row_keys
        .iter()
        .map(|(s, p)| format!("{s}x{s}, p = {p}"))
        .collect();
    let col_labels: Vec<String> = cfg.agents.iter().map(|a| a.to_string()).collect();
    let grid: Vec<Vec<plot::HeatCell>> = row_keys
        .iter()
        .map(|&(s, p)| {
            cfg.agents
                .iter()
                .map(|&a| {
                    cells
                        .iter()
                        .find(|c| c.group.size == s && c.group.p == p && c.group.agents == a)
                        .map(|c| {
                            let mark = if c.distinguishable { " *" } else { "" };
                            let pct = 100.0 * c.diff.mean / c.paper_rounds.mean;
                            (c.best, format!("{}{mark} ({pct:+.1}%)", c.best))
                        })
                })
                .collect()
        })
        .collect();
    let stem = "lambda-best".to_owned();
    let title = "Best lambda per cell (* distinguishable from 0.2; rounds vs 0.2)".to_owned();
    let path = plots.join(&stem);
    plot::heatmap(
        &path,
        &title,
        (&row_labels, &col_labels),
        "agents",
        &grid,
        (0.0, 1.0),
    )
    .map_err(SweepError::plot(&path))?;
    let _ = writeln!(
        md,
        "![{title}](plots/{stem}.png)\n\n([SVG](plots/{stem}.svg))\n"
    );
    Ok(Some(md))
}

#[cfg(test)]
mod tests {
    use super::*;
    use mazeswarm_core::MethodKind;

    fn row(l: f64, run: u32, rounds: u32) -> RunRow {
        RunRow {
            method: "cu_new".into(),
            lambda: Some(l),
            size: 15,
            obstacle_prob: 0.85,
            agents: 2,
            run,
            maze_seed: 0,
            rounds,
            cost: 0,
            efficiency: 0.0,
            map_quality: 1.0,
            coverage: 1.0,
            stopped: mazeswarm_core::StopReason::Explored,
            fault: crate::sweep::Condition::default(),
            unreachable_left: 0,
            planning_s: None,
            exploration_time_s: None,
            turns_90: Some(0),
            turns_180: Some(0),
            idle_rounds: Some(0),
            radio_tx_bytes: Some(0),
            radio_rx_bytes: Some(0),
            energy_j: Some(0.0),
            rounds_lower_bound: None,
            cost_lower_bound: None,
            gap: None,
            rounds_all_know: None,
            comm_bytes: 0,
            comm_frames: 0,
            comm_cells: 0,
            frames_dropped: 0,
            comm_cost: None,
            comm_bytes_2bit: None,
        }
    }

    fn cfg(lambdas: &[f64]) -> SweepConfig {
        SweepConfig {
            variants: lambdas
                .iter()
                .map(|&l| Variant {
                    method: MethodKind::CuNew,
                    lambda: Some(l),
                })
                .collect(),
            agents: vec![2],
            obstacle_probs: vec![0.85],
            ..SweepConfig::paper()
        }
    }

    #[test]
    fn a_consistently_better_lambda_is_distinguishable() {
        // lambda 0.5 saves 2 rounds on every maze, with a little noise.
        let mut rows = Vec::new();
        for run in 0..100 {
            let base = 40 + run % 7;
            rows.push(row(0.2, run, base));
            rows.push(row(0.5, run, base - 2 + run % 2));
            rows.push(row(0.0, run, base + 1));
        }
        let c = cells(&cfg(&[0.0, 0.2, 0.5]), &rows);
        assert_eq!(c.len(), 1);
        assert_eq!(c[0].best, 0.5);
        assert_eq!(c[0].runs, 100);
        assert!((c[0].diff.mean + 1.5).abs() < 1e-9, "{:?}", c[0].diff);
        assert!(c[0].distinguishable);
    }

    #[test]
    fn noise_alone_is_not_distinguishable() {
        // The same rounds up to a symmetric +-3 on alternate mazes: the mean is a hair lower
        // for 0.5 only by chance of the last pair.
        let mut rows = Vec::new();
        for run in 0..60 {
            let base = 40 + run % 5;
            let noise = if run % 2 == 0 { 3 } else { -3 };
            rows.push(row(0.2, run, base));
            rows.push(row(
                0.5,
                run,
                (base as i32 + noise) as u32 - u32::from(run == 59),
            ));
        }
        let c = cells(&cfg(&[0.2, 0.5]), &rows);
        assert_eq!(c[0].best, 0.5);
        assert!(!c[0].distinguishable, "{:?}", c[0]);
    }

    #[test]
    fn no_study_without_the_papers_lambda() {
        let rows = vec![row(0.0, 0, 10), row(0.5, 0, 9)];
        assert!(cells(&cfg(&[0.0, 0.5]), &rows).is_empty());
    }
}
