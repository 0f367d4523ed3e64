//! The model descriptions' ranges and the models' own rules agree: every Real and Integer
//! parameter of every FMU in the registry (tunable or fixed; Strings have no range), alone
//! at its declared `min` and alone at its declared `max`, the others at their starts, is
//! accepted by the setter and by `fmi2ExitInitializationMode` (the model's validation of
//! all parameters together), through the packaged FMUs' C ABI. A value the XML declares
//! admissible that the model refuses is a contract the FMU breaks.

mod common;

use common::*;
use sbw4ws::fmi::variables::{Causality, Kind};
use sbw4ws::fmus::REGISTRY;

#[test]
fn every_parameter_is_accepted_at_each_declared_bound() {
    let mut refused = Vec::new();
    let mut tried = 0;
    for r in REGISTRY {
        let md = r.description;
        let fmu = fmu(md.identifier);
        let kind = if md.co_simulation {
            CO_SIMULATION
        } else {
            MODEL_EXCHANGE
        };
        let parameters = md.variables.iter().filter(|v| {
            v.causality == Causality::Parameter && matches!(v.kind, Kind::Real | Kind::Integer)
        });
        for v in parameters {
            for (end, bound) in [("min", v.min), ("max", v.max)] {
                if !bound.is_finite() {
                    continue;
                }
                tried += 1;
                let i = Instance::new(fmu, kind);
                assert_eq!(i.setup(), OK);
                let set = match v.kind {
                    Kind::Real => i.set_real(v.name, bound),
                    _ => i.set_integer(v.name, bound as i32),
                };
                let what = format!("{}.{} = {bound} (its {end})", md.identifier, v.name);
                if set != OK {
                    refused.push(format!("{what}: set: {}", i.last_message()));
                    continue;
                }
                // SAFETY: a live instance.
                let status = unsafe {
                    assert_eq!((fmu.api.fmi2EnterInitializationMode)(i.c), OK);
                    (fmu.api.fmi2ExitInitializationMode)(i.c)
                };
                if status != OK {
                    refused.push(format!("{what}: initialization: {}", i.last_message()));
                }
            }
        }
    }
    eprintln!("{tried} declared bounds tried");
    assert!(
        refused.is_empty(),
        "{} declared bounds refused:\n{}",
        refused.len(),
        refused.join("\n")
    );
}
