//! The checks a value must pass before it enters an instance, shared by the setters
//! (`fmi2Set*`) and by restored states (`fmi2DeSerializeFMUstate`), so a state buffer can
//! hold nothing a setter would refuse:
//! Reals finite and inside the XML's `[min, max]`, Integers inside theirs, Enumerations one
//! of their items, Strings at most [`MAX_STRING_BYTES`] long, the model's own check of each parameter and input, and, for a state past
//! initialization, the model's validation of all parameters together (FMI 2.0 sections
//! 2.1.7 and 2.1.8); and a restored clock the loop can reach: no samples taken by a model
//! without a sample period, and, where only steps move the time, no time before the last
//! successful one.

use super::model::Model;
use super::snapshot::Snapshot;
use super::variables::{Causality, Kind, VariableInfo};

/// The longest String value an instance takes, in bytes (UTF-8): a path of `PATH_MAX`
/// (4096 on Linux) fits; anything longer is refused rather than stored.
pub const MAX_STRING_BYTES: usize = 4096;

/// A String is at most [`MAX_STRING_BYTES`] long.
pub fn string_allowed(v: &VariableInfo, value: &str) -> Result<(), String> {
    if value.len() > MAX_STRING_BYTES {
        return Err(format!(
            "{} refused: a string of {} bytes is longer than {MAX_STRING_BYTES}",
            v.name,
            value.len()
        ));
    }
    Ok(())
}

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

/// Everything a deserialized snapshot holds is something the instance could have reached
/// through its setters and steps; the first thing that is not is named. `initialized`: the
/// snapshot was taken after initialization, so the parameters must also pass the model's
/// validation and a sampled model's clock must be running. `stepped`: the instance's time
/// moves only by its steps (Co-Simulation; a Model Exchange importer sets the time with
/// `fmi2SetTime`, to any value), each of which ends at a successful time, so the time cannot
/// lie before the last successful one.
pub fn restored_content<M: Model>(
    snapshot: &Snapshot<M>,
    initialized: bool,
    stepped: bool,
) -> Result<(), String> {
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
    if stepped && clock.time < clock.last_successful_time {
        return Err(format!(
            "the time {} lies before the last successful time {}, which no step reaches",
            clock.time, clock.last_successful_time
        ));
    }
    let model = &snapshot.model;
    if model.sample_period().is_none() && clock.samples_taken != 0 {
        return Err(format!(
            "{} samples taken, but {} has no sample period",
            clock.samples_taken,
            M::DESCRIPTION.identifier
        ));
    }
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
            Kind::String => {
                let value = model.get_string(vr);
                string_allowed(v, value)?;
                model
                    .check_string(vr, value)
                    .map_err(|why| format!("{} = {value:?} refused: {why}", v.name))?;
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
