//! The FMI 2.0 edge of the machinery: the C types of `fmi2TypesPlatform.h` and
//! `fmi2FunctionTypes.h`, the instance state machine of sections 3.2.3 and 4.2.4, logging
//! through `fmi2CallbackLogger`, and the instance with its Model Exchange and Co-Simulation
//! functions on safe arguments. Everything here is specific to FMI 2.0; what any FMI version
//! needs (the Model trait, values, variables, snapshots, checks, the Co-Simulation loop) is
//! in the parent module, so an FMI 3.0 edge can be added beside this one without touching
//! models.

pub mod co_simulation;
pub mod instance;
pub mod logger;
pub mod model_exchange;
pub mod state;
pub mod types;

use std::ffi::CStr;

use crate::fmi::model::Model;
use crate::fmi::resources::folder_of_uri;
pub use instance::{Common, Instance};
pub use types::{Interface, Status};

/// Everything an exported instance can do: the union of the three interfaces.
pub trait Component: Common + model_exchange::ModelExchange + co_simulation::CoSimulation {}

impl<T: Common + model_exchange::ModelExchange + co_simulation::CoSimulation> Component for T {}

/// What `fmi2Instantiate` was given, after the C strings were read.
pub struct InstantiateArgs<'a> {
    pub instance_name: &'a str,
    pub interface: Interface,
    pub callbacks: Option<&'a types::CallbackFunctions>,
    pub logging_on: bool,
    /// `fmuResourceLocation`, `None` when NULL.
    pub resource_location: Option<&'a str>,
}

/// Creates an instance of `M` as a trait object, or logs why not.
pub fn instantiate<M: Model>(args: &InstantiateArgs) -> Option<Box<dyn Component>> {
    let log = logger::Logger::new(args.callbacks, args.instance_name, args.logging_on);
    let resources = args
        .resource_location
        .and_then(|uri| match folder_of_uri(uri) {
            Ok(folder) => Some(folder),
            Err(why) => {
                log.warning(
                    Status::Warning,
                    &format!(
                        "fmi2Instantiate: fmuResourceLocation {why}: files named relative to \
                         the resources folder will be refused"
                    ),
                );
                None
            }
        });
    match Instance::<M>::new(args.interface, log, resources) {
        Ok(instance) => {
            instance.log_event_instantiated();
            Some(Box::new(instance))
        }
        Err(message) => {
            logger::Logger::new(args.callbacks, args.instance_name, true)
                .error(&format!("fmi2Instantiate: {message}"));
            None
        }
    }
}

/// Reads a C string argument that must be present.
pub fn required_str<'a>(value: Option<&'a CStr>, what: &str) -> Result<&'a str, String> {
    value
        .ok_or_else(|| format!("{what} is NULL"))?
        .to_str()
        .map_err(|_| format!("{what} is not UTF-8"))
}
