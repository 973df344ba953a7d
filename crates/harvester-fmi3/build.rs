//! The FMI 3.0 library exports the fmi3 functions only (`fmu-build/link_exports.rs`).
//! The harvester rlib exports no C symbol and passes no version script.

include!("../../fmu-build/link_exports.rs");

fn main() {
    link_exports("exports-fmi3.map", "exports-fmi3.def");
}
