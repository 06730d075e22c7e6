//! Board support for the LM3S6965 (Cortex-M3) under QEMU: semihosting output and exit,
//! SysTick as a clock (exactly repeatable with `-icount`), the painted-stack high-water
//! mark, and the panic handler.

use core::sync::atomic::{AtomicU32, Ordering};

use cortex_m::peripheral::SYST;
use cortex_m::peripheral::syst::SystClkSource;
use cortex_m_rt::exception;
use cortex_m_semihosting::{debug, hprintln};
use mazeswarm_core::Method;
use mazeswarm_core::search::Layout;

use crate::suite::{Case, run_case};

static WRAPS: AtomicU32 = AtomicU32::new(0);
const RELOAD: u32 = 0x00FF_FFFF;

#[exception]
fn SysTick() {
    WRAPS.fetch_add(1, Ordering::Relaxed);
}

/// Starts SysTick as a free-running 24-bit counter extended by its wrap interrupt.
pub fn start_clock(mut syst: SYST) {
    syst.set_clock_source(SystClkSource::Core);
    syst.set_reload(RELOAD);
    syst.clear_current();
    syst.enable_interrupt();
    syst.enable_counter();
    // The cleared counter reads 0 until its first reload, which raises no wrap interrupt.
    while SYST::get_current() == 0 {}
}

/// SysTick ticks since [`start_clock`].
pub fn ticks() -> u64 {
    loop {
        let w = WRAPS.load(Ordering::Relaxed);
        let current = SYST::get_current();
        if WRAPS.load(Ordering::Relaxed) == w {
            return (u64::from(w) << 24) | u64::from(RELOAD - current);
        }
    }
}

/// `(used, total)` bytes of the stack: cortex-m-rt's `paint-stack` fills everything between
/// the end of static data and the top of RAM with `0xCCCCCCCC` at reset; the lowest word that
/// no longer holds it marks the deepest the stack has been.
pub fn stack_usage() -> (usize, usize) {
    unsafe extern "C" {
        static _stack_end: u32;
        static _stack_start: u32;
    }
    let end = (&raw const _stack_end) as usize;
    let start = (&raw const _stack_start) as usize;
    let mut addr = end;
    while addr < start {
        // SAFETY: `addr` is word-aligned and lies in RAM between the linker's `_stack_end` and
        // `_stack_start`, which is mapped, readable memory owned by the stack.
        let v = unsafe { core::ptr::read_volatile(addr as *const u32) };
        if v != cortex_m_rt::STACK_PAINT_VALUE {
            break;
        }
        addr += 4;
    }
    (start - addr, start - end)
}

/// The board's [`StackProbe`](crate::suite::StackProbe): paints the free stack again below
/// the caller's frame, then finds the lowest word no longer painted. Both methods are inlined
/// into the caller, so the stack pointer they read is the caller's own, the one the planner's
/// calls start from.
#[derive(Debug)]
pub struct PlannerStack {
    base: usize,
    /// The whole stack's high-water mark when the probe repainted it (which erases it).
    used_before: usize,
}

impl PlannerStack {
    /// A probe that has not marked yet (its depth is 0).
    pub const fn new() -> Self {
        PlannerStack {
            base: 0,
            used_before: 0,
        }
    }
}

impl Default for PlannerStack {
    fn default() -> Self {
        Self::new()
    }
}

impl crate::suite::StackProbe for PlannerStack {
    #[inline(always)]
    fn mark(&mut self) {
        unsafe extern "C" {
            static _stack_end: u32;
        }
        let end = (&raw const _stack_end) as usize;
        self.used_before = stack_usage().0;
        // With interrupts off, nothing lives below the stack pointer while it is painted.
        cortex_m::interrupt::free(|_| {
            let sp = cortex_m::register::msp::read() as usize;
            let mut addr = end;
            while addr + 4 <= sp {
                // SAFETY: `addr` is word-aligned and lies between the linker's `_stack_end`
                // and the stack pointer: stack memory that no frame uses now, and no
                // interrupt can until `free` returns.
                unsafe {
                    core::ptr::write_volatile(addr as *mut u32, cortex_m_rt::STACK_PAINT_VALUE)
                };
                addr += 4;
            }
            self.base = sp;
        });
    }

