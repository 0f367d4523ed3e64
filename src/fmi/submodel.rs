//! A model stepped in-process, without the C API: the Co-Simulation step of FMI 2.0
//! section 4.2.2 (`fmi2DoStep`: the sampled update at each sample instant inside the step,
//! the continuous states integrated by RK4 in equal sub-steps between them) as plain
//! functions over a model, its clock and its solver work space. `fmi2DoStep` of every
//! exported instance runs [`step`]; a composite FMU (several models coupled inside one
//! FMU) runs the same function on each of its parts through [`Submodel`], so a part takes
//! exactly the steps its own FMU would take under an external master.

use super::checks::restored_state;
use super::model::{Model, StateVisitor};
use super::snapshot::{Clock, Snapshot};
use super::state::ModelState;
use super::types::Interface;
use super::variables::ModelDescription;
use crate::solver::{Ode, Rk4};

/// The model seen as an ODE in its continuous states, inputs frozen over the step.
struct ModelOde<'a, M>(&'a mut M);

impl<M: Model> Ode for ModelOde<'_, M> {
    fn dimension(&self) -> usize {
        M::DESCRIPTION.states.len()
    }
    fn derivatives(&mut self, t: f64, x: &[f64], dx: &mut [f64]) {
        self.0.set_continuous_states(x);
        self.0.derivatives(t, dx);
    }
}

/// How close to the end of a step a sample instant may fall and still be taken in it: a
/// millionth of the shorter of the step and the period, plus the rounding of the time.
pub fn sample_tolerance(time: f64, step: f64, period: f64) -> f64 {
    1e-6 * step.min(period) + 8.0 * f64::EPSILON * time.abs()
}

/// Why a step stopped early.
#[derive(Debug, Clone, PartialEq)]
pub enum StepFailure {
    /// A continuous state became non-finite after this time (the last good sub-step).
    NonFinite(f64),
    /// The model's sampled update failed at this sample time, for this reason.
    Sample(f64, String),
}

/// The work space of the integration: RK4 stages and the state vector, allocated once.
#[derive(Clone)]
pub struct Integrator {
    solver: Rk4,
    x: Vec<f64>,
}

impl Integrator {
    /// Work space for a model of `M`'s continuous states.
    pub fn new<M: Model>() -> Self {
        let n = M::DESCRIPTION.states.len();
        Self {
            solver: Rk4::new(n),
            x: vec![0.0; n],
        }
    }

    /// Integrates the continuous states of `model` from `clock.time` to `target` and moves
    /// the clock there; on a non-finite state stops at the last good sub-step.
    pub fn advance<M: Model>(
        &mut self,
        model: &mut M,
        clock: &mut Clock,
        target: f64,
    ) -> Result<(), StepFailure> {
        let start = clock.time;
        let duration = target - start;
        if !self.x.is_empty() && duration > 0.0 {
            model.continuous_states(&mut self.x);
            let max_step = model.solver_step();
            let result = {
                let mut ode = ModelOde(model);
                self.solver
                    .integrate(&mut ode, start, duration, max_step, &mut self.x)
            };
            model.set_continuous_states(&self.x);
            if let Err((reached, _)) = result {
                clock.time = reached;
                clock.last_successful_time = reached;
                return Err(StepFailure::NonFinite(reached));
            }
        }
        clock.time = target;
        clock.last_successful_time = target;
        Ok(())
    }

    /// One Co-Simulation step from the communication point `t` over `step` (checked by the
    /// caller): every sample instant up to the end, then the rest of the way.
    pub fn step<M: Model>(
        &mut self,
        model: &mut M,
        clock: &mut Clock,
        t: f64,
        step: f64,
    ) -> Result<(), StepFailure> {
        let end = t + step;
        let period = model.sample_period().unwrap_or(f64::INFINITY);
        let tolerance = sample_tolerance(end, step, period);
        while let Some(sample_time) = next_sample(model, clock).filter(|&ts| ts <= end + tolerance)
        {
            self.advance(model, clock, sample_time.max(clock.time))?;
            model
                .checked_sample(sample_time)
                .map_err(|why| StepFailure::Sample(sample_time, why))?;
            clock.samples_taken += 1;
        }
        self.advance(model, clock, end)
    }
}

/// Time of the next sample of a sampled model.
pub fn next_sample<M: Model>(model: &M, clock: &Clock) -> Option<f64> {
    let period = model.sample_period()?;
    Some(clock.sample_origin + clock.samples_taken as f64 * period)
}

