//! The outputs of a sweep: `runs.csv`, `summary.csv`, `copeland.csv`, the plots and
//! `report.md`, all rebuilt from the rows alone (so `mazeswarm report DIR` needs no re-run).
//!
//! - this module: what is written where, and the paper's table to compare with;
//! - [`tables`]: the Markdown of `report.md` (setup, summaries, Copeland, the paper, paired);
//! - [`figures`]: the metric, Copeland and lambda figures;
//! - [`faults`]: the fault effects, computed once for their table and their figure;
//! - [`comm`]: the decentralized conditions and the comparison with the follow-up paper.

pub mod comm;
pub mod faults;
pub mod figures;
pub mod tables;

use std::path::Path;

use crate::stats::{self, PaperError, PaperRow};
use crate::sweep::{self, RunRow, SweepConfig, SweepError, Variant, csv_bytes, write_atomic};

pub use faults::{FaultEffect, fault_effects};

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
    pub fn load(path: Option<&Path>) -> Result<Self, PaperError> {
        match path {
            None => Ok(Self::builtin()),
            Some(p) => Ok(PaperTable {
                source: p.display().to_string(),
                rows: stats::read_paper(p)?,
            }),
        }
    }
}

/// A figure drawn into `plots/`: its title and file stem (`plots/{stem}.png` and `.svg`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Figure {
    /// The title, also the image's alt text.
    pub title: String,
    /// The file name without extension.
    pub stem: String,
}

/// Writes `sweep.json` and `runs.csv`, then everything `report` writes.
pub fn write_all(
    dir: &Path,
    cfg: &SweepConfig,
    rows: &[RunRow],
    ctx: &Context,
) -> Result<(), SweepError> {
    std::fs::create_dir_all(dir).map_err(SweepError::io(dir))?;
    let cfg_path = dir.join("sweep.json");
    let json = serde_json::to_string_pretty(cfg).map_err(|source| SweepError::Json {
        path: cfg_path.clone(),
        source,
    })?;
    write_atomic(&cfg_path, json.as_bytes()).map_err(SweepError::io(&cfg_path))?;
    let runs = dir.join("runs.csv");
    write_atomic(&runs, &sweep::runs_csv(rows)?).map_err(SweepError::io(&runs))?;
    report(dir, cfg, rows, ctx)
}

/// Writes `summary.csv`, `copeland.csv`, the plots and `report.md` into `dir`.
pub fn report(
    dir: &Path,
    cfg: &SweepConfig,
    rows: &[RunRow],
    ctx: &Context,
) -> Result<(), SweepError> {
    let summary = stats::summarise(cfg, rows);
    let copeland = stats::copeland_table(cfg, &summary);
    let effects = fault_effects(cfg, rows);
    let p = dir.join("summary.csv");
    write_atomic(&p, &csv_bytes(&summary)?).map_err(SweepError::io(&p))?;
    let p = dir.join("copeland.csv");
    write_atomic(&p, &csv_bytes(&copeland)?).map_err(SweepError::io(&p))?;
    let plots = dir.join("plots");
    std::fs::create_dir_all(&plots).map_err(SweepError::io(&plots))?;
    let fault_figures = faults::draw(&plots, cfg, &effects)?;
    let figures = figures::draw(&plots, cfg, &summary, &copeland)?;
    let mut md = tables::markdown(&tables::Inputs {
        cfg,
        rows,
        summary: &summary,
        copeland: &copeland,
        figures: &figures,
        ctx,
    });
    faults::section(&mut md, cfg, &effects, &fault_figures);
    if let Some(section) = comm::section(&plots, cfg, rows)? {
        md.push_str(&section);
    }
    if let Some(section) = crate::lambda::section(&plots, cfg, rows)? {
        md.push_str(&section);
    }
    if let Some(section) = crate::beyond::section(&plots, cfg, rows, &summary)? {
        md.push_str(&section);
    }
    let p = dir.join("report.md");
    write_atomic(&p, md.as_bytes()).map_err(SweepError::io(&p))
}

/// A variant's name in tables and legends (with its lambda in a lambda sweep).
fn label(cfg: &SweepConfig, v: &Variant) -> String {
    v.label(cfg.is_lambda_sweep())
}
