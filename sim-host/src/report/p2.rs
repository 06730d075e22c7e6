//! The p2 model's runs in a sweep (condition `p2`: `sweep --model p2`, `--preset paper2`;
//! docs/paper2.md §6): its means against the follow-up paper's table, the check that the
//! model is right; and each of our radio planners' methods against the p2 model's same
//! method, paired on the same mazes and starts (our decentralized cu_new against CU-LVP
//! among them), with the mean paired difference, its standard error, z and the verdict at
//! 95% ([`paired_diff`]).

use std::collections::BTreeMap;
use std::fmt::Write as _;

use super::comm::{CU_LVP, paper2_rows};
use super::label;
use crate::stats::{PairedDiff, Summary, Verdict, paired_diff};
use crate::sweep::{Condition, Group, RunRow, SweepConfig, Variant};

/// One row of the paired comparison: one of our conditions' variant against the p2 model's
/// same variant in one group, `ours - p2` (lower is better for ours).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PairedRow {
    /// Our condition (a radio range).
    pub condition: Condition,
    /// The group.
    pub group: Group,
    /// The variant, ours and the p2 model's.
    pub variant: Variant,
    /// Rounds.
    pub rounds: PairedDiff,
    /// Cost (moves).
    pub cost: PairedDiff,
    /// Communication in cells: our frames' cells (each broadcast once) against the p2
    /// model's `comm_cost` (the published count).
    pub cells: PairedDiff,
    /// Communication in bytes: our frames' bytes (each broadcast once, headers and CRCs
    /// included) against the p2 model's `comm_bytes_2bit`.
    pub bytes: PairedDiff,
}

type Key = (usize, u64, usize, u32);

/// The values `(ours, p2)` of one metric from a pair of rows, if both have it.
type Pick<'a> = &'a dyn Fn(&RunRow, &RunRow) -> Option<(f64, f64)>;

fn key(r: &RunRow) -> Key {
    (r.size, r.obstacle_prob.to_bits(), r.agents, r.run)
}

/// Our decentralized conditions that the p2 model's runs are compared with, in order.
fn ours(cfg: &SweepConfig) -> Vec<Condition> {
    cfg.conditions()
        .into_iter()
        .filter(|c| c.range.is_some())
        .collect()
}

/// The paired comparison of every decentralized condition's variants with the p2 model's,
/// per group, in the order of conditions, groups and variants; empty without p2 runs.
pub fn paired_rows(cfg: &SweepConfig, rows: &[RunRow]) -> Vec<PairedRow> {
    let mut out = Vec::new();
    if !cfg.conditions().contains(&Condition::P2) {
        return out;
    }
    for c in ours(cfg) {
        for group in cfg.groups() {
            for v in &cfg.variants {
                let p2: BTreeMap<Key, &RunRow> = rows
                    .iter()
                    .filter(|r| r.fault == Condition::P2 && r.is_of(v, &group))
                    .map(|r| (key(r), r))
                    .collect();
                let pairs: Vec<(&RunRow, &RunRow)> = rows
                    .iter()
                    .filter(|r| r.fault == c && r.is_of(v, &group))
                    .filter_map(|r| p2.get(&key(r)).map(|&q| (r, q)))
                    .collect();
                if pairs.is_empty() {
                    continue;
                }
                let of = |f: Pick<'_>| {
                    paired_diff(
                        &pairs
                            .iter()
                            .filter_map(|(a, b)| f(a, b))
                            .collect::<Vec<_>>(),
                    )
                };
                out.push(PairedRow {
                    condition: c,
                    group,
                    variant: *v,
                    rounds: of(&|a, b| Some((f64::from(a.rounds), f64::from(b.rounds)))),
                    cost: of(&|a, b| Some((a.cost as f64, b.cost as f64))),
                    cells: of(&|a, b| Some((a.comm_cells as f64, b.comm_cost? as f64))),
                    bytes: of(&|a, b| Some((a.comm_bytes as f64, b.comm_bytes_2bit? as f64))),
                });
            }
        }
    }
    out
}

