// Included by the build scripts of the FMU cdylib crates (crates/harvester-fmi2,
// crates/harvester-fmi3, crates/circuit-fmi2): restricts the library's exports to the
// FMI functions, with a linker version script on Linux (`nm -D --defined-only`) and a
// module-definition file on Windows (`objdump -p`, written by `cargo xtask codegen`,
// xtask/src/exports.rs). Both files are in fmu-build/ at the workspace root.

/// Passes `fmu-build/<map>` (Linux) or `fmu-build/<def>` (Windows) to the cdylib's link.
fn link_exports(map: &str, def: &str) {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../fmu-build");
    let (map, def) = (format!("{dir}/{map}"), format!("{dir}/{def}"));
    println!("cargo:rerun-if-changed={map}");
    println!("cargo:rerun-if-changed={def}");
    match std::env::var("CARGO_CFG_TARGET_OS").unwrap_or_default().as_str() {
        "linux" => println!("cargo:rustc-cdylib-link-arg=-Wl,--version-script={map}"),
        // A plain input file, not `-Wl,…`: the linker driver (zig cc through
        // cargo-zigbuild, or MinGW gcc) reads a `.def` input as the export list.
        "windows" => println!("cargo:rustc-cdylib-link-arg={def}"),
        _ => {}
    }
}
