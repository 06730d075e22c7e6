//! Large maps: every method on a 63x63 generated maze with 64 agents (the host's middle
//! capacity tier), explored fully with every invariant kept; and the largest tier (255x255)
//! (capacity 255x255) set up and explored by a cheap method. Timings of 127x127 and 255x255 are in
//! BENCHMARKS.md (`mazeswarm bench scaling`).

use mazeswarm_core::MethodKind;
use mazeswarm_core::methods::Params;
use mazeswarm_sim::sim::{FieldType, Maze, MethodSpec, Record, simulate};

fn spec(kind: MethodKind) -> MethodSpec {
    MethodSpec {
        kind,
        params: Params::default(),
        field: FieldType::F64,
        view_range: 2,
        round_limit: None,
        faults: Default::default(),
    }
}

#[test]
fn every_method_explores_63x63_with_64_agents() {
    let (maze, starts) = Maze::generate(63, 0.15, 64, 7).unwrap();
    assert_eq!((maze.rows, maze.cols, starts.len()), (63, 63, 64));
    for kind in MethodKind::ALL {
        let r = simulate(
            &maze,
            &starts,
            &spec(kind),
            Record {
                trace: true,
                on_round: None,
            },
        )
        .unwrap();
        assert_eq!(r.stopped, "explored", "{kind}");
        assert_eq!(r.unknown_left, 0);
        // No two agents ever share a cell.
        for round in r.trace.as_ref().unwrap() {
            let mut cells = round.clone();
            cells.sort_unstable();
            cells.dedup();
            assert_eq!(cells.len(), 64, "{kind}: agents collided");
        }
    }
}

#[test]
fn the_largest_tier_runs() {
    // 127x127 is past the 4096-cell tier, so it runs on the 255x255 capacity.
    let (maze, starts) = Maze::generate(127, 0.15, 64, 3).unwrap();
    assert_eq!(maze.rows * maze.cols, 16129);
    let r = simulate(
        &maze,
        &starts,
        &spec(MethodKind::FloodFill),
        Record::default(),
    )
    .unwrap();
    assert_eq!(r.stopped, "explored");
    assert_eq!(r.coverage, 1.0);
}
