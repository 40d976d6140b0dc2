//! The batch on an RV32IMAC (`riscv32imac-unknown-none-elf`, QEMU `virt`, `-bios none`):
//! output on the 16550 UART, instructions counted by `minstret` (exact under
//! `-icount shift=0`), exit through the SiFive test device.
#![no_std]
#![no_main]

use core::ptr::write_volatile;
use footprint_firmware::Counter;
#[cfg(not(feature = "intmath"))]
use footprint_firmware::Formats;
use riscv::register::minstret;
use riscv_rt::entry;

/// The UART's transmit holding register.
const UART_THR: *mut u8 = 0x1000_0000 as *mut u8;
/// The SiFive test device: 0x5555 passes, code << 16 | 0x3333 fails.
const TEST_DEVICE: *mut u32 = 0x0010_0000 as *mut u32;

/// `minstret`, low 32 bits (a window is far below 2^32 instructions).
struct Instret;

impl Counter for Instret {
    const COUNTS: bool = true;
    #[inline(always)]
    fn read(&mut self) -> u32 {
        minstret::read() as u32
    }
    fn instructions(&mut self, start: u32, end: u32) -> Option<u32> {
        Some(end.wrapping_sub(start))
    }
}

fn write(s: &str) {
    for b in s.bytes() {
        // SAFETY: the UART THR of QEMU virt; QEMU's 16550 accepts a byte at any time.
        unsafe { write_volatile(UART_THR, b) };
    }
}

fn exit(ok: bool) -> ! {
    // SAFETY: the test device of QEMU virt ends the emulation.
    unsafe { write_volatile(TEST_DEVICE, if ok { 0x5555 } else { (1 << 16) | 0x3333 }) };
    loop {
        riscv::asm::wfi();
    }
}

#[entry]
fn main() -> ! {
    #[cfg(not(feature = "intmath"))]
    let formats = Formats { f32: true, f64: true };
    let mut counter = Instret;
    // SAFETY (both): nops, nothing else.
    let n1000 = footprint_firmware::count(&mut counter, || unsafe {
        core::arch::asm!(".rept 1000", "nop", ".endr", options(nomem, nostack, preserves_flags))
    });
    let n2000 = footprint_firmware::count(&mut counter, || unsafe {
        core::arch::asm!(".rept 2000", "nop", ".endr", options(nomem, nostack, preserves_flags))
    });
    footprint_firmware::calibration("rv32", n1000, n2000, &mut |line: &str| write(line));
    #[cfg(feature = "intmath")]
    let ok = footprint_firmware::intmath_costs::run(&mut counter, "rv32", &mut |line: &str| write(line));
    #[cfg(not(feature = "intmath"))]
    let ok = footprint_firmware::run(&mut counter, "rv32", formats, &mut |line: &str| write(line));
    exit(ok)
}

#[export_name = "ExceptionHandler"]
fn exception_handler(_: &riscv_rt::TrapFrame) -> ! {
    write("firmware: exception\n");
    exit(false)
}

#[panic_handler]
fn panic(_: &core::panic::PanicInfo<'_>) -> ! {
    write("firmware: panic\n");
    exit(false)
}
