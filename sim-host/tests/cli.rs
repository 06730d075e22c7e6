//! The `mazeswarm` binary: output formats, and bad input answered with one line on stderr and
//! exit status 2, never a panic or a partial JSON line.

use std::path::PathBuf;
use std::process::{Command, Output};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_mazeswarm"))
}

fn golden(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../data/reference/golden")
        .join(name)
}

fn tmp(name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("mazeswarm-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

fn one_line_error(out: &Output, needle: &str) {
    assert_eq!(out.status.code(), Some(2), "{out:?}");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(err.lines().count(), 1, "stderr: {err}");
    assert!(err.starts_with("mazeswarm: "), "{err}");
    assert!(err.contains(needle), "{err:?} lacks {needle:?}");
    assert!(!err.contains("panicked"));
}

#[test]
fn replay_prints_one_json_line_per_file_in_order() {
    let files = ["nf-pocket-v.json", "cu_new-pocket-v.json"];
    let out = bin()
        .arg("replay")
        .args(files.map(golden))
        .output()
        .unwrap();
    assert!(out.status.success(), "{out:?}");
    let text = String::from_utf8(out.stdout).unwrap();
    let lines: Vec<serde_json::Value> = text
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), 2);
    assert_eq!(lines[0]["name"], "nf-pocket-v");
    assert_eq!(lines[1]["name"], "cu_new-pocket-v");
    for l in &lines {
        for key in [
            "method",
            "rounds",
            "cost",
            "stopped",
            "coverage",
            "efficiency",
            "trace",
            "goals",
            "planning_s",
        ] {
            assert!(l.get(key).is_some(), "missing {key}");
        }
    }
    assert_eq!(lines[1]["stopped"], "stuck");
}

#[test]
fn replay_reports_bad_files_and_keeps_good_ones() {
    let cases = [
        ("notjson.json", "{", "not valid JSON"),
        (
            "ragged.json",
            r######"{"method":"nf","maze":["###","#.","###"],"starts":[[1,1]]}"######,
            "ragged",
        ),
        (
            "method.json",
            r######"{"method":"astar","maze":["###","#.#","###"],"starts":[[1,1]]}"######,
            "unknown method",
        ),
        (
            "wall.json",
            r######"{"method":"nf","maze":["###","#.#","###"],"starts":[[0,0]]}"######,
            "on a wall",
        ),
        (
            "open.json",
            r######"{"method":"nf","maze":["#.#","#.#","###"],"starts":[[1,1]]}"######,
            "outer ring",
        ),
        (
            "param.json",
            r######"{"method":"nf","params":{"speed":1},"maze":["###","#.#","###"],"starts":[[1,1]]}"######,
            "unknown parameter",
        ),
    ];
    for (name, text, needle) in cases {
        let bad = tmp(name, text);
        let out = bin()
            .arg("replay")
            .arg(golden("nf-pocket-v.json"))
            .arg(&bad)
            .output()
            .unwrap();
        one_line_error(&out, needle);
        assert!(String::from_utf8_lossy(&out.stderr).contains(name));
        let stdout = String::from_utf8(out.stdout).unwrap();
        assert_eq!(stdout.lines().count(), 1, "the good file still prints");
        assert!(stdout.ends_with('\n'));
    }
    let out = bin()
        .args(["replay", "/nonexistent/x.json"])
        .output()
        .unwrap();
    one_line_error(&out, "cannot read");
}

#[test]
fn flags_out_of_range_are_one_line_errors() {
    for (args, needle) in [
        (&["run", "--agents", "0"][..], "--agents"),
        (&["run", "--agents", "65"][..], "--agents"),
        (&["run", "--obstacle-prob", "1.5"][..], "outside [0, 1]"),
        (&["run", "--size", "2"][..], "--size"),
        (&["run", "--size", "400"][..], "--size"),
        (&["run", "--method", "dfs"][..], "unknown method"),
        (&["run", "--lambda", "-1"][..], "--lambda"),
        (&["run", "--view-range", "0"][..], "--view-range"),
        (&["run", "--view-range", "40"][..], "view-range"),
        (&["run", "--size", "5", "--agents", "60"][..], "free cells"),
        (&["maze", "--seed", "x"][..], "--seed"),
    ] {
        let out = bin().args(args).output().unwrap();
        one_line_error(&out, needle);
    }
}

#[test]
fn run_and_maze_work_with_defaults() {
    let out = bin().arg("run").output().unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("stopped          explored"), "{text}");
    let out = bin()
        .args(["run", "--json", "--method", "hedac"])
        .output()
        .unwrap();
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["method"], "hedac");
    let out = bin()
        .args(["maze", "--size", "9", "--seed", "3"])
        .output()
        .unwrap();
    let rows: Vec<&str> = std::str::from_utf8(&out.stdout).unwrap().lines().collect();
    assert_eq!(rows.len(), 9);
    assert!(rows.iter().all(|r| r.len() == 9));
    // A generated scenario replays.
    let out = bin()
        .args(["maze", "--agents", "3", "--method", "nf"])
        .output()
        .unwrap();
    let f = tmp("gen.json", std::str::from_utf8(&out.stdout).unwrap());
    let out = bin().arg("replay").arg(f).output().unwrap();
    assert!(out.status.success(), "{out:?}");
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["stopped"], "explored");
}
