//! `mazeswarm report`: a sweep's summaries, plots and report.md rebuilt from its runs.csv and
//! sweep.json.

use std::process::ExitCode;

use mazeswarm_sim::report::{self, Context};
use mazeswarm_sim::sweep;

use crate::cli::ReportArgs;

/// `mazeswarm report`.
pub(crate) fn report(a: &ReportArgs) -> anyhow::Result<ExitCode> {
    let paper = a.paper.load()?;
    let cfg = sweep::read_config(&a.dir)?;
    let rows = sweep::read_runs(&a.dir.join("runs.csv"))?;
    let ctx = Context {
        command: None,
        wall_s: None,
        paper: Some(paper),
    };
    report::report(&a.dir, &cfg, &rows, &ctx)?;
    eprintln!("mazeswarm: rebuilt the report in {}", a.dir.display());
    Ok(ExitCode::SUCCESS)
}
