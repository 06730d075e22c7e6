//! The decentralized conditions of a sweep (`--comm-ranges`, `--preset paper2`): rounds,
//! rounds until every robot knows the whole map, cost and communication per method and team,
//! their figures, and the comparison with the follow-up paper's table
//! (`data/reference/paper2-limited-comm.csv`, docs/paper2.md) for the condition that runs its
//! protocol (range `quarter`, Manhattan model).

use std::fmt::Write as _;
use std::path::Path;

use serde::Deserialize;

use super::{Figure, label};
use crate::air::{CommModel, CommRange, Presume};
use crate::plot;
use crate::stats::Summary;
use crate::sweep::Condition;
use crate::sweep::{Group, RunRow, SweepConfig, SweepError, Variant};

/// One row of the follow-up paper's table.
#[derive(Clone, Debug, PartialEq, Deserialize)]
pub struct Paper2Row {
    /// Method (`new_cu_diffgoal_path_0.2` is CU-LVP).
    pub method: String,
    /// `15x15` or `30x30` (generated as 31x31).
    pub size: String,
    /// Agents.
    pub agents: usize,
    /// Obstacle probability.
    pub obstacle_prob: f64,
    /// Runs.
    pub runs: usize,
    /// Mean rounds.
    pub rounds_mean: f64,
    /// Std of rounds.
    pub rounds_std: f64,
    /// Mean cost.
    pub cost_mean: f64,
    /// Std of cost.
    pub cost_std: f64,
    /// Mean communication, cells (docs/paper2.md §3).
    pub comm_cost_mean: f64,
    /// Its std.
    pub comm_cost_std: f64,
    /// Mean coverage.
    pub coverage: f64,
}

/// The follow-up paper's table, built in.
pub const PAPER2: &str = include_str!("../../../data/reference/paper2-limited-comm.csv");

/// The follow-up paper's proposed method, CU-LVP.
pub const CU_LVP: &str = "new_cu_diffgoal_path_0.2";

/// The built-in table's rows (none if it does not parse: a build defect the tests catch).
pub fn paper2_rows() -> Vec<Paper2Row> {
    csv::Reader::from_reader(PAPER2.as_bytes())
        .deserialize()
        .filter_map(Result::ok)
        .collect()
}

impl Paper2Row {
    /// Our maze side for the table's size.
    pub fn side(&self) -> Option<usize> {
        match self.size.as_str() {
            "15x15" => Some(15),
            "30x30" => Some(31),
            _ => None,
        }
    }

    /// Our method the row is compared with: CU-LVP with decentralized cu_new, the others
    /// with themselves.
    pub fn ours(&self) -> &str {
        if self.method == CU_LVP {
            "cu_new"
        } else {
            &self.method
        }
    }
}

/// Means of one (condition, variant, group).
#[derive(Clone, Copy, Debug, Default)]
struct Cell {
    rounds: Summary,
    cost: f64,
    all_know: Option<f64>,
    all_know_share: f64,
    cells: Summary,
    bytes: f64,
    /// Bytes received, summed over receivers (`radio_rx_bytes`, the run's `comm_bytes_heard`).
    heard: f64,
    dropped: f64,
}

fn cell(rows: &[RunRow], c: &Condition, v: &Variant, g: &Group) -> Option<Cell> {
    let sel: Vec<&RunRow> = rows
        .iter()
        .filter(|r| r.fault == *c && r.is_of(v, g))
        .collect();
    if sel.is_empty() {
        return None;
    }
    let n = sel.len() as f64;
    let mean = |f: &dyn Fn(&RunRow) -> f64| sel.iter().map(|r| f(r)).sum::<f64>() / n;
    let know: Vec<f64> = sel
        .iter()
        .filter_map(|r| r.rounds_all_know.map(f64::from))
        .collect();
    let of =
        |f: &dyn Fn(&RunRow) -> f64| Summary::of(&sel.iter().map(|r| f(r)).collect::<Vec<_>>());
    Some(Cell {
        rounds: of(&|r| f64::from(r.rounds)),
        cost: mean(&|r| r.cost as f64),
        all_know: (!know.is_empty()).then(|| know.iter().sum::<f64>() / know.len() as f64),
        all_know_share: know.len() as f64 / n,
        cells: of(&|r| r.comm_cells as f64),
        bytes: mean(&|r| r.comm_bytes as f64),
        heard: mean(&|r| r.radio_rx_bytes.unwrap_or(0) as f64),
        dropped: mean(&|r| r.frames_dropped as f64),
    })
}

