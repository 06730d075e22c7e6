//! Nearest frontier on 15x15 mazes with up to 10 agents.
#![cfg_attr(target_os = "none", no_std)]
#![cfg_attr(target_os = "none", no_main)]

#[cfg(target_os = "none")]
use mazeswarm_core::methods::Nf;
#[cfg(target_os = "none")]
use mazeswarm_firmware_example::{board, suite};

#[cfg(target_os = "none")]
#[cortex_m_rt::entry]
fn main() -> ! {
    board::run_suite::<225, 10, u8, _>("nf", "-", &suite::CASES_15, || Nf)
}

/// On the host this binary only says where it runs.
#[cfg(not(target_os = "none"))]
fn main() {
    eprintln!(
        "nf is Cortex-M firmware: from firmware-example/, run `cargo run --release --bin nf` (QEMU)"
    );
    std::process::exit(2);
}
