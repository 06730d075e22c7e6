//! HEDAC with an f32 field (no double-precision FPU on small cores) on 15x15 mazes with up
//! to 10 agents.
#![cfg_attr(target_os = "none", no_std)]
#![cfg_attr(target_os = "none", no_main)]

#[cfg(target_os = "none")]
use mazeswarm_core::methods::Hedac;
#[cfg(target_os = "none")]
use mazeswarm_firmware_example::{board, suite};

#[cfg(target_os = "none")]
#[cortex_m_rt::entry]
fn main() -> ! {
    board::run_suite::<225, 10, u8, _>("hedac", "f32", &suite::CASES_15, || {
        Hedac::<f32, 225>::new(10.0, 100)
    })
}

/// On the host this binary only says where it runs.
#[cfg(not(target_os = "none"))]
fn main() {
    eprintln!(
        "hedac is Cortex-M firmware: from firmware-example/, run `cargo run --release --bin hedac` (QEMU)"
    );
    std::process::exit(2);
}
