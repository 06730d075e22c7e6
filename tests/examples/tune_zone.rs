//! Tuning harness for cu_zone (docs/methods-beyond.md): paired runs of cu_new and cu_zone
//! weight settings on generated mazes, with seeds that the evaluation does not use.
//!
//! `cargo run --release -p mazeswarm-tests --example tune_zone -- SEED RUNS SIZE[,SIZE..]
//!  T:S:R[,T:S:R..]` prints, per size, p and team size, the mean rounds and cost of cu_new and
//! of each setting (territory T, spread S, radius R).

use mazeswarm_core::grid::Grid;
use mazeswarm_core::methods::{CuNew, CuZone, ZoneParams};
use mazeswarm_core::{Cell, Config, Explorer, Method};
use mazeswarm_sim::sim::Maze;
use mazeswarm_sim::sweep::{Group, maze_seed};
use rayon::prelude::*;

fn run<const C: usize, const A: usize, M: Method<A>>(g: &Grid<C>, s: &[Cell], m: M) -> (u32, u64) {
    let mut world = g.clone();
    let mut ex = Box::new(Explorer::<C, A, M>::new(g, s, m, Config::default()).unwrap());
    ex.run(&mut world).unwrap();
    (ex.rounds(), ex.cost())
}

fn one<const C: usize>(
    maze: &Maze,
    starts: &[(usize, usize)],
    sets: &[ZoneParams],
) -> Vec<(u32, u64)> {
    let rows: Vec<String> = maze.to_rows();
    let g: Grid<C> = Grid::from_rows(rows.iter().map(|s| s.as_str())).unwrap();
    let d = g.dims();
    let s: Vec<Cell> = starts.iter().map(|&(r, c)| d.cell(r, c).unwrap()).collect();
    let mut out = vec![run::<C, 16, _>(&g, &s, CuNew::default())];
    for p in sets {
        out.push(run::<C, 16, _>(&g, &s, CuZone::<C, 16>::new(*p)));
    }
    out
}

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let seed: u64 = a[1].parse().unwrap();
    let runs: u32 = a[2].parse().unwrap();
    let sizes: Vec<usize> = a[3].split(',').map(|x| x.parse().unwrap()).collect();
    let sets: Vec<ZoneParams> = a[4]
        .split(',')
        .map(|t| {
            let v: Vec<f64> = t.split(':').map(|x| x.parse().unwrap()).collect();
            ZoneParams {
                territory: v[0],
                spread: v[1],
                radius: v[2] as u16,
                lambda: v.get(3).copied().unwrap_or(0.2),
                gain: v.get(4).copied().unwrap_or(0.0),
                team_gain: v.get(5).copied().unwrap_or(0.0),
                others_only: v.get(6).is_some_and(|&x| x > 0.0),
            }
        })
        .collect();
    let agents: Vec<usize> = a.get(5).map_or(vec![1, 2, 4, 6, 8, 10], |s| {
        s.split(',').map(|x| x.parse().unwrap()).collect()
    });
    let mut total = vec![(0.0f64, 0.0f64); sets.len() + 1];
    for &size in &sizes {
        for p in [0.85, 0.15] {
            for &ag in &agents {
                let g = Group {
                    size,
                    p,
                    agents: ag,
                };
                let res: Vec<Vec<(u32, u64)>> = (0..runs)
                    .into_par_iter()
                    .map(|r| {
                        let (m, st) = Maze::generate(size, p, ag, maze_seed(seed, &g, r)).unwrap();
                        if size <= 31 {
                            one::<1024>(&m, &st, &sets)
                        } else {
                            one::<4096>(&m, &st, &sets)
                        }
                    })
                    .collect();
                let n = res.len() as f64;
                let mut line = format!("{size:>2} p{p} a{ag:>2}:");
                for v in 0..=sets.len() {
                    let mr = res.iter().map(|x| f64::from(x[v].0)).sum::<f64>() / n;
                    let mc = res.iter().map(|x| x[v].1 as f64).sum::<f64>() / n;
                    let base_r = res.iter().map(|x| f64::from(x[0].0)).sum::<f64>() / n;
                    let base_c = res.iter().map(|x| x[0].1 as f64).sum::<f64>() / n;
                    total[v].0 += mr / base_r;
                    total[v].1 += mc / base_c;
                    line += &format!("  {mr:7.2}/{mc:7.1}");
                }
                println!("{line}");
            }
        }
    }
    let ng = (sizes.len() * 2 * agents.len()) as f64;
    let mut line = "mean ratio to cu_new:".to_owned();
    for (r, c) in &total {
        line += &format!("  {:.4}/{:.4}", r / ng, c / ng);
    }
    println!("{line}");
}
