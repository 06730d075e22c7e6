//! # mazeswarm firmware example
//!
//! The mazeswarm planner on a Cortex-M, as a robot builder would start from it:
//!
//! - [`robot`]: the robot-facing side, written against `embedded-hal` 1.0 — a range sensor and
//!   a one-cell drive per robot, a status LED ([`OutputPin`](embedded_hal::digital::OutputPin))
//!   and pacing ([`DelayNs`](embedded_hal::delay::DelayNs)) — turned into the planner's
//!   [`World`](mazeswarm_core::World);
//! - [`sim`]: a simulated maze that implements those traits, for QEMU and for host tests;
//! - [`suite`]: the explorations every binary runs (the same seeds and settings `cargo xtask
//!   qemu` replays on the host), driven one agent at a time through the stepping API;
//! - [`node`]: the `robot` binary's control loop — one robot's own planner and radio link
//!   served over a serial port (`embedded-io`), for hardware-in-the-loop runs (`cargo xtask
//!   hil`) and real boards;
//! - `board` (Cortex-M only): semihosting output, SysTick timing, stack measurement, UART0,
//!   exit.
//!
//! Nothing is allocated: the planner, the maze and the robots live on the stack of `main`.
#![no_std]
#![deny(missing_docs)]

#[cfg(target_os = "none")]
pub mod board;
pub mod node;
pub mod robot;
pub mod sim;
pub mod suite;
