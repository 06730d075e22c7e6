//! `mazeswarm replay`: scenario files replayed in order, one JSON line each (the line
//! `mazeswarm_sim::replay_line` makes), optionally shown round by round or as a GIF.

use std::io::Write;
use std::process::ExitCode;

use mazeswarm_sim::air::{Comm, CommRange};
use mazeswarm_sim::sim::{Planner, RoundHook, RoundView, replay_line_with};

use crate::cli::{Model, ReplayArgs};
use crate::output;

impl ReplayArgs {
    /// The planner the flags choose (the same for every file).
    fn planner(&self) -> anyhow::Result<Planner> {
        let c = &self.comm;
        let on = c.decentralized
            || c.comm_range.is_some()
            || c.comm_model.is_some()
            || c.mtu.is_some()
            || c.claim_expiry.is_some()
            || c.zones
            || c.presume.is_some()
            || c.relay.is_some();
        if self.model == Model::P2 {
            if on {
                anyhow::bail!(
                    "--decentralized / --comm-range and the radio flags do not work with --model p2 (its broadcast range is the paper's, floor(max(rows, cols) / 4))"
                );
            }
            if self.render || self.gif.gif.is_some() {
                anyhow::bail!(
                    "{} does not work with --model p2 (it records no trace)",
                    if self.render { "--render" } else { "--gif" }
                );
            }
            return Ok(Planner::P2);
        }
        if !on {
            return Ok(Planner::Team);
        }
        let range = match c.comm_range {
            None | Some(CommRange::Inf) => None,
            Some(CommRange::Cells(r)) => Some(r),
            Some(CommRange::Quarter) => anyhow::bail!(
                "--comm-range quarter depends on each maze's size: give a number of cells or inf to replay"
            ),
        };
        let d = Comm::PERFECT;
        Ok(Planner::Radio(Comm {
            range,
            model: c.comm_model.unwrap_or(d.model),
            mtu: c.mtu.unwrap_or(d.mtu),
            expiry: c.claim_expiry,
            zones: c.zones,
            presume: c.presume.unwrap_or(d.presume),
            relay: c.relay.unwrap_or(d.relay),
        }))
    }
}

/// `mazeswarm replay`: a JSON line per good file on stdout, a line on stderr per bad one
/// (then the exit status is 2).
pub(crate) fn replay(a: &ReplayArgs) -> anyhow::Result<ExitCode> {
    let files = &a.files;
    if a.gif.gif.is_some() && files.len() != 1 {
        anyhow::bail!(
            "--gif animates one scenario: give exactly one file, not {}",
            files.len()
        );
    }
    let planner = a.planner()?;
    let mut gif = a.gif.writer()?;
    let mut text = a.render.then(|| output::text_frames(true));
    let mut failed = false;
    let mut out = std::io::stdout().lock();
    for f in files {
        let mut hook = |v: &RoundView<'_>| {
            if let Some(show) = text.as_mut() {
                show(v.round, &v.picture());
            }
            if let Some(g) = gif.as_mut() {
                g.frame(v);
            }
        };
        let hook: Option<&mut RoundHook<'_>> = if a.render || a.gif.gif.is_some() {
            Some(&mut hook)
        } else {
            None
        };
        let line = replay_line_with(f, planner, hook);
        match line {
            Ok(l) => {
                if let Err(e) = writeln!(out, "{l}") {
                    // stdout is gone (a closed pipe): nobody to tell, and main ends quietly.
                    return Err(e.into());
                }
            }
            Err(e) => {
                let _ = out.flush();
                eprintln!("mazeswarm: {}: {e}", f.display());
                failed = true;
            }
        }
    }
    if let Some(g) = gif.take() {
        if failed {
            // Dropped: the temporary file goes, no GIF of a bad scenario.
            drop(g);
        } else if let Err(e) = g.finish() {
            eprintln!("mazeswarm: {e}");
            failed = true;
        }
    }
    Ok(if failed {
        ExitCode::from(2)
    } else {
        ExitCode::SUCCESS
    })
}
