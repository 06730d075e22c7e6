//! Board support for the LM3S6965 (Cortex-M3) under QEMU: semihosting output and exit,
//! SysTick as a clock (exactly repeatable with `-icount`), the painted-stack high-water
//! mark, and the panic handler.

use core::sync::atomic::{AtomicU32, Ordering};

use cortex_m::peripheral::SYST;
use cortex_m::peripheral::syst::SystClkSource;
use cortex_m_rt::exception;
use cortex_m_semihosting::{debug, hprintln};
use mazeswarm_core::Method;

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

/// Runs every case with a fresh method from `make`, prints one line per case, then the
/// memory figures, and exits (success only if every case was explored).
pub fn run_suite<const CELLS: usize, const AGENTS: usize, M: Method<CELLS, AGENTS>>(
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
    for case in cases {
        match run_case::<CELLS, AGENTS, M>(case, make(), &mut ticks) {
            Ok(o) => {
                hprintln!(
                    "run binary={} method={} field={} size={} p={} agents={} seed={} rounds={} cost={} stopped={} checksum={:#018x} steps={} ticks={} blinks={}",
                    name,
                    Method::<CELLS, AGENTS>::name(&make()),
                    field,
                    case.size,
                    case.p,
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
                hprintln!("error: case {:?}: {:?}", case, e);
                ok = false;
            }
        }
    }
    let (used, total) = stack_usage();
    hprintln!(
        "mem binary={} cells={} agents={} explorer_bytes={} grid_bytes={} stack_used={} stack_total={}",
        name,
        CELLS,
        AGENTS,
        core::mem::size_of::<mazeswarm_core::Explorer<CELLS, AGENTS, M>>(),
        core::mem::size_of::<mazeswarm_core::Grid<CELLS>>(),
        used,
        total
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

#[panic_handler]
fn panic(info: &core::panic::PanicInfo) -> ! {
    hprintln!("panic: {}", info);
    exit(false)
}
