//! One robot's own planner (15x15 mazes, teams of up to 10) and radio link, served over
//! UART0 in core's serial protocol: the other end is the robot's body and radio (in `cargo
//! xtask hil`, the host playing the maze and the air). No semihosting: its control path is
//! the UART alone.
#![cfg_attr(target_os = "none", no_std)]
#![cfg_attr(target_os = "none", no_main)]

#[cfg(target_os = "none")]
use mazeswarm_firmware_example::{board, node};

#[cfg(target_os = "none")]
#[cortex_m_rt::entry]
fn main() -> ! {
    let Some(p) = cortex_m::Peripherals::take() else {
        board::exit(false)
    };
    board::start_clock(p.SYST);
    let Some(mut uart) = board::Uart0::take() else {
        board::exit(false)
    };
    // Returns only when the port fails, which UART0 never does: the host ends the run by
    // stopping the emulator.
    let _ = node::serve(&mut uart, &mut board::BoardMeter::calibrated());
    board::exit(false)
}

/// On the host this binary only says where it runs.
#[cfg(not(target_os = "none"))]
fn main() {
    eprintln!(
        "robot is Cortex-M firmware for hardware-in-the-loop runs: from the repository root, run `cargo xtask hil`"
    );
    std::process::exit(2);
}