    #[inline(always)]
    fn depth(&mut self) -> usize {
        unsafe extern "C" {
            static _stack_end: u32;
        }
        let end = (&raw const _stack_end) as usize;
        let mut addr = end;
        while addr < self.base {
            // SAFETY: as in `stack_usage`: word-aligned stack memory, mapped and readable.
            let v = unsafe { core::ptr::read_volatile(addr as *const u32) };
            if v != cortex_m_rt::STACK_PAINT_VALUE {
                break;
            }
            addr += 4;
        }
        self.base.saturating_sub(addr)
    }
}

/// Ends the QEMU run: status 0 if `ok`, 1 otherwise (all semihosting can say).
pub fn exit(ok: bool) -> ! {
    debug::exit(if ok {
        debug::EXIT_SUCCESS
    } else {
        debug::EXIT_FAILURE
    });
    loop {
        cortex_m::asm::wfi();
    }
}

/// A probability printed as `{}` prints it (`0.85`, `0.5`, `1`) for values with at most three
/// decimals, with integer formatting only: `core`'s float formatting would link about 50
/// panic call sites (`cargo xtask mem` counts them) into a firmware that has no other use
/// for it.
struct Decimal(f64);

impl core::fmt::Display for Decimal {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        // Saturating casts: no panic for any value (negative ones print as 0).
        let milli = (self.0 * 1000.0 + 0.5) as u64;
        let (int, frac) = (milli / 1000, milli % 1000);
        write!(f, "{int}")?;
        match frac {
            0 => Ok(()),
            _ if frac % 100 == 0 => write!(f, ".{}", frac / 100),
            _ if frac % 10 == 0 => write!(f, ".{:02}", frac / 10),
            _ => write!(f, ".{frac:03}"),
        }
    }
}

/// Runs every case with a fresh method from `make`, prints one line per case, then the
/// memory figures, and exits (success only if every case was explored).
pub fn run_suite<const CELLS: usize, const AGENTS: usize, S: Layout, M: Method<AGENTS, S>>(
    name: &str,
    field: &str,
    cases: &[Case],
    make: impl Fn() -> M,
) -> ! {
    let Some(p) = cortex_m::Peripherals::take() else {
        hprintln!("error: peripherals already taken");
        exit(false)
    };
    start_clock(p.SYST);
    // Calibration: cortex_m::asm::delay(n) executes about n instructions on a Cortex-M3.
    let t0 = ticks();
    cortex_m::asm::delay(4_000_000);
    let t1 = ticks();
    hprintln!("calibration delay_instructions=4000000 ticks={}", t1 - t0);
    let mut ok = true;
    let (mut planner_stack, mut deepest) = (0, 0);
    for case in cases {
        let mut probe = PlannerStack::new();
        let outcome = run_case::<CELLS, AGENTS, S, M>(case, &make, &mut ticks, &mut probe);
        // The probe repainted the stack: keep the high-water mark it erased.
        deepest = deepest.max(probe.used_before);
        match outcome {
            Ok(o) => {
                planner_stack = planner_stack.max(o.planner_stack);
                hprintln!(
                    "run binary={} method={} field={} size={} p={} agents={} seed={} rounds={} cost={} stopped={} checksum={:#018x} steps={} ticks={} blinks={}",
                    name,
                    o.method,
                    field,
                    case.size,
                    Decimal(case.p),
                    case.agents,
                    case.seed,
                    o.rounds,
                    o.cost,
                    o.stop.name(),
                    o.checksum,
                    o.steps,
                    o.ticks,
                    o.blinks
                );
                ok &= o.stop == mazeswarm_core::StopReason::Explored;
            }
            Err(e) => {
                // Without the error's Debug form: its values would link float formatting.
                let why = match e {
                    crate::suite::CaseError::Setup(_) => "the planner refused the setup",
                    crate::suite::CaseError::Fleet(_) => "the simulated fleet failed",
                };
                hprintln!(
                    "error: case size={} p={} agents={} seed={}: {}",
                    case.size,
                    Decimal(case.p),
                    case.agents,
                    case.seed,
                    why
                );
                ok = false;
            }
        }
    }
    let (used, total) = stack_usage();
    let used = used.max(deepest);
    hprintln!(
        "mem binary={} cells={} agents={} explorer_bytes={} grid_bytes={} stack_used={} stack_total={} planner_stack={}",
        name,
        CELLS,
        AGENTS,
        core::mem::size_of::<mazeswarm_core::Explorer<CELLS, AGENTS, M, S>>(),
        core::mem::size_of::<mazeswarm_core::Grid<CELLS>>(),
        used,
        total,
        planner_stack
    );
    hprintln!("done {}", if ok { "ok" } else { "failed" });
    exit(ok)
}

