//! Properties of the planner on random generated mazes, sizes, densities, team sizes and
//! seeds, checked against plain models written here.

use mazeswarm_core::grid::{Cell, Grid, Terrain};
use mazeswarm_core::map::{Knowledge, KnownMap};
use mazeswarm_core::methods::{AnyMethod, CuNew, FloodFill, Hedac, Nf, Params};
use mazeswarm_core::search::{Bfs, Blocking, INF, Packed, PathRule, first_step, walk_back};
use mazeswarm_core::{Config, Explorer, MethodKind, Step, StopReason, maze};
use mazeswarm_tests::plain_bfs;
use proptest::prelude::*;
use rand_core::{Rng, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

const C: usize = 1024;
const A: usize = 16;

type Ex = Explorer<C, A, AnyMethod<C, A, Xoshiro256PlusPlus>>;

fn world(size: usize, p: f64, agents: usize, seed: u64) -> (Grid<C>, heapless::Vec<Cell, A>) {
    world_in(size, p, agents, seed)
}

fn world_in<const CC: usize, const AA: usize>(
    size: usize,
    p: f64,
    agents: usize,
    seed: u64,
) -> (Grid<CC>, heapless::Vec<Cell, AA>) {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let g: Grid<CC> = maze::generate(size, size, p, &mut rng).unwrap();
    let mut starts = heapless::Vec::new();
    // Small dense mazes may have fewer free cells than agents.
    maze::place_agents(&g, agents.min(g.free_count()), &mut rng, &mut starts).unwrap();
    (g, starts)
}

fn explorer(kind: MethodKind, g: &Grid<C>, starts: &[Cell], seed: u64) -> Ex {
    explorer_in(kind, g, starts, seed)
}

/// An explorer of `kind` at any capacity and search width.
fn explorer_in<const CC: usize, const AA: usize, S: mazeswarm_core::search::Width>(
    kind: MethodKind,
    g: &Grid<CC>,
    starts: &[Cell],
    seed: u64,
) -> Explorer<CC, AA, AnyMethod<CC, AA, Xoshiro256PlusPlus>, S> {
    let m = AnyMethod::new(
        kind,
        &Params::default(),
        Xoshiro256PlusPlus::seed_from_u64(seed),
    )
    .unwrap();
    Explorer::new(g, starts, m, Config::default()).unwrap()
}

/// Every known cell holds its true value; agents are on distinct free cells.
fn check_invariants(ex: &Ex, g: &Grid<C>) -> Result<(), TestCaseError> {
    let map = ex.map();
    for c in g.dims().cells() {
        match map.knowledge(c) {
            Knowledge::Unknown => {}
            Knowledge::Free => prop_assert_eq!(g.terrain(c), Terrain::Free),
            Knowledge::Wall => prop_assert_eq!(g.terrain(c), Terrain::Wall),
        }
    }
    let pos = ex.positions();
    for (i, &p) in pos.iter().enumerate() {
        prop_assert!(g.is_free(p), "agent {} on a wall", i);
        prop_assert!(map.is_occupied(p));
        prop_assert!(!pos[..i].contains(&p), "agent {} shares a cell", i);
    }
    Ok(())
}

fn arb_world() -> impl Strategy<Value = (usize, f64, usize, u64)> {
    (
        5usize..=25,
        prop_oneof![Just(0.15), Just(0.85), 0.0..=1.0f64],
        1usize..=10,
        any::<u64>(),
    )
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 128, ..ProptestConfig::default() })]

    /// The planner's distances equal a plain breadth-first search, with and without agents
    /// blocking, on maps with random knowledge and random occupied cells.
    #[test]
    fn distances_match_plain_bfs((size, p, _a, seed) in arb_world(), know in 0.0..=1.0f64, occ in 0.0..0.3f64) {
        let (g, _) = world(size, p, 1, seed);
        let d = g.dims();
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed ^ 0x9e37);
        let mut m: KnownMap<C> = KnownMap::new(d).unwrap();
        for c in d.cells() {
            if mazeswarm_core::unit_f64(&mut rng) < know {
                m.learn(c, g.terrain(c));
            }
            if g.is_free(c) && mazeswarm_core::unit_f64(&mut rng) < occ {
                m.set_occupied(c, true);
            }
        }
        let free: Vec<Cell> = d.cells().filter(|&c| g.is_free(c)).collect();
        let start = free[(rng.next_u32() as usize) % free.len()];
        let mut bfs: Bfs<C> = Bfs::new();
        for blocking in [Blocking::Agents, Blocking::NoAgents] {
            let open: Vec<bool> = d.cells().map(|c| m.is_passable(c, blocking == Blocking::Agents)).collect();
            let want = plain_bfs(d.rows(), d.cols(), &open, start.index());
            bfs.run(&m, start, blocking, None);
            for c in d.cells() {
                let got = bfs.dist()[c.index()];
                prop_assert_eq!(want[c.index()], (got != INF).then_some(u32::from(got)));
            }
        }
    }

    /// Step by step, for every method and up to 10 agents: sensing writes only true values,
    /// no two agents share a cell, none stands on a wall, and every generated maze ends
    /// explored (or `stuck`, for cu_jgr only).
    #[test]
    fn every_method_explores_truthfully((size, p, agents, seed) in arb_world(), k in 0..MethodKind::EVERY.len()) {
        let kind = MethodKind::EVERY[k];
        let (mut g, starts) = world(size, p, agents, seed);
        let mut ex = explorer(kind, &g, &starts, seed);
        let mut steps = 0u64;
        // Whether an agent moved in the current round and in the last complete one.
        let (mut moved, mut moved_last_round) = (false, true);
        let reason = loop {
            let Ok(step) = ex.step_agent(&mut g);
            check_invariants(&ex, &g)?;
            steps += 1;
            match step {
                Step::Finished(r) => break r,
                Step::Moved { .. } => moved = true,
                Step::Stayed { .. } => {}
            }
            if !ex.in_round() {
                (moved_last_round, moved) = (moved, false);
            }
        };
        // A goal-based team whose agents all wait (each one's path held by another) stops
        // `stuck` by the model's rule (docs/model.md §9): rare, but cu_jgr does on some
        // corridor mazes, as the published code would. Then nobody moved in the last round.
        // No other method may end so on a generated (connected) maze.
        if reason == StopReason::Stuck {
            prop_assert_eq!(kind, MethodKind::CuJgr, "{} stuck after {} steps", kind, steps);
            prop_assert!(!moved_last_round, "{} stuck after a round with a move", kind);
            prop_assert!(!ex.map().is_complete());
        } else {
            prop_assert_eq!(reason, StopReason::Explored, "{} after {} steps", kind, steps);
            prop_assert!(ex.map().is_complete());
        }
        prop_assert!(ex.rounds() <= ex.round_limit());
    }

    /// cu_new never gives two agents the same goal while at least as many cells are unknown
    /// as there are agents.
    #[test]
    fn cu_new_goals_are_distinct((size, p, agents, seed) in arb_world()) {
        let (mut g, starts) = world(size, p, agents, seed);
        let mut ex = explorer(MethodKind::CuNew, &g, &starts, seed);
        let Ok(()) = ex.begin(&mut g);
        loop {
            if ex.map().unknown_count() >= starts.len() {
                let goals = ex.team().goals();
                for (i, gl) in goals.iter().enumerate() {
                    let own = *gl == ex.positions()[i];
                    prop_assert!(own || !goals[..i].contains(gl), "goal {:?} shared", gl);
                }
            }
            let Ok(done) = ex.step_round(&mut g);
            if done.is_some() {
                break;
            }
        }
        prop_assert_eq!(ex.stop_reason(), Some(StopReason::Explored));
    }

    /// cu_new and nf explore every generated maze to coverage 1, with up to 10 agents.
    #[test]
    fn cu_new_and_nf_explore_fully((size, p, agents, seed) in arb_world()) {
        let (g, starts) = world(size, p, agents, seed);
        for kind in [MethodKind::CuNew, MethodKind::Nf] {
            let mut w = g.clone();
            let mut ex = explorer(kind, &g, &starts, seed);
            let Ok(r) = ex.run(&mut w);
            prop_assert_eq!(r, StopReason::Explored);
            prop_assert_eq!(ex.map().coverage(), 1.0);
        }
    }
}

