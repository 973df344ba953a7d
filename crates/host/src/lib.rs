//! A small safe FMI 2.0 co-simulation importer, used by `cargo xtask` (run, fmu
//! reference results, soak) and the robustness tests; not shipped in any FMU.
//!
//! - [`import`]: loads a shared library with libloading and wraps its fmi2
//!   functions in safe methods;
//! - [`logger`]: the importer's logger, a C variadic function (`logger.c`) feeding a
//!   Rust sink;
//! - [`import3`]: the FMI 3.0 co-simulation functions of a fixed-step run;
//! - [`run`]: a fixed-step run with constant inputs, FMI 2.0 or 3.0 (the `fmi-run`
//!   binary).

/// Declares `struct $name`, a table of the C functions named by its fields, and its
/// `load`, which resolves each symbol in a library: the FMI 2.0 and FMI 3.0
/// importers' function tables.
macro_rules! fn_table {
    ($name:ident, $($field:ident: $sym:literal fn($($arg:ty),*) $(-> $ret:ty)?;)*) => {
        struct $name {
            $($field: unsafe extern "C" fn($($arg),*) $(-> $ret)?,)*
        }
        impl $name {
            fn load(lib: &Library) -> Result<Self, String> {
                Ok(Self {
                    $($field: {
                        // SAFETY: the symbol is the FMI function of that name, whose
                        // header signature (FMI 2.0 or 3.0) is the field's type.
                        let s = unsafe { lib.get::<unsafe extern "C" fn($($arg),*) $(-> $ret)?>($sym) }
                            .map_err(|e| format!("symbol {}: {e}", String::from_utf8_lossy($sym)))?;
                        *s
                    },)*
                })
            }
        }
    };
}

pub mod import;
pub mod import3;
pub mod logger;
pub mod run;

pub use import::{Fmu, LogLine, Slave};
pub use logger::LogSink;
