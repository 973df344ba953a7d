//! # FlutterCircuit FMU
//!
//! The circuit side of the harvester's Norton port as an FMI 2.0 co-simulation FMU:
//! the patch capacitance C^S and leakage r, a full-bridge rectifier of four Schottky
//! diodes, a storage capacitor and a resistive or threshold-switched load
//! ([`flutter_physics::piezo::rectifier`]). It takes the harvester's
//! `source_current` and returns the `terminal_voltage` that drives the harvester.
//!
//! - [`model::Model`]: the safe model API behind [`fmi2_slave::Slave`];
//! - [`variables`]: the one table of value references behind the get/set dispatch
//!   and `modelDescription/FlutterCircuit.xml`;
//! - no C symbols: the FMU library is crates/circuit-fmi2, a thin cdylib over this
//!   rlib with the `fmi2*` symbols of [`fmi2_slave::export_fmi2`].
//!
//! # Coupling to the harvester
//! A fixed-step master on the communication grid t_n: step the harvester over
//! [t_n, t_n+1] with `terminal_voltage` V_n held; it returns `source_current`, the
//! mean source current of that step; set it here and step the circuit over the same
//! interval; its `terminal_voltage` V_n+1 goes back to the harvester. The circuit
//! integrates C^S implicitly (backward Euler), so the loop is stable for any load and
//! step; the harvester must run with `circuit.external = true` and the circuit's
//! `patch.capacitance`, `patch.internal_resistance` set to the harvester's
//! `patch_capacitance` and `circuit.internal_resistance`.
//!
//! # Architecture invariant
//! Safe Rust; the only `unsafe` is the generated C ABI (in [`fmi2_slave`]).

#![deny(unsafe_code)]

pub mod model;
pub mod variables;
