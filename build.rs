//! Restricts the cdylib's exported symbols to the fmi2 functions (linker version
//! script `fmu-build/exports.map`); check with `nm -D --defined-only`.

fn main() {
    println!("cargo:rerun-if-changed=fmu-build/exports.map");
    let os = std::env::var("CARGO_CFG_TARGET_OS").unwrap_or_default();
    if os == "linux" {
        let dir = std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets CARGO_MANIFEST_DIR");
        println!("cargo:rustc-cdylib-link-arg=-Wl,--version-script={dir}/fmu-build/exports.map");
    }
}
