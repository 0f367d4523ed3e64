//! The checks a value must pass before it enters an instance, shared by `fmi2Set*` and by
//! `fmi2DeSerializeFMUstate`, so a state buffer can hold nothing a setter would refuse:
//! Reals finite and inside the XML's `[min, max]`, Integers inside theirs, Enumerations one
//! of their items, the model's own check of each parameter and input, and, for a state past
//! initialization, the model's validation of all parameters together (FMI 2.0 sections
//! 2.1.7 and 2.1.8).

use super::model::Model;
use super::snapshot::Snapshot;
use super::state::ModelState;
use super::types::Interface;
use super::variables::{Causality, Kind, VariableInfo};

/// A Real is finite and inside the variable's `[min, max]`.
pub fn real_in_range(v: &VariableInfo, value: f64) -> Result<(), String> {
    if !value.is_finite() {
        return Err(format!("{} = {value} refused: not a finite number", v.name));
    }
    if value < v.min {
        return Err(format!(
            "{} = {value} refused: below its minimum {}",
            v.name, v.min
        ));
    }
    if value > v.max {
        return Err(format!(
            "{} = {value} refused: above its maximum {}",
            v.name, v.max
        ));
    }
    Ok(())
}

/// An Integer is inside its `[min, max]`; an Enumeration is one of its items.
pub fn integer_allowed(v: &VariableInfo, value: i32) -> Result<(), String> {
    if v.kind == Kind::Enumeration {
        if v.items.iter().any(|i| i.value == value) {
            return Ok(());
        }
        let names: Vec<String> = v
            .items
            .iter()
            .map(|i| format!("{}={}", i.name, i.value))
            .collect();
        return Err(format!(
            "{} = {value} refused: not one of {}",
            v.name,
            names.join(", ")
        ));
    }
    real_in_range(v, f64::from(value))
}

/// The states an instance of `interface` can be in when it takes a snapshot.
fn reachable(interface: Interface, state: ModelState) -> bool {
    use ModelState::*;
    match state {
        Instantiated | InitializationMode | Terminated | Error => true,
        EventMode | ContinuousTimeMode => interface == Interface::ModelExchange,
        StepComplete | StepFailed => interface == Interface::CoSimulation,
        Fatal => false,
    }
}

/// Everything a deserialized snapshot holds is something the instance could have reached
/// through its setters and steps; the first thing that is not is named.
pub fn restored_state<M: Model>(
    interface: Interface,
    snapshot: &Snapshot<M>,
) -> Result<(), String> {
    let state = ModelState::from_code(snapshot.state_code)
        .ok_or_else(|| format!("unknown state code {}", snapshot.state_code))?;
    if !reachable(interface, state) {
        return Err(format!(
            "state {state:?} does not exist for a {interface:?} instance"
        ));
    }
    let clock = &snapshot.clock;
    for (name, t) in [
        ("time", clock.time),
        ("last successful time", clock.last_successful_time),
        ("sample origin", clock.sample_origin),
    ] {
        if !t.is_finite() {
            return Err(format!("{name} = {t} is not finite"));
        }
    }
    if clock.last_successful_time > clock.time {
        return Err(format!(
            "last successful time {} lies after the time {}",
            clock.last_successful_time, clock.time
        ));
    }
    let model = &snapshot.model;
    let initialized = !matches!(
        state,
        ModelState::Instantiated | ModelState::InitializationMode
    );
    for v in M::DESCRIPTION.variables {
        let vr = v.value_reference;
        let known = matches!(v.causality, Causality::Parameter | Causality::Input)
            || M::DESCRIPTION.states.contains(&vr);
        match v.kind {
            Kind::Real if known => {
                let value = model.get_real(vr);
                real_in_range(v, value)?;
                model
                    .check_real(vr, value)
                    .map_err(|why| format!("{} = {value} refused: {why}", v.name))?;
            }
            Kind::Integer | Kind::Enumeration => {
                let value = model.get_integer(vr);
                integer_allowed(v, value)?;
                model
                    .check_integer(vr, value)
                    .map_err(|why| format!("{} = {value} refused: {why}", v.name))?;
            }
            _ => {}
        }
    }
    if let Some(period) = model.sample_period()
        && initialized
    {
        let next = clock.sample_origin + clock.samples_taken as f64 * period;
        let slack = 1e-6 * period + 8.0 * f64::EPSILON * clock.time.abs();
        if !(next >= clock.time - slack && next <= clock.time + period + slack) {
            return Err(format!(
                "the next sample at {next} does not follow the time {} by at most one \
                 period {period}",
                clock.time
            ));
        }
    }
    if initialized {
        model.validate()?;
    }
    Ok(())
}
