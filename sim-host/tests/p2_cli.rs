//! `--model p2` on `run`, `replay` and `sweep` (docs/paper2.md §6): the follow-up paper's
//! counts are printed for every method, a new seed is a new maze, a scenario replays on its
//! own maze and starts, flags that mean nothing under p2 are one line on stderr, and the
//! paper2 preset writes the paired comparison of our radio planners with the p2 model.

mod common;
use common::{bin, one_line_error};

fn json(args: &[&str]) -> serde_json::Value {
    let out = bin().args(args).output().unwrap();
    assert!(out.status.success(), "{args:?}: {out:?}");
    let text = String::from_utf8(out.stdout).unwrap();
    serde_json::from_str(text.trim()).unwrap()
}

const METHODS: [&str; 7] = [
    "cu_new",
    "nf",
    "cu_mnm",
    "cu_jgr",
    "cu_bso",
    "flood_fill",
    "hedac",
];

fn run_p2(method: &str, seed: &str) -> serde_json::Value {
    json(&[
        "run",
        "--model",
        "p2",
        "--method",
        method,
        "--size",
        "15",
        "--agents",
        "4",
        "--obstacle-prob",
        "0.85",
        "--seed",
        seed,
        "--json",
    ])
}

#[test]
fn run_prints_the_papers_counts_for_every_method() {
    for m in METHODS {
        let v = run_p2(m, "5");
        assert_eq!(v["method"], m);
        assert_eq!(v["model"], "p2");
        assert_eq!(v["broadcast_range"], 3, "{v}");
        let rounds = v["rounds"].as_u64().unwrap();
        let cost = v["cost"].as_u64().unwrap();
        assert!(rounds > 0 && cost >= rounds, "{v}");
        let pairs = v["comm_pairs"].as_u64().unwrap();
        // The published count: 2 x 15 x 15 cells per ordered pair and broadcast; 2 bits a
        // cell: 2 x ceil(225 / 4) = 114 bytes.
        assert_eq!(v["comm_cost"].as_u64(), Some(pairs * 450), "{v}");
        assert_eq!(v["comm_bytes_2bit"].as_u64(), Some(pairs * 114), "{v}");
        assert!(pairs > 0, "four robots on 15x15 meet: {v}");
        assert_eq!(v["stopped"], "explored", "{v}");
        assert_eq!(v["coverage"], 1.0);
        // What the p2 model does not measure is not printed, rather than printed as 0.
        for k in [
            "trace_checksum",
            "energy_j",
            "turns_90",
            "moves",
            "comm_cells",
        ] {
            assert!(v.get(k).is_none(), "{m}: {k} in {v}");
        }
    }
    // Our model's line has none of the p2 keys.
    let ours = json(&["run", "--json"]);
    for k in ["model", "comm_cost", "comm_bytes_2bit", "broadcast_range"] {
        assert!(ours.get(k).is_none(), "{k} in {ours}");
    }
    assert!(ours.get("trace_checksum").is_some());
}

