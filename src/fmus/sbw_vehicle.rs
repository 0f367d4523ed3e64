//! The whole car as one FMU: the five models of `modelDescription/SbwVehicle.ssd` (Driver,
//! LqgController, SteerByWire, FourWsController, Vehicle4WS) coupled in-process.
//!
//! Everything about the coupling is generated at build time (`build/sbw_vehicle.rs`): the
//! parts and their order are the SSD's elements, the connections the SSD's, the ties those of
//! `modelDescription/SbwVehicle.ties`. To the FMI layer the composite is a sampled model
//! without continuous states whose period is the macro step: each sample is one macro step
//! of the Gauss–Seidel scheme of the five-FMU master (`sbw4ws_sim.master`). Part by part, in
//! order, the inputs are set from the latest outputs of the parts they are connected to, and
//! the part takes the Co-Simulation step its own FMU would take (`fmi::submodel` over
//! `fmi::stepping`: its samples at its own sample instants, RK4 sub-steps), then computes
//! its outputs. The macro
//! time is `t + h` rounded to the picosecond, as the master keeps it, so the composite and
//! the master hand the parts the same communication points and their trajectories agree bit
//! for bit.

use super::find_by_identifier;
use crate::fmi::submodel::Submodel;
use crate::fmi::values::ValueStore;
use crate::fmi::variables::Kind;
use crate::fmi::{Model, StateVisitor};

/// The generated coupling: `PARTS`, `CONNECTIONS`, `INPUTS`, `ROUTES` and `apply_ties`.
#[allow(unused_parens)]
mod wiring {
    use super::{Connection, Route, follow, python_min};
    use crate::fmi::submodel::Submodel;
    use crate::fmi::values::ValueStore;
    include!(concat!(env!("OUT_DIR"), "/SbwVehicle_wiring.rs"));
}

pub use wiring::PARTS;

/// One connection of the SSD, between parts by their position in [`PARTS`].
pub struct Connection {
    pub from: usize,
    pub output: u32,
    pub to: usize,
    pub input: u32,
}

/// Where a composite variable lives.
pub enum Route {
    /// A parameter of the composite itself (the macro step, the work bound).
    Own,
    /// A parameter or an unconnected input of a part; `source` when a tie reads it.
    Part { part: usize, vr: u32, source: bool },
    /// A tied parameter of a part: 0 follows the tie, any other value overrides it.
    Tied { part: usize, vr: u32, source: bool },
    /// An output of a part.
    Output { part: usize, vr: u32 },
}

/// `min(a, b)` as Python computes it: `a` unless `b` is smaller.
fn python_min(a: f64, b: f64) -> f64 {
    if b < a { b } else { a }
}

/// Sets a tie's follower: the composite's own value when one was given (not 0), else `value`.
fn follow(
    parts: &mut [Box<dyn Submodel>],
    values: &ValueStore,
    part: usize,
    vr: u32,
    composite: Option<u32>,
    value: f64,
) {
    let explicit = composite.map(|k| values.real(k)).filter(|&x| x != 0.0);
    parts[part].set_real(vr, explicit.unwrap_or(value));
}

/// Python's `round(x, 12)` for the macro time: the double nearest to `x` rounded to the
/// picosecond (exact for times below 9000 s, where `x * 1e12` is below 2^53).
fn round_to_picosecond(x: f64) -> f64 {
    (x * 1e12).round() / 1e12
}

/// The SbwVehicle FMU.
#[derive(Clone)]
pub struct SbwVehicleFmu {
    values: ValueStore,
    /// The parts in stepping order, as [`PARTS`].
    parts: Vec<Box<dyn Submodel>>,
    /// Communication point of the next macro step.
    macro_time: f64,
    /// Whether the parts' clocks have been started (the first sample).
    started: bool,
    /// Why the last macro step failed, until `checked_sample` reports it.
    failure: Option<String>,
}

binding!(SbwVehicleFmu, "SbwVehicle");

impl SbwVehicleFmu {
    fn macro_step(&self) -> f64 {
        self.values.real(md::vr::MACRO_STEP)
    }

