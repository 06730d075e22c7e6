//! The maze generator: deterministic per seed, a wall ring, every free cell reachable, and
//! free-cell counts that match the published generator's (docs/scenario-format.md §6).

use mazeswarm_core::grid::Grid;
use mazeswarm_core::maze::generate;
use mazeswarm_tests::plain_bfs;
use proptest::prelude::*;
use rand_core::SeedableRng;
use rand_xoshiro::Xoshiro256PlusPlus;

fn gen_maze(size: usize, p: f64, seed: u64) -> Grid<4096> {
    generate(size, size, p, &mut Xoshiro256PlusPlus::seed_from_u64(seed)).unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    #[test]
    fn same_seed_same_maze_ring_walls_all_reachable(size in 5usize..=63, p in 0.0..=1.0f64, seed in any::<u64>()) {
        let g = gen_maze(size, p, seed);
        let again = gen_maze(size, p, seed);
        prop_assert_eq!(g.to_string(), again.to_string());
        let d = g.dims();
        prop_assert_eq!(d.rows(), 2 * (size / 2) + 1);
        prop_assert!(g.open_ring_cell().is_none());
        let open: Vec<bool> = d.cells().map(|c| g.is_free(c)).collect();
        let first = d.cells().find(|&c| g.is_free(c));
        prop_assert!(first.is_some(), "no free cell");
        let dist = plain_bfs(d.rows(), d.cols(), &open, first.unwrap().index());
        for c in d.cells().filter(|&c| g.is_free(c)) {
            prop_assert!(dist[c.index()].is_some(), "{:?} unreachable", d.coords(c));
        }
    }
}

#[test]
fn a_3x3_maze_has_no_free_cell_and_placement_says_so() {
    // The lattice has one cell, which the carving never enters: the published generator
    // makes an all-wall 3x3 grid.
    let g = gen_maze(3, 0.0, 0);
    assert_eq!(g.free_count(), 0);
    let mut out: heapless::Vec<mazeswarm_core::Cell, 1> = heapless::Vec::new();
    let r = mazeswarm_core::maze::place_agents(
        &g,
        1,
        &mut Xoshiro256PlusPlus::seed_from_u64(0),
        &mut out,
    );
    assert!(matches!(
        r,
        Err(mazeswarm_core::SetupError::NotEnoughFreeCells { agents: 1, free: 0 })
    ));
}

#[test]
fn different_seeds_differ() {
    assert_ne!(
        gen_maze(15, 0.85, 1).to_string(),
        gen_maze(15, 0.85, 2).to_string()
    );
}

fn mean_free(p: f64, n: u64) -> f64 {
    (0..n)
        .map(|s| gen_maze(15, p, 1_000_000 + s).free_count() as f64)
        .sum::<f64>()
        / n as f64
}

#[test]
fn free_cell_means_match_the_reference() {
    // docs/scenario-format.md §6: 15x15 mazes, 4000 each: p = 0.85 -> 118.32 (std 5.12),
    // p = 0.15 -> 166.87.
    let dense = mean_free(0.85, 2000);
    let open = mean_free(0.15, 2000);
    assert!((dense - 118.32).abs() <= 0.5, "p=0.85 mean {dense}");
    assert!((open - 166.87).abs() <= 0.5, "p=0.15 mean {open}");
}
