//! docs/metrics.md documents every key the binary prints and nothing else: the JSON line of
//! `run --json` (team, radio and `--model p2`) and `replay` (team, `--decentralized` and
//! `--model p2`), and the columns
//! of a sweep's `runs.csv`, `summary.csv` and `copeland.csv`. Both ways: a printed key the
//! document does not name fails, and so does a documented key that is never printed.

mod common;

use std::collections::BTreeSet;
use std::path::PathBuf;

use common::bin;

/// docs/metrics.md, from the repository.
fn doc() -> String {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../docs/metrics.md");
    std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// The lines of the section that starts at the heading `heading` (up to the next heading of
/// the same or a higher level).
fn section<'a>(doc: &'a str, heading: &str) -> Vec<&'a str> {
    let level = heading.chars().take_while(|&c| c == '#').count();
    let mut lines = doc.lines().skip_while(|l| l.trim_end() != heading);
    assert!(lines.next().is_some(), "docs/metrics.md has no {heading:?}");
    lines
        .take_while(|l| {
            let h = l.chars().take_while(|&c| c == '#').count();
            h == 0 || h > level || !l.starts_with('#')
        })
        .collect()
}

/// The rows of the Markdown tables in `lines` (header and rule left out), split into cells.
fn table_rows(lines: &[&str]) -> Vec<Vec<String>> {
    let mut rows = Vec::new();
    let mut prev_was_table = false;
    for l in lines {
        let t = l.trim();
        if !t.starts_with('|') {
            prev_was_table = false;
            continue;
        }
        let cells: Vec<String> = t
            .trim_matches('|')
            .split('|')
            .map(|c| c.trim().to_owned())
            .collect();
        let is_rule = cells.iter().all(|c| c.chars().all(|ch| "-: ".contains(ch)));
        // The first row of a table is its header.
        if prev_was_table && !is_rule {
            rows.push(cells);
        }
        prev_was_table = true;
    }
    // Header rows were skipped by `prev_was_table`, rules here.
    rows
}

/// The `backticked` names in a table cell.
fn names(cell: &str) -> Vec<String> {
    cell.split('`')
        .skip(1)
        .step_by(2)
        .map(str::to_owned)
        .collect()
}

/// The keys of a JSON object, nested objects' keys as `outer.inner`.
fn keys(v: &serde_json::Value, prefix: &str, out: &mut BTreeSet<String>) {
    if let Some(obj) = v.as_object() {
        for (k, v) in obj {
            let name = format!("{prefix}{k}");
            if v.is_object() {
                keys(v, &format!("{name}."), out);
            } else {
                out.insert(name);
            }
        }
    }
}

fn json_keys(args: &[&str]) -> BTreeSet<String> {
    let out = bin().args(args).output().unwrap();
    assert!(out.status.success(), "{args:?}: {out:?}");
    let text = String::from_utf8(out.stdout).unwrap();
    let v: serde_json::Value = serde_json::from_str(text.trim()).unwrap();
    let mut k = BTreeSet::new();
    keys(&v, "", &mut k);
    k
}

fn golden(name: &str) -> String {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../data/reference/golden")
        .join(name)
        .display()
        .to_string()
}

