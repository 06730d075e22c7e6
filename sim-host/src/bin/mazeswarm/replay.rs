//! `mazeswarm replay`: scenario files replayed in order, one JSON line each (the line
//! `mazeswarm_sim::replay_line` makes), optionally shown round by round or as a GIF.

use std::io::Write;
use std::process::ExitCode;

use mazeswarm_sim::sim::{RoundHook, RoundView, replay_line_with};

use crate::cli::ReplayArgs;
use crate::output;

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
    let comm = a.comm.comm(0.0);
    if comm.is_some() && (a.render || a.gif.gif.is_some()) {
        anyhow::bail!("--render and --gif do not work with a decentralized replay yet");
    }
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
        let line = match comm {
            Some(c) => mazeswarm_sim::decentral::replay_decentralized_line(f, c),
            None => replay_line_with(f, hook),
        };
        match line {
            Ok(l) => {
                if writeln!(out, "{l}").is_err() {
                    // stdout is gone (a closed pipe): nobody to tell.
                    return Ok(ExitCode::from(2));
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