/// `+1.23 ± 0.45 (z +2.7, W p 0.007) **worse**`, with `digits` decimals.
fn cell(d: &PairedDiff, digits: usize) -> String {
    if d.n < 2 {
        return format!("{:+.digits$} (n < 2) tie", d.mean);
    }
    let verdict = match d.verdict {
        Verdict::Tie => "tie".to_owned(),
        v => format!("**{}**", v.name()),
    };
    format!(
        "{:+.digits$} ± {:.digits$} (z {:+.1}, W p {}) {verdict}",
        d.mean,
        d.sem,
        d.z,
        p_value(d.wilcoxon_p)
    )
}

/// A p-value in three significant places, `< 0.001` below that.
fn p_value(p: f64) -> String {
    if p.is_nan() {
        "n/a".to_owned()
    } else if p < 0.001 {
        "< 0.001".to_owned()
    } else {
        format!("{p:.3}")
    }
}

/// The report's section on the p2 model, or `None` if the sweep has no p2 runs.
pub fn section(cfg: &SweepConfig, rows: &[RunRow]) -> Option<String> {
    if !cfg.conditions().contains(&Condition::P2) {
        return None;
    }
    let mut md = String::new();
    let _ = writeln!(
        md,
        "## The follow-up paper's model (p2) on the same mazes\n"
    );
    let _ = writeln!(
        md,
        "Condition `p2`: the follow-up paper's limited-communication model as its published \
         code runs it (docs/paper2.md §6; `cu_new` under it is CU-LVP), on the same mazes and \
         starts as every other condition. `comm_cost`: the published count, `2 x rows x cols` \
         cells per ordered pair of robots in range after every move; `comm_bytes_2bit`: the \
         same exchanges at 2 bits a cell.\n"
    );
    validation(&mut md, cfg, rows);
    let paired = paired_rows(cfg, rows);
    if paired.is_empty() {
        return Some(md);
    }
    let _ = writeln!(md, "### Ours against the p2 model, paired\n");
    let _ = writeln!(
        md,
        "Each of our decentralized methods against the p2 model's same method on the same \
         mazes and starts (run `i` of a group is one maze for both): the mean of `ours - p2` \
         per run ± its standard error, z = mean / SE, and the verdict at 95% (|z| above \
         Student's 0.975 quantile for n - 1 degrees of freedom, 1.96 for large n; lower is \
         better, so **better** means ours is significantly lower); `W p`: the two-sided p-value of \
         the Wilcoxon signed-rank test on the same differences (normal approximation, zeros \
         dropped, ties corrected), which does not lean on the differences being normal: where \
         it and the verdict disagree (p below 0.05 on a tie, or above it on a verdict), the \
         typical run and the mean differ, a few runs with large differences deciding the \
         mean. `cells`: our frames' map \
         cells (each broadcast counted once) against the p2 model's `comm_cost`; `bytes`: our \
         frames' bytes (headers and CRCs included, each broadcast once) against \
         `comm_bytes_2bit`, the p2 model's exchanges at 2 bits a cell per receiver.\n"
    );
    for c in ours(cfg) {
        let mine: Vec<&PairedRow> = paired.iter().filter(|p| p.condition == c).collect();
        if mine.is_empty() {
            continue;
        }
        let _ = writeln!(md, "#### {} against p2\n", c.label());
        let _ = writeln!(
            md,
            "| size | p | agents | method | n | rounds | cost | cells | bytes |\n|---|---:|---:|---|---:|---:|---:|---:|---:|"
        );
        for p in &mine {
            let name = if p.variant.method == mazeswarm_core::MethodKind::CuNew {
                "cu_new vs CU-LVP".to_owned()
            } else {
                label(cfg, &p.variant)
            };
            let _ = writeln!(
                md,
                "| {0}x{0} | {1} | {2} | {3} | {4} | {5} | {6} | {7} | {8} |",
                p.group.size,
                p.group.p,
                p.group.agents,
                name,
                p.rounds.n,
                cell(&p.rounds, 2),
                cell(&p.cost, 1),
                cell(&p.cells, 0),
                cell(&p.bytes, 0)
            );
        }
        md.push('\n');
        let lvp: Vec<&&PairedRow> = mine
            .iter()
            .filter(|p| p.variant.method == mazeswarm_core::MethodKind::CuNew && p.group.agents > 1)
            .collect();
        if !lvp.is_empty() {
            let count = |f: &dyn Fn(&PairedRow) -> Verdict| {
                let n = |v: Verdict| lvp.iter().filter(|p| f(p) == v).count();
                format!(
                    "{} better / {} tie / {} worse",
                    n(Verdict::Better),
                    n(Verdict::Tie),
                    n(Verdict::Worse)
                )
            };
            let _ = writeln!(
                md,
                "Our cu_new under `{}` against CU-LVP on the {} rows with 2 or more agents: \
                 rounds {}; cost {}; cells {}; bytes {}.\n",
                c.label(),
                lvp.len(),
                count(&|p| p.rounds.verdict),
                count(&|p| p.cost.verdict),
                count(&|p| p.cells.verdict),
                count(&|p| p.bytes.verdict)
            );
        }
    }
    Some(md)
}

