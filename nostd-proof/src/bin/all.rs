//! The core in every format (floats included): links only if no panic path survives.
#![no_std]
#![no_main]

#[no_mangle]
pub extern "C" fn _start() -> ! {
    footprint_nostd_proof::planted();
    footprint_nostd_proof::exercise_floats();
    footprint_nostd_proof::exercise_fixed();
    loop {}
}

#[panic_handler]
fn panic(_: &core::panic::PanicInfo<'_>) -> ! {
    footprint_nostd_proof::unreachable_panic()
}