/// The decentralized conditions of `cfg`, in order.
fn decentralized(cfg: &SweepConfig) -> Vec<Condition> {
    cfg.conditions()
        .into_iter()
        .filter(|c| c.range.is_some())
        .collect()
}

/// The condition compared with the follow-up paper: range `quarter`, no loss, no failure,
/// Manhattan model.
fn paper2_condition(cfg: &SweepConfig) -> Option<Condition> {
    let c = Condition {
        range: Some(CommRange::Quarter),
        ..Condition::default()
    };
    (cfg.comm_model == CommModel::Manhattan && cfg.conditions().contains(&c)).then_some(c)
}

/// The report's section on decentralized conditions (`None` if the sweep has none), with its
/// figures drawn into `dir`.
pub fn section(
    dir: &Path,
    cfg: &SweepConfig,
    rows: &[RunRow],
) -> Result<Option<String>, SweepError> {
    let conds = decentralized(cfg);
    if conds.is_empty() {
        return Ok(None);
    }
    let mut md = String::new();
    let _ = writeln!(md, "## Decentralized runs\n");
    let _ = writeln!(
        md,
        "Every robot plans on its own map and tells its teammates what it learns over a radio \
         (docs/decentralized.md): frames of at most {} bytes, `{}` model; `rangeR` hears within \
         Manhattan distance R, `rangequarter` within floor(max(rows, cols) / 4) (3 on 15x15, 7 \
         on 31x31), `lossQ` loses each frame to each receiver with probability Q. `rounds`: \
         until the union of the robots' maps is complete (as the follow-up paper counts); \
         `all know`: until every robot's own map is, with the share of runs where that \
         happened; `cells`: map cells carried by the frames sent (each broadcast once); \
         `bytes`: the frames' bytes, headers and CRCs included.\n",
        cfg.mtu,
        cfg.comm_model.name()
    );
    if cfg.zones {
        let _ = writeln!(
            md,
            "Zones on (docs/decentralized.md §12): while a robot has not heard some teammate, it \
             chooses its goals nearest to the starts of the robots it has heard first.\n"
        );
    }
    if cfg.presume == Presume::Oracle {
        let _ = writeln!(
            md,
            "**Oracle (`--presume oracle`), an experiment:** at every round each robot is told \
             which cells some robot knows, and cu_new prefers the others (docs/decentralized.md \
             §14). No real robot has this; these rows measure what it is worth.\n"
        );
    }
    for c in &conds {
        let _ = writeln!(md, "### {}\n", c.label());
        let _ = writeln!(
            md,
            "| size | p | agents | method | rounds | team planner | all know | cost | cells | bytes | frames lost |\n|---|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|"
        );
        for g in cfg.groups() {
            for v in &cfg.variants {
                let Some(x) = cell(rows, c, v, &g) else {
                    continue;
                };
                let team = cell(rows, &Condition::default(), v, &g);
                let _ = writeln!(
                    md,
                    "| {0}x{0} | {1} | {2} | {3} | {4:.2} ± {5:.2} | {6} | {7} | {8:.1} | {9:.0} | {10:.0} | {11:.1} |",
                    g.size,
                    g.p,
                    g.agents,
                    label(cfg, v),
                    x.rounds.mean,
                    x.rounds.sem,
                    team.map_or("".to_owned(), |t| format!("{:.2}", t.rounds.mean)),
                    x.all_know.map_or("-".to_owned(), |k| format!(
                        "{k:.1} ({:.0}%)",
                        100.0 * x.all_know_share
                    )),
                    x.cost,
                    x.cells.mean,
                    x.bytes,
                    x.dropped
                );
            }
        }
        md.push('\n');
    }
    if let Some(c) = paper2_condition(cfg) {
        comparison(&mut md, cfg, rows, &c);
    }
    for f in draw(dir, cfg, rows, &conds)? {
        let _ = writeln!(md, "![{}](plots/{}.png)\n", f.title, f.stem);
    }
    Ok(Some(md))
}

