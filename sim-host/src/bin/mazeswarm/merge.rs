//! `mazeswarm merge`: the outputs of `sweep --shard K/N` runs joined into those of one sweep.

use std::process::ExitCode;

use mazeswarm_sim::report::{self, Context};

use crate::cli::MergeArgs;
use crate::output;

/// `mazeswarm merge`.
pub(crate) fn merge(a: &MergeArgs) -> anyhow::Result<ExitCode> {
    let paper = a.paper.load()?;
    let (cfg, rows) = mazeswarm_sim::sweep::merge(&a.dirs)?;
    let ctx = Context {
        command: Some(output::command_line()),
        wall_s: None,
        paper: Some(paper),
    };
    report::write_all(&a.out, &cfg, &rows, &ctx)?;
    eprintln!(
        "mazeswarm: merged {} explorations into {}",
        rows.len(),
        a.out.display()
    );
    Ok(ExitCode::SUCCESS)
}
