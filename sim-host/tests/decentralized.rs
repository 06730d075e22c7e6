//! `run --comm-range` and `replay --decentralized` from the command line: the communication
//! figures are printed, and with perfect communication the replay's decisions are the team
//! planner's.

mod common;
use common::{bin, one_line_error};

fn json(args: &[&str]) -> serde_json::Value {
    let out = bin().args(args).output().unwrap();
    assert!(out.status.success(), "{out:?}");
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn run_with_a_radio_range_prints_the_comm_fields() {
    let v = json(&["run", "--comm-range", "3", "--json"]);
    for k in [
        "comm_frames",
        "comm_cells",
        "frames_dropped",
        "rounds_all_know",
        "rounds",
    ] {
        assert!(v.get(k).is_some(), "{k} missing from {v}");
    }
    assert_eq!(v["comm_range"], 3);
    assert!(v["comm_frames"].as_u64().unwrap() > 0);
    let out = bin()
        .args(["run", "--comm-range", "near"])
        .output()
        .unwrap();
    one_line_error(&out, "not a range");
}

#[test]
fn a_decentralized_replay_with_perfect_radio_decides_as_the_team() {
    let golden = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../data/reference/golden/cu_new-15x15-p0.15-a4-101-0005.json");
    let path = golden.to_str().unwrap();
    let team = json(&["replay", path]);
    let robots = json(&["replay", "--decentralized", path]);
    for k in [
        "rounds",
        "cost",
        "stopped",
        "trace",
        "goals",
        "trace_checksum",
    ] {
        assert_eq!(team[k], robots[k], "{k}");
    }
    assert_eq!(robots["frames_dropped"], 0);
}
