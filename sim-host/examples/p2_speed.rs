//! Time per agent step of the p2 model (seconds / (rounds x agents), whole runs including the
//! initial state), on one thread, on the mazes of the paper2 sweep (seed 1): wall time, and
//! the process's CPU time (`bench::Clock`): what the code costs when other jobs share the cores):
//!
//! ```sh
//! cargo run --release -p mazeswarm-sim --example p2_speed -- [METHOD [RUNS_15 [RUNS_31]]]
//! ```

use std::process::ExitCode;
use std::str::FromStr;
use std::time::Instant;

use mazeswarm_core::MethodKind;
use mazeswarm_sim::Maze;
use mazeswarm_sim::bench::Clock;
use mazeswarm_sim::p2::{P2Spec, simulate};
use mazeswarm_sim::sweep::{Group, maze_seed};

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("p2_speed: {e:#}");
            ExitCode::FAILURE
        }
    }
}

fn run() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let method = match args.first() {
        Some(m) => MethodKind::from_str(m).map_err(|_| anyhow::anyhow!("unknown method {m:?}"))?,
        None => MethodKind::CuNew,
    };
    let num = |i: usize, d: u32| -> anyhow::Result<u32> {
        args.get(i).map_or(Ok(d), |s| {
            s.parse()
                .map_err(|_| anyhow::anyhow!("runs {s:?} is not a whole number"))
        })
    };
    let (r15, r31) = (num(1, 100)?, num(2, 20)?);
    println!(
        "method {}  us per agent step (seconds / (rounds x agents)), one thread",
        method.name()
    );
    for (size, runs) in [(15, r15), (31, r31)] {
        for (agents, p) in [(2, 0.85), (2, 0.15), (6, 0.85), (6, 0.15)] {
            let g = Group { size, p, agents };
            let mut scenarios = Vec::new();
            for r in 0..runs {
                let s = maze_seed(1, &g, r);
                let (maze, starts) = Maze::generate(size, p, agents, s)?;
                scenarios.push((maze, starts, s));
            }
            let t0 = Instant::now();
            let c0 = Clock::now();
            let mut steps = 0u64;
            for (maze, starts, s) in &scenarios {
                let r = simulate(maze, starts, &P2Spec::new(method, *s))?;
                steps += u64::from(r.rounds) * agents as u64;
            }
            let secs = t0.elapsed().as_secs_f64();
            let cpu = c0.secs();
            println!(
                "{size}x{size}  agents {agents}  p {p}  {runs} runs  {steps} agent steps  {:.2} us wall  {:.2} us CPU per agent step",
                secs * 1e6 / steps.max(1) as f64,
                cpu * 1e6 / steps.max(1) as f64
            );
        }
    }
    Ok(())
}