/// The comparison with the follow-up paper's table, row by row.
fn comparison(md: &mut String, cfg: &SweepConfig, rows: &[RunRow], c: &Condition) {
    let paper = paper2_rows();
    let _ = writeln!(md, "### Against the follow-up paper\n");
    let _ = writeln!(
        md,
        "The follow-up paper's table (`data/reference/paper2-limited-comm.csv`; its protocol and \
         how it counts in docs/paper2.md) against condition `{}` on our own mazes. Its CU-LVP \
         (`{CU_LVP}`) is compared with our decentralized cu_new; its communication counts a \
         whole map (2 x rows x cols cells) per ordered pair of robots in range after every move, \
         ours the cells our frames carry. In bytes, theirs are those cells at 2 bits each without \
         any header (cells / 4: a map's exchange priced for a receiver), ours every byte our \
         frames put on the air (headers, CRCs, positions, digests, catch-up answers, relays) \
         counted once per robot that received it. Ratios are ours / theirs.\n",
        c.label()
    );
    let _ = writeln!(
        md,
        "| size | p | agents | method | rounds (ours) | rounds (theirs) | ratio | cost (ours) | cost (theirs) | cells (ours) | cells (theirs) | ratio | bytes heard (ours) | bytes at 2 bits/cell (theirs) | ratio |\n|---|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
    );
    let (mut rows_cmp, mut fewer_rounds, mut within_10, mut bytes_within_10) = (0, 0, 0, 0);
    for g in cfg.groups() {
        for p in paper
            .iter()
            .filter(|p| p.side() == Some(g.size) && p.agents == g.agents && p.obstacle_prob == g.p)
        {
            let Some(v) = cfg.variants.iter().find(|v| v.method.name() == p.ours()) else {
                continue;
            };
            let Some(x) = cell(rows, c, v, &g) else {
                continue;
            };
            let rr = x.rounds.mean / p.rounds_mean;
            let cr = if p.comm_cost_mean > 0.0 {
                format!("{:.3}", x.cells.mean / p.comm_cost_mean)
            } else {
                "-".to_owned()
            };
            // Their cells at 2 bits each, no header: what a receiver of their maps gets.
            let their_bytes = p.comm_cost_mean / 4.0;
            let br = if their_bytes > 0.0 {
                format!("{:.3}", x.heard / their_bytes)
            } else {
                "-".to_owned()
            };
            let name = if p.method == CU_LVP {
                "cu_new vs CU-LVP".to_owned()
            } else {
                p.method.clone()
            };
            let _ = writeln!(
                md,
                "| {0}x{0} | {1} | {2} | {3} | {4:.2} | {5:.2} | {6:.3} | {7:.1} | {8:.1} | {9:.0} | {10:.0} | {11} | {12:.0} | {13:.0} | {14} |",
                g.size,
                g.p,
                g.agents,
                name,
                x.rounds.mean,
                p.rounds_mean,
                rr,
                x.cost,
                p.cost_mean,
                x.cells.mean,
                p.comm_cost_mean,
                cr,
                x.heard,
                their_bytes,
                br
            );
            if p.method == CU_LVP && g.agents >= 2 {
                rows_cmp += 1;
                fewer_rounds += usize::from(x.rounds.mean < p.rounds_mean);
                within_10 += usize::from(x.cells.mean <= 0.1 * p.comm_cost_mean);
                bytes_within_10 += usize::from(x.heard <= 0.1 * their_bytes);
            }
        }
    }
    md.push('\n');
    if rows_cmp > 0 {
        let _ = writeln!(
            md,
            "On the {rows_cmp} rows with 2 or more agents, decentralized cu_new needs fewer rounds \
             than CU-LVP on **{fewer_rounds}**, at most 10% of its communication in cells on \
             **{within_10}** and in bytes per receiver on **{bytes_within_10}**.\n"
        );
    }
}

