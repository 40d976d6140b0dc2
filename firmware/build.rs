//! Linker scripts for the firmware images, per target. Emitted with `rustc-link-arg-bins`
//! (not `.cargo/config.toml` rustflags, which would also reach build scripts on the host and
//! break them); the host digest program gets nothing.
use std::{env, fs, path::PathBuf};

fn main() {
    let arch = env::var("CARGO_CFG_TARGET_ARCH").unwrap_or_default();
    let os = env::var("CARGO_CFG_TARGET_OS").unwrap_or_default();
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rerun-if-changed=memory-m4f.x");
    println!("cargo:rerun-if-changed=memory-rv32.x");
    let memory = match (arch.as_str(), os.as_str()) {
        ("arm", "none") => "memory-m4f.x",
        ("riscv32", "none") => "memory-rv32.x",
        _ => return,
    };
    let out = PathBuf::from(env::var("OUT_DIR").expect("OUT_DIR"));
    fs::copy(memory, out.join("memory.x")).expect("copy memory.x");
    // cortex-m-rt's and riscv-rt's link.x both `INCLUDE memory.x` from the search path.
    println!("cargo:rustc-link-search={}", out.display());
    println!("cargo:rustc-link-arg-bins=-Tlink.x");
    if arch == "arm" {
        println!("cargo:rustc-link-arg-bins=--nmagic");
    }
}