/// Mazes of at most 15x15 (225 cells), for searches kept in bytes.
const SMALL: usize = 225;

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, ..ProptestConfig::default() })]

    /// Searches kept in bytes (`u8`, maps of at most 255 cells) decide exactly as searches kept
    /// in `u16`: for every method, step by step, the same positions and goals, and the same
    /// rounds, cost and stop reason.
    #[test]
    fn byte_searches_decide_as_u16_searches(
        size in 5usize..=15,
        p in prop_oneof![Just(0.15), Just(0.85), 0.0..=1.0f64],
        agents in 1usize..=10,
        seed in any::<u64>(),
        k in 0..MethodKind::EVERY.len(),
    ) {
        let kind = MethodKind::EVERY[k];
        let (g, starts) = world_in::<SMALL, 10>(size, p, agents, seed);
        let (mut g16, mut g8) = (g.clone(), g);
        let mut wide = explorer_in::<SMALL, 10, u16>(kind, &g16, &starts, seed);
        let mut narrow = explorer_in::<SMALL, 10, u8>(kind, &g8, &starts, seed);
        loop {
            let (Ok(a), Ok(b)) = (wide.step_agent(&mut g16), narrow.step_agent(&mut g8));
            prop_assert_eq!(a, b);
            prop_assert_eq!(wide.positions(), narrow.positions());
            prop_assert_eq!(wide.goals(), narrow.goals());
            if let Step::Finished(_) = a {
                break;
            }
        }
        prop_assert_eq!((wide.rounds(), wide.cost()), (narrow.rounds(), narrow.cost()));
    }

    /// Byte-wide distances equal `u16` distances from the same start, agents blocking or not.
    #[test]
    fn byte_distances_equal_u16_distances(size in 3usize..=15, p in 0.0..=1.0f64, seed in any::<u64>(), occ in 0.0..0.3f64) {
        let g: Grid<SMALL> = maze::generate(size, size, p, &mut Xoshiro256PlusPlus::seed_from_u64(seed)).unwrap();
        let d = g.dims();
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed ^ 0x51);
        let mut m: KnownMap<SMALL> = KnownMap::new(d).unwrap();
        for c in d.cells() {
            m.learn(c, g.terrain(c));
            if g.is_free(c) && mazeswarm_core::unit_f64(&mut rng) < occ {
                m.set_occupied(c, true);
            }
        }
        let start = d.cells().find(|&c| g.is_free(c)).unwrap_or(d.cell(0, 0).unwrap());
        let (mut wide, mut narrow): (Bfs<SMALL>, Bfs<SMALL, u8>) = (Bfs::new(), Bfs::new());
        for blocking in [Blocking::Agents, Blocking::NoAgents] {
            wide.run(&m, start, blocking, None);
            narrow.run(&m, start, blocking, None);
            for c in d.cells() {
                prop_assert_eq!(wide.distance(c), narrow.distance(c));
            }
            prop_assert!(wide.reached(0..wide.reached_len()).eq(narrow.reached(0..narrow.reached_len())));
        }
    }
}