/// Prints `size_of` of the planner (an `Explorer` with each method) for the capacities the
/// firmware supports, as compiled for this target.
pub fn print_sizes() {
    use mazeswarm_core::Explorer;
    use mazeswarm_core::methods::{CuBso, CuJgr, CuMnm, CuNew, FloodFill, Hedac, Nf};
    use rand_xoshiro::Xoshiro256PlusPlus;
    macro_rules! sizes {
        ($c:literal, $a:literal) => {
            hprintln!(
                "size cells={} agents={} cu_new={} nf={} cu_mnm={} cu_jgr={} cu_bso={} flood_fill={} hedac_f32={} hedac_f64={} hedac_fixed={} grid={}",
                $c,
                $a,
                core::mem::size_of::<Explorer<$c, $a, CuNew>>(),
                core::mem::size_of::<Explorer<$c, $a, Nf>>(),
                core::mem::size_of::<Explorer<$c, $a, CuMnm<Xoshiro256PlusPlus>>>(),
                core::mem::size_of::<Explorer<$c, $a, CuJgr>>(),
                core::mem::size_of::<Explorer<$c, $a, CuBso<$c, $a>>>(),
                core::mem::size_of::<Explorer<$c, $a, FloodFill>>(),
                core::mem::size_of::<Explorer<$c, $a, Hedac<f32, $c>>>(),
                core::mem::size_of::<Explorer<$c, $a, Hedac<f64, $c>>>(),
                core::mem::size_of::<Explorer<$c, $a, Hedac<fixed::types::I16F16, $c>>>(),
                core::mem::size_of::<mazeswarm_core::Grid<$c>>()
            );
        };
    }
    sizes!(225, 10);
    sizes!(1024, 8);
    sizes!(4096, 16);
}

/// UART0 of the LM3S6965 (PL011-compatible, at 0x4000_C000), polled: the robot binary's
/// serial port. On QEMU it is the machine's first `-serial` character device; on an
/// EK-LM3S6965 board it is PA0 (U0Rx) and PA1 (U0Tx), through the board's USB debug port.
#[derive(Debug)]
pub struct Uart0 {
    _private: (),
}

const UART0: usize = 0x4000_C000;
const UART_DR: usize = UART0;
const UART_FR: usize = UART0 + 0x18;
const UART_LCRH: usize = UART0 + 0x2C;
const UART_CTL: usize = UART0 + 0x30;
const FR_RXFE: u32 = 1 << 4;
const FR_TXFF: u32 = 1 << 5;
const FR_BUSY: u32 = 1 << 3;
const UART_IM: usize = UART0 + 0x38;
/// Receive and receive-timeout interrupts.
const IM_RX: u32 = (1 << 4) | (1 << 6);
/// UART0's interrupt number on the LM3S6965.
const UART0_IRQ: i16 = 5;
/// NVIC interrupt set-enable register 0.
const NVIC_ISER0: usize = 0xE000_E100;
/// System control: run-mode clock gating of UART0 (RCGC1 bit 0) and GPIO port A (RCGC2 bit 0).
const RCGC1: usize = 0x400F_E104;
const RCGC2: usize = 0x400F_E108;

fn read_reg(addr: usize) -> u32 {
    // SAFETY: `addr` is one of the UART0 or system-control registers above, which are
    // mapped, word-aligned device registers of the LM3S6965; reading them has no side effect
    // beyond the UART's own (DR pops the receive FIFO, as intended).
    unsafe { core::ptr::read_volatile(addr as *const u32) }
}

fn write_reg(addr: usize, v: u32) {
    // SAFETY: as in `read_reg`; `Uart0` is created once (`Uart0::take`), so no other code
    // writes these registers concurrently.
    unsafe { core::ptr::write_volatile(addr as *mut u32, v) }
}

