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

pub mod import;
pub mod import3;
pub mod logger;
pub mod run;

pub use import::{Fmu, LogLine, Slave};
pub use logger::LogSink;
