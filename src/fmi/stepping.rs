//! The Co-Simulation loop, free of any FMI version: a model, its clock and the RK4 solver,
//! stepped from one communication point to the next. An FMI 2.0 `fmi2DoStep` (and an FMI
//! 3.0 `fmi3DoStep` later) only adds its state machine and status codes around
//! [`Simulation::step`], which checks the step and runs [`Integrator::step`]; the
//! integrator works on any model and clock, so a composite FMU steps each of its parts
//! exactly as the part's own FMU would be stepped.
//!
//! Every step is checked before any work is done: the step size is finite and positive, the
//! communication point is the instance's time (within [`time_tolerance`], relative to the
//! time and not to the step), the step does not pass a defined stop time, and its work —
//! RK4 sub-steps plus samples — stays within the model's `max_substeps` parameter, as
//! CVODE's `mxstep` bounds an integrator's steps. A refused step leaves everything as it
//! was. Within the step, the continuous states are integrated with RK4 in equal sub-steps no
//! longer than the model's `solver_step`, and a sampled model's discrete update runs at
//! each sample instant `t0 + k period`.

use super::model::Model;
use super::snapshot::Clock;
use crate::solver::{Ode, Rk4};

/// How far a communication point may lie from the instance's time, and the end of a step
/// beyond the stop time: a billionth of the time, at least of one second. That covers a
/// master that computes `t = k h` instead of adding `h` up (or rounds its time to 12
/// digits), and never a whole step: the tolerance does not grow with the step size.
pub fn time_tolerance(time: f64) -> f64 {
    1e-9 * time.abs().max(1.0)
}

/// How close to the end of a step a sample instant may fall and still be taken in it: a
/// millionth of the shorter of the step and the period, plus the rounding of the time.
pub fn sample_tolerance(time: f64, step: f64, period: f64) -> f64 {
    1e-6 * step.min(period) + 8.0 * f64::EPSILON * time.abs()
}

/// A count held as a float, in digits while it is exact and in exponent form beyond.
fn count(n: f64) -> String {
    if n.abs() < 1e15 {
        format!("{n:.0}")
    } else {
        format!("{n:e}")
    }
}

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

/// Why a step stopped early.
#[derive(Debug, Clone, PartialEq)]
pub enum StepFailure {
    /// A continuous state became non-finite after this time (the last good sub-step).
    NonFinite(f64),
    /// The model's sampled update failed at this sample time, for this reason.
    Sample(f64, String),
}

/// The work space of the integration: RK4 stages and the state vector, allocated once. Its
/// methods step any model with its clock, so a composite FMU can step each of its parts
/// exactly as the part's own FMU would be stepped.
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

/// What the end of initialization does to the clock and a sampled model: the samples count
/// from now, and the first is taken now.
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

/// A model with its time keeping and solver: what an FMI instance steps.
pub struct Simulation<M: Model> {
    pub model: M,
    pub clock: Clock,
    /// States and inputs changed since the model last computed its outputs.
    pub dirty: bool,
    /// The stop time of the experiment, if one was defined: no step may pass it.
    pub stop_time: Option<f64>,
    integrator: Integrator,
}

impl<M: Model> Simulation<M> {
    /// The model at its start values, at time 0.
    pub fn new() -> Self {
        Self {
            model: M::new(),
            clock: Clock::default(),
            dirty: true,
            stop_time: None,
            integrator: Integrator::new::<M>(),
        }
    }

    /// Lets the model recompute what depends on states and inputs, once per change.
    pub fn refresh(&mut self) {
        if self.dirty {
            self.model.update(self.clock.time);
            self.dirty = false;
        }
    }

    /// Starts the clock at the end of initialization and takes a sampled model's sample 0.
    pub fn start(&mut self) -> Result<(), String> {
        self.dirty = true;
        start_sampling(&mut self.model, &mut self.clock)
    }

    /// Samples that fall in a step ending at `end`, as a float (it may be astronomically
    /// large for a garbage step size).
    fn samples_until(&self, end: f64, tolerance: f64) -> f64 {
        match (
            self.model.sample_period(),
            next_sample(&self.model, &self.clock),
        ) {
            (Some(period), Some(next)) if next <= end + tolerance => {
                ((end + tolerance - next) / period).floor() + 1.0
            }
            _ => 0.0,
        }
    }

    /// Refuses a step whose RK4 sub-steps plus samples would exceed `max_substeps`, before
    /// any of it is done.
    fn check_work(&self, step: f64, end: f64) -> Result<(), String> {
        let Some(vr) = M::DESCRIPTION.max_substeps else {
            return Ok(());
        };
        let limit = self.model.get_integer(vr);
        let period = self.model.sample_period().unwrap_or(f64::INFINITY);
        let samples = self.samples_until(end, sample_tolerance(end, step, period));
        let substeps = if M::DESCRIPTION.states.is_empty() {
            0.0
        } else {
            // Each sample instant splits one sub-step in two at most.
            (step / self.model.solver_step()).ceil() + samples
        };
        let work = substeps + samples;
        if work.is_nan() || work > f64::from(limit) {
            return Err(format!(
                "communicationStepSize = {step} needs {} solver sub-steps and samples \
                 ({} sub-steps of at most {} s, {} samples), more than the limit \
                 max_substeps = {limit}; take shorter steps or raise the parameter \
                 max_substeps",
                count(work),
                count(substeps),
                self.model.solver_step(),
                count(samples)
            ));
        }
        Ok(())
    }

    /// The checks of a step from `t` by `step`, before any work; `Ok` with its end.
    fn check_step(&self, t: f64, step: f64) -> Result<f64, String> {
        if step.is_nan() || step <= 0.0 || step.is_infinite() {
            return Err(format!(
                "communicationStepSize = {step} must be > 0 and finite"
            ));
        }
        if !t.is_finite() || (t - self.clock.time).abs() > time_tolerance(self.clock.time) {
            return Err(format!(
                "currentCommunicationPoint = {t} does not match the instance time {}",
                self.clock.time
            ));
        }
        let end = t + step;
        // Twice the tolerance: a master that clips its last step to the stop time with a
        // relative comparison (fmpy's `isclose`) may end a rounding beyond it.
        if let Some(stop) = self.stop_time
            && end > stop + 2.0 * time_tolerance(stop)
        {
            return Err(format!(
                "the step from {t} by {step} ends at {end}, after the stop time {stop} \
                 of the experiment"
            ));
        }
        self.check_work(step, end)?;
        Ok(end)
    }

    /// One communication step from `t` by `step`: refused with `Err(message)` before any
    /// work (nothing changed), or taken, with the outcome of the integration.
    pub fn step(&mut self, t: f64, step: f64) -> Result<Result<(), StepFailure>, String> {
        self.check_step(t, step)?;
        let outcome = self
            .integrator
            .step(&mut self.model, &mut self.clock, t, step);
        self.dirty = true;
        Ok(outcome)
    }
}

impl<M: Model> Default for Simulation<M> {
    fn default() -> Self {
        Self::new()
    }
}
