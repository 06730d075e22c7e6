//! A small experiment from Rust code: cu_new against nf on the same mazes, paired.
//!
//! `mazeswarm sweep` is this, with every knob as a flag and a report at the end. Here the
//! experiment is built by hand: a [`SweepConfig`] (methods, sizes, teams, densities, runs),
//! [`sweep::run`] to explore every maze in parallel — run *i* of a group is the same maze and
//! the same starts for every method — and [`stats::summarise`] for means and 95% intervals.
//!
//! Run it with `cargo run --release -p mazeswarm-sim --example small_experiment`.

use mazeswarm_core::MethodKind;
use mazeswarm_sim::stats::{self, Metric};
use mazeswarm_sim::sweep::{self, SweepConfig, Variant};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let cfg = SweepConfig {
        variants: vec![
            Variant {
                method: MethodKind::CuNew,
                lambda: Some(0.2),
            },
            Variant {
                method: MethodKind::Nf,
                lambda: None,
            },
        ],
        sizes: vec![21],
        agents: vec![2, 4],
        obstacle_probs: vec![0.85],
        runs: 50,
        timing: false,
        ..SweepConfig::paper()
    };
    let rows = sweep::run(&cfg, &|| {})?;
    println!("{} explorations", rows.len());

    // Means with their 95% intervals, per method and team size.
    for s in stats::summarise(&cfg, &rows)
        .iter()
        .filter(|s| s.metric == Metric::Rounds)
    {
        println!(
            "{:>7} {} agents: rounds {:6.2}  (95% CI {:.2} .. {:.2}, n = {})",
            s.method, s.agents, s.mean, s.ci95_low, s.ci95_high, s.count
        );
    }

    // Paired: the same maze and starts for both methods, so compare run by run.
    for agents in &cfg.agents {
        let rounds = |m: &str| -> Vec<u32> {
            rows.iter()
                .filter(|r| r.method == m && r.agents == *agents)
                .map(|r| r.rounds)
                .collect()
        };
        let (a, b) = (rounds("cu_new"), rounds("nf"));
        let wins = a.iter().zip(&b).filter(|(x, y)| x < y).count();
        let losses = a.iter().zip(&b).filter(|(x, y)| x > y).count();
        println!(
            "{agents} agents: cu_new needs fewer rounds than nf on {wins} mazes, more on {losses}, as many on {}",
            a.len() - wins - losses
        );
    }
    Ok(())
}
