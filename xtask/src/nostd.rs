//! `cargo xtask nostd`: the planner builds for microcontrollers without `std` or `alloc`.

use crate::util::{Failures, cargo, ensure_target, root, step};

/// The targets the core must build for: Cortex-M0+ (no FPU), Cortex-M4F, RISC-V RV32IMC.
pub const TARGETS: [&str; 3] = [
    "thumbv6m-none-eabi",
    "thumbv7em-none-eabihf",
    "riscv32imc-unknown-none-elf",
];

pub fn run(_args: &[String]) -> Result<(), Failures> {
    let mut failures = Failures::new();
    for t in TARGETS {
        if let Err(e) = ensure_target(t) {
            failures.push(format!("target {t}: {e}"));
            continue;
        }
        step(
            &mut failures,
            &format!("build mazeswarm-core for {t}"),
            cargo().current_dir(root()).args([
                "build",
                "--release",
                "-p",
                "mazeswarm-core",
                "--target",
                t,
            ]),
        );
    }
    if failures.is_empty() {
        Ok(())
    } else {
        Err(failures)
    }
}
