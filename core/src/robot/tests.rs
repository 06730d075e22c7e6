//! The robot's planner with perfect communication decides as the team's; the roster's
//! claim-expiry rule on a hand-made map; the planner's size.

use heapless::Vec;
use rand_core::SeedableRng;
use rand_xoshiro::Xoshiro256PlusPlus;

use super::*;
use crate::grid::Grid;
use crate::methods::{CuBso, CuJgr, CuMnm, CuNew, FloodFill, Hedac, Nf};
use crate::sense::free_run;

const C: usize = 121;
const A: usize = 4;

/// The true maze with the robots where they really are: a move into a robot is refused.
struct Truth<const N: usize = C> {
    grid: Grid<N>,
    pos: Vec<Cell, A>,
}

impl<const N: usize> World for Truth<N> {
    type Error = ();

    fn look(&mut self, _: AgentId, from: Cell, dir: Dir, range: u8) -> Result<u8, ()> {
        Ok(free_run(&self.grid, from, dir, range))
    }

    fn drive(&mut self, agent: AgentId, from: Cell, dir: Dir) -> Result<(), ()> {
        let to = self.grid.dims().step(from, dir).ok_or(())?;
        if self.pos.contains(&to) || !self.grid.is_free(to) {
            return Err(());
        }
        self.pos[agent] = to;
        Ok(())
    }
}

type Rounds = Vec<[Cell; A], 400>;

fn snapshot(cells: &[Cell]) -> [Cell; A] {
    let mut out = [Cell::default(); A];
    out[..cells.len()].copy_from_slice(cells);
    out
}

/// Runs the team planner and every robot with every report delivered, and checks that
/// positions, goals, rounds, cost and the stop reason are the same.
fn same_as_team<const N: usize, M: Method<A> + Clone>(
    grid: &Grid<N>,
    starts: &[Cell],
    method: M,
) -> u32 {
    let config = Config::default();
    let mut team: Explorer<N, A, M> = Explorer::new(grid, starts, method.clone(), config).unwrap();
    let mut w = grid.clone();
    let Ok(()) = team.begin(&mut w);
    let (mut pos, mut goals) = (Rounds::new(), Rounds::new());
    goals.push(snapshot(team.team().goals())).unwrap();
    let stop = loop {
        let Ok(done) = team.step_round(&mut w);
        if pos.len() < team.rounds() as usize {
            pos.push(snapshot(team.positions())).unwrap();
            goals.push(snapshot(team.team().goals())).unwrap();
        }
        if let Some(r) = done {
            break r;
        }
    };
    let dims = grid.dims();
    let mut robots: Vec<Robot<N, A, M>, A> = Vec::new();
    for i in 0..starts.len() {
        let r = Robot::new(
            dims,
            starts,
            i,
            method.clone(),
            config,
            RobotConfig::default(),
        );
        robots.push(r.unwrap()).map_err(|_| ()).unwrap();
    }
    let mut truth = Truth {
        grid: grid.clone(),
        pos: Vec::from_slice(starts).unwrap(),
    };
    let mut inbox: [Vec<Report, 8>; A] = Default::default();
    let deliver = |inbox: &mut [Vec<Report, 8>; A], rep: Report| {
        for (j, b) in inbox.iter_mut().enumerate().take(starts.len()) {
            if j != rep.sender {
                b.push(rep.clone()).unwrap();
            }
        }
    };
    for r in robots.iter_mut() {
        let rep = r.start(&mut truth).unwrap();
        deliver(&mut inbox, rep);
    }
    let mut round = 0;
    let mut cost = 0;
    while robots.iter().any(|r| !r.is_done()) {
        round += 1;
        assert!(round < 1000);
        let mut acted = false;
        for (i, robot) in robots.iter_mut().enumerate() {
            let heard = core::mem::take(&mut inbox[i]);
            robot.catch_up(&heard);
            if robot.is_done() {
                continue;
            }
            let ended = robot.ended_round() as usize;
            assert_eq!(
                robot.goal(),
                goals[ended][i],
                "goal of {i} after round {ended}"
            );
            let before = robot.position();
            if let Some(rep) = robot.act(&mut truth).unwrap() {
                if !rep.done {
                    acted = true;
                    cost += u64::from(rep.pos != before);
                }
                deliver(&mut inbox, rep);
            }
        }
        if acted {
            assert_eq!(
                &truth.pos[..],
                &pos[round - 1][..starts.len()],
                "round {round}"
            );
        }
    }
    for r in &robots {
        assert_eq!(r.stop_reason(), Some(stop));
        assert_eq!(r.replica().rounds(), team.rounds());
        assert_eq!(r.replica().cost(), team.cost());
        assert_eq!(r.stats().bumps, 0);
        assert_eq!(r.stats().lapses, 0);
        assert_eq!(r.replica().cycles_broken(), team.cycles_broken());
    }
    assert_eq!(cost, team.cost());
    team.cycles_broken()
}