/// The capacity of the 64x64 firmware, whose searches are [`Packed`].
const LARGE: usize = 4096;

/// A random maze of side up to 63 with random knowledge and occupied cells, and a free start.
fn packed_world(
    size: usize,
    p: f64,
    seed: u64,
    know: f64,
    occ: f64,
) -> (Grid<LARGE>, KnownMap<LARGE>, Vec<Cell>) {
    let g: Grid<LARGE> =
        maze::generate(size, size, p, &mut Xoshiro256PlusPlus::seed_from_u64(seed)).unwrap();
    let d = g.dims();
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed ^ 0x7a3);
    let mut m: KnownMap<LARGE> = KnownMap::new(d).unwrap();
    for c in d.cells() {
        if mazeswarm_core::unit_f64(&mut rng) < know {
            m.learn(c, g.terrain(c));
        }
        if g.is_free(c) && mazeswarm_core::unit_f64(&mut rng) < occ {
            m.set_occupied(c, true);
        }
    }
    let mut free: Vec<Cell> = d.cells().filter(|&c| g.is_free(c)).collect();
    if free.is_empty() {
        free.push(d.cell(1, 1).unwrap());
    }
    // Shuffled: the first cells serve as starts.
    for i in (1..free.len()).rev() {
        free.swap(i, (rng.next_u32() as usize) % (i + 1));
    }
    (g, m, free)
}

