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
    // The firmware example is its own workspace: format, clippy for its target, and the
    // host tests of its robot layer (mock embedded-hal devices).
    let fw = r.join("firmware-example");
    step(
        &mut failures,
        "firmware: cargo fmt --check",
        cargo().current_dir(&fw).args(["fmt", "--", "--check"]),
    );
    if let Err(e) = crate::util::ensure_target("thumbv7m-none-eabi") {
        failures.push(format!("target thumbv7m-none-eabi: {e}"));
    }
    step(
        &mut failures,
        "firmware: cargo clippy (thumbv7m-none-eabi, warnings denied)",
        cargo()
            .current_dir(&fw)
            .args(["clippy", "--release", "--", "-D", "warnings"]),
    );
    match crate::util::host_triple() {
        Ok(host) => {
            step(
                &mut failures,
                "firmware: host tests of the robot layer",
                cargo()
                    .current_dir(&fw)
                    .args(["test", "--target", &host, "--lib", "--tests"]),
            );
        }
        Err(e) => failures.push(e),
    }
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
