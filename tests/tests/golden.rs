//! Every golden scenario replays exactly (rounds, cost, stopped, trace, goals) through the
//! same code path as `mazeswarm replay`; cu_mnm, whose published path ties are in hash
//! order, is checked by its statistics.

use mazeswarm_sim::replay_line;
use mazeswarm_tests::golden_files;
use serde_json::Value;

fn check_exact(method: &str) {
    let files = golden_files(Some(method));
    assert!(!files.is_empty(), "no {method} goldens found");
    let mut failures = Vec::new();
    for f in &files {
        let golden: Value = serde_json::from_str(&std::fs::read_to_string(f).unwrap()).unwrap();
        let expected = &golden["expected"];
        let line = replay_line(f).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        let got: Value = serde_json::from_str(&line).unwrap();
        assert_eq!(got["name"], golden["name"]);
        for key in ["rounds", "cost", "stopped", "trace", "goals"] {
            if expected.get(key).is_some() && expected[key] != got[key] {
                failures.push(format!("{}: {key} differs", f.display()));
            }
        }
        let cov = got["coverage"].as_f64().unwrap();
        assert!((cov - expected["coverage"].as_f64().unwrap()).abs() < 1e-12);
        let eff = got["published_efficiency"].as_f64().unwrap();
        assert!(
            (eff - expected["efficiency"].as_f64().unwrap()).abs() < 1e-9,
            "{}",
            f.display()
        );
        if method == "hedac" {
            assert!(got.get("goals").is_none(), "hedac has no goals");
        } else {
            assert!(
                expected.get("goals").is_some(),
                "{} has no goals",
                f.display()
            );
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn cu_new_goldens_replay_exactly() {
    check_exact("cu_new");
}

#[test]
fn nf_goldens_replay_exactly() {
    check_exact("nf");
}

#[test]
fn cu_jgr_goldens_replay_exactly() {
    check_exact("cu_jgr");
}

#[test]
fn cu_bso_goldens_replay_exactly() {
    check_exact("cu_bso");
}

#[test]
fn flood_fill_goldens_replay_exactly() {
    check_exact("flood_fill");
}

#[test]
fn hedac_goldens_replay_exactly() {
    check_exact("hedac");
}

#[test]
fn cu_mnm_explores_every_golden_and_matches_mean_rounds() {
    let files = golden_files(Some("cu_mnm"));
    assert!(files.len() >= 5);
    let (mut ours, mut theirs) = (0.0, 0.0);
    for f in &files {
        let golden: Value = serde_json::from_str(&std::fs::read_to_string(f).unwrap()).unwrap();
        let got: Value = serde_json::from_str(&replay_line(f).unwrap()).unwrap();
        assert_eq!(got["stopped"], "explored", "{}", f.display());
        assert_eq!(got["coverage"], 1.0);
        ours += got["rounds"].as_f64().unwrap();
        theirs += golden["expected"]["rounds"].as_f64().unwrap();
    }
    let rel = (ours - theirs).abs() / theirs;
    assert!(
        rel <= 0.10,
        "cu_mnm mean rounds differ by {:.1}%",
        rel * 100.0
    );
}
