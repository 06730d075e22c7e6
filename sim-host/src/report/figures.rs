//! The figures of `report.md`: every ranked metric against the number of agents (a panel
//! per obstacle probability, mean and 95% interval), the Copeland points, and for a lambda
//! sweep rounds against lambda.

use std::path::Path;

use super::{Figure, label};
use crate::plot;
use crate::stats::{CopelandRow, Metric, SummaryRow, find};
use crate::sweep::{Group, SweepConfig, SweepError, Variant};

/// A metric against agents on `size`x`size` mazes: a panel per obstacle probability, a line
/// per variant with each point's mean and 95% interval (variants without data left out).
pub fn metric_panels(
    cfg: &SweepConfig,
    sum: &[SummaryRow],
    size: usize,
    metric: Metric,
) -> Vec<plot::Panel> {
    cfg.obstacle_probs
        .iter()
        .map(|&p| {
            let lines = cfg
                .variants
                .iter()
                .map(|v| {
                    let pts = cfg
                        .agents_for(size)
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
        .collect()
}

/// Draws the figures of every size: each ranked metric against agents, the Copeland points,
/// and for a lambda sweep rounds against lambda.
pub fn draw(
    dir: &Path,
    cfg: &SweepConfig,
    sum: &[SummaryRow],
    cop: &[CopelandRow],
) -> Result<Vec<Figure>, SweepError> {
    let mut figs = Vec::new();
    for &size in &cfg.sizes {
        for &metric in Metric::ranked() {
            let panels = metric_panels(cfg, sum, size, metric);
            if panels.iter().all(|p| p.1.is_empty()) {
                continue;
            }
            let stem = format!("{metric}-{size}");
            let title = format!("{} on {size}x{size} mazes (mean, 95% CI)", metric.title());
            // Times span decades (one agent plans far longer than ten): a log axis.
            let scale = if metric.is_time() {
                plot::Scale::Log
            } else {
                plot::Scale::Linear
            };
            let path = dir.join(&stem);
            plot::lines(&path, &title, "agents", metric.title(), scale, &panels)
                .map_err(SweepError::plot(&path))?;
            figs.push(Figure { title, stem });
        }
        let charts: Vec<(String, Vec<(String, f64)>)> = Metric::ranked()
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
                (m.title().to_owned(), bars)
            })
            .filter(|c: &(String, Vec<(String, f64)>)| !c.1.is_empty())
            .collect();
        if !charts.is_empty() {
            let stem = format!("copeland-{size}");
            let title = format!("Copeland points, {size}x{size}, both densities");
            let path = dir.join(&stem);
            plot::bars(&path, &title, &charts).map_err(SweepError::plot(&path))?;
            figs.push(Figure { title, stem });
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
                        .agents_for(size)
                        .iter()
                        .map(|&a| {
                            let pts = lambda_variants
                                .iter()
                                .filter(|v| v.method == method)
                                .filter_map(|v| {
                                    let l = v.lambda?;
                                    find(sum, v, &Group { size, p, agents: a }, Metric::Rounds)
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
            let path = dir.join(&stem);
            plot::lines(
                &path,
                &title,
                "lambda",
                "rounds",
                plot::Scale::Linear,
                &panels,
            )
            .map_err(SweepError::plot(&path))?;
            figs.push(Figure { title, stem });
        }
    }
    Ok(figs)
}
