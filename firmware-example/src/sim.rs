//! A simulated maze behind the robot traits: each robot's sensor reads the true grid from the
//! robot's position, its drive moves that position (and refuses to enter a wall). Used on
//! QEMU, where there are no real robots, and by the host tests.

use core::cell::Cell as Shared;
use core::convert::Infallible;

use embedded_hal::delay::DelayNs;
use embedded_hal::digital::{ErrorType as PinErrorType, OutputPin};
use mazeswarm_core::grid::{Cell, Dir, Grid};
use mazeswarm_core::sense::free_run;

use crate::robot::{Drive, ErrorKind, ErrorType, RangeSensor};

/// A robot's position, shared by its simulated sensor and drive.
pub type Position = Shared<Cell>;

/// A range sensor reading the true maze from the robot's position.
#[derive(Debug)]
pub struct SimSensor<'a, const CELLS: usize> {
    world: &'a Grid<CELLS>,
    pos: &'a Position,
}

impl<'a, const CELLS: usize> SimSensor<'a, CELLS> {
    /// A sensor on the robot at `pos`.
    pub fn new(world: &'a Grid<CELLS>, pos: &'a Position) -> Self {
        SimSensor { world, pos }
    }
}

impl<const CELLS: usize> ErrorType for SimSensor<'_, CELLS> {
    type Error = Infallible;
}

impl<const CELLS: usize> RangeSensor for SimSensor<'_, CELLS> {
    fn free_cells(&mut self, dir: Dir, max: u8) -> Result<u8, Infallible> {
        Ok(free_run(self.world, self.pos.get(), dir, max))
    }
}

/// A drive that moves the robot's position one cell, refusing walls and the edge.
#[derive(Debug)]
pub struct SimDrive<'a, const CELLS: usize> {
    world: &'a Grid<CELLS>,
    pos: &'a Position,
}

impl<'a, const CELLS: usize> SimDrive<'a, CELLS> {
    /// A drive for the robot at `pos`.
    pub fn new(world: &'a Grid<CELLS>, pos: &'a Position) -> Self {
        SimDrive { world, pos }
    }
}

impl<const CELLS: usize> ErrorType for SimDrive<'_, CELLS> {
    type Error = ErrorKind;
}

impl<const CELLS: usize> Drive for SimDrive<'_, CELLS> {
    fn step(&mut self, dir: Dir) -> Result<(), ErrorKind> {
        let next = self
            .world
            .dims()
            .step(self.pos.get(), dir)
            .ok_or(ErrorKind::Blocked)?;
        if !self.world.is_free(next) {
            return Err(ErrorKind::Blocked);
        }
        self.pos.set(next);
        Ok(())
    }
}

/// A status LED that only counts how often it was switched on.
#[derive(Debug, Default)]
pub struct SimLed {
    /// Times switched on.
    pub blinks: u32,
    /// Current state.
    pub on: bool,
}

impl PinErrorType for SimLed {
    type Error = Infallible;
}

impl OutputPin for SimLed {
    fn set_low(&mut self) -> Result<(), Infallible> {
        self.on = false;
        Ok(())
    }

    fn set_high(&mut self) -> Result<(), Infallible> {
        self.on = true;
        self.blinks += 1;
        Ok(())
    }
}

/// A delay that returns at once (simulated time), counting what it was asked to wait.
#[derive(Debug, Default)]
pub struct NoDelay {
    /// Nanoseconds asked for.
    pub asked_ns: u64,
}

impl DelayNs for NoDelay {
    fn delay_ns(&mut self, ns: u32) {
        self.asked_ns += u64::from(ns);
    }
}
