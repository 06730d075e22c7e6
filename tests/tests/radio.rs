//! Radio runs (the radio planner, docs/decentralized.md): with perfect communication every robot's own
//! planner decides exactly as the team planner (every golden scenario and random mazes, for
//! every method); with range 1 every run still ends.

use mazeswarm_core::methods::{CuNew, Params};
use mazeswarm_core::robot::Robot;
use mazeswarm_core::wire;
use mazeswarm_core::{MethodKind, StopReason};
use mazeswarm_sim::air::{Comm, Presume};
use mazeswarm_sim::sim::{CommStats, Faults, SimError};
use mazeswarm_sim::{Maze, Planner, Record, RunResult, RunSpec, replay_line, simulate};
use mazeswarm_tests::golden_files;
use proptest::prelude::*;
use serde_json::Value;

#[test]
fn every_golden_replays_the_same_decentralized_with_perfect_communication() {
    let files = golden_files(None);
    assert!(files.len() > 10);
    let mut failures = Vec::new();
    // At the default MTU every report is one frame; at the smallest, several.
    // Zones change nothing either: every robot hears every other before the first assignment.
    for (f, mtu, zones) in files.iter().flat_map(|f| {
        [
            (f, wire::DEFAULT_MTU, false),
            (f, wire::MIN_MTU, false),
            (f, wire::DEFAULT_MTU, true),
        ]
    }) {
        let team: Value = serde_json::from_str(&replay_line(f, Planner::Team).unwrap()).unwrap();
        let comm = Comm {
            mtu,
            zones,
            ..Comm::PERFECT
        };
        let line = replay_line(f, Planner::Radio(comm)).unwrap();
        let robots: Value = serde_json::from_str(&line).unwrap();
        for key in [
            "name",
            "rounds",
            "cost",
            "stopped",
            "trace",
            "goals",
            "trace_checksum",
            "coverage",
            "published_efficiency",
            "map_quality",
            "unknown_left",
            "unreachable_left",
            "cycles_broken",
            "rounds_lower_bound",
            "gap",
        ] {
            // Present on both sides and equal: a key missing from both is no agreement
            // (only HEDAC has no goals).
            let hedac_goals = key == "goals" && team["method"] == "hedac";
            match (team.get(key), robots.get(key)) {
                (Some(a), Some(b)) if a == b => {}
                (None, None) if hedac_goals => {}
                (a, b) => failures.push(format!(
                    "{}: {key} differs: {a:?} in the team run, {b:?} in the robots' run",
                    f.display()
                )),
            }
        }
        let n = team["trace"][0].as_array().unwrap().len() as u64;
        assert_eq!(robots["frames_dropped"], 0);
        assert_eq!(robots["lapses"], 0);
        assert_eq!(robots["bumps"], 0);
        let trace_rounds = team["trace"].as_array().unwrap().len() as u64;
        let simulated = robots["rounds_simulated"].as_u64().unwrap();
        if team["stopped"] == "explored" {
            assert_eq!(simulated, trace_rounds, "{}", f.display());
        } else {
            assert!(simulated >= trace_rounds, "{}", f.display());
        }
        if team["stopped"] == "explored" {
            assert_eq!(robots["rounds_all_know"], team["rounds"], "{}", f.display());
        }
        // One report per robot and round, its first view and its final one; every frame is
        // at most the MTU. No gaps, so no catch-up, but a robot that stops without knowing
        // its whole map asks (a one-frame digest of a 15x15 map), and learns nothing.
        let frames = robots["comm_frames"].as_u64().unwrap();
        let bytes = robots["comm_bytes"].as_u64().unwrap();
        let rounds = trace_rounds;
        let digests = robots["digests"].as_u64().unwrap();
        if team["stopped"] == "explored" {
            assert_eq!(digests, 0, "{}", f.display());
        }
        if mtu == wire::DEFAULT_MTU {
            assert_eq!(frames, n * (rounds + 2) + digests, "{}", f.display());
        } else {
            assert!(frames > n * (rounds + 2), "{}", f.display());
        }
        assert!(bytes <= frames * mtu as u64 && bytes >= frames * 10);
        assert_eq!(robots["cells_caught_up"], 0);
        assert_eq!(robots["frames_rejected"], 0);
        assert_eq!(robots["frames_received"], frames * (n - 1));
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

fn spec(kind: MethodKind, seed: u64) -> RunSpec {
    RunSpec {
        kind,
        params: Params::new().with_seed(seed),
        view_range: 2,
        round_limit: None,
        faults: Faults::default(),
        planner: Planner::Team,
    }
}

/// A radio run's result and its communication.
struct Radio {
    run: RunResult,
    comm: CommStats,
}

/// `s` on the radio planner with radio `comm`.
fn simulate_radio(
    maze: &Maze,
    starts: &[(usize, usize)],
    s: &RunSpec,
    comm: Comm,
) -> Result<Radio, SimError> {
    let s = s.clone().with_planner(Planner::Radio(comm));
    let mut run = simulate(maze, starts, &s, Record::default())?;
    let comm = run
        .comm
        .take()
        .expect("a radio run has a communication part");
    Ok(Radio { run, comm })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    /// On random mazes, densities, team sizes and seeds, every method decentralized with
    /// perfect communication gives the team planner's trace, rounds, cost and stop reason.
    #[test]
    fn perfect_communication_equals_the_team_planner(
        size in 5usize..=17,
        p in prop_oneof![Just(0.15), Just(0.85), 0.0..=1.0f64],
        agents in 1usize..=8,
        seed in any::<u64>(),
    ) {
        let (maze, starts) = Maze::generate(size, p, agents.min(3 + size / 4), seed).unwrap();
        for kind in MethodKind::EVERY {
            let s = spec(kind, seed);
            let team = simulate(&maze, &starts, &s, Record::default()).unwrap();
            // Zones and the oracle (docs/decentralized.md §12, §14) change nothing either.
            let presume = if seed % 3 == 0 { Presume::Oracle } else { Presume::Off };
            let comm = Comm { zones: seed % 2 == 0, presume, ..Comm::PERFECT };
            let d = simulate_radio(&maze, &starts, &s, comm)
                .unwrap();
            prop_assert_eq!(&team.trace_checksum, &d.run.trace_checksum, "{}", kind);
            prop_assert_eq!(team.rounds, d.run.rounds, "{}", kind);
            prop_assert_eq!(team.cost, d.run.cost, "{}", kind);
            prop_assert_eq!(team.stopped, d.run.stopped, "{}", kind);
            prop_assert_eq!(d.comm.frames_dropped, 0);
        }
    }
}

#[test]
fn with_range_1_every_run_ends_and_all_know_no_sooner_than_the_union() {
    for kind in MethodKind::EVERY {
        for p in [0.85, 0.15] {
            for seed in 1..=3u64 {
                let (maze, starts) = Maze::generate(15, p, 4, seed).unwrap();
                let s = spec(kind, seed);
                let d = simulate_radio(&maze, &starts, &s, Comm::range(Some(1))).unwrap();
                let what = format!("{kind} p {p} seed {seed}: {:?}", d.comm);
                assert!(d.comm.rounds_simulated <= 10 * 225 + 101, "{what}");
                assert!(d.comm.robot_stops.iter().all(|s| *s != "none"), "{what}");
                if let Some(all) = d.comm.rounds_all_know {
                    assert!(all >= d.run.rounds, "{what}");
                    assert_eq!(d.run.stopped, StopReason::Explored, "{what}");
                }
                assert!(d.comm.comm_frames > 0);
                assert!(d.comm.cost_all >= d.run.cost);
            }
        }
    }
}

#[test]
fn with_a_lossy_short_radio_every_run_ends() {
    for kind in [MethodKind::CuNew, MethodKind::Nf, MethodKind::Hedac] {
        for seed in 1..=3u64 {
            let (maze, starts) = Maze::generate(15, 0.85, 6, seed).unwrap();
            let mut s = spec(kind, seed);
            s.faults.loss = 0.3;
            let d = simulate_radio(&maze, &starts, &s, Comm::range(Some(3))).unwrap();
            assert!(d.comm.frames_dropped > 0, "{kind} seed {seed}");
            assert!(
                d.comm.robot_stops.iter().all(|s| *s != "none"),
                "{kind} seed {seed}"
            );
        }
    }
}

#[test]
fn a_robot_for_15x15_and_10_agents_fits_in_2_kib() {
    let size = size_of::<Robot<225, 10, CuNew>>();
    println!("size_of::<Robot<225, 10, CuNew>>() = {size} bytes");
    assert!(size <= 2048, "{size}");
}

/// With a short range zones do change the decisions: robots that have not heard each other
/// keep to their own regions first (docs/decentralized.md §12); every run still ends.
#[test]
fn zones_keep_robots_apart_while_they_have_not_met() {
    let mut differs = 0;
    for seed in 1..=8u64 {
        let (maze, starts) = Maze::generate(21, 0.15, 4, seed).unwrap();
        let s = spec(MethodKind::CuNew, seed);
        let run = |zones| {
            let comm = Comm {
                zones,
                ..Comm::range(Some(2))
            };
            simulate_radio(&maze, &starts, &s, comm).unwrap()
        };
        let (plain, zoned) = (run(false), run(true));
        assert_eq!(zoned.run.stopped, StopReason::Explored, "seed {seed}");
        differs += usize::from(plain.run.trace_checksum != zoned.run.trace_checksum);
    }
    assert!(differs >= 6, "zones changed only {differs} of 8 runs");
}

/// A report that contradicts what a robot knows (a damaged or lying teammate) fills only
/// unknown cells: the robot's own knowledge and the outer ring keep their values. Found by the
/// `link` fuzz target: reports used to overwrite known cells.
#[test]
fn reports_never_overwrite_what_a_robot_knows() {
    use mazeswarm_core::grid::{Grid, Terrain};
    use mazeswarm_core::robot::{Patch, Report, RobotConfig};
    use mazeswarm_core::{Config, Knowledge};
    let mut world: Grid<49> =
        Grid::from_ascii("#######\n#.....#\n#.###.#\n#.....#\n#.#.#.#\n#.....#\n#######").unwrap();
    let d = world.dims();
    let starts = [d.cell(1, 1).unwrap(), d.cell(5, 5).unwrap()];
    let mut robot: Robot<49, 2, CuNew> = Robot::new(
        d,
        &starts,
        0,
        CuNew::default(),
        Config::default(),
        RobotConfig::default(),
    )
    .unwrap();
    let Ok(_) = robot.start(&mut world);
    let free = d.cell(1, 2).unwrap();
    let ring = d.cell(0, 3).unwrap();
    assert_eq!(robot.map().knowledge(free), Knowledge::Free);
    let learned = Patch::of(
        d,
        &[
            (free, Terrain::Wall),
            (ring, Terrain::Free),
            (d.cell(3, 3).unwrap(), Terrain::Free),
        ],
    )
    .unwrap();
    let lie = Report {
        sender: 1,
        round: 0,
        pos: starts[1],
        goal: starts[1],
        done: false,
        learned,
    };
    robot.catch_up(std::slice::from_ref(&lie));
    assert_eq!(robot.map().knowledge(free), Knowledge::Free);
    assert_eq!(robot.map().knowledge(ring), Knowledge::Wall);
    assert_eq!(
        robot.map().knowledge(d.cell(3, 3).unwrap()),
        Knowledge::Free
    );
    // The same through the catch-up path.
    assert_eq!(
        robot.learn_cells(&[(free, Terrain::Wall), (ring, Terrain::Free)]),
        0
    );
    assert_eq!(robot.map().knowledge(free), Knowledge::Free);
    assert_eq!(robot.map().knowledge(ring), Knowledge::Wall);
}

/// The oracle (`--presume oracle`, docs/decentralized.md §14) tells each robot only what some
/// robot knows and it does not: with perfect communication a robot has heard all of it by its
/// turn, so every mark is cleared before it plans and the runs are the team planner's.
#[test]
fn the_oracle_changes_nothing_with_perfect_communication() {
    for seed in 1..=6u64 {
        let (maze, starts) = Maze::generate(15, [0.15, 0.85][seed as usize % 2], 4, seed).unwrap();
        for kind in [MethodKind::CuNew, MethodKind::Nf] {
            let s = spec(kind, seed);
            let team = simulate(&maze, &starts, &s, Record::default()).unwrap();
            let comm = Comm {
                presume: Presume::Oracle,
                zones: seed % 2 == 0,
                ..Comm::PERFECT
            };
            let d = simulate_radio(&maze, &starts, &s, comm).unwrap();
            assert_eq!(
                team.trace_checksum, d.run.trace_checksum,
                "{kind} seed {seed}"
            );
            assert_eq!(team.rounds, d.run.rounds, "{kind} seed {seed}");
            assert_eq!(d.comm.presume, Presume::Oracle);
        }
    }
}

/// With a short range the oracle keeps cu_new's robots off the cells some teammate has seen:
/// it changes the runs, every run still ends explored, and the union is complete sooner in
/// all (the follow-up paper's CU-LVP reads this information when it picks a region).
#[test]
fn with_a_short_range_the_oracle_saves_rounds() {
    let (mut plain_rounds, mut oracle_rounds, mut differs) = (0, 0, 0);
    for seed in 1..=16u64 {
        let (maze, starts) = Maze::generate(21, 0.15, 4, seed).unwrap();
        let s = spec(MethodKind::CuNew, seed);
        let run = |presume| {
            let comm = Comm {
                presume,
                ..Comm::range(Some(2))
            };
            simulate_radio(&maze, &starts, &s, comm).unwrap()
        };
        let (plain, oracle) = (run(Presume::Off), run(Presume::Oracle));
        assert_eq!(oracle.run.stopped, StopReason::Explored, "seed {seed}");
        plain_rounds += plain.run.rounds;
        oracle_rounds += oracle.run.rounds;
        differs += usize::from(plain.run.trace_checksum != oracle.run.trace_checksum);
    }
    assert!(
        differs >= 12,
        "the oracle changed only {differs} of 16 runs"
    );
    assert!(
        oracle_rounds < plain_rounds,
        "rounds with the oracle {oracle_rounds}, without {plain_rounds}"
    );
}

/// The robot firmware has no message for the oracle: a hardware-in-the-loop run refuses it
/// before starting any emulator.
#[test]
fn a_hardware_in_the_loop_run_refuses_the_oracle() {
    use mazeswarm_sim::hil::{HilError, HilFaults, run_hil};
    let (maze, starts) = Maze::generate(9, 0.15, 2, 1).unwrap();
    let comm = Comm {
        presume: Presume::Oracle,
        ..Comm::range(Some(3))
    };
    let missing = std::path::Path::new("/nonexistent/robot.elf");
    let err = run_hil(
        &maze,
        &starts,
        &spec(MethodKind::CuNew, 1).with_planner(Planner::Radio(comm)),
        missing,
        missing,
        HilFaults::default(),
    )
    .unwrap_err();
    assert!(
        matches!(&err, HilError::Spawn(m) if m.contains("--presume oracle")),
        "{err}"
    );
}

/// Relays (docs/decentralized.md §15), driven by hand: robots with their own planner and
/// link, an air that delivers every frame to the robots within `air` Manhattan cells of its
/// sender (`None`: all), and links that believe their radio reaches `rated` cells.
mod relays {
    use mazeswarm_core::grid::{Cell, Dir, Grid};
    use mazeswarm_core::methods::CuNew;
    use mazeswarm_core::robot::{Heard, Link, RelayPolicy, Report, Robot, RobotConfig};
    use mazeswarm_core::sense::{AgentId, World, free_run};
    use mazeswarm_core::wire::dirty_words;
    use mazeswarm_core::{Config, Knowledge};

    const C: usize = 225;
    const A: usize = 6;
    const W: usize = dirty_words(C);

    struct Truth {
        grid: Grid<C>,
        pos: Vec<Cell>,
    }

    impl World for Truth {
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

    pub(super) struct Team {
        pub robots: Vec<Robot<C, A, CuNew>>,
        pub links: Vec<Link<A, W>>,
        inbox: Vec<Vec<Report>>,
        truth: Truth,
        air: Option<u32>,
        /// Positions after every round.
        pub trace: Vec<Vec<Cell>>,
    }

    impl Team {
        pub fn new(
            grid: Grid<C>,
            starts: &[Cell],
            air: Option<u32>,
            policy: RelayPolicy,
            rated: Option<u32>,
        ) -> Team {
            let d = grid.dims();
            let n = starts.len();
            let cfg = Config::default().with_view_range(1);
            let robots = (0..n)
                .map(|i| {
                    Robot::new(d, starts, i, CuNew::new(0.2), cfg, RobotConfig::default()).unwrap()
                })
                .collect();
            let links = (0..n)
                .map(|i| {
                    let mut l = Link::new(i, n, 64, d).unwrap();
                    l.set_relay(policy, rated);
                    l
                })
                .collect();
            Team {
                robots,
                links,
                inbox: vec![Vec::new(); n],
                truth: Truth {
                    grid,
                    pos: starts.to_vec(),
                },
                air,
                trace: Vec::new(),
            }
        }

        fn deliver(&mut self, from: usize, frames: &[Vec<u8>]) {
            let d = self.truth.grid.dims();
            let at = self.truth.pos[from];
            for j in 0..self.robots.len() {
                let near = self
                    .air
                    .is_none_or(|r| d.manhattan(at, self.truth.pos[j]) <= r);
                if j == from || !near {
                    continue;
                }
                for f in frames {
                    if let Heard::Report(r) = self.links[j].receive(f, &mut self.robots[j]) {
                        self.inbox[j].push(r);
                    }
                }
            }
        }

        fn send(&mut self, i: usize, rep: Option<&Report>) {
            let mut out = Vec::new();
            let (link, robot) = (&mut self.links[i], &self.robots[i]);
            link.send(rep, robot.map(), |f| out.push(f.to_vec()))
                .unwrap();
            link.send_relay(robot, |f| out.push(f.to_vec())).unwrap();
            self.deliver(i, &out);
        }

        pub fn start(&mut self) {
            for i in 0..self.robots.len() {
                let rep = self.robots[i].start(&mut self.truth).unwrap();
                self.send(i, Some(&rep));
            }
        }

        /// One round; false if nobody acted.
        pub fn round(&mut self) -> bool {
            let mut acted = false;
            for i in 0..self.robots.len() {
                let heard = std::mem::take(&mut self.inbox[i]);
                self.robots[i].catch_up(&heard);
                let rep = self.robots[i].act(&mut self.truth).unwrap_or(None);
                acted |= rep.as_ref().is_some_and(|r| !r.done);
                if rep.is_some() || self.links[i].has_pending(self.robots[i].map()) {
                    self.send(i, rep.as_ref());
                }
            }
            self.trace.push(self.truth.pos.clone());
            acted
        }

        pub fn knows(&self, k: usize, c: Cell) -> bool {
            self.robots[k].map().knowledge(c) != Knowledge::Unknown
        }
    }

    /// A corridor 13 cells long; A at its west end, B in the middle, C at its east end: A and
    /// B hear each other, B and C too, A and C never (range 3, and they stay apart).
    fn chain(policy: RelayPolicy) -> Team {
        let g: Grid<C> =
            Grid::from_ascii("###############\n#.............#\n###############").unwrap();
        let d = g.dims();
        let s = [
            d.cell(1, 1).unwrap(),
            d.cell(1, 4).unwrap(),
            d.cell(1, 7).unwrap(),
        ];
        let mut t = Team::new(g, &s, Some(3), policy, Some(3));
        t.start();
        t.round();
        t
    }

    #[test]
    fn a_relay_carries_knowledge_across_a_chain() {
        let d = mazeswarm_core::grid::Dims::new(3, 15).unwrap();
        // Only A sees (1, 2) (view range 1; C stays east of column 6).
        let west = d.cell(1, 2).unwrap();
        for policy in [RelayPolicy::Deltas, RelayPolicy::All] {
            let t = chain(policy);
            // A and C stayed out of each other's range.
            for p in &t.trace {
                assert!(d.manhattan(p[0], p[2]) > 3, "{policy:?}: {p:?}");
            }
            // C knows it, through B.
            assert!(t.knows(2, west), "{policy:?}");
            assert!(t.links[1].stats().relays_sent > 0, "{policy:?}");
            // With `all`, C also holds A's position of round 1, which it never heard itself.
            let a = t.robots[2].roster()[0];
            if policy == RelayPolicy::All {
                assert_eq!(a.heard, 1, "{a:?}");
                assert_eq!(a.pos, t.trace[0][0]);
                assert!(t.links[2].stats().states_taken > 0);
            } else {
                assert_eq!(a.heard, 0);
            }
        }
        // Without relays C knows nothing of it.
        let t = chain(RelayPolicy::Off);
        assert!(!t.knows(2, west));
        assert_eq!(t.robots[2].roster()[0].heard, 0);
        assert_eq!(t.links[1].stats().relays_sent, 0);
    }

    /// A perfect air, but links that believe the radio reaches 1 cell: they relay nearly
    /// everything, every relayed state is older than what the receiver heard directly, every
    /// relayed cell is already known, and the robots move exactly as without relays.
    #[test]
    fn relayed_items_under_a_perfect_radio_change_no_decision() {
        let mut relayed = 0;
        for seed in 0..6u64 {
            for (p, agents) in [(0.85, 4), (0.15, 6), (0.5, 3)] {
                let (maze, starts) = mazeswarm_sim::Maze::generate(15, p, agents, seed).unwrap();
                let text = maze.to_rows().join("\n");
                let grid: Grid<C> = Grid::from_ascii(&text).unwrap();
                let d = grid.dims();
                let s: Vec<Cell> = starts.iter().map(|&(r, c)| d.cell(r, c).unwrap()).collect();
                let run = |policy, rated| {
                    let mut t = Team::new(grid.clone(), &s, None, policy, rated);
                    t.start();
                    for _ in 0..500 {
                        if !t.round() {
                            break;
                        }
                    }
                    t
                };
                let off = run(RelayPolicy::Off, None);
                let on = run(RelayPolicy::All, Some(1));
                assert_eq!(off.trace, on.trace, "seed {seed}, p {p}");
                for (a, b) in off.robots.iter().zip(&on.robots) {
                    assert_eq!(a.stop_reason(), b.stop_reason());
                    assert_eq!(a.goal(), b.goal());
                }
                for l in &on.links {
                    assert_eq!(l.stats().states_taken, 0);
                    relayed += l.stats().relays_sent;
                }
                assert!(off.links.iter().all(|l| l.stats().relays_sent == 0));
            }
        }
        // The relays were there to be ignored.
        assert!(relayed > 100, "{relayed}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    /// No run ends deadlocked (docs/decentralized.md §16): on random mazes, with ranges 1 to
    /// 8 and up to 30% of frames lost, every run ends within its round limit with the union
    /// complete and every robot's own map complete (generated mazes have no free cell out
    /// of reach, `unreachable_left` 0), whatever each robot's planner stopped on.
    #[test]
    fn every_radio_run_ends_with_every_robot_knowing_the_map(
        size in 7usize..=17,
        p in prop::sample::select(vec![0.15, 0.5, 0.85]),
        agents in 1usize..=8,
        seed in any::<u64>(),
        range in 1u32..=8,
        loss in 0.0f64..=0.3,
        zones in any::<bool>(),
        nf in any::<bool>(),
    ) {
        let (maze, starts) = Maze::generate(size, p, agents, seed).unwrap();
        let kind = if nf { MethodKind::Nf } else { MethodKind::CuNew };
        let mut s = spec(kind, seed);
        s.faults.loss = loss;
        let comm = Comm { zones, ..Comm::range(Some(range)) };
        let d = simulate_radio(&maze, &starts, &s, comm).unwrap();
        let dims = mazeswarm_core::Dims::new(maze.rows, maze.cols).unwrap();
        let limit = mazeswarm_core::Config::default_round_limit(dims);
        prop_assert_eq!(d.run.unreachable_left, 0);
        prop_assert_eq!(d.run.stopped, StopReason::Explored, "stops {:?}", d.comm.robot_stops);
        prop_assert!(d.comm.rounds_simulated <= limit, "{} rounds", d.comm.rounds_simulated);
        let all = d.comm.rounds_all_know;
        prop_assert!(all.is_some_and(|a| a >= d.run.rounds), "all know {:?}, stops {:?}",
            all, d.comm.robot_stops);
    }
}

/// The deadlock left after the endgame (docs/decentralized.md §16, §17): seed 202, run 15
/// of 15x15, p 0.85, 2 robots (cu_new, range `quarter` = 3, zones). Both robots stopped
/// `stuck` in range of each other with 8 cells unknown: each one's only way to them ran
/// through the other, which is the team planner's own stop with that news. Now they go on
/// and the lower index yields; every robot's map ends complete.
#[test]
fn two_robots_that_block_each_other_in_range_both_finish() {
    use mazeswarm_sim::sweep::{Group, maze_seed};
    let g = Group {
        size: 15,
        p: 0.85,
        agents: 2,
    };
    let s = maze_seed(202, &g, 15);
    let (maze, starts) = Maze::generate(g.size, g.p, g.agents, s).unwrap();
    let spec = spec(MethodKind::CuNew, s);
    let comm = Comm {
        zones: true,
        ..Comm::range(Some(3))
    };
    let d = simulate_radio(&maze, &starts, &spec, comm).unwrap();
    assert_eq!(
        d.run.stopped,
        StopReason::Explored,
        "{:?}",
        d.comm.robot_stops
    );
    assert!(
        d.comm.rounds_all_know.is_some_and(|a| a >= d.run.rounds),
        "all know {:?}, stops {:?}",
        d.comm.rounds_all_know,
        d.comm.robot_stops
    );
}
