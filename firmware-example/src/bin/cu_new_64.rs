//! cu_new on 63x63 mazes with 16 agents: the 64x64 capacity (the 16 KiB configuration). Its
//! searches keep one `u16` per cell ([`Packed`]: the queue's entry and the distance modulo 3),
//! 8 KiB instead of the 16 KiB of `u16` distances and queue, and decide the same.
#![cfg_attr(target_os = "none", no_std)]
#![cfg_attr(target_os = "none", no_main)]

#[cfg(target_os = "none")]
use mazeswarm_core::methods::CuNew;
#[cfg(target_os = "none")]
use mazeswarm_core::search::Packed;
#[cfg(target_os = "none")]
use mazeswarm_firmware_example::{board, suite};

#[cfg(target_os = "none")]
#[cortex_m_rt::entry]
fn main() -> ! {
    board::run_suite::<4096, 16, Packed, _>("cu_new_64", "-", &suite::CASES_63, CuNew::default)
}

/// On the host this binary only says where it runs.
#[cfg(not(target_os = "none"))]
fn main() {
    eprintln!(
        "cu_new_64 is Cortex-M firmware: from firmware-example/, run `cargo run --release --bin cu_new_64` (QEMU)"
    );
    std::process::exit(2);
}
