//! Not a robot: a binary that links a panic call site on purpose, for `cargo xtask mem`. Its
//! count of panic sites must find one here, or the count itself is broken, and the 0 it
//! reports for every other binary (each must link none) would prove nothing.
#![cfg_attr(target_os = "none", no_std)]
#![cfg_attr(target_os = "none", no_main)]

#[cfg(target_os = "none")]
#[cortex_m_rt::entry]
#[allow(
    clippy::indexing_slicing,
    reason = "the panic site this binary exists for: an index the compiler cannot check"
)]
fn main() -> ! {
    let table = [1u8, 2, 3, 4];
    let i = usize::from(core::hint::black_box(2u8));
    mazeswarm_firmware_example::board::exit(table[i] == 3)
}

/// On the host this binary only says where it runs.
#[cfg(not(target_os = "none"))]
fn main() {
    eprintln!("canary is Cortex-M firmware for `cargo xtask mem`'s panic-site count");
    std::process::exit(2);
}
