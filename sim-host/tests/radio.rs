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
        "comm_bytes",
        "comm_frames",
        "comm_cells",
        "frames_dropped",
        "rounds_all_know",
        "rounds",
    ] {
        assert!(v.get(k).is_some(), "{k} missing from {v}");
    }
    assert_eq!(v["comm_range"], 3);
    assert_eq!(v["comm_model"], "manhattan");
    assert_eq!(v["mtu"], 64);
    let frames = v["comm_frames"].as_u64().unwrap();
    assert!(frames > 0);
    assert!(v["comm_bytes"].as_u64().unwrap() <= 64 * frames);
    // Radio bytes are priced in the energy.
    assert_eq!(v["radio_tx_bytes"], v["comm_bytes"]);
    assert!(v["radio_rx_bytes"].as_u64().unwrap() > 0);
    for (args, needle) in [
        (&["run", "--comm-range", "near"][..], "not a radio range"),
        (&["run", "--mtu", "17"][..], "not an MTU"),
        (&["run", "--mtu", "256"][..], "not an MTU"),
        (&["run", "--comm-model", "radar"][..], "not a radio model"),
        (
            &["sweep", "--comm-ranges", "3,far"][..],
            "not a radio range",
        ),
        (
            &["sweep", "--preset", "paper2", "--comm-ranges", "3"][..],
            "--comm-ranges",
        ),
    ] {
        let out = bin().args(args).output().unwrap();
        one_line_error(&out, needle);
    }
}

#[test]
fn walls_block_a_line_of_sight_radio_and_frames_can_be_lost() {
    let manhattan = json(&["run", "--comm-range", "4", "--agents", "6", "--json"]);
    let los = json(&[
        "run",
        "--comm-range",
        "4",
        "--agents",
        "6",
        "--comm-model",
        "los",
        "--json",
    ]);
    assert_eq!(los["comm_model"], "los");
    // Fewer pairs hear each other through a maze of corridors.
    let received = |v: &serde_json::Value| {
        v["frames_received"]
            .as_u64()
            .unwrap_or_else(|| panic!("no frames_received in {v}"))
    };
    assert!(received(&los) < received(&manhattan), "{los} {manhattan}");
    let lossy = json(&[
        "run",
        "--agents",
        "6",
        "--loss-prob",
        "0.3",
        "--json",
        "--mtu",
        "27",
    ]);
    assert!(lossy["frames_dropped"].as_u64().unwrap() > 0);
    assert_eq!(lossy["mtu"], 27);
}

#[test]
fn a_sweep_with_radio_ranges_reports_the_decentralized_runs() {
    let out_dir = std::env::temp_dir().join(format!("mazeswarm-comm-sweep-{}", std::process::id()));
    let out = bin()
        .args([
            "sweep",
            "--methods",
            "cu_new",
            "--agents",
            "2,4",
            "--runs",
            "4",
            "--comm-ranges",
            "2,inf",
            "--timing",
            "off",
            "--out",
        ])
        .arg(&out_dir)
        .output()
        .unwrap();
    assert!(out.status.success(), "{out:?}");
    let runs = std::fs::read_to_string(out_dir.join("runs.csv")).unwrap();
    let mut lines = runs.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    for k in [
        "rounds_all_know",
        "comm_bytes",
        "comm_frames",
        "comm_cells",
        "frames_dropped",
    ] {
        assert!(header.contains(&k), "{k}");
    }
    let col = |k: &str| header.iter().position(|h| *h == k).unwrap();
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    // The team planner, then each range, on the same 2 x 2 x 4 scenarios.
    assert_eq!(rows.len(), 3 * 16);
    for r in &rows {
        let bytes: u64 = r[col("comm_bytes")].parse().unwrap();
        assert_eq!(bytes > 0, r[col("fault")] != "none", "{r:?}");
    }
    // With an infinite range the decentralized rounds are the team planner's, run for run.
    let rounds = |f: &str| -> Vec<&str> {
        rows.iter()
            .filter(|r| r[col("fault")] == f)
            .map(|r| r[col("rounds")])
            .collect()
    };
    assert_eq!(rounds("none"), rounds("rangeinf"));
    let report = std::fs::read_to_string(out_dir.join("report.md")).unwrap();
    assert!(report.contains("## Decentralized runs"));
    assert!(report.contains("### range2"));
    assert!(out_dir.join("plots/comm-rounds-15.png").exists());
    let _ = std::fs::remove_dir_all(&out_dir);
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

#[test]
fn the_paper2_preset_runs_its_protocol_and_compares_with_the_table() {
    let out_dir = std::env::temp_dir().join(format!("mazeswarm-paper2-{}", std::process::id()));
    // One run per group (shard 1 of 500): the protocol, not its statistics.
    let out = bin()
        .args([
            "sweep", "--preset", "paper2", "--shard", "1/500", "--timing", "off", "--out",
        ])
        .arg(&out_dir)
        .output()
        .unwrap();
    assert!(out.status.success(), "{out:?}");
    let cfg: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out_dir.join("sweep.json")).unwrap())
            .unwrap();
    assert_eq!(cfg["zones"], true);
    assert_eq!(cfg["sizes"], serde_json::json!([15, 31]));
    assert_eq!(cfg["runs"], 500);
    assert_eq!(cfg["faults"][0]["range"], "quarter");
    let report = std::fs::read_to_string(out_dir.join("report.md")).unwrap();
    assert!(report.contains("### Against the follow-up paper"));
    assert!(report.contains("| 31x31 | 0.15 | 20 | cu_new vs CU-LVP |"));
    // Ours in bytes per receiver beside theirs at 2 bits a cell.
    assert!(report.contains("| bytes heard (ours) | bytes at 2 bits/cell (theirs) | ratio |"));
    assert!(report.contains("and in bytes per receiver on"));
    assert!(!report.contains("| 15x15 | 0.15 | 20 |"));
    assert!(out_dir.join("plots/comm-cells-31.png").exists());
    let _ = std::fs::remove_dir_all(&out_dir);
    // --no-zones turns the preset's zones off.
    let out = bin()
        .args([
            "sweep",
            "--preset",
            "paper2",
            "--no-zones",
            "--shard",
            "1/500",
            "--timing",
            "off",
            "--out",
        ])
        .arg(&out_dir)
        .output()
        .unwrap();
    assert!(out.status.success(), "{out:?}");
    let cfg: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out_dir.join("sweep.json")).unwrap())
            .unwrap();
    assert!(cfg.get("zones").is_none(), "{cfg}");
    let _ = std::fs::remove_dir_all(&out_dir);
}