/// The p2 model's means against the follow-up paper's table, in units of the combined
/// standard error: the check that the model is right.
fn validation(md: &mut String, cfg: &SweepConfig, rows: &[RunRow]) {
    let paper = paper2_rows();
    let mut lines = String::new();
    let (mut n, mut within) = (0, 0);
    for g in cfg.groups() {
        for v in &cfg.variants {
            let Some(pr) = paper.iter().find(|p| {
                p.ours() == v.method.name()
                    && p.side() == Some(g.size)
                    && p.agents == g.agents
                    && p.obstacle_prob == g.p
                    && (p.method != CU_LVP || v.lambda == Some(0.2))
            }) else {
                continue;
            };
            let sel: Vec<&RunRow> = rows
                .iter()
                .filter(|r| r.fault == Condition::P2 && r.is_of(v, &g))
                .collect();
            if sel.is_empty() {
                continue;
            }
            let of = |f: &dyn Fn(&RunRow) -> f64| {
                Summary::of(&sel.iter().map(|r| f(r)).collect::<Vec<_>>())
            };
            let z = |s: &Summary, mean: f64, std: f64| {
                let se = (s.sem.powi(2) + std.powi(2) / pr.runs.max(1) as f64).sqrt();
                if se > 0.0 {
                    (s.mean - mean) / se
                } else if (s.mean - mean).abs() < 1e-9 {
                    0.0
                } else {
                    f64::INFINITY
                }
            };
            let rounds = of(&|r| f64::from(r.rounds));
            let cost = of(&|r| r.cost as f64);
            let comm = of(&|r| r.comm_cost.unwrap_or(0) as f64);
            let zs = [
                z(&rounds, pr.rounds_mean, pr.rounds_std),
                z(&cost, pr.cost_mean, pr.cost_std),
                z(&comm, pr.comm_cost_mean, pr.comm_cost_std),
            ];
            n += 1;
            within += usize::from(zs.iter().all(|z| z.abs() <= 3.0));
            let _ = writeln!(
                lines,
                "| {0}x{0} | {1} | {2} | {3} | {4} | {5:.2} ± {6:.2} | {7:.2} | {8:+.2} | {9:.1} | {10:.1} | {11:+.2} | {12:.0} | {13:.0} | {14:+.2} |",
                g.size,
                g.p,
                g.agents,
                if pr.method == CU_LVP {
                    "cu_new (CU-LVP)".to_owned()
                } else {
                    label(cfg, v)
                },
                rounds.count,
                rounds.mean,
                rounds.sem,
                pr.rounds_mean,
                zs[0],
                cost.mean,
                pr.cost_mean,
                zs[1],
                comm.mean,
                pr.comm_cost_mean,
                zs[2]
            );
        }
    }
    if n == 0 {
        return;
    }
    let _ = writeln!(md, "### The p2 model against the follow-up paper's table\n");
    let _ = writeln!(
        md,
        "Our p2 runs' means against the paper's (`data/reference/paper2-limited-comm.csv`, 500 \
         runs a row), z = (ours - paper) / sqrt(SE_ours^2 + SE_paper^2): the check that the \
         model is right. **{within} of {n}** rows within 3 combined standard errors on rounds, \
         cost and comm_cost (at few runs a row the check is weak).\n"
    );
    let _ = writeln!(
        md,
        "| size | p | agents | method | runs | rounds (p2) | rounds (paper) | z | cost (p2) | cost (paper) | z | comm_cost (p2) | comm_cost (paper) | z |\n|---|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
    );
    md.push_str(&lines);
    md.push('\n');
}