#[test]
fn a_new_seed_is_a_new_maze_and_the_same_seed_the_same_run() {
    let a = run_p2("cu_new", "5");
    let b = run_p2("cu_new", "6");
    let again = run_p2("cu_new", "5");
    let counts = |v: &serde_json::Value| {
        (
            v["rounds"].clone(),
            v["cost"].clone(),
            v["comm_cost"].clone(),
            v["rounds_lower_bound"].clone(),
            v["cost_lower_bound"].clone(),
        )
    };
    assert_eq!(counts(&a), counts(&again));
    assert_ne!(counts(&a), counts(&b), "{a} / {b}");
    // The maze of seed 6 is another maze: `maze` prints the one `run` explores.
    let maze = |seed: &str| {
        bin()
            .args(["maze", "--seed", seed, "--agents", "4"])
            .output()
            .unwrap()
            .stdout
    };
    assert_ne!(maze("5"), maze("6"));
    // The text output names the model and its counts.
    let out = bin()
        .args(["run", "--model", "p2", "--seed", "5"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{out:?}");
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.lines().next().unwrap().contains("p2 model"), "{text}");
    let comm = a["comm_cost"].as_u64().unwrap().to_string();
    assert!(
        text.lines()
            .any(|l| l.starts_with("comm_cost") && l.contains(&comm)),
        "{text}"
    );
    assert!(!text.contains("trace checksum"), "{text}");
}

#[test]
fn a_scenario_replays_under_p2_on_its_maze_and_starts() {
    let dir = std::env::temp_dir().join(format!("mazeswarm-p2-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("s.json");
    let scenario = bin()
        .args(["maze", "--seed", "5", "--agents", "4", "--method", "nf"])
        .output()
        .unwrap();
    assert!(scenario.status.success());
    std::fs::write(&file, &scenario.stdout).unwrap();
    let f = file.to_str().unwrap();
    let replayed = json(&["replay", "--model", "p2", f]);
    assert_eq!(replayed["model"], "p2");
    assert_eq!(replayed["method"], "nf");
    assert!(replayed.get("trace").is_none() && replayed.get("name").is_some());
    // The scenario's maze and starts are those `run --seed 5` explores: the same lower bound.
    let run = run_p2("nf", "5");
    for k in ["rounds_lower_bound", "cost_lower_bound"] {
        assert_eq!(replayed[k], run[k], "{k}");
    }
    // And our model on the same file is another run.
    let ours = json(&["replay", f]);
    assert!(ours.get("model").is_none() && ours.get("trace").is_some());
    for (args, needle) in [
        (
            vec!["--decentralized"],
            "radio flags do not work with --model p2",
        ),
        (
            vec!["--comm-range", "3"],
            "radio flags do not work with --model p2",
        ),
        (vec!["--render"], "--render does not work with --model p2"),
    ] {
        let out = bin()
            .args(["replay", "--model", "p2"])
            .args(&args)
            .arg(f)
            .output()
            .unwrap();
        one_line_error(&out, needle);
    }
    let out = bin().args(["replay", "--model", "p3", f]).output().unwrap();
    one_line_error(&out, "invalid value 'p3'");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn flags_that_mean_nothing_under_p2_are_refused() {
    for (args, needle) in [
        (vec!["--method", "cu_zone"], "not one of the paper's seven"),
        (vec!["--comm-range", "3"], "radio flags do not work"),
        (vec!["--decentralized"], "radio flags do not work"),
        (vec!["--zones"], "radio flags do not work"),
        (vec!["--fail", "0@3"], "--fail and --loss-prob"),
        (vec!["--loss-prob", "0.1"], "--fail and --loss-prob"),
        (vec!["--hedac-field", "f32"], "--hedac-field"),
        (vec!["--method-seed", "3"], "--method-seed"),
        (vec!["--energy", "move=1"], "--energy"),
        (vec!["--render"], "--render does not work"),
        (vec!["--gif", "/tmp/never.gif"], "--gif does not work"),
        (vec!["--obstacle-prob", "1.5"], "--obstacle-prob"),
        (vec!["--agents", "0"], "--agents"),
    ] {
        let out = bin()
            .args(["run", "--model", "p2"])
            .args(&args)
            .output()
            .unwrap();
        one_line_error(&out, needle);
    }
    let out = bin().args(["run", "--model", "p9"]).output().unwrap();
    one_line_error(&out, "invalid value 'p9'");
    assert!(!std::path::Path::new("/tmp/never.gif").exists());
    for (args, needle) in [
        (vec!["--model", "p2", "--methods", "cu_zone"], "cu_zone"),
        (vec!["--model", "p9"], "invalid value 'p9'"),
        (
            vec!["--preset", "paper2", "--methods", "cu_zone"],
            "the preset does not run it",
        ),
        (
            vec!["--preset", "paper2", "--sizes", "63"],
            "the preset's sizes",
        ),
        (vec!["--preset", "paper2", "--agents", "3"], "--agents"),
    ] {
        let out = bin().arg("sweep").args(&args).output().unwrap();
        one_line_error(&out, needle);
    }
}

/// The paired section's row of `report` for a group and method, split into cells.
fn paired_row(report: &str, head: &str) -> Vec<String> {
    let section = report
        .split("#### rangequarter against p2")
        .nth(1)
        .unwrap_or_else(|| panic!("no paired section in {report}"));
    let line = section
        .lines()
        .find(|l| l.starts_with(head))
        .unwrap_or_else(|| panic!("no row {head:?} in {section}"));
    line.trim_matches('|')
        .split('|')
        .map(|c| c.trim().to_owned())
        .collect()
}

#[test]
fn the_paper2_preset_writes_the_paired_comparison() {
    let dir = std::env::temp_dir().join(format!("mazeswarm-p2-sweep-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let out = bin()
        .args([
            "sweep",
            "--preset",
            "paper2",
            "--methods",
            "cu_new",
            "--sizes",
            "15",
            "--runs",
            "6",
            "--timing",
            "off",
            "--out",
        ])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(out.status.success(), "{out:?}");
    let cfg: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("sweep.json")).unwrap()).unwrap();
    assert_eq!(cfg["faults"][1]["p2"], true, "{cfg}");
    let runs = std::fs::read_to_string(dir.join("runs.csv")).unwrap();
    let p2_rows: Vec<&str> = runs.lines().filter(|l| l.contains(",p2,")).collect();
    assert_eq!(p2_rows.len(), 12 * 6, "12 groups x 6 runs");
    let report = std::fs::read_to_string(dir.join("report.md")).unwrap();
    assert!(report.contains("### The p2 model against the follow-up paper's table"));
    assert!(report.contains("### Against the follow-up paper"), "kept");
    // The paired row, recomputed from runs.csv: ours (rangequarter) - p2 on each run.
    let header: Vec<&str> = runs.lines().next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|&h| h == name).unwrap();
    let (agents, fault, run, rounds) = (col("agents"), col("fault"), col("run"), col("rounds"));
    let of = |f: &str| -> Vec<(u32, f64)> {
        runs.lines()
            .skip(1)
            .map(|l| l.split(',').collect::<Vec<_>>())
            .filter(|c| c[agents] == "6" && c[fault] == f && c[col("obstacle_prob")] == "0.85")
            .map(|c| (c[run].parse().unwrap(), c[rounds].parse().unwrap()))
            .collect()
    };
    let (ours, p2) = (of("rangequarter"), of("p2"));
    assert_eq!(ours.len(), 6);
    let diffs: Vec<f64> = ours
        .iter()
        .map(|(r, x)| x - p2.iter().find(|(s, _)| s == r).unwrap().1)
        .collect();
    let mean = diffs.iter().sum::<f64>() / 6.0;
    let sd = (diffs.iter().map(|d| (d - mean).powi(2)).sum::<f64>() / 5.0).sqrt();
    let row = paired_row(&report, "| 15x15 | 0.85 | 6 | cu_new vs CU-LVP |");
    assert_eq!(row[4], "6");
    let expect = format!("{:+.2} ± {:.2}", mean, sd / 6f64.sqrt());
    assert!(row[5].starts_with(&expect), "{} vs {expect}", row[5]);
    assert!(
        ["tie", "**better**", "**worse**"]
            .iter()
            .any(|v| row[5].ends_with(v)),
        "{}",
        row[5]
    );
    assert!(report.contains("Our cu_new under `rangequarter` against CU-LVP on the 10 rows"));
    // Each paired cell carries the Wilcoxon signed-rank p beside z.
    for cell in &row[5..9] {
        assert!(cell.contains(", W p "), "{cell}");
    }
    // cu_new alone: the paired tests against cu_new say there is nothing to pair, instead
    // of tables with a header and no row.
    let paired = report
        .split("## Paired tests against cu_new")
        .nth(1)
        .expect("the section");
    assert!(
        paired
            .trim_start()
            .starts_with("cu_new is the only method of this sweep"),
        "{paired}"
    );
    assert!(
        !report.contains("### rounds, all agent counts together"),
        "{report}"
    );
    // --model ours drops the preset's p2 runs.
    let _ = std::fs::remove_dir_all(&dir);
    let out = bin()
        .args([
            "sweep",
            "--preset",
            "paper2",
            "--model",
            "ours",
            "--methods",
            "nf",
            "--sizes",
            "15",
            "--runs",
            "1",
            "--timing",
            "off",
            "--out",
        ])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(out.status.success(), "{out:?}");
    let report = std::fs::read_to_string(dir.join("report.md")).unwrap();
    assert!(!report.contains("(p2)"), "{report}");
    assert!(
        !std::fs::read_to_string(dir.join("runs.csv"))
            .unwrap()
            .contains(",p2,")
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn sweep_model_p2_adds_the_p2_condition_beside_ours() {
    let dir = std::env::temp_dir().join(format!("mazeswarm-p2-model-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let out = bin()
        .args([
            "sweep",
            "--model",
            "p2",
            "--methods",
            "nf,hedac",
            "--sizes",
            "9",
            "--agents",
            "1,3",
            "--obstacle-probs",
            "0.85",
            "--runs",
            "2",
            "--comm-ranges",
            "2",
            "--timing",
            "off",
            "--out",
        ])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(out.status.success(), "{out:?}");
    let runs = std::fs::read_to_string(dir.join("runs.csv")).unwrap();
    // 2 methods x 2 groups x 2 runs under each of none, range2 and p2.
    assert_eq!(runs.lines().count(), 1 + 3 * 8);
    let report = std::fs::read_to_string(dir.join("report.md")).unwrap();
    assert!(report.contains("#### range2 against p2"), "{report}");
    // Every method is paired with the p2 model's same method, not only cu_new.
    for m in ["nf", "hedac"] {
        for a in [1, 3] {
            let head = format!("| 9x9 | 0.85 | {a} | {m} | 2 |");
            assert!(report.contains(&head), "{head} in {report}");
        }
    }
    // Two methods: the paired tests against cu_new are not there (no cu_new), and the
    // note for a lone baseline is not either.
    assert!(
        !report.contains("is the only method of this sweep"),
        "{report}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
