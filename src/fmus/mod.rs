//! One small binding per FMU and the registry that `fmi2Instantiate` consults by GUID.
//! Adding an FMU: its XML in `modelDescription/`, its model in `models/`, a binding file here
//! and one line in [`REGISTRY`].

pub mod driver;
pub mod four_ws_controller;
pub mod lqg_controller;
pub mod sbw_vehicle;
pub mod steer_by_wire;
pub mod vehicle_4ws;

use crate::fmi::submodel::{Submodel, new_submodel};
use crate::fmi::variables::ModelDescription;
use crate::fmi::{Component, InstantiateArgs, Model, StateVisitor, instantiate};
use crate::models::memory::MemoryVisitor;

/// One FMU this library serves.
pub struct Registration {
    pub description: &'static ModelDescription,
    /// Creates an instance, or `None` after logging why not.
    pub instantiate: fn(&InstantiateArgs) -> Option<Box<dyn Component>>,
    /// HTML fragment with the model in short and its equations, for `documentation/index.html`.
    pub documentation: &'static str,
    /// Creates the model as a part of a composite FMU (`sbw_vehicle`).
    pub submodel: fn() -> Box<dyn Submodel>,
}

const fn register<M: Model>(documentation: &'static str) -> Registration {
    Registration {
        description: M::DESCRIPTION,
        instantiate: instantiate::<M>,
        documentation,
        submodel: new_submodel::<M>,
    }
}

/// Every FMU of the library.
pub static REGISTRY: &[Registration] = &[
    register::<steer_by_wire::SteerByWireFmu>(include_str!("../../docs/fmu/SteerByWire.html")),
    register::<vehicle_4ws::Vehicle4WsFmu>(include_str!("../../docs/fmu/Vehicle4WS.html")),
    register::<lqg_controller::LqgControllerFmu>(include_str!("../../docs/fmu/LqgController.html")),
    register::<four_ws_controller::FourWsControllerFmu>(include_str!(
        "../../docs/fmu/FourWsController.html"
    )),
    register::<driver::DriverFmu>(include_str!("../../docs/fmu/Driver.html")),
    register::<sbw_vehicle::SbwVehicleFmu>(include_str!("../../docs/fmu/SbwVehicle.html")),
];

/// The registration whose GUID is `guid`.
pub fn find(guid: &str) -> Option<&'static Registration> {
    REGISTRY.iter().find(|r| r.description.guid == guid)
}

/// The registration whose model identifier is `identifier`.
pub fn find_by_identifier(identifier: &str) -> Option<&'static Registration> {
    REGISTRY
        .iter()
        .find(|r| r.description.identifier == identifier)
}

/// Lets a model's memory walk (`models::memory`) write to or read from an FMU snapshot.
pub(crate) struct MemoryAdapter<'a>(pub &'a mut dyn StateVisitor);

impl MemoryVisitor for MemoryAdapter<'_> {
    fn real(&mut self, value: &mut f64) {
        self.0.real(value);
    }
    fn word(&mut self, value: &mut u64) {
        self.0.word(value);
    }
    fn flag(&mut self, value: &mut bool) {
        self.0.boolean(value);
    }
}
