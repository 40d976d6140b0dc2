//! The mixed pipeline in fx32 and fx16 only: its optimised IR for 32-bit targets must hold
//! no i128 value (nostd-proof/check), and its link no panic path.
#![no_std]
#![no_main]

#[no_mangle]
pub extern "C" fn _start() -> ! {
    footprint_nostd_proof::planted();
    footprint_nostd_proof::exercise_narrow();
    loop {}
}

#[panic_handler]
fn panic(_: &core::panic::PanicInfo<'_>) -> ! {
    footprint_nostd_proof::unreachable_panic()
}
