//! # FlutterHarvester physics
//!
//! A piezoelectric flutter energy harvester: a thin PET plate clamped at its leading
//! edge in an axial air stream, with a PVDF patch near the root feeding a resistive
//! load. This crate couples
//!
//! - a nonlinear 2D ANCF cable beam ([`beam`], paper §2.1),
//! - a 3D unsteady vortex lattice with a free wake ([`aero`], paper §2.2),
//! - the piezoelectric patch and its circuit ([`piezo`], paper §2.3),
//! - the three, advanced together in time ([`coupled`], paper §2.4),
//!
//! configured by [`config::HarvesterConfig`] and the named [`presets`]. [`signal`]
//! measures an oscillation: its frequency and the whole periods its RMS values are
//! taken over. [`wind`] makes the wind records that drive the flow speed (IEC
//! 61400-1 Kaimal turbulence, calm–gust schedules). [`rom`] is the reduced-order
//! harvester: one flutter mode identified from the full model's transients, with the
//! full model's own circuit code.
//!
//! Data flows one way: [`config`] → mesh → (beam state ⇄ aero lattice/wake ⇄
//! circuit) per step → outputs.
//!
//! # Architecture invariant
//! Plain safe Rust (`#![forbid(unsafe_code)]`), and no FMI: nothing here knows of
//! value references, C types or an importer. The FMU (`flutter_harvester`) drives
//! this crate through [`coupled::harvester::Harvester`].
//!
//! # References
//! T. Mukogawa et al., "Piezoelectric flutter energy harvesting: Absolute nodal
//! coordinate formulation model and wind tunnel experiment" (the paper; its equation
//! and table numbers are cited throughout).

#![forbid(unsafe_code)]

pub mod aero;
pub mod beam;
// config.rs writes units as `[m]`, which rustdoc reads as intra-doc links.
#[allow(rustdoc::broken_intra_doc_links)]
pub mod config;
pub mod coupled;
pub mod piezo;
pub mod presets;
pub mod rom;
pub mod signal;
pub mod wind;

pub use config::HarvesterConfig;
