//! sbw4ws: FMI 2.0 FMUs of a steer-by-wire car with independent four-wheel steering.
//!
//! - [`models`]: the physics as plain Rust, usable without FMI;
//! - [`solver`]: the integrators of Co-Simulation;
//! - [`fmi`]: the FMI machinery, generic over one trait, [`fmi::Model`]: version-neutral
//!   values, variables, snapshots, checks and the Co-Simulation loop, and in [`fmi::fmi2`]
//!   the FMI 2.0 state machine, C types, logging and instance;
//! - [`fmus`]: one binding per FMU and the registry by GUID, the one list of FMUs;
//! - `export`: the `unsafe extern "C" fn fmi2*` edge of the shared library.
//!
//! Dependencies point one way: export → fmus → models, export → fmi, fmus → fmi, fmi → solver;
//! the generated variable tables come from the `sbw4ws-codegen` crate at build time. See
//! `ARCHITECTURE.md`.

#![deny(clippy::undocumented_unsafe_blocks)]

pub mod fmi;
pub mod fmus;
pub mod models;
pub mod solver;

mod export;
