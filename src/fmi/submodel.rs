//! A model stepped in-process, without the C API, as a part of a composite FMU (several
//! models coupled inside one FMU). Each part is a [`Simulation`], the same loop `fmi2DoStep`
//! runs (its checks, its samples at its own sample instants, its RK4 sub-steps), so a part
//! takes exactly the steps its own FMU would take under an external master. The trait
//! object [`Submodel`] lets a composite hold parts of different types, created from the
//! registry by model identifier.

use super::checks::restored_content;
use super::model::{Model, StateVisitor};
use super::snapshot::{Clock, Snapshot};
use super::stepping::{Simulation, StepEnd};
use super::variables::ModelDescription;

/// One model inside a composite FMU.
pub trait Submodel: Send {
    fn description(&self) -> &'static ModelDescription;
    fn get_real(&self, vr: u32) -> f64;
    fn get_integer(&self, vr: u32) -> i32;
    fn get_boolean(&self, vr: u32) -> bool;
    fn get_string(&self, vr: u32) -> &str;
    /// Writes a value the composite has checked against its own description.
    fn set_real(&mut self, vr: u32, value: f64);
    fn set_integer(&mut self, vr: u32, value: i32);
    fn set_boolean(&mut self, vr: u32, value: bool);
    fn set_string(&mut self, vr: u32, value: &str);
    /// The composite FMU's resources folder ([`Model::set_resource_location`]).
    fn set_resource_location(&mut self, resources: Option<&std::path::Path>);
    /// What `fmi2ExitInitializationMode` asks of the model: its consistency check and
    /// design work.
    fn exit_initialization(&mut self) -> Result<(), String>;
    /// The checks of a restored FMU state (`checks::restored_content`) on the part: its
    /// parameters, inputs and states in range, its clock, and once `started`, its sampling
    /// and [`Model::validate`].
    fn validate(&self, started: bool) -> Result<(), String>;
    /// Starts the part's clock at `time` and takes its first sample.
    fn start(&mut self, time: f64);
    /// One step from the communication point `t`, as `fmi2DoStep(t, step)` would take it;
    /// `Err` says why it was refused or stopped early.
    fn step(&mut self, t: f64, step: f64) -> Result<(), String>;
    /// Recomputes the outputs from the current states and inputs, if they changed.
    fn refresh(&mut self);
    /// Visits the clock and the model's state, for FMU-state serialization.
    fn visit_state(&mut self, visitor: &mut dyn StateVisitor);
    fn clone_box(&self) -> Box<dyn Submodel>;
}

/// A fresh part of model `M`, as a trait object.
pub fn new_submodel<M: Model>() -> Box<dyn Submodel> {
    Box::new(Simulation::<M>::new())
}

impl<M: Model> Submodel for Simulation<M> {
    fn description(&self) -> &'static ModelDescription {
        M::DESCRIPTION
    }
    fn get_real(&self, vr: u32) -> f64 {
        self.model.get_real(vr)
    }
    fn get_integer(&self, vr: u32) -> i32 {
        self.model.get_integer(vr)
    }
    fn get_boolean(&self, vr: u32) -> bool {
        self.model.get_boolean(vr)
    }
    fn get_string(&self, vr: u32) -> &str {
        self.model.get_string(vr)
    }
    fn set_real(&mut self, vr: u32, value: f64) {
        self.model.set_real(vr, value);
        self.dirty = true;
    }
    fn set_integer(&mut self, vr: u32, value: i32) {
        self.model.set_integer(vr, value);
        self.dirty = true;
    }
    fn set_boolean(&mut self, vr: u32, value: bool) {
        self.model.set_boolean(vr, value);
        self.dirty = true;
    }
    fn set_string(&mut self, vr: u32, value: &str) {
        self.model.set_string(vr, value);
        self.dirty = true;
    }
    fn set_resource_location(&mut self, resources: Option<&std::path::Path>) {
        self.model.set_resource_location(resources);
    }
    fn exit_initialization(&mut self) -> Result<(), String> {
        self.model.validate()?;
        self.model.exit_initialization()
    }
    fn validate(&self, started: bool) -> Result<(), String> {
        let snapshot = Snapshot {
            model: self.model.clone(),
            clock: self.clock,
            state_code: 0,
        };
        restored_content(&snapshot, started, true)
    }
    fn start(&mut self, time: f64) {
        self.clock = Clock {
            time,
            ..Clock::default()
        };
        Simulation::start(self);
    }
    fn step(&mut self, t: f64, step: f64) -> Result<(), String> {
        match Simulation::step(self, t, step)? {
            StepEnd::Completed => Ok(()),
            StepEnd::Failed { reached, .. } => {
                Err(format!("a state became non-finite after t = {reached}"))
            }
            StepEnd::SampleFailed { time, why, .. } => {
                Err(format!("the update at t = {time} failed: {why}"))
            }
        }
    }
    fn refresh(&mut self) {
        Simulation::refresh(self);
    }
    fn visit_state(&mut self, visitor: &mut dyn StateVisitor) {
        visitor.real(&mut self.clock.time);
        visitor.real(&mut self.clock.last_successful_time);
        visitor.real(&mut self.clock.sample_origin);
        visitor.word(&mut self.clock.samples_taken);
        self.model.visit_state(visitor);
        self.dirty = true;
    }
    fn clone_box(&self) -> Box<dyn Submodel> {
        Box::new(self.clone())
    }
}

impl Clone for Box<dyn Submodel> {
    fn clone(&self) -> Self {
        self.clone_box()
    }
}
