//! The FMI 2.0 co-simulation ABI: the only module with `unsafe` and `extern "C"`.
//!
//! - [`types`]: the C types, spelled as in the FMI headers;
//! - [`states`]: the call-state table (which function in which state), as data;
//! - [`instance`]: the instance data (no global state) and the one entry guard —
//!   null/liveness check, state check, `catch_unwind`, logging through the host's
//!   callback with the declared categories, status combining, and the transitions
//!   fmi2Error → state `Error`, panic → fmi2Fatal and an unusable instance;
//! - [`imp`]: the functions, generic over [`crate::model::Physics`];
//! - [`exports`]: the `#[no_mangle]` symbols, with [`crate::model::ActivePhysics`];
//! - `import` (feature `importer`): a small safe importer for `cargo xtask run` and
//!   the robustness tests;
//! - `host` (feature `importer`, and the unit tests): the importer's logger, a C
//!   variadic function (`host_logger.c`) feeding a Rust sink.
//!
//! The FMI layer only talks to [`crate::model::Model`].

pub mod exports;
#[cfg(any(test, feature = "importer"))]
pub mod host;
pub mod imp;
#[cfg(feature = "importer")]
pub mod import;
pub mod instance;
pub mod states;
pub mod types;

#[cfg(test)]
mod tests;
