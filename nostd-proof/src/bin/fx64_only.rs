//! The mixed pipeline in fx64 only, whose sums are i128: nostd-proof/check's i128 test must
//! find them in its IR (the positive control of proof-narrow's test).
#![no_std]
#![no_main]

#[no_mangle]
pub extern "C" fn _start() -> ! {
    footprint_nostd_proof::exercise_fx64();
    loop {}
}

#[panic_handler]
fn panic(_: &core::panic::PanicInfo<'_>) -> ! {
    footprint_nostd_proof::unreachable_panic()
}