/// What `fmi2ExitInitializationMode` does to the clock and a sampled model: the samples
/// count from now, and the first is taken now.
pub fn start_sampling<M: Model>(model: &mut M, clock: &mut Clock) -> Result<(), String> {
    clock.last_successful_time = clock.time;
    clock.sample_origin = clock.time;
    clock.samples_taken = 0;
    if model.sample_period().is_some() {
        model.checked_sample(clock.time)?;
        clock.samples_taken = 1;
    }
    Ok(())
}

/// One model inside a composite FMU, behind a trait object so that the composite can hold
/// parts of different types, created from the registry by model identifier.
pub trait Submodel: Send {
    fn description(&self) -> &'static ModelDescription;
    fn get_real(&self, vr: u32) -> f64;
    fn get_integer(&self, vr: u32) -> i32;
    fn get_boolean(&self, vr: u32) -> bool;
    /// Writes a value the composite has checked against its own description.
    fn set_real(&mut self, vr: u32, value: f64);
    fn set_integer(&mut self, vr: u32, value: i32);
    fn set_boolean(&mut self, vr: u32, value: bool);
    /// The model's own consistency check and design work (`fmi2ExitInitializationMode`).
    fn exit_initialization(&mut self) -> Result<(), String>;
    /// The checks of a restored FMU state (`checks::restored_state`) on the part: its
    /// parameters, inputs and states in range, its clock, and once `started`, its sampling
    /// and [`Model::validate`].
    fn validate(&self, started: bool) -> Result<(), String>;
    /// Starts the part's clock at `time` and takes its first sample.
    fn start(&mut self, time: f64) -> Result<(), String>;
    /// One step from the communication point `t`, as `fmi2DoStep(t, step)` would take it.
    fn step(&mut self, t: f64, step: f64) -> Result<(), StepFailure>;
    /// Recomputes the outputs from the current states and inputs.
    fn refresh(&mut self);
    /// Back to the state after instantiation.
    fn reset(&mut self);
    /// Visits the clock and the model's state, for FMU-state serialization.
    fn visit_state(&mut self, visitor: &mut dyn StateVisitor);
    fn clone_box(&self) -> Box<dyn Submodel>;
}

/// A model with its clock and integrator: what an [`super::Instance`] steps, without the
/// FMI state machine, checks and logging.
#[derive(Clone)]
pub struct Part<M: Model> {
    model: M,
    clock: Clock,
    integrator: Integrator,
}

/// A fresh part of model `M`, as a trait object.
pub fn new_submodel<M: Model>() -> Box<dyn Submodel> {
    Box::new(Part::<M> {
        model: M::new(),
        clock: Clock::default(),
        integrator: Integrator::new::<M>(),
    })
}

impl<M: Model> Submodel for Part<M> {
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
    fn set_real(&mut self, vr: u32, value: f64) {
        self.model.set_real(vr, value);
    }
    fn set_integer(&mut self, vr: u32, value: i32) {
        self.model.set_integer(vr, value);
    }
    fn set_boolean(&mut self, vr: u32, value: bool) {
        self.model.set_boolean(vr, value);
    }
    fn exit_initialization(&mut self) -> Result<(), String> {
        self.model.validate()?;
        self.model.exit_initialization()
    }
    fn validate(&self, started: bool) -> Result<(), String> {
        let state = if started {
            ModelState::StepComplete
        } else {
            ModelState::Instantiated
        };
        let snapshot = Snapshot {
            model: self.model.clone(),
            clock: self.clock,
            state_code: state.code(),
        };
        restored_state(Interface::CoSimulation, &snapshot)
    }
    fn start(&mut self, time: f64) -> Result<(), String> {
        self.clock = Clock {
            time,
            ..Clock::default()
        };
        start_sampling(&mut self.model, &mut self.clock)
    }
    fn step(&mut self, t: f64, step: f64) -> Result<(), StepFailure> {
        self.integrator
            .step(&mut self.model, &mut self.clock, t, step)
    }
    fn refresh(&mut self) {
        self.model.update(self.clock.time);
    }
    fn reset(&mut self) {
        self.model = M::new();
        self.clock = Clock::default();
    }
    fn visit_state(&mut self, visitor: &mut dyn StateVisitor) {
        visitor.real(&mut self.clock.time);
        visitor.real(&mut self.clock.last_successful_time);
        visitor.real(&mut self.clock.sample_origin);
        visitor.word(&mut self.clock.samples_taken);
        self.model.visit_state(visitor);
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
