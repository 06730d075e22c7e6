//! How faults change a run: per fault setting, variant and group, the completion rate and
//! the rounds and cost as multiples of the fault-free runs' on the same scenarios. Computed
//! once ([`fault_effects`]) for both the report's table and its figure.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

use mazeswarm_core::StopReason;

use super::tables::agents_header;
use super::{Figure, label};
use crate::plot;
use crate::sweep::Condition;
use crate::sweep::{Group, RunRow, SweepConfig, SweepError, Variant};

/// The effect of one fault setting on one variant in one group.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FaultEffect {
    /// The fault setting.
    pub condition: Condition,
    /// The variant.
    pub variant: Variant,
    /// The (size, p, agents) group.
    pub group: Group,
    /// Runs ending explored, as a fraction of the runs.
    pub completion_rate: f64,
    /// Mean rounds / the fault-free runs' mean rounds on the same scenarios.
    pub rounds_ratio: f64,
    /// Mean cost / the fault-free runs' mean cost on the same scenarios.
    pub cost_ratio: f64,
}

/// The effects of every fault setting of `cfg` besides the fault-free one, per variant and
/// group, against the fault-free runs of the same scenarios; in the order of the settings,
/// then groups, then variants.
pub fn fault_effects(cfg: &SweepConfig, rows: &[RunRow]) -> Vec<FaultEffect> {
    let mut out = Vec::new();
    let base: BTreeMap<_, (u32, u64)> = rows
        .iter()
        .filter(|r| r.fault.is_none())
        .map(|r| (r.key(), (r.rounds, r.cost)))
        .collect();
    // The p2 model is another model, not a fault: its section is the paired comparison.
    for &condition in cfg.conditions().iter().skip(1).filter(|c| !c.p2) {
        for group in cfg.groups() {
            for variant in &cfg.variants {
                let (mut n, mut done, mut rf, mut rb, mut cf, mut cb) =
                    (0u32, 0u32, 0.0, 0.0, 0.0, 0.0);
                for r in rows
                    .iter()
                    .filter(|r| r.fault == condition && r.is_of(variant, &group))
                {
                    let Some(&(br, bc)) = base.get(&r.key()) else {
                        continue;
                    };
                    n += 1;
                    done += u32::from(r.stopped == StopReason::Explored);
                    rf += f64::from(r.rounds);
                    rb += f64::from(br);
                    cf += r.cost as f64;
                    cb += bc as f64;
                }
                if n > 0 {
                    out.push(FaultEffect {
                        condition,
                        variant: *variant,
                        group,
                        completion_rate: f64::from(done) / f64::from(n),
                        rounds_ratio: rf / rb.max(1.0),
                        cost_ratio: cf / cb.max(1.0),
                    });
                }
            }
        }
    }
    out
}

/// One figure per size and obstacle probability: the rounds ratio against agents, a panel
/// per fault setting. Nothing without fault settings.
pub fn draw(
    dir: &Path,
    cfg: &SweepConfig,
    effects: &[FaultEffect],
) -> Result<Vec<Figure>, SweepError> {
    let mut figs = Vec::new();
    if effects.is_empty() {
        return Ok(figs);
    }
    for &size in &cfg.sizes {
        for &p in &cfg.obstacle_probs {
            let panels: Vec<plot::Panel> = cfg
                .conditions()
                .iter()
                .skip(1)
                .filter(|c| !c.p2)
                .map(|f| {
                    let lines = cfg
                        .variants
                        .iter()
                        .map(|v| {
                            let pts = effects
                                .iter()
                                .filter(|e| {
                                    e.condition == *f
                                        && e.variant == *v
                                        && e.group.size == size
                                        && e.group.p == p
                                })
                                .map(|e| {
                                    let y = e.rounds_ratio;
                                    (e.group.agents as f64, y, y, y)
                                })
                                .collect();
                            (label(cfg, v), pts)
                        })
                        .collect();
                    (f.label(), lines)
                })
                .collect();
            let stem = format!("faults-{size}-p{p}");
            let title = format!("Rounds under faults / fault-free rounds, {size}x{size}, p = {p}");
            let path = dir.join(&stem);
            plot::lines(
                &path,
                &title,
                "agents",
                "rounds ratio",
                plot::Scale::Linear,
                &panels,
            )
            .map_err(SweepError::plot(&path))?;
            figs.push(Figure { title, stem });
        }
    }
    Ok(figs)
}

/// The report's section on faults: a table per setting, size and p, then the figures.
pub fn section(md: &mut String, cfg: &SweepConfig, effects: &[FaultEffect], figs: &[Figure]) {
    if effects.is_empty() {
        return;
    }
    let _ = writeln!(md, "## Faults\n");
    let _ = writeln!(
        md,
        "Each fault setting ran on the same scenarios as the fault-free runs. `failN@R`: robot N \
         fails before round R and stays as an obstacle; `lossQ`: with probability Q per robot and \
         turn its observations reach the team a round late. Each cell: completion rate (runs \
         ending explored), then mean rounds and mean cost as multiples of the fault-free runs' on \
         the same scenarios.\n"
    );
    for f in cfg.conditions().iter().skip(1).filter(|c| !c.p2) {
        let name = f.label();
        for &size in &cfg.sizes {
            for &p in &cfg.obstacle_probs {
                let _ = writeln!(md, "**{name}, {size}x{size}, p = {p}**\n");
                agents_header(md, cfg.agents_for(size));
                for v in &cfg.variants {
                    let _ = write!(md, "| {} |", label(cfg, v));
                    for &agents in cfg.agents_for(size) {
                        let g = Group { size, p, agents };
                        match effects
                            .iter()
                            .find(|e| e.condition == *f && e.variant == *v && e.group == g)
                        {
                            Some(e) => {
                                let _ = write!(
                                    md,
                                    " {:.0}% · {:.2}x · {:.2}x |",
                                    100.0 * e.completion_rate,
                                    e.rounds_ratio,
                                    e.cost_ratio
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
    for Figure { title, stem } in figs {
        let _ = writeln!(md, "![{title}](plots/{stem}.png)\n");
    }
}
