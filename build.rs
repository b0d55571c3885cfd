//! Records the compiler's version for the machine fingerprint of `furnace bench` (timings
//! compare only between builds of the same compiler on the same machine).

use std::process::Command;

fn main() {
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into());
    let version = Command::new(rustc)
        .arg("--version")
        .output()
        .ok()
        .and_then(|o| String::from_utf8(o.stdout).ok())
        .map(|s| s.trim().to_owned())
        .filter(|s| !s.is_empty())
        .unwrap_or_else(|| "unknown".into());
    println!("cargo:rustc-env=FURNACE_RUSTC_VERSION={version}");
    println!("cargo:rerun-if-changed=build.rs");
}