/// One line of the decentralized figures.
#[derive(Clone, Debug, PartialEq)]
struct Series {
    /// The panel it is drawn in (besides its obstacle probability's): its condition when
    /// several methods run under several conditions, `None` when one panel holds every line.
    facet: Option<Condition>,
    /// Its legend label.
    name: String,
    /// The condition it was run under (the default one for the team planner).
    condition: Condition,
    variant: Variant,
}

/// The lines of the decentralized figures and their panels. One method: a line per condition,
/// the team planner's first, in one panel. Several methods under one condition: a line per
/// method. Several methods under several conditions: a panel per condition with a line per
/// method, so a panel has as many lines as methods and a method keeps its colour across them.
fn series(cfg: &SweepConfig, conds: &[Condition]) -> Vec<Series> {
    let mut out = Vec::new();
    for c in std::iter::once(Condition::default()).chain(conds.iter().copied()) {
        for v in &cfg.variants {
            let (facet, name) = match (cfg.variants.len(), c.range) {
                (1, None) => (None, "team planner".to_owned()),
                (1, Some(_)) => (None, c.label()),
                (_, None) => continue,
                _ if conds.len() == 1 => (None, label(cfg, v)),
                _ => (Some(c), label(cfg, v)),
            };
            out.push(Series {
                facet,
                name,
                condition: c,
                variant: *v,
            });
        }
    }
    out
}

/// The panels of `series` for one obstacle probability, in order.
fn facets(series: &[Series]) -> Vec<Option<Condition>> {
    let mut out: Vec<Option<Condition>> = Vec::new();
    for s in series {
        if !out.contains(&s.facet) {
            out.push(s.facet);
        }
    }
    out
}

