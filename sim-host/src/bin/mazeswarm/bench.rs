//! `mazeswarm bench`: the measurements behind BENCHMARKS.md, as Markdown on stdout (the
//! measuring itself is `mazeswarm_sim::bench`).

use std::process::ExitCode;

use anyhow::Context as _;
use mazeswarm_sim::{bench, goldens_or_default};

use crate::cli::BenchCommand;

/// `mazeswarm bench ...`.
pub(crate) fn bench(b: BenchCommand) -> anyhow::Result<ExitCode> {
    let md = match b {
        BenchCommand::Speed {
            goldens,
            repeats,
            runs,
        } => bench::report(&goldens_or_default(goldens.as_deref())?, repeats, runs)?,
        BenchCommand::Steps {
            methods,
            size,
            agents,
            obstacle_probs,
            runs,
        } => {
            let agents: Vec<usize> = agents.iter().map(|&a| usize::from(a)).collect();
            bench::per_step(&methods, size.into(), &agents, &obstacle_probs, runs)?.0
        }
        BenchCommand::HedacField { goldens, runs } => {
            bench::hedac_fields(&goldens_or_default(goldens.as_deref())?, runs)?
        }
        BenchCommand::Scaling {
            sizes,
            agents,
            obstacle_prob,
            runs,
            plot,
        } => {
            let sizes: Vec<usize> = sizes.iter().map(|&s| usize::from(s)).collect();
            let (md, pts) = bench::scaling(&sizes, agents.into(), obstacle_prob, runs)?;
            // One line per method: (cells, µs per agent step).
            let mut lines: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
            for (m, cells, s) in pts {
                match lines.iter_mut().find(|l| l.0 == m) {
                    Some(l) => l.1.push((cells, s * 1e6)),
                    None => lines.push((m, vec![(cells, s * 1e6)])),
                }
            }
            if let Some(dir) = plot.parent() {
                std::fs::create_dir_all(dir).with_context(|| dir.display().to_string())?;
            }
            let title = format!(
                "Time per agent step, {}, p = {obstacle_prob}",
                mazeswarm_sim::plot::agents_label(agents.into())
            );
            mazeswarm_sim::plot::loglog(&plot, &title, "cells", "µs per agent step", &lines)
                .map_err(|e| anyhow::anyhow!("{}: {e}", plot.display()))?;
            md
        }
    };
    {
        use std::io::Write as _;
        write!(std::io::stdout().lock(), "{md}")?;
    }
    Ok(ExitCode::SUCCESS)
}
