//! Dumps the p2 validation's runs of one row as JSON lines (maze, starts, the run's random
//! initial goals and the p2 model's result), for a paired re-run of the published code on the
//! very same mazes:
//!
//! ```sh
//! cargo run --release -p mazeswarm-sim --example p2_dump -- METHOD SIDE P AGENTS FIRST COUNT > runs.jsonl
//! ```
//!
//! or, with `-`, runs the p2 model on the mazes and starts of JSON lines read from stdin
//! (`{"run", "seed", "maze": [rows of # and .], "starts": [[r, c], ...]}`: mazes drawn by
//! another generator), its own random initial goals drawn from `seed`.
//!
//! SIDE is the sweep's size (31 for the table's 30x30 rows; 30 also makes 31x31 mazes, from
//! other seeds), P the obstacle probability; runs `FIRST..FIRST+COUNT` of the group, maze
//! seeds as `p2_validate` and `sweep --preset paper2` draw them (base seed 1).

use std::process::ExitCode;
use std::str::FromStr;

use mazeswarm_core::MethodKind;
use mazeswarm_sim::p2::{P2Spec, simulate};
use mazeswarm_sim::sim::Maze;
use mazeswarm_sim::sweep::{Group, maze_seed, mix};
use rand_core::SeedableRng;
use rand_xoshiro::Xoshiro256PlusPlus;

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("p2_dump: {e:#}");
            ExitCode::FAILURE
        }
    }
}

fn run() -> anyhow::Result<()> {
    let a: Vec<String> = std::env::args().skip(1).collect();
    if let [method, dash] = a.as_slice()
        && dash == "-"
    {
        return from_stdin(method);
    }
    let [method, side, p, agents, first, count] = a.as_slice() else {
        anyhow::bail!(
            "usage: p2_dump METHOD SIDE P AGENTS FIRST COUNT, or p2_dump METHOD - < runs.jsonl"
        );
    };
    let method = MethodKind::from_str(method).map_err(|_| anyhow::anyhow!("unknown method"))?;
    let side: usize = side.parse()?;
    let p: f64 = p.parse()?;
    let agents: usize = agents.parse()?;
    let first: u32 = first.parse()?;
    let count: u32 = count.parse()?;
    // The sweep's group size: 31 for the table's 30x30 rows (p2_validate's seeds); 30 makes
    // 31x31 mazes too, from other seeds (an independent sample).
    let g = Group {
        size: side,
        p,
        agents,
    };
    for run in first..first + count {
        let s = maze_seed(1, &g, run);
        let (maze, starts) = Maze::generate(g.size, p, agents, s)?;
        // The initial goals as `simulate` draws them.
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(mix(s ^ 0x7032_6d6f_6465_6c00));
        let free: Vec<usize> = (0..maze.free.len()).filter(|&i| maze.free[i]).collect();
        let goals: Vec<(usize, usize)> = starts
            .iter()
            .map(|_| {
                let k = mazeswarm_core::util::below(&mut rng, free.len() as u32) as usize;
                (free[k] / maze.cols, free[k] % maze.cols)
            })
            .collect();
        let r = simulate(&maze, &starts, &P2Spec::new(method, s))?;
        println!(
            "{}",
            serde_json::json!({
                "run": run, "seed": s, "maze": maze.to_rows(), "starts": starts, "goals": goals,
                "rounds": r.rounds, "cost": r.cost, "comm_cost": r.comm_cost,
                "pairs": r.comm_pairs, "stopped": r.stopped.to_string(),
            })
        );
    }
    Ok(())
}

fn from_stdin(method: &str) -> anyhow::Result<()> {
    let method = MethodKind::from_str(method).map_err(|_| anyhow::anyhow!("unknown method"))?;
    for line in std::io::stdin().lines() {
        let line = line?;
        if !line.starts_with('{') {
            continue;
        }
        let v: serde_json::Value = serde_json::from_str(&line)?;
        let rows: Vec<String> = serde_json::from_value(v["maze"].clone())?;
        let starts: Vec<(usize, usize)> = serde_json::from_value(v["starts"].clone())?;
        let seed = v["seed"].as_u64().unwrap_or(0);
        let maze = Maze::from_rows(&rows);
        let r = simulate(&maze, &starts, &P2Spec::new(method, seed))?;
        println!(
            "{}",
            serde_json::json!({
                "run": v["run"], "rounds": r.rounds, "cost": r.cost, "comm_cost": r.comm_cost,
                "pairs": r.comm_pairs, "stopped": r.stopped.to_string(),
            })
        );
    }
    Ok(())
}
