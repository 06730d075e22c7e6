//! The endgame of radio runs (docs/decentralized.md §16): union rounds, rounds until every
//! robot knows the map, and deadlocked runs, per run, on the mazes of `sweep` (run `r` of a
//! group is the maze and starts of `sweep::maze_seed(seed, group, r)`, as the sweep's).
//!
//! ```sh
//! cargo run --release -p mazeswarm-sim --example endgame -- \
//!     --seed 1 --runs 500 --groups 15:0.85:8,31:0.85:20 [--no-zones] [--loss 0.1] [--range R]
//! ```
//!
//! One CSV line per run on stdout (`size,p,agents,run,seed,rounds,stopped,all_know,simulated,
//! deadlocked,unknown_left,stops`), a summary per group on stderr. A run is *deadlocked* when
//! its union is incomplete with some unknown cell reachable, or some robot stopped with an
//! unknown cell it could reach.

use mazeswarm_core::MethodKind;
use mazeswarm_core::methods::Params;
use mazeswarm_sim::air::{Comm, CommRange};
use mazeswarm_sim::sim::Faults;
use mazeswarm_sim::sweep::{Group, maze_seed};
use mazeswarm_sim::{Maze, Planner, Record, RunSpec, simulate};
use rayon::prelude::*;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut seed = 1u64;
    let mut runs = 100u32;
    let mut first = 0u32;
    let mut groups: Vec<Group> = Vec::new();
    let mut zones = true;
    let mut loss = 0.0f64;
    let mut range: Option<CommRange> = None;
    let mut show: Option<usize> = None;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let mut val = || args.next().ok_or(format!("{a} needs a value"));
        match a.as_str() {
            "--seed" => seed = val()?.parse()?,
            "--runs" => runs = val()?.parse()?,
            "--first" => first = val()?.parse()?,
            "--no-zones" => zones = false,
            "--loss" => loss = val()?.parse()?,
            "--range" => range = Some(val()?.parse()?),
            "--show" => show = Some(val()?.parse()?),
            "--groups" => {
                for g in val()?.split(',') {
                    let f: Vec<&str> = g.split(':').collect();
                    let [s, p, n] = f[..] else {
                        return Err(format!("bad group {g:?} (SIZE:P:AGENTS)").into());
                    };
                    groups.push(Group {
                        size: s.parse()?,
                        p: p.parse()?,
                        agents: n.parse()?,
                    });
                }
            }
            _ => return Err(format!("unknown argument {a:?}").into()),
        }
    }
    if groups.is_empty() {
        return Err("--groups SIZE:P:AGENTS,... is required".into());
    }
    println!(
        "size,p,agents,run,seed,rounds,stopped,all_know,simulated,deadlocked,unknown_left,stops"
    );
    for g in &groups {
        let rows: Vec<String> = (first..first + runs)
            .into_par_iter()
            .map(|r| {
                let s = maze_seed(seed, g, r);
                let (maze, starts) = Maze::generate(g.size, g.p, g.agents, s).expect("maze");
                let comm = Comm {
                    range: range.unwrap_or(CommRange::Quarter).on(maze.rows, maze.cols),
                    zones,
                    ..Comm::PERFECT
                };
                let spec = RunSpec {
                    kind: MethodKind::CuNew,
                    params: Params::new().with_seed(s),
                    view_range: 2,
                    round_limit: None,
                    faults: Faults {
                        loss,
                        ..Faults::default()
                    },
                    planner: Planner::Radio(comm),
                };
                let mut hook = |v: &mazeswarm_sim::sim::RoundView<'_>| eprintln!("{}", v.picture());
                let record = Record {
                    on_round: if show.is_some() {
                        Some(&mut hook)
                    } else {
                        None
                    },
                    view_of: show.filter(|&k| k < g.agents),
                    ..Record::default()
                };
                let res = simulate(&maze, &starts, &spec, record).expect("run");
                let c = res.comm.as_ref().expect("radio");
                let stuck = c
                    .robot_stops
                    .iter()
                    .any(|s| *s != "explored" && *s != "none");
                let deadlocked = (res.unknown_left > res.unreachable_left)
                    || (stuck && c.rounds_all_know.is_none());
                format!(
                    "{},{},{},{},{},{},{},{},{},{},{},{}",
                    g.size,
                    g.p,
                    g.agents,
                    r,
                    s,
                    res.rounds,
                    res.stopped.name(),
                    c.rounds_all_know.map_or(String::new(), |x| x.to_string()),
                    c.rounds_simulated,
                    u8::from(deadlocked),
                    res.unknown_left,
                    c.robot_stops.join(" ")
                )
            })
            .collect();
        let (mut u, mut k, mut nk, mut dl) = (0.0, 0.0, 0usize, 0usize);
        for row in &rows {
            println!("{row}");
            let f: Vec<&str> = row.split(',').collect();
            u += f[5].parse::<f64>()?;
            if let Ok(x) = f[7].parse::<f64>() {
                k += x;
                nk += 1;
            }
            dl += usize::from(f[9] == "1");
        }
        let n = rows.len() as f64;
        eprintln!(
            "{}x{} p {} {} robots: union {:.2}, all know {:.2} in {}/{} runs, deadlocked {}",
            g.size,
            g.size,
            g.p,
            g.agents,
            u / n,
            k / nk.max(1) as f64,
            nk,
            rows.len(),
            dl
        );
    }
    Ok(())
}
