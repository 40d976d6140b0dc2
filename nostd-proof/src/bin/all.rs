//! The core in every format (floats included): links only if no panic path survives.
#![no_std]
#![no_main]

use fixed::types::{I16F16, I1F15, I32F32, I4F12, I8F24};
use footprint_core::F32Fast;

#[no_mangle]
pub extern "C" fn _start() -> ! {
    footprint_nostd_proof::planted();
    footprint_nostd_proof::exercise(0.25f64);
    footprint_nostd_proof::exercise(0.25f32);
    footprint_nostd_proof::exercise(F32Fast(0.25));
    footprint_nostd_proof::exercise(I32F32::from_bits(1 << 30));
    footprint_nostd_proof::exercise(I16F16::from_bits(1 << 14));
    footprint_nostd_proof::exercise(I8F24::from_bits(1 << 22));
    footprint_nostd_proof::exercise(I4F12::from_bits(1 << 10));
    footprint_nostd_proof::exercise(I1F15::from_bits(1 << 13));
    loop {}
}

#[panic_handler]
fn panic(_: &core::panic::PanicInfo<'_>) -> ! {
    extern "C" {
        /// Never defined: any panic path left after optimisation fails the link.
        fn footprint_core_has_a_reachable_panic() -> !;
    }
    unsafe { footprint_core_has_a_reachable_panic() }
}