impl Uart0 {
    /// Clocks and enables UART0 (8N1, FIFOs on; the baud rate divisors are left at their
    /// reset values, which QEMU ignores: set IBRD/FBRD for a real board). `None` after the
    /// first call.
    pub fn take() -> Option<Uart0> {
        static TAKEN: core::sync::atomic::AtomicBool = core::sync::atomic::AtomicBool::new(false);
        if TAKEN.swap(true, Ordering::Relaxed) {
            return None;
        }
        write_reg(RCGC1, read_reg(RCGC1) | 1);
        write_reg(RCGC2, read_reg(RCGC2) | 1);
        write_reg(UART_CTL, 0);
        // WLEN = 8 bits, FIFOs enabled.
        write_reg(UART_LCRH, (0b11 << 5) | (1 << 4));
        // UARTEN, TXE, RXE.
        write_reg(UART_CTL, 1 | (1 << 8) | (1 << 9));
        // Its interrupt only wakes the core from `wfi` while a read waits (see `read`).
        write_reg(UART_IM, 0);
        write_reg(NVIC_ISER0, 1 << UART0_IRQ);
        Some(Uart0 { _private: () })
    }
}

impl embedded_io::ErrorType for Uart0 {
    type Error = core::convert::Infallible;
}

impl embedded_io::Read for Uart0 {
    /// Blocks until at least one byte has arrived, then takes what the FIFO holds. While
    /// nothing has arrived the core sleeps (`wfi`) until the UART's receive interrupt, so an
    /// emulated robot waiting for its body costs its host no CPU.
    fn read(&mut self, buf: &mut [u8]) -> Result<usize, Self::Error> {
        if buf.is_empty() {
            return Ok(0);
        }
        while read_reg(UART_FR) & FR_RXFE != 0 {
            // Interrupts off between the check and `wfi`, so a byte that arrives in between
            // still wakes the core (a pending interrupt ends `wfi` even while masked).
            cortex_m::interrupt::disable();
            write_reg(UART_IM, IM_RX);
            if read_reg(UART_FR) & FR_RXFE != 0 {
                cortex_m::asm::wfi();
            }
            // SAFETY: re-enables the interrupts disabled above; no critical section of this
            // program spans this point.
            unsafe { cortex_m::interrupt::enable() };
        }
        let mut n = 0;
        for b in buf.iter_mut() {
            if read_reg(UART_FR) & FR_RXFE != 0 {
                break;
            }
            *b = read_reg(UART_DR) as u8;
            n += 1;
        }
        Ok(n)
    }
}

impl embedded_io::Write for Uart0 {
    fn write(&mut self, buf: &[u8]) -> Result<usize, Self::Error> {
        for &b in buf {
            while read_reg(UART_FR) & FR_TXFF != 0 {}
            write_reg(UART_DR, u32::from(b));
        }
        Ok(buf.len())
    }

    fn flush(&mut self) -> Result<(), Self::Error> {
        while read_reg(UART_FR) & FR_BUSY != 0 {}
        Ok(())
    }
}

/// The board's [`Meter`](crate::node::Meter): SysTick and the painted stack.
#[derive(Debug)]
pub struct BoardMeter {
    calibration: u32,
}

impl BoardMeter {
    /// Times `cortex_m::asm::delay(4_000_000)` (about 4,000,000 instructions on a
    /// Cortex-M3) on the clock started by [`start_clock`].
    pub fn calibrated() -> Self {
        let t0 = ticks();
        cortex_m::asm::delay(4_000_000);
        let t1 = ticks();
        BoardMeter {
            calibration: u32::try_from(t1 - t0).unwrap_or(u32::MAX),
        }
    }
}

impl crate::node::Meter for BoardMeter {
    fn ticks(&mut self) -> u64 {
        ticks()
    }

    fn calibration(&mut self) -> u32 {
        self.calibration
    }

    fn stack_used(&mut self) -> u32 {
        stack_usage().0 as u32
    }
}

/// Every interrupt without a handler of its own. UART0's masks its receive interrupt again
/// (`Uart0::read` unmasks it before it sleeps); any other has nothing to do.
#[exception]
unsafe fn DefaultHandler(irqn: i16) {
    if irqn == UART0_IRQ {
        write_reg(UART_IM, 0);
    }
}

#[panic_handler]
fn panic(info: &core::panic::PanicInfo) -> ! {
    hprintln!("panic: {}", info);
    exit(false)
}
