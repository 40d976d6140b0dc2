//! The batch on a Cortex-M4F (`thumbv7em-none-eabihf`, QEMU `mps2-an386`): output by
//! semihosting, instructions counted by SysTick under `-icount shift=10` (25 MHz SysTick,
//! 1024 ns per instruction: instructions = (ticks * 5 + 64) / 128), exit by semihosting.
#![no_std]
#![no_main]

use cortex_m as _;
use cortex_m::peripheral::syst::SystClkSource;
use cortex_m::peripheral::SYST;
use cortex_m_rt::{entry, exception, ExceptionFrame};
use cortex_m_semihosting::{debug, hio};
use footprint_firmware::{Counter, Formats};

/// SysTick as a down-counter, reloaded before every window (24 bits: ~655k instructions).
struct SysTick(SYST);

impl Counter for SysTick {
    const COUNTS: bool = true;
    fn arm(&mut self) {
        self.0.clear_current();
        let _ = self.0.has_wrapped(); // reading COUNTFLAG clears it
    }
    #[inline(always)]
    fn read(&mut self) -> u32 {
        SYST::get_current()
    }
    fn instructions(&mut self, start: u32, end: u32) -> Option<u32> {
        if self.0.has_wrapped() || end > start {
            return None;
        }
        Some(((start - end) * 5 + 64) / 128)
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
    let formats = Formats { f32: true, f64: true };
    let mut counter = SysTick(syst);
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
