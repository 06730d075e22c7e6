//! A sweep split into shards run by GNU `parallel` (as a cluster's job array would run them,
//! see docs/cluster.md), then merged, gives the unsharded sweep's outputs byte for byte.
//!
//! Needs GNU parallel on the PATH (`apt-get install parallel`; `.ci/run` installs it).

use std::path::{Path, PathBuf};
use std::process::Command;

const SWEEP: [&str; 8] = [
    "--runs",
    "5",
    "--agents",
    "1,3",
    "--methods",
    "cu_new,nf,cu_bso,hedac",
    "--timing",
    "off",
];

fn files(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else {
                out.push(p.strip_prefix(dir).unwrap().to_path_buf());
            }
        }
    }
    out.sort();
    out
}

/// report.md names the command that made it and its wall time; the rest must be equal.
fn without_provenance(md: &str) -> String {
    md.lines()
        .filter(|l| !l.starts_with("mazeswarm ") && !l.starts_with("| wall time |"))
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn shards_run_by_gnu_parallel_merge_into_the_unsharded_sweep() {
    let have_parallel = Command::new("parallel").arg("--version").output();
    assert!(
        have_parallel.is_ok_and(|o| o.status.success()),
        "GNU parallel is not installed: apt-get install parallel"
    );
    let bin = env!("CARGO_BIN_EXE_mazeswarm");
    let d = std::env::temp_dir().join(format!("mazeswarm-shards-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();

    let full = Command::new(bin)
        .current_dir(&d)
        .args(["sweep", "--out", "full"])
        .args(SWEEP)
        .output()
        .unwrap();
    assert!(full.status.success(), "{full:?}");

    // Three shards, as three array tasks: `--shard {}/3` with {} = 1, 2, 3.
    let par = Command::new("parallel")
        .current_dir(&d)
        .args(["--will-cite", "--halt", "now,fail=1", bin, "sweep"])
        .args(SWEEP)
        .args(["--shard", "{}/3", "--out", "shard{}", ":::", "1", "2", "3"])
        .output()
        .unwrap();
    assert!(par.status.success(), "{par:?}");
    let merge = Command::new(bin)
        .current_dir(&d)
        .args(["merge", "shard3", "shard1", "shard2", "--out", "merged"])
        .output()
        .unwrap();
    assert!(merge.status.success(), "{merge:?}");

    let (a, b) = (d.join("full"), d.join("merged"));
    let listed = files(&a);
    assert_eq!(listed, files(&b));
    assert!(listed.iter().any(|f| f.ends_with("runs.csv")));
    assert!(
        listed
            .iter()
            .any(|f| f.extension().is_some_and(|x| x == "png"))
    );
    for f in &listed {
        let (x, y) = (
            std::fs::read(a.join(f)).unwrap(),
            std::fs::read(b.join(f)).unwrap(),
        );
        if f.ends_with("report.md") {
            let (x, y) = (String::from_utf8(x).unwrap(), String::from_utf8(y).unwrap());
            assert_eq!(without_provenance(&x), without_provenance(&y));
        } else {
            assert!(x == y, "{} differs", f.display());
        }
    }
}
