//! The core in the fixed formats only (fx64, fx32, fx16): its riscv32imac build must link
//! no soft-float routine, and no panic path.
#![no_std]
#![no_main]

#[no_mangle]
pub extern "C" fn _start() -> ! {
    footprint_nostd_proof::planted();
    footprint_nostd_proof::exercise_fixed();
    loop {}
}

#[panic_handler]
fn panic(_: &core::panic::PanicInfo<'_>) -> ! {
    footprint_nostd_proof::unreachable_panic()
}
