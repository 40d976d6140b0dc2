//! The batch on a Cortex-M4F (`thumbv7em-none-eabihf`, QEMU `mps2-an386`): output by
//! semihosting, instructions counted by SysTick under `-icount shift=10` (25 MHz SysTick,
//! 1024 ns per instruction: instructions = (ticks * 5 + 64) / 128), exit by semihosting.
//! The stack is metered by painting: before each fragment's window the [`STACK_WINDOW`]
//! bytes below the measuring function's stack pointer are filled with [`PAINT`], after it
//! the deepest word that no longer holds [`PAINT`] tells how far the pipeline call wrote.
#![no_std]
#![no_main]

use core::fmt::Write;
use cortex_m as _;
use cortex_m::peripheral::syst::SystClkSource;
use cortex_m::peripheral::SYST;
use cortex_m_rt::{entry, exception, ExceptionFrame};
use cortex_m_semihosting::{debug, hio};
use footprint_firmware::Counter;
#[cfg(not(feature = "intmath"))]
use footprint_firmware::Formats;

/// Bytes painted below the measuring function's stack pointer per fragment (a pipeline that
/// writes the lowest of them may have used more: the batch reports `overflow`).
const STACK_WINDOW: usize = 16 * 1024;
/// The paint: a word a pipeline is unlikely to store.
const PAINT: u32 = 0x5a7c_c0de;

extern "C" {
    /// The bottom of the stack region (cortex-m-rt's link.x: the end of .bss and the heap).
    static _stack_end: u32;
}

/// SysTick as a down-counter, reloaded before every window (24 bits: ~655k instructions),
/// and the stack meter: `top` is the measuring function's stack pointer.
struct SysTick {
    syst: SYST,
    top: usize,
}

impl Counter for SysTick {
    const COUNTS: bool = true;
    const METERS_STACK: bool = true;
    fn arm(&mut self) {
        self.syst.clear_current();
        let _ = self.syst.has_wrapped(); // reading COUNTFLAG clears it
    }
    #[inline(always)]
    fn read(&mut self) -> u32 {
        SYST::get_current()
    }
    fn instructions(&mut self, start: u32, end: u32) -> Option<u32> {
        if self.syst.has_wrapped() || end > start {
            return None;
        }
        Some(((start - end) * 5 + 64) / 128)
    }
    /// Inlined into the measuring function, so the stack pointer read is the one the
    /// pipeline is called with (its frame is fixed in its prologue; nothing is pushed in its
    /// body) and everything below it is free: no interrupt is enabled, and this code keeps
    /// its values in registers (LLVM never stores below the stack pointer on ARM).
    #[inline(always)]
    fn paint(&mut self) {
        let sp: usize;
        // SAFETY: reads the stack pointer, nothing else.
        unsafe { core::arch::asm!("mov {}, sp", out(reg) sp, options(nomem, nostack, preserves_flags)) };
        let bottom = core::ptr::addr_of!(_stack_end) as usize;
        self.top = sp & !3;
        if self.top < bottom + STACK_WINDOW {
            self.top = 0; // too little stack left to paint: stack_used reports overflow
            return;
        }
        let mut p = (self.top - STACK_WINDOW) as *mut u32;
        while (p as usize) < self.top {
            // SAFETY: a word-aligned address in the stack region below the stack pointer,
            // which holds nothing live (see above).
            unsafe {
                p.write_volatile(PAINT);
                p = p.add(1);
            }
        }
    }
    #[inline(always)]
    fn stack_used(&mut self) -> Option<u32> {
        if self.top == 0 {
            return None;
        }
        let mut p = (self.top - STACK_WINDOW) as *const u32;
        // SAFETY: the words painted above, read back (the deepest first).
        if unsafe { p.read_volatile() } != PAINT {
            return None;
        }
        while (p as usize) < self.top && unsafe { p.read_volatile() } == PAINT {
            // SAFETY: stays within the painted window.
            p = unsafe { p.add(1) };
        }
        Some((self.top - p as usize) as u32)
    }
}

fn exit(ok: bool) -> ! {
    debug::exit(if ok { debug::EXIT_SUCCESS } else { debug::EXIT_FAILURE });
    loop {
        cortex_m::asm::wfi();
    }
}

#[entry]
fn main() -> ! {
    let Some(p) = cortex_m::Peripherals::take() else { exit(false) };
    let mut syst = p.SYST;
    syst.disable_interrupt();
    syst.set_clock_source(SystClkSource::Core);
    syst.set_reload(0x00ff_ffff);
    syst.clear_current();
    syst.enable_counter();
    let Ok(mut stdout) = hio::hstdout() else { exit(false) };
    #[cfg(not(feature = "intmath"))]
    let formats = Formats { f32: true, f64: true };
    let mut counter = SysTick { syst, top: 0 };
    let mut out = |line: &str| {
        let _ = stdout.write_all(line.as_bytes());
    };
    // SAFETY (both): nops, nothing else.
    let n1000 = footprint_firmware::count(&mut counter, || unsafe {
        core::arch::asm!(".rept 1000", "nop", ".endr", options(nomem, nostack, preserves_flags))
    });
    let n2000 = footprint_firmware::count(&mut counter, || unsafe {
        core::arch::asm!(".rept 2000", "nop", ".endr", options(nomem, nostack, preserves_flags))
    });
    footprint_firmware::calibration("m4f", n1000, n2000, &mut out);
    let mut line = footprint_firmware::Line::new();
    if writeln!(line, "stackwindow m4f {}", STACK_WINDOW).is_ok() {
        out(line.as_str());
    }
    #[cfg(feature = "intmath")]
    let ok = footprint_firmware::intmath_costs::run(&mut counter, "m4f", &mut out);
    #[cfg(not(feature = "intmath"))]
    let ok = footprint_firmware::run(&mut counter, "m4f", formats, &mut out);
    exit(ok)
}

#[exception]
unsafe fn HardFault(_frame: &ExceptionFrame) -> ! {
    if let Ok(mut err) = hio::hstderr() {
        let _ = err.write_all(b"firmware: hard fault\n");
    }
    exit(false)
}

#[panic_handler]
fn panic(_: &core::panic::PanicInfo<'_>) -> ! {
    if let Ok(mut err) = hio::hstderr() {
        let _ = err.write_all(b"firmware: panic\n");
    }
    exit(false)
}