    /// Hands every parameter and free input of the composite to its part, then the ties.
    fn forward_all(&mut self) {
        for (k, route) in wiring::ROUTES.iter().enumerate() {
            if let Route::Part { part, vr, .. } | Route::Tied { part, vr, .. } = *route {
                let k = k as u32;
                match md::DESCRIPTION.variables[k as usize].kind {
                    Kind::Real => self.parts[part].set_real(vr, self.values.real(k)),
                    Kind::Boolean => self.parts[part].set_boolean(vr, self.values.boolean(k)),
                    Kind::String => self.parts[part].set_string(vr, self.values.string(k)),
                    _ => self.parts[part].set_integer(vr, self.values.integer(k)),
                }
            }
        }
        wiring::apply_ties(&mut self.parts, &self.values);
    }

    /// Forwards one set value; re-evaluates the ties when a tie reads or overrides it.
    fn forward(&mut self, vr: u32, set: impl FnOnce(&mut dyn Submodel, u32)) {
        match wiring::ROUTES[vr as usize] {
            Route::Part { part, vr, source } => {
                set(self.parts[part].as_mut(), vr);
                if source {
                    wiring::apply_ties(&mut self.parts, &self.values);
                }
            }
            Route::Tied { .. } => wiring::apply_ties(&mut self.parts, &self.values),
            Route::Own | Route::Output { .. } => {}
        }
    }

    /// One macro step from `macro_time`: each part in order reads its inputs, steps and
    /// computes its outputs.
    fn macro_step_parts(&mut self) -> Result<(), String> {
        let (t, h) = (self.macro_time, self.macro_step());
        for (i, (&(first, end), (name, _))) in wiring::INPUTS.iter().zip(PARTS).enumerate() {
            for c in &wiring::CONNECTIONS[first..end] {
                let value = self.parts[c.from].get_real(c.output);
                self.parts[i].set_real(c.input, value);
            }
            self.parts[i]
                .step(t, h)
                .map_err(|why| format!("{name}: {why}"))?;
            self.parts[i].refresh();
        }
        self.macro_time = round_to_picosecond(t + h);
        Ok(())
    }
}

impl Model for SbwVehicleFmu {
    fn new() -> Self {
        let parts = PARTS
            .iter()
            .map(|(_, identifier)| {
                let registration = find_by_identifier(identifier)
                    .unwrap_or_else(|| panic!("SbwVehicle: no FMU {identifier} in the registry"));
                (registration.submodel)()
            })
            .collect();
        let mut fmu = Self {
            values: ValueStore::from_start(&md::DESCRIPTION),
            parts,
            macro_time: 0.0,
            started: false,
            failure: None,
        };
        fmu.forward_all();
        fmu
    }

    fn set_real(&mut self, vr: u32, value: f64) {
        self.values.set_real(vr, value);
        self.forward(vr, |part, vr| part.set_real(vr, value));
    }

    fn set_integer(&mut self, vr: u32, value: i32) {
        self.values.set_integer(vr, value);
        self.forward(vr, |part, vr| part.set_integer(vr, value));
    }

    fn set_boolean(&mut self, vr: u32, value: bool) {
        self.values.set_boolean(vr, value);
        self.forward(vr, |part, vr| part.set_boolean(vr, value));
    }

    fn set_string(&mut self, vr: u32, value: &str) {
        self.values.set_string(vr, value);
        self.forward(vr, |part, vr| part.set_string(vr, value));
    }

    fn set_resource_location(&mut self, resources: Option<&std::path::Path>) {
        for part in &mut self.parts {
            part.set_resource_location(resources);
        }
    }

    fn update(&mut self, _time: f64) {
        for (k, route) in wiring::ROUTES.iter().enumerate() {
            if let Route::Output { part, vr } = *route {
                let (k, part) = (k as u32, &self.parts[part]);
                match md::DESCRIPTION.variables[k as usize].kind {
                    Kind::Real => self.values.set_real(k, part.get_real(vr)),
                    Kind::Boolean => self.values.set_boolean(k, part.get_boolean(vr)),
                    _ => self.values.set_integer(k, part.get_integer(vr)),
                }
            }
        }
    }

