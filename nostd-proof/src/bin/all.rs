//! The core in every format (fx64, fx32, fx16, f64, f32, f32fast): links only if no panic
//! path survives.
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