/// Rounds, rounds until all know, and communication (log scale) against agents.
fn draw(
    dir: &Path,
    cfg: &SweepConfig,
    rows: &[RunRow],
    conds: &[Condition],
) -> Result<Vec<Figure>, SweepError> {
    let paper = paper2_rows();
    let compare = paper2_condition(cfg);
    let mut figs = Vec::new();
    let series = series(cfg, conds);
    let facets = facets(&series);
    for &size in &cfg.sizes {
        type Pick = fn(&Cell) -> Option<(f64, f64, f64)>;
        let metrics: [(&str, &str, plot::Scale, Pick); 3] = [
            ("comm-rounds", "rounds", plot::Scale::Linear, |x| {
                Some((x.rounds.mean, x.rounds.ci95_low, x.rounds.ci95_high))
            }),
            (
                "comm-all-know",
                "rounds until every robot knows the map",
                plot::Scale::Linear,
                |x| x.all_know.map(|k| (k, k, k)),
            ),
            ("comm-cells", "cells communicated", plot::Scale::Log, |x| {
                (x.cells.mean > 0.0).then_some((
                    x.cells.mean,
                    x.cells.ci95_low.max(1.0),
                    x.cells.ci95_high,
                ))
            }),
        ];
        for (stem, what, scale, pick) in metrics {
            let panels: Vec<plot::Panel> = cfg
                .obstacle_probs
                .iter()
                .flat_map(|&p| facets.iter().map(move |&f| (p, f)))
                .map(|(p, facet)| {
                    let mut lines: Vec<plot::Line> = series
                        .iter()
                        .filter(|s| s.facet == facet)
                        .map(|s| (&s.name, &s.condition, &s.variant))
                        .filter(|(_, c, _)| stem != "comm-cells" || c.range.is_some())
                        .filter(|(_, c, _)| stem != "comm-all-know" || c.range.is_some())
                        .map(|(name, c, v)| {
                            let pts = cfg
                                .agents_for(size)
                                .iter()
                                .filter_map(|&agents| {
                                    let x = cell(rows, c, v, &Group { size, p, agents })?;
                                    let (m, lo, hi) = pick(&x)?;
                                    Some((agents as f64, m, lo, hi))
                                })
                                .collect();
                            (name.clone(), pts)
                        })
                        .collect();
                    let compared = compare.is_some() && facet.is_none_or(|f| Some(f) == compare);
                    if compared && stem != "comm-all-know" {
                        let pts: Vec<(f64, f64, f64, f64)> = paper
                            .iter()
                            .filter(|r| {
                                r.method == CU_LVP && r.side() == Some(size) && r.obstacle_prob == p
                            })
                            .filter_map(|r| {
                                let (m, s) = if stem == "comm-rounds" {
                                    (r.rounds_mean, r.rounds_std)
                                } else {
                                    (r.comm_cost_mean, r.comm_cost_std)
                                };
                                let h = 1.96 * s / (r.runs.max(1) as f64).sqrt();
                                (m > 0.0).then_some((r.agents as f64, m, (m - h).max(1.0), m + h))
                            })
                            .collect();
                        if !pts.is_empty() {
                            lines.push(("CU-LVP, paper 2".to_owned(), pts));
                        }
                    }
                    lines.retain(|l| !l.1.is_empty());
                    let title = match facet {
                        Some(c) => format!("p = {p}, {}", c.label()),
                        None => format!("p = {p}"),
                    };
                    (title, lines)
                })
                .collect();
            if panels.iter().all(|p| p.1.is_empty()) {
                continue;
            }
            let stem = format!("{stem}-{size}");
            let title = format!("Decentralized: {what} on {size}x{size} mazes (mean, 95% CI)");
            let path = dir.join(&stem);
            plot::lines(&path, &title, "agents", what, scale, &panels)
                .map_err(SweepError::plot(&path))?;
            figs.push(Figure { title, stem });
        }
    }
    Ok(figs)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ranges(rs: &[CommRange]) -> Vec<Condition> {
        rs.iter()
            .map(|&r| Condition {
                range: Some(r),
                ..Condition::default()
            })
            .collect()
    }

    #[test]
    fn several_methods_under_several_ranges_get_a_panel_per_range() {
        let cfg = SweepConfig::paper();
        let conds = ranges(&[CommRange::Cells(1), CommRange::Cells(3), CommRange::Inf]);
        let s = series(&cfg, &conds);
        let f = facets(&s);
        assert_eq!(f, conds.iter().map(|&c| Some(c)).collect::<Vec<_>>());
        let methods: Vec<String> = cfg.variants.iter().map(|v| label(&cfg, v)).collect();
        for facet in &f {
            let names: Vec<&str> = s
                .iter()
                .filter(|x| x.facet == *facet)
                .map(|x| x.name.as_str())
                .collect();
            // Each panel: every method once, in the same order (so the same colour).
            assert_eq!(names, methods, "{facet:?}");
            assert!(
                s.iter()
                    .filter(|x| x.facet == *facet)
                    .all(|x| Some(x.condition) == *facet)
            );
        }
    }

    #[test]
    fn one_method_or_one_range_keeps_one_panel() {
        let conds = ranges(&[CommRange::Cells(1), CommRange::Inf]);
        let one = SweepConfig {
            variants: SweepConfig::paper().variants[..1].to_vec(),
            ..SweepConfig::paper()
        };
        let s = series(&one, &conds);
        assert_eq!(facets(&s), [None]);
        let names: Vec<&str> = s.iter().map(|x| x.name.as_str()).collect();
        assert_eq!(names, ["team planner", "range1", "rangeinf"]);
        let s = series(&SweepConfig::paper(), &conds[..1]);
        assert_eq!(facets(&s), [None]);
        assert_eq!(s.len(), SweepConfig::paper().variants.len());
    }

    #[test]
    fn the_built_in_table_parses_whole() {
        let rows = paper2_rows();
        assert_eq!(rows.len(), PAPER2.lines().count() - 1);
        assert!(rows.iter().all(|r| r.side().is_some()));
        assert!(
            rows.iter()
                .any(|r| r.method == CU_LVP && r.ours() == "cu_new")
        );
    }
}
