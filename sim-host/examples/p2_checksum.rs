//! A checksum of the p2 model's decisions: every method on the paper2 protocol's mazes
//! (15x15 and 31x31, p 0.85 and 0.15, 1 to 10 robots, 31x31 also 15 and 20; mazes, starts and
//! run seeds as `sweep --preset paper2` and `p2_validate` draw them), every run's rounds,
//! cost, comm_pairs, stop reason and coverage hashed (FNV-1a, in run order). A change of the
//! model's speed must leave every checksum as it was.
//!
//! ```sh
//! cargo run --release -p mazeswarm-sim --example p2_checksum -- [RUNS_15 [RUNS_31 [METHODS]]]
//! ```
//!
//! Defaults 40 and 8 runs a row; METHODS a comma list or `all`. Prints one checksum per
//! method and size, and the total.

use std::process::ExitCode;
use std::str::FromStr;

use mazeswarm_core::MethodKind;
use mazeswarm_sim::Maze;
use mazeswarm_sim::p2::{P2Spec, P2Stop, simulate};
use mazeswarm_sim::sweep::{Group, maze_seed};
use rayon::prelude::*;

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("p2_checksum: {e:#}");
            ExitCode::FAILURE
        }
    }
}

fn fnv(h: &mut u64, x: u64) {
    for b in x.to_le_bytes() {
        *h ^= u64::from(b);
        *h = h.wrapping_mul(0x0100_0000_01b3);
    }
}

fn run() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let num = |i: usize, d: u32| -> anyhow::Result<u32> {
        args.get(i).map_or(Ok(d), |s| {
            s.parse()
                .map_err(|_| anyhow::anyhow!("runs {s:?} is not a whole number"))
        })
    };
    let (r15, r31) = (num(0, 40)?, num(1, 8)?);
    let methods: Vec<MethodKind> = match args.get(2).map(String::as_str) {
        None | Some("all") => MethodKind::ALL.to_vec(),
        Some(s) => s
            .split(',')
            .map(|m| MethodKind::from_str(m).map_err(|_| anyhow::anyhow!("unknown method {m:?}")))
            .collect::<anyhow::Result<_>>()?,
    };
    let mut total = 0xcbf2_9ce4_8422_2325u64;
    for &method in &methods {
        for (size, runs) in [(15usize, r15), (31, r31)] {
            let agents: Vec<usize> = if size == 15 {
                (1..=10).collect()
            } else {
                (1..=10).chain([15, 20]).collect()
            };
            let mut tasks = Vec::new();
            for p in [0.85, 0.15] {
                for &a in &agents {
                    for r in 0..runs {
                        tasks.push((Group { size, p, agents: a }, r));
                    }
                }
            }
            let out: Vec<[u64; 5]> = tasks
                .par_iter()
                .map(|(g, r)| {
                    let s = maze_seed(1, g, *r);
                    let (maze, starts) = Maze::generate(g.size, g.p, g.agents, s)?;
                    let res = simulate(&maze, &starts, &P2Spec::new(method, s))?;
                    let stop = match res.stopped {
                        P2Stop::Complete => 0,
                        P2Stop::Stuck => 1,
                        P2Stop::Stalled => 2,
                        P2Stop::RoundLimit => 3,
                    };
                    Ok([
                        u64::from(res.rounds),
                        res.cost,
                        res.comm_pairs,
                        stop,
                        res.coverage.to_bits(),
                    ])
                })
                .collect::<anyhow::Result<_>>()?;
            let mut h = 0xcbf2_9ce4_8422_2325u64;
            for row in &out {
                for &x in row {
                    fnv(&mut h, x);
                }
            }
            fnv(&mut total, h);
            println!(
                "{:10} {size}x{size} {:5} runs  {h:016x}",
                method.name(),
                out.len()
            );
        }
    }
    println!("total {total:016x}");
    Ok(())
}
