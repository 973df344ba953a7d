//! The FMI 2.0 library exports the fmi2 functions only (`fmu-build/link_exports.rs`).

include!("../../fmu-build/link_exports.rs");

fn main() {
    link_exports("exports.map", "exports-fmi2.def");
}
