//! cu_new on 15x15 mazes with up to 10 agents (the 4 KiB configuration), and the planner's
//! sizes for every method and supported capacity.
#![cfg_attr(target_os = "none", no_std)]
#![cfg_attr(target_os = "none", no_main)]

#[cfg(target_os = "none")]
use mazeswarm_core::methods::CuNew;
#[cfg(target_os = "none")]
use mazeswarm_firmware_example::{board, suite};

#[cfg(target_os = "none")]
#[cortex_m_rt::entry]
fn main() -> ! {
    board::print_sizes();
    board::run_suite::<225, 10, u8, _>("cu_new", "-", &suite::CASES_15, CuNew::default)
}

/// On the host this binary only says where it runs.
#[cfg(not(target_os = "none"))]
fn main() {
    eprintln!(
        "cu_new is Cortex-M firmware: from firmware-example/, run `cargo run --release --bin cu_new` (QEMU)"
    );
    std::process::exit(2);
}
