//! One small binding per FMU and the registry that `fmi2Instantiate` consults by GUID.
//! Adding an FMU: its XML in `modelDescription/`, its model in `models/`, a binding file here
//! (a struct with a `values: ValueStore` field, [`binding!`] and `impl Model`) and one line
//! in [`REGISTRY`]; everything else (packaging, documentation page, tests) follows the
//! registry. See ARCHITECTURE.md for the whole checklist.

/// The parts every binding shares, written once: the generated description of the FMU
/// `$identifier` as the module `md` (with `md::vr` value references, `md::start` start
/// values and `md::items` enumeration values), and the [`Bound`](crate::fmi::model::Bound)
/// impl of `$fmu`, whose struct keeps its variables in a field `values: ValueStore`.
macro_rules! binding {
    ($fmu:ty, $identifier:literal) => {
        #[allow(dead_code)]
        mod md {
            include!(concat!(env!("OUT_DIR"), "/", $identifier, ".rs"));
        }
        #[allow(unused_imports)]
        use md::{items, vr};

        impl $crate::fmi::model::Bound for $fmu {
            const DESCRIPTION: &'static $crate::fmi::variables::ModelDescription = &md::DESCRIPTION;
            const DOCUMENTATION: &'static str = md::DOCUMENTATION;
            fn values(&self) -> &$crate::fmi::values::ValueStore {
                &self.values
            }
            fn values_mut(&mut self) -> &mut $crate::fmi::values::ValueStore {
                &mut self.values
            }
        }
    };
}

pub mod driver;
pub mod four_ws_controller;
pub mod lqg_controller;
pub mod sbw_vehicle;
pub mod steer_by_wire;
pub mod vehicle_4ws;

use crate::fmi::model::AnyModel;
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
    /// A model at its start values, outside any instance (for tests and tools).
    pub new_model: fn() -> Box<dyn AnyModel>,
    /// Creates the model as a part of a composite FMU (`sbw_vehicle`).
    pub submodel: fn() -> Box<dyn Submodel>,
}

fn new_model<M: Model>() -> Box<dyn AnyModel> {
    Box::new(M::new())
}

const fn register<M: Model>() -> Registration {
    Registration {
        description: M::DESCRIPTION,
        instantiate: instantiate::<M>,
        documentation: M::DOCUMENTATION,
        new_model: new_model::<M>,
        submodel: new_submodel::<M>,
    }
}

/// Every FMU of the library.
pub static REGISTRY: &[Registration] = &[
    register::<steer_by_wire::SteerByWireFmu>(),
    register::<vehicle_4ws::Vehicle4WsFmu>(),
    register::<lqg_controller::LqgControllerFmu>(),
    register::<four_ws_controller::FourWsControllerFmu>(),
    register::<driver::DriverFmu>(),
    register::<sbw_vehicle::SbwVehicleFmu>(),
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
