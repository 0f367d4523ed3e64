//! The FMI machinery, free of any particular model. It knows one trait, [`model::Model`],
//! and nothing of vehicles.
//!
//! Version-neutral (any FMI edge uses them): the [`model::Model`] trait, the value store
//! ([`values`]), the generated variable tables ([`variables`]), FMU-state snapshots and
//! their serialization ([`snapshot`]), the checks shared by setters and restored states
//! ([`checks`]), the FMU's resources folder from its URI ([`resources`]), the arguments of a directional derivative ([`derivatives`]), the Co-Simulation loop ([`stepping`]) and a model stepped inside a
//! composite FMU ([`submodel`]).
//!
//! FMI 2.0 ([`fmi2`]): the C types, the state machine, logging through the importer's
//! callback, the instance and its Model Exchange and Co-Simulation functions. Its modules
//! are re-exported here under their old paths (`fmi::types`, `fmi::state`, ...).

pub mod checks;
pub mod derivatives;
pub mod fmi2;
pub mod model;
pub mod resources;
pub mod snapshot;
pub mod stepping;
pub mod submodel;
pub mod values;
pub mod variables;

pub use fmi2::{
    Common, Component, Instance, InstantiateArgs, Interface, Status, co_simulation, instance,
    instantiate, logger, model_exchange, required_str, state, types,
};
pub use model::{Model, StateVisitor};
