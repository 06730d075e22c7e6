//! `cargo xtask ci`: every check, all run, all failures reported together.

use crate::util::{Failures, cargo, ensure_component, root, step};

pub fn run(args: &[String]) -> Result<(), Failures> {
    let mut failures = Failures::new();
    for c in ["rustfmt", "clippy"] {
        if let Err(e) = ensure_component(c) {
            failures.push(format!("component {c}: {e}"));
        }
    }
    let r = root();
    step(
        &mut failures,
        "cargo fmt --check",
        cargo()
            .current_dir(&r)
            .args(["fmt", "--all", "--", "--check"]),
    );
    step(
        &mut failures,
        "cargo clippy (warnings denied)",
        cargo().current_dir(&r).args([
            "clippy",
            "--workspace",
            "--all-targets",
            "--",
            "-D",
            "warnings",
        ]),
    );
    step(
        &mut failures,
        "cargo test",
        cargo().current_dir(&r).args(["test", "--workspace"]),
    );
    step(
        &mut failures,
        "cargo doc",
        cargo()
            .current_dir(&r)
            .args(["doc", "--workspace", "--no-deps"])
            .env("RUSTDOCFLAGS", "-D warnings"),
    );
    for (name, sub) in [
        (
            "nostd",
            crate::nostd::run as fn(&[String]) -> Result<(), Failures>,
        ),
        ("qemu", crate::qemu::run),
        ("mem", crate::mem::run),
    ] {
        eprintln!("\n==> xtask {name}");
        if let Err(f) = sub(args) {
            failures.extend(f.into_iter().map(|f| format!("{name}: {f}")));
        }
    }
    if failures.is_empty() {
        eprintln!("\nxtask ci: all checks passed");
        Ok(())
    } else {
        Err(failures)
    }
}
