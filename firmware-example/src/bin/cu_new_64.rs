//! cu_new on 63x63 mazes with 16 agents: the 64x64 capacity (the 32 KiB configuration).
#![cfg_attr(target_os = "none", no_std)]
#![cfg_attr(target_os = "none", no_main)]

#[cfg(target_os = "none")]
use mazeswarm_core::methods::CuNew;
#[cfg(target_os = "none")]
use mazeswarm_firmware_example::{board, suite};

#[cfg(target_os = "none")]
#[cortex_m_rt::entry]
fn main() -> ! {
    board::run_suite::<4096, 16, u16, _>("cu_new_64", "-", &suite::CASES_63, CuNew::default)
}

/// On the host this binary only says where it runs.
#[cfg(not(target_os = "none"))]
fn main() {
    eprintln!(
        "cu_new_64 is Cortex-M firmware: from firmware-example/, run `cargo run --release --bin cu_new_64` (QEMU)"
    );
    std::process::exit(2);
}