    /// Every part's own checks: its parameters and inputs in their ranges, its clock, its
    /// consistency (so a forged serialized state cannot hide a bad value inside a part).
    fn validate(&self) -> Result<(), String> {
        for (part, (name, _)) in self.parts.iter().zip(PARTS) {
            part.validate(self.started)
                .map_err(|why| format!("{name}: {why}"))?;
        }
        Ok(())
    }

    fn exit_initialization(&mut self) -> Result<(), String> {
        wiring::apply_ties(&mut self.parts, &self.values);
        for (part, (name, _)) in self.parts.iter_mut().zip(PARTS) {
            part.exit_initialization()
                .map_err(|why| format!("{name}: {why}"))?;
        }
        self.started = false;
        Ok(())
    }

    fn sample_period(&self) -> Option<f64> {
        Some(self.macro_step())
    }

    /// The first sample (at the end of initialization) starts the parts' clocks; every
    /// later one is a macro step.
    fn sample(&mut self, time: f64) {
        if self.started {
            self.failure = self.macro_step_parts().err();
            return;
        }
        for part in &mut self.parts {
            part.start(time);
            part.refresh();
        }
        self.macro_time = time;
        self.started = true;
    }

    fn checked_sample(&mut self, time: f64) -> Result<(), String> {
        self.sample(time);
        self.failure.take().map_or(Ok(()), Err)
    }

    fn solver_step(&self) -> f64 {
        self.macro_step()
    }

    fn visit_state(&mut self, visitor: &mut dyn StateVisitor) {
        self.values.visit(visitor);
        visitor.real(&mut self.macro_time);
        visitor.boolean(&mut self.started);
        for part in &mut self.parts {
            part.visit_state(visitor);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fmus::REGISTRY;

    fn value_reference(name: &str) -> u32 {
        md::DESCRIPTION
            .variables
            .iter()
            .find(|v| v.name == name)
            .unwrap_or_else(|| panic!("no variable {name}"))
            .value_reference
    }

    #[test]
    fn every_part_is_in_the_registry() {
        for (name, identifier) in PARTS {
            assert!(
                REGISTRY
                    .iter()
                    .any(|r| r.description.identifier == identifier),
                "{name}"
            );
        }
    }

    #[test]
    fn ties_follow_and_an_explicit_value_wins() {
        let mut fmu = SbwVehicleFmu::new();
        let fourws = PARTS.iter().position(|p| p.0 == "fourws").unwrap();
        let m = fmu.parts[fourws]
            .description()
            .variables
            .iter()
            .find(|v| v.name == "m")
            .unwrap()
            .value_reference;
        assert_eq!(fmu.parts[fourws].get_real(m), 1573.0);
        fmu.set_real(value_reference("vehicle.m"), 1800.0);
        assert_eq!(fmu.parts[fourws].get_real(m), 1800.0);
        fmu.set_real(value_reference("fourws.m"), 1200.0);
        assert_eq!(fmu.parts[fourws].get_real(m), 1200.0);
        fmu.set_real(value_reference("vehicle.m"), 1700.0);
        assert_eq!(fmu.parts[fourws].get_real(m), 1200.0);
        fmu.set_real(value_reference("fourws.m"), 0.0);
        assert_eq!(fmu.parts[fourws].get_real(m), 1700.0);
    }

    #[test]
    fn the_road_feeds_the_vehicle_and_the_controllers_estimate() {
        let mut fmu = SbwVehicleFmu::new();
        let fourws = PARTS.iter().position(|p| p.0 == "fourws").unwrap();
        let mu = fmu.parts[fourws]
            .description()
            .variables
            .iter()
            .find(|v| v.name == "mu")
            .unwrap()
            .value_reference;
        assert_eq!(fmu.parts[fourws].get_real(mu), 0.675);
        fmu.set_real(value_reference("mu_rl"), 0.3);
        assert_eq!(fmu.parts[fourws].get_real(mu), 0.3);
    }

    #[test]
    fn picosecond_rounding_matches_the_master() {
        let mut t = 0.0;
        for k in 1..=20_000u32 {
            t = round_to_picosecond(t + 1e-3);
            assert_eq!(t, f64::from(k) / 1000.0);
        }
    }
}