/// The map of tests/tests/explorer.rs on which the published model's cu_new cycles for ever:
/// the team planner's cycle watch hashes every goal, so robots that plan only their own
/// goals plan the whole team in the rounds it hashes, and break the cycle alike.
#[test]
fn robots_break_a_livelock_as_the_team_does() {
    let g: Grid<225> = Grid::from_ascii(concat!(
        "###############\n",
        "#...#.....#...#\n",
        "#.#.#.#.#.#.#.#\n",
        "#.#.......#.#.#\n",
        "#####.#.###...#\n",
        "#.....#.#...#.#\n",
        "#.####..#.###.#\n",
        "#.#.....#.#...#\n",
        "#.#.##.#....###\n",
        "#.#.#.....#...#\n",
        "#.#.###....##.#\n",
        "#.#...#.#.#...#\n",
        "#..##.###.#.###\n",
        "#.........#...#\n",
        "###############",
    ))
    .unwrap();
    let d = g.dims();
    let starts = [d.cell(8, 8).unwrap(), d.cell(9, 3).unwrap()];
    assert!(same_as_team(&g, &starts, CuNew::default()) > 0);
}

fn mazes(mut each: impl FnMut(&Grid<C>, &[Cell])) {
    let g: Grid<C> =
        Grid::from_ascii("#######\n#.....#\n#.###.#\n#.....#\n#.#.#.#\n#.....#\n#######").unwrap();
    let d = g.dims();
    each(&g, &[d.cell(1, 1).unwrap(), d.cell(5, 5).unwrap()]);
    for seed in 0..6u64 {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
        let p = if seed % 2 == 0 { 0.85 } else { 0.15 };
        let g: Grid<C> = crate::maze::generate(11, 11, p, &mut rng).unwrap();
        let mut starts: Vec<Cell, A> = Vec::new();
        crate::maze::place_agents(&g, 1 + seed as usize % A, &mut rng, &mut starts).unwrap();
        each(&g, &starts);
    }
}

#[test]
fn perfect_communication_decides_as_the_team() {
    mazes(|g, s| {
        same_as_team(g, s, Nf);
        same_as_team(g, s, CuNew::default());
        same_as_team(g, s, CuJgr::new(0.8));
        same_as_team(g, s, CuBso::<C, A>::new());
        same_as_team(g, s, FloodFill);
        same_as_team(g, s, Hedac::<f64, C>::new(10.0, 100));
        same_as_team(g, s, CuMnm::new(Xoshiro256PlusPlus::seed_from_u64(7)));
    });
}

/// Robot 0 at (1,1) behind teammate 1's start (1,3) in a corridor, and teammate 1 is not
/// heard from (it is really gone): its cell blocks robot 0 until its claims lapse.
#[test]
fn an_unheard_teammate_stops_blocking_after_the_expiry_and_counts_again_when_heard() {
    let grid: Grid<C> = Grid::from_ascii("#######\n#.....#\n#######").unwrap();
    let d = grid.dims();
    let (at, mate) = (d.cell(1, 1).unwrap(), d.cell(1, 3).unwrap());
    let expiry = 3;
    let mut robot: Robot<C, A, Nf> = Robot::new(
        d,
        &[at, mate],
        0,
        Nf,
        Config::default(),
        RobotConfig::with_expiry(expiry),
    )
    .unwrap();
    let mut truth = Truth {
        grid: grid.clone(),
        pos: Vec::from_slice(&[at, d.cell(1, 5).unwrap()]).unwrap(),
    };
    robot.start(&mut truth).unwrap();
    // Robot 0 learns (1,2) and (1,3); (1,4) and (1,5) are unknown behind the teammate.
    assert_eq!(robot.map().unknown_count(), 2);
    for round in 1..=expiry {
        robot.catch_up(&[]);
        assert_eq!(robot.roster()[1].standing, Standing::Heard, "round {round}");
        assert!(robot.replica().team().is_active(1));
        assert!(robot.map().is_occupied(mate));
        let rep = robot.act(&mut truth).unwrap().unwrap();
        assert_eq!(rep.pos, at, "blocked in round {round}");
        assert!(
            !rep.done,
            "an unheard teammate keeps the round from being idle"
        );
    }
    // Round expiry + 1: the turn of round `expiry` is unheard and 3 rounds after its start.
    robot.catch_up(&[]);
    assert_eq!(robot.roster()[1].standing, Standing::Lapsed);
    let team = robot.replica().team();
    assert!(!team.is_active(1));
    assert_eq!(
        team.goals()[1],
        mate,
        "its goal is its cell: nothing reserved"
    );
    assert!(!robot.map().is_occupied(mate));
    assert_eq!(robot.stats().lapses, 1);
    assert_eq!(robot.goal(), d.cell(1, 4).unwrap());
    let rep = robot.act(&mut truth).unwrap().unwrap();
    assert_eq!(rep.pos, d.cell(1, 2).unwrap());
    // Heard again, at (1,5) with goal (1,5): it works and blocks again.
    let back = Report {
        sender: 1,
        round: robot.round() - 1,
        pos: d.cell(1, 5).unwrap(),
        goal: d.cell(1, 5).unwrap(),
        done: false,
        learned: Patch::EMPTY,
    };
    robot.catch_up(&[back]);
    assert_eq!(robot.roster()[1].standing, Standing::Heard);
    assert_eq!(robot.roster()[1].heard, robot.round() - 1);
    assert!(robot.replica().team().is_active(1));
    assert!(robot.map().is_occupied(d.cell(1, 5).unwrap()));
    assert!(!robot.map().is_occupied(mate));
}

