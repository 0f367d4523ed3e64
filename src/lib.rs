//! sbw4ws: FMI 2.0 FMUs of a steer-by-wire car with independent four-wheel steering.
//!
//! - [`models`]: the physics as plain Rust, usable without FMI;
//! - [`solver`]: the integrators of Co-Simulation;
//! - [`fmi`]: the FMI 2.0 machinery (state machine, checks, logging, snapshots), generic over
//!   one trait, [`fmi::Model`];
//! - [`fmus`]: one binding per FMU and the registry by GUID;
//! - `export`: the `extern "C" fn fmi2*` edge of the shared library.
//!
//! Dependencies point one way: export → fmus → models, export → fmi, fmus → fmi, fmi → solver.

#![deny(clippy::undocumented_unsafe_blocks)]

pub mod fmi;
pub mod fmus;
pub mod models;
pub mod solver;

mod export;