#[test]
fn every_json_key_is_documented_and_every_documented_key_is_printed() {
    let cu_new = golden("cu_new-15x15-p0.15-a4-101-0005.json");
    // The outputs, in the order of the columns of the document's table after the field.
    let outputs: [(&str, Vec<&str>); 6] = [
        ("run --json", vec!["run", "--json", "--size", "9"]),
        (
            "run --json --comm-range R",
            vec!["run", "--json", "--size", "9", "--comm-range", "3"],
        ),
        ("replay", vec!["replay", &cu_new]),
        (
            "replay --decentralized",
            vec!["replay", "--decentralized", &cu_new],
        ),
        (
            "run --json --model p2",
            vec!["run", "--json", "--size", "9", "--model", "p2"],
        ),
        (
            "replay --model p2",
            vec!["replay", "--model", "p2", &cu_new],
        ),
    ];
    let doc = doc();
    let rows = table_rows(&section(
        &doc,
        "## 3. The JSON line of `replay` and `run --json`",
    ));
    assert!(rows.len() > 10, "{rows:?}");
    let mut documented = BTreeSet::new();
    let mut problems = Vec::new();
    for (i, (what, args)) in outputs.iter().enumerate() {
        let printed = json_keys(args);
        for row in &rows {
            let presence = row.get(i + 1).map_or("", String::as_str);
            for k in names(&row[0]) {
                documented.insert(k.clone());
                let is_printed = printed.contains(&k);
                if presence.starts_with("yes") && !is_printed {
                    problems.push(format!("{what}: documented `{k}` is not printed"));
                }
                if presence.starts_with("no") && is_printed {
                    problems.push(format!("{what}: `{k}` is printed, documented as absent"));
                }
            }
        }
        for k in &printed {
            if !rows.iter().any(|r| names(&r[0]).contains(k)) {
                problems.push(format!("{what}: `{k}` is printed but not documented"));
            }
        }
    }
    // Each documented key is printed by some output: a "goal-based methods" key by the
    // cu_new replay, a "with `--presume oracle`" one by this run.
    let presume = [
        "run",
        "--json",
        "--size",
        "9",
        "--comm-range",
        "3",
        "--presume",
        "oracle",
    ];
    let all: BTreeSet<String> = outputs
        .iter()
        .map(|(_, a)| a.as_slice())
        .chain([presume.as_slice()])
        .flat_map(json_keys)
        .collect();
    for k in documented.difference(&all) {
        problems.push(format!(
            "documented `{k}` is printed by none of the outputs"
        ));
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

/// The documented columns of the CSV file whose section starts at `heading`.
fn documented_columns(doc: &str, heading: &str) -> Vec<String> {
    table_rows(&section(doc, heading))
        .iter()
        .flat_map(|r| names(&r[0]))
        .collect()
}

#[test]
fn every_csv_column_is_documented_and_every_documented_column_is_written() {
    let dir = std::env::temp_dir().join(format!("mazeswarm-metrics-doc-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let out = bin()
        .args([
            "sweep",
            "--methods",
            "cu_new,nf",
            "--sizes",
            "7",
            "--agents",
            "1,2",
            "--runs",
            "2",
            "--comm-ranges",
            "3",
            "--fail-rounds",
            "3",
            "--model",
            "p2",
            "--out",
        ])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(out.status.success(), "{out:?}");
    let doc = doc();
    let mut problems = Vec::new();
    for (file, heading) in [
        ("runs.csv", "### `runs.csv`: one row per exploration"),
        (
            "summary.csv",
            "### `summary.csv`: one row per variant, group and metric",
        ),
        ("copeland.csv", "### `copeland.csv`: Copeland points"),
    ] {
        let text = std::fs::read_to_string(dir.join(file)).unwrap();
        let header: BTreeSet<String> = text
            .lines()
            .next()
            .unwrap_or_default()
            .split(',')
            .map(str::to_owned)
            .collect();
        let documented: BTreeSet<String> = documented_columns(&doc, heading).into_iter().collect();
        for c in header.difference(&documented) {
            problems.push(format!(
                "{file}: column `{c}` is written but not documented"
            ));
        }
        for c in documented.difference(&header) {
            problems.push(format!("{file}: documented column `{c}` is not written"));
        }
    }
    // The metrics of summary.csv and copeland.csv: the values of their `metric` column, as
    // the document lists them in the row of that column.
    for (file, heading, column) in [
        (
            "summary.csv",
            "### `summary.csv`: one row per variant, group and metric",
            5,
        ),
        ("copeland.csv", "### `copeland.csv`: Copeland points", 0),
    ] {
        let text = std::fs::read_to_string(dir.join(file)).unwrap();
        let written: BTreeSet<String> = text
            .lines()
            .skip(1)
            .filter_map(|l| l.split(',').nth(column).map(str::to_owned))
            .collect();
        let rows = table_rows(&section(&doc, heading));
        let documented: BTreeSet<String> = rows
            .iter()
            .find(|r| names(&r[0]) == ["metric"])
            .map(|r| names(&r[1]).into_iter().collect())
            .unwrap_or_default();
        for m in written.difference(&documented) {
            problems.push(format!(
                "{file}: metric `{m}` is written but not documented"
            ));
        }
        for m in documented.difference(&written) {
            problems.push(format!("{file}: documented metric `{m}` is not written"));
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}
