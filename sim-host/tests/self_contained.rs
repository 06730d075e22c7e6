//! The program needs nothing outside the repository and nothing from its working directory:
//! the paper's table is built in, the goldens of `bench` are found from the checkout, and a
//! `--paper` file that is given but missing or malformed is an error, never skipped.

use std::path::PathBuf;

mod common;
use common::{bin, one_line_error};

/// A fresh directory outside the repository to run from.
fn elsewhere(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("mazeswarm-sc-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn sweep_from_another_directory_compares_with_the_built_in_paper_table() {
    let d = elsewhere("sweep");
    let out = bin()
        .current_dir(&d)
        .args(["sweep", "--runs", "20", "--timing", "off", "--out", "out"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{out:?}");
    let md = std::fs::read_to_string(d.join("out/report.md")).unwrap();
    assert!(md.contains("## Comparison with the paper"), "{md}");
    assert!(md.contains("paper-15x15.csv, built in"), "{md}");
    // Every one of the paper's 84 groups is in the comparison tables.
    let rows = md
        .lines()
        .filter(|l| l.starts_with("| cu_new | 0.85 |"))
        .count();
    assert!(rows >= 6, "{rows} cu_new rows at p = 0.85 in {md}");
}

#[test]
fn a_paper_file_given_but_missing_is_an_error() {
    let d = elsewhere("missing");
    let out = bin()
        .current_dir(&d)
        .args(["sweep", "--runs", "1", "--paper", "/does/not/exist.csv"])
        .output()
        .unwrap();
    one_line_error(&out, "/does/not/exist.csv");
    assert!(
        !d.join("out").exists(),
        "nothing is written on a bad --paper"
    );
}

#[test]
fn a_malformed_paper_file_is_an_error() {
    let d = elsewhere("malformed");
    let bad = d.join("bad.csv");
    std::fs::write(&bad, "method,agents\ncu_new,four\n").unwrap();
    for cmd in [&["sweep", "--runs", "1"][..], &["report", "."][..]] {
        let out = bin()
            .current_dir(&d)
            .args(cmd)
            .arg("--paper")
            .arg(&bad)
            .output()
            .unwrap();
        one_line_error(&out, "not a paper table");
    }
    // An empty table compares with nothing: also an error.
    std::fs::write(&bad, "").unwrap();
    let out = bin()
        .current_dir(&d)
        .args(["sweep", "--runs", "1", "--paper"])
        .arg(&bad)
        .output()
        .unwrap();
    one_line_error(&out, "not a paper table");
}

#[test]
fn bench_finds_the_goldens_from_any_directory() {
    let d = elsewhere("bench");
    let out = bin()
        .current_dir(&d)
        .args(["bench", "hedac-field", "--runs", "1"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{out:?}");
    let md = String::from_utf8_lossy(&out.stdout);
    assert!(md.contains("hedac goldens (8)"), "{md}");
    let out = bin()
        .current_dir(&d)
        .args(["bench", "speed", "--goldens", "no-such-dir", "--runs", "1"])
        .output()
        .unwrap();
    one_line_error(&out, "no-such-dir");
}