/// Step by step, `kind` with [`Packed`] searches against `u16` searches.
fn packed_decides_as_u16<M>(
    make: impl Fn() -> M,
    g: &Grid<LARGE>,
    starts: &[Cell],
) -> Result<(), TestCaseError>
where
    M: mazeswarm_core::Method<16> + mazeswarm_core::Method<16, Packed>,
{
    let (mut g16, mut gp) = (g.clone(), g.clone());
    let mut wide: Box<Explorer<LARGE, 16, M>> =
        Box::new(Explorer::new(&g16, starts, make(), Config::default()).unwrap());
    let mut packed: Box<Explorer<LARGE, 16, M, Packed>> =
        Box::new(Explorer::new(&gp, starts, make(), Config::default()).unwrap());
    loop {
        let (Ok(a), Ok(b)) = (wide.step_agent(&mut g16), packed.step_agent(&mut gp));
        prop_assert_eq!(a, b);
        prop_assert_eq!(wide.positions(), packed.positions());
        prop_assert_eq!(wide.goals(), packed.goals());
        if let Step::Finished(_) = a {
            break;
        }
    }
    prop_assert_eq!(
        (wide.rounds(), wide.cost()),
        (packed.rounds(), packed.cost())
    );
    prop_assert_eq!(wide.unreachable_unknown(), packed.unreachable_unknown());
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    /// [`Packed`] searches (the distance modulo 3 beside the queue's entry) against plain
    /// breadth-first search and `u16` searches, on mazes up to 63x63 with random knowledge
    /// and occupied cells, agents blocking or not, from one start and from several: the same
    /// cells reached in the same order (each level in order of distance, as the plain search
    /// gives it), the same nearest level (distance and range) for a random acceptance, the
    /// same distance to a goal, and walking back from cells of every distance the same paths
    /// and first steps under every rule (the tie-breaks).
    #[test]
    fn packed_searches_equal_plain_and_u16_searches(
        size in 5usize..=63,
        p in prop_oneof![Just(0.15), Just(0.85), 0.0..=1.0f64],
        seed in any::<u64>(),
        know in 0.0..=1.0f64,
        occ in 0.0..0.3f64,
        starts in 1usize..=4,
    ) {
        let (_, m, free) = packed_world(size, p, seed, know, occ);
        let d = m.dims();
        let mut wide: Box<Bfs<LARGE>> = Box::new(Bfs::new());
        let mut packed: Box<Bfs<LARGE, Packed>> = Box::new(Bfs::new());
        let start = free[0];
        let multi = &free[..starts.min(free.len())];
        let rules = [PathRule::Snew, PathRule::Nswe, PathRule::Lex];
        for blocking in [Blocking::Agents, Blocking::NoAgents] {
            let open: Vec<bool> = d.cells().map(|c| m.is_passable(c, blocking == Blocking::Agents)).collect();
            let plain = plain_bfs(d.rows(), d.cols(), &open, start.index());
            wide.run(&m, start, blocking, None);
            packed.run(&m, start, blocking, None);
            let order: Vec<Cell> = packed.reached(0..packed.reached_len()).collect();
            prop_assert!(order.iter().copied().eq(wide.reached(0..wide.reached_len())));
            // Level order: the plain distances along the queue never fall, and every cell the
            // plain search reaches is there.
            let levels: Vec<u32> = order.iter().map(|c| plain[c.index()].unwrap()).collect();
            prop_assert!(levels.windows(2).all(|w| w[0] <= w[1]));
            prop_assert_eq!(order.len(), plain.iter().filter(|x| x.is_some()).count());
            for c in d.cells() {
                prop_assert_eq!(packed.is_unreached(c), plain[c.index()].is_none());
                prop_assert_eq!(wide.is_unreached(c), packed.is_unreached(c));
            }
            // Walking back from every 7th reached cell (and the farthest) under every rule.
            let dims = d;
            for (k, &c) in order.iter().enumerate() {
                if k % 7 != 0 && k + 1 != order.len() {
                    continue;
                }
                let dc = wide.distance(c).unwrap();
                for rule in rules {
                    prop_assert_eq!(
                        packed.first_step_from(&dims, c, dc, rule),
                        first_step(&dims, wide.dist(), c, rule)
                    );
                    let (mut a, mut b) = (Vec::new(), Vec::new());
                    prop_assert!(packed.walk_back_from(&dims, c, dc, rule, |x| a.push(x)));
                    prop_assert!(walk_back(&dims, wide.dist(), c, rule, |x| b.push(x)));
                    prop_assert_eq!(a, b);
                }
                // A wrong distance is refused (a cell is at one distance only).
                let refused = !packed.walk_back_from(&dims, c, dc + 1, PathRule::Snew, |_| ());
                prop_assert!(refused);
            }
            // The distance to a goal, reached or not.
            for &goal in free.iter().take(8) {
                prop_assert_eq!(
                    packed.run_to(&m, start, blocking, goal),
                    wide.run_to(&m, start, blocking, goal)
                );
                prop_assert_eq!(wide.run_to(&m, start, blocking, goal), plain[goal.index()].map(|x| x as u16));
            }
            // The nearest cells of a random acceptance, from one start and from several.
            let pick = seed | 1;
            let accept = |c: Cell| m.is_unknown(c) && (c.index() as u64).wrapping_mul(pick) % 5 == 0;
            let a = packed.run_nearest_multi(&m, multi, blocking, accept);
            let b = wide.run_nearest_multi(&m, multi, blocking, accept);
            prop_assert_eq!(&a, &b);
            prop_assert!(packed.reached(0..packed.reached_len()).eq(wide.reached(0..wide.reached_len())));
            if let Some((dist, level)) = a {
                for c in wide.reached(level.clone()) {
                    prop_assert_eq!(wide.distance(c), Some(dist));
                    for rule in rules {
                        prop_assert_eq!(
                            packed.first_step_from(&dims, c, dist, rule),
                            first_step(&dims, wide.dist(), c, rule)
                        );
                    }
                }
            }
        }
    }

    /// cu_new, nf, flood_fill and hedac with [`Packed`] searches decide exactly as with `u16`
    /// searches, step by step, on mazes up to 63x63 (hedac: 15x15) with up to 16 agents.
    #[test]
    fn packed_searches_decide_as_u16_searches(
        size in 5usize..=63,
        p in prop_oneof![Just(0.15), Just(0.85), 0.0..=1.0f64],
        agents in 1usize..=16,
        seed in any::<u64>(),
        k in 0usize..4,
    ) {
        // HEDAC's sweeps of a large map are slow in a test: its searches are the explorer's
        // own (is anything unknown reachable), on mazes up to 15x15.
        let size = if k == 3 { size.min(15) } else { size };
        let (g, starts) = world_in::<LARGE, 16>(size, p, agents, seed);
        match k {
            0 => packed_decides_as_u16(CuNew::default, &g, &starts)?,
            1 => packed_decides_as_u16(|| Nf, &g, &starts)?,
            2 => packed_decides_as_u16(|| FloodFill, &g, &starts)?,
            _ => packed_decides_as_u16(|| Hedac::<f32, LARGE>::new(0.1, 20), &g, &starts)?,
        }
    }
}