/// A final report makes its sender an obstacle for good, and a done robot still listens.
#[test]
fn a_done_teammate_blocks_and_a_done_robot_still_learns() {
    let grid: Grid<C> = Grid::from_ascii("#######\n#.....#\n#######").unwrap();
    let d = grid.dims();
    let starts = [d.cell(1, 1).unwrap(), d.cell(1, 5).unwrap()];
    let mut robot: Robot<C, A, CuNew> = Robot::new(
        d,
        &starts,
        1,
        CuNew::default(),
        Config::default(),
        RobotConfig::default(),
    )
    .unwrap();
    let mut truth = Truth {
        grid: grid.clone(),
        pos: Vec::from_slice(&starts).unwrap(),
    };
    robot.start(&mut truth).unwrap();
    let done = Report {
        sender: 0,
        round: 1,
        pos: starts[0],
        goal: starts[0],
        done: true,
        learned: Patch::of(
            d,
            &[1, 2, 3].map(|c| (d.cell(1, c).unwrap(), Terrain::Free)),
        )
        .unwrap(),
    };
    robot.catch_up(&[done]);
    assert_eq!(robot.roster()[0].standing, Standing::Done);
    assert!(!robot.replica().team().is_active(0));
    assert!(robot.map().is_occupied(starts[0]));
    // Everything is known now: robot 1 ends its turn and, at the start of the next round,
    // stops and sends its final report.
    assert!(robot.map().is_complete());
    assert!(!robot.act(&mut truth).unwrap().unwrap().done);
    robot.catch_up(&[]);
    let last = robot.act(&mut truth).unwrap().unwrap();
    assert_eq!(robot.stop_reason(), Some(StopReason::Explored));
    assert!(last.done && robot.is_done());
    assert_eq!(robot.act(&mut truth).unwrap(), None);
}

#[test]
fn a_robot_for_225_cells_and_10_agents_fits_in_2_kib() {
    let size = size_of::<Robot<225, 10, CuNew>>();
    let team = size_of::<Explorer<225, 10, CuNew>>();
    assert!(size <= 2048, "{size} bytes");
    assert!(
        size - team <= 200,
        "{size} bytes, {team} of them the replica"
    );
}

#[test]
fn setup_errors() {
    let d = Dims::new(5, 5).unwrap();
    let s = [d.cell(1, 1).unwrap()];
    let cfg = |r| Config {
        view_range: r,
        ..Config::default()
    };
    let r = Robot::<C, A, Nf>::new(d, &s, 1, Nf, cfg(2), RobotConfig::default());
    assert_eq!(
        r.err(),
        Some(SetupError::NoSuchRobot {
            robot: 1,
            agents: 1
        })
    );
    let r = Robot::<C, A, Nf>::new(d, &s, 0, Nf, cfg(5), RobotConfig::default());
    assert!(matches!(
        r.err(),
        Some(SetupError::ViewRange { range: 5, .. })
    ));
}

#[test]
fn knows_all_counts_the_inbox_once_per_cell() {
    let grid: Grid<49> =
        Grid::from_ascii("#######\n#.....#\n#.###.#\n#.....#\n#.#.#.#\n#.....#\n#######").unwrap();
    let d = grid.dims();
    let starts = [d.cell(1, 1).unwrap(), d.cell(5, 5).unwrap()];
    let r: Robot<49, 2, Nf> =
        Robot::new(d, &starts, 0, Nf, Config::default(), RobotConfig::default()).unwrap();
    let unknown: Vec<Cell, 49> = r.map().unknown_cells().collect();
    assert!(!unknown.is_empty() && !r.knows_all(&[]));
    // Reports of a teammate that carry every unknown cell, the last one twice.
    let report = |cells: &[Cell]| {
        let mut learned = Patch::around(d, d.cell(3, 3).unwrap());
        for &c in cells {
            assert!(learned.insert(c, grid.terrain(c)));
        }
        Report {
            sender: 1,
            round: 1,
            pos: starts[1],
            goal: starts[1],
            done: false,
            learned,
        }
    };
    let mut inbox: Vec<Report, 4> = unknown.chunks(MAX_LEARNED).map(report).collect();
    assert!(r.knows_all(&inbox));
    // One cell missing, however many times another is repeated: not all.
    let last = *unknown.last().unwrap();
    let first = unknown[0];
    for rep in &mut inbox {
        if rep.learned.remove(last).is_some() {
            rep.learned.insert(first, grid.terrain(first));
        }
    }
    assert!(!r.knows_all(&inbox));
}
