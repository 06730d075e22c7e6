//! Honest byte accounting of radio runs (docs/decentralized.md §8, docs/metrics.md): every byte
//! put on the air counted once per broadcast (`comm_bytes`), once per receiver that heard it
//! (`comm_bytes_heard`), and broadcasts that nobody was placed to hear (`comm_bytes_wasted`).

use mazeswarm_core::MethodKind;
use mazeswarm_core::methods::Params;
use mazeswarm_sim::air::Comm;
use mazeswarm_sim::sim::{CommStats, Faults};
use mazeswarm_sim::{Maze, Planner, Record, RunSpec, simulate};

fn maze(rows: &[&str]) -> Maze {
    Maze::from_rows(&rows.iter().map(|r| (*r).to_owned()).collect::<Vec<_>>())
}

fn radio(m: &Maze, starts: &[(usize, usize)], comm: Comm, loss: f64) -> CommStats {
    let spec = RunSpec {
        kind: MethodKind::CuNew,
        params: Params::new().with_seed(3),
        view_range: 2,
        round_limit: None,
        faults: Faults {
            loss,
            ..Faults::default()
        },
        planner: Planner::Radio(comm),
    };
    simulate(m, starts, &spec, Record::default())
        .unwrap()
        .comm
        .unwrap()
}

/// Two robots side by side on the only two free cells: each says what it saw from its start
/// (round 0) and then stops (its map is complete). Counted by hand: an update of its two cells
/// is a header (8 bytes), a body of 7 (variant 0, position, goal, then the cells as runs:
/// variant 1, start 5 or 6, a token string of length 1 and one token, "2 free cells") and a
/// CRC (2): 17 bytes; a final report with no cells is 8 + 6 (variant 3, position, goal, the
/// empty delta: variant 1, start 0, no tokens) + 2 = 16 bytes.
#[test]
fn a_hand_counted_run_and_two_robots_in_range_hear_every_byte_sent() {
    let m = maze(&["####", "#..#", "####"]);
    let c = radio(&m, &[(1, 1), (1, 2)], Comm::PERFECT, 0.0);
    assert_eq!(c.comm_frames, 4);
    assert_eq!(c.comm_bytes, 2 * 17 + 2 * 16);
    // Each frame reaches the one teammate: heard = sent, nothing for nobody.
    assert_eq!(c.comm_bytes_heard, c.comm_bytes);
    assert_eq!(c.comm_bytes_wasted, 0);
    assert_eq!(c.frames_received, c.comm_frames);
}

#[test]
fn three_robots_in_range_hear_each_byte_twice() {
    let m = maze(&["#######", "#.....#", "#.###.#", "#.....#", "#######"]);
    let c = radio(&m, &[(1, 1), (1, 5), (3, 3)], Comm::PERFECT, 0.0);
    assert!(c.comm_bytes > 0);
    assert_eq!(c.comm_bytes_heard, 2 * c.comm_bytes);
    assert_eq!(c.comm_bytes_wasted, 0);
}

#[test]
fn robots_out_of_range_hear_nothing_and_every_byte_is_wasted() {
    let m = maze(&["#######", "#.....#", "#.###.#", "#.....#", "#######"]);
    // Range 0: a frame reaches only a robot on the sender's own cell, which no teammate is.
    let c = radio(&m, &[(1, 1), (3, 5)], Comm::range(Some(0)), 0.0);
    assert!(c.comm_bytes > 0);
    assert_eq!(c.comm_bytes_heard, 0);
    assert_eq!(c.frames_received, 0);
    assert_eq!(c.comm_bytes_wasted, c.comm_bytes);
}

#[test]
fn lost_frames_are_neither_heard_nor_wasted() {
    let m = maze(&["#######", "#.....#", "#.###.#", "#.....#", "#######"]);
    // Every frame is lost: a teammate was in range, so nothing was sent for nobody.
    let c = radio(&m, &[(1, 1), (3, 5)], Comm::PERFECT, 1.0);
    assert!(c.comm_bytes > 0);
    assert_eq!(c.comm_bytes_heard, 0);
    assert_eq!(c.comm_bytes_wasted, 0);
    assert_eq!(c.frames_dropped, c.comm_frames);
}
