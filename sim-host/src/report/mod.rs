//! The outputs of a sweep: `runs.csv`, `summary.csv`, `copeland.csv`, the plots and
//! `report.md`, all rebuilt from the rows alone (so `mazeswarm report DIR` needs no re-run).
//!
//! - this module: what is written where, and the paper's table to compare with;
//! - [`tables`]: the Markdown of `report.md` (setup, summaries, Copeland, the paper, paired);
//! - [`figures`]: the metric, Copeland and lambda figures;
//! - [`faults`]: the fault effects, computed once for their table and their figure;
//! - [`comm`]: the decentralized conditions and the comparison with the follow-up paper;
//! - [`p2`]: the follow-up paper's model on the same mazes: against its table, and our radio
//!   planners against it, paired.

pub mod beyond;
pub mod comm;
pub mod faults;
pub mod figures;
pub mod p2;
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

/// Writes `summary.csv`, `copeland.csv`, the plots and `report.md` into `dir`. The figures are
/// drawn into a fresh folder beside `plots/`, then moved in, one file at a time; a figure of an
/// earlier sweep there that this one does not draw (a radio sweep's `comm-*`, a fault sweep's
/// `faults-*`) is removed, and any other file left alone.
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
    let plots = dir.join(format!(".plots.tmp-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&plots);
    std::fs::create_dir_all(&plots).map_err(SweepError::io(&plots))?;
    let md = draw_and_write(&plots, cfg, rows, ctx, &summary, &copeland, &effects)
        .and_then(|md| install_figures(&plots, &dir.join("plots")).map(|()| md))
        .inspect_err(|_| {
            let _ = std::fs::remove_dir_all(&plots);
        })?;
    let p = dir.join("report.md");
    write_atomic(&p, md.as_bytes()).map_err(SweepError::io(&p))
}

/// Draws every figure into `plots` and returns `report.md`.
fn draw_and_write(
    plots: &Path,
    cfg: &SweepConfig,
    rows: &[RunRow],
    ctx: &Context,
    summary: &[stats::SummaryRow],
    copeland: &[stats::CopelandRow],
    effects: &[FaultEffect],
) -> Result<String, SweepError> {
    let fault_figures = faults::draw(plots, cfg, effects)?;
    let figures = figures::draw(plots, cfg, summary, copeland)?;
    let mut md = tables::markdown(&tables::Inputs {
        cfg,
        rows,
        summary,
        copeland,
        figures: &figures,
        ctx,
    });
    faults::section(&mut md, cfg, effects, &fault_figures);
    if let Some(section) = comm::section(plots, cfg, rows)? {
        md.push_str(&section);
        md.push_str(&unread_notes(cfg));
    }
    if let Some(section) = p2::section(cfg, rows) {
        md.push_str(&section);
    }
    if let Some(section) = crate::lambda::section(plots, cfg, rows)? {
        md.push_str(&section);
    }
    if let Some(section) = beyond::section(plots, cfg, rows, summary)? {
        md.push_str(&section);
    }
    Ok(md)
}

/// Notes on radio settings that some of the sweep's methods do not read (a preset's zones
/// with hedac, say): their rows are as without them.
fn unread_notes(cfg: &SweepConfig) -> String {
    let unread = |reads: fn(mazeswarm_core::MethodKind) -> bool| {
        let mut names: Vec<&str> = cfg
            .variants
            .iter()
            .filter(|v| !reads(v.method))
            .map(|v| v.method.name())
            .collect();
        names.dedup();
        names.join(", ")
    };
    let mut md = String::new();
    let zones = unread(sweep::reads_zones);
    if cfg.zones && !zones.is_empty() {
        md.push_str(&format!(
            "Note: zones have no effect on {zones} (only {} choose their goals by zone).\n\n",
            sweep::ZONE_READERS
        ));
    }
    let presume = unread(sweep::reads_presumed);
    if cfg.presume != crate::air::Presume::Off && !presume.is_empty() {
        md.push_str(&format!(
            "Note: --presume {} has no effect on {presume} (only {} reads the cells presumed \
             seen).\n\n",
            cfg.presume.name(),
            sweep::PRESUMED_READERS
        ));
    }
    md
}

/// Whether `name`, a file in `plots/`, is a figure some sweep draws: a `.png` or `.svg`
/// named after a metric, or starting `copeland-`, `lambda-`, `faults-`, `comm-` or `gap-`.
fn is_sweep_figure(name: &str) -> bool {
    let Some(stem) = name
        .strip_suffix(".png")
        .or_else(|| name.strip_suffix(".svg"))
    else {
        return false;
    };
    let metrics = crate::metric::Metric::ALL.map(|m| format!("{m}-"));
    ["copeland-", "lambda-", "faults-", "comm-", "gap-"]
        .iter()
        .any(|p| stem.starts_with(p))
        || metrics.iter().any(|p| stem.starts_with(p.as_str()))
}

/// Moves the figures drawn in `fresh` into `plots` and removes `fresh`; removes the figures of
/// an earlier sweep in `plots` that were not drawn again.
fn install_figures(fresh: &Path, plots: &Path) -> Result<(), SweepError> {
    std::fs::create_dir_all(plots).map_err(SweepError::io(plots))?;
    let names = |d: &Path| -> Result<Vec<std::ffi::OsString>, SweepError> {
        std::fs::read_dir(d)
            .and_then(|it| it.map(|e| e.map(|e| e.file_name())).collect())
            .map_err(SweepError::io(d))
    };
    let drawn = names(fresh)?;
    for n in &drawn {
        let (from, to) = (fresh.join(n), plots.join(n));
        std::fs::rename(&from, &to).map_err(SweepError::io(&to))?;
    }
    for n in names(plots)? {
        if !drawn.contains(&n) && n.to_str().is_some_and(is_sweep_figure) {
            let p = plots.join(&n);
            std::fs::remove_file(&p).map_err(SweepError::io(&p))?;
        }
    }
    std::fs::remove_dir(fresh).map_err(SweepError::io(fresh))
}

/// A variant's name in tables and legends (with its lambda in a lambda sweep).
fn label(cfg: &SweepConfig, v: &Variant) -> String {
    v.label(cfg.is_lambda_sweep())
}
