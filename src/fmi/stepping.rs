//! The Co-Simulation loop, free of any FMI version: a model, its clock and the RK4 solver,
//! stepped from one communication point to the next. An FMI 2.0 `fmi2DoStep` (and an FMI
//! 3.0 `fmi3DoStep` later) only adds its state machine and status codes around
//! [`Simulation::step`].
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
fn sample_tolerance(time: f64, step: f64, period: f64) -> f64 {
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

/// How a step that was not refused ended.
#[derive(Debug, Clone, PartialEq)]
pub enum StepEnd {
    /// The instance is at the end of the step.
    Completed,
    /// A state turned non-finite; the instance stopped at the last good sub-step, at
    /// `reached`, short of `target`.
    Failed { reached: f64, target: f64 },
    /// The sampled update at `time` failed (a part of a composite model), for `why`; the
    /// instance stopped there, short of `target`.
    SampleFailed { time: f64, target: f64, why: String },
}

/// A model with its time keeping and solver.
#[derive(Clone)]
pub struct Simulation<M: Model> {
    pub model: M,
    pub clock: Clock,
    /// States and inputs changed since the model last computed its outputs.
    pub dirty: bool,
    /// The stop time of the experiment, if one was defined: no step may pass it.
    pub stop_time: Option<f64>,
    solver: Rk4,
    /// Work vector for the continuous states.
    x: Vec<f64>,
}

impl<M: Model> Simulation<M> {
    /// The model at its start values, at time 0.
    pub fn new() -> Self {
        let n = M::DESCRIPTION.states.len();
        Self {
            model: M::new(),
            clock: Clock::default(),
            dirty: true,
            stop_time: None,
            solver: Rk4::new(n),
            x: vec![0.0; n],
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
    pub fn start(&mut self) {
        self.dirty = true;
        self.clock.last_successful_time = self.clock.time;
        self.clock.sample_origin = self.clock.time;
        self.clock.samples_taken = 0;
        if self.model.sample_period().is_some() {
            self.model.sample(self.clock.time);
            self.clock.samples_taken = 1;
        }
    }

    /// Time of the next sample of a sampled model.
    pub fn next_sample(&self) -> Option<f64> {
        let period = self.model.sample_period()?;
        Some(self.clock.sample_origin + self.clock.samples_taken as f64 * period)
    }

    /// Samples that fall in a step ending at `end`, as a float (it may be astronomically
    /// large for a garbage step size).
    fn samples_until(&self, end: f64, tolerance: f64) -> f64 {
        match (self.model.sample_period(), self.next_sample()) {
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
        let substeps = if self.x.is_empty() {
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
                 given to fmi2SetupExperiment"
            ));
        }
        self.check_work(step, end)?;
        Ok(end)
    }

    /// One communication step from `t` by `step`: refused (`Err`, nothing changed) or done.
    pub fn step(&mut self, t: f64, step: f64) -> Result<StepEnd, String> {
        let end = self.check_step(t, step)?;
        let period = self.model.sample_period().unwrap_or(f64::INFINITY);
        let tolerance = sample_tolerance(end, step, period);
        while let Some(sample_time) = self.next_sample().filter(|&ts| ts <= end + tolerance) {
            let reached = self.advance(sample_time.max(self.clock.time));
            if reached != StepEnd::Completed {
                return Ok(reached);
            }
            let sampled = self.model.checked_sample(sample_time);
            self.dirty = true;
            if let Err(why) = sampled {
                return Ok(StepEnd::SampleFailed {
                    time: sample_time,
                    target: end,
                    why,
                });
            }
            self.clock.samples_taken += 1;
        }
        Ok(self.advance(end))
    }

    /// Integrates the continuous states from the instance time to `target`; when a state
    /// turns non-finite, stops at the last good sub-step.
    fn advance(&mut self, target: f64) -> StepEnd {
        let start = self.clock.time;
        let duration = target - start;
        if !self.x.is_empty() && duration > 0.0 {
            self.model.continuous_states(&mut self.x);
            let max_step = self.model.solver_step();
            let result = {
                let mut ode = ModelOde(&mut self.model);
                self.solver
                    .integrate(&mut ode, start, duration, max_step, &mut self.x)
            };
            self.model.set_continuous_states(&self.x);
            self.dirty = true;
            if let Err((reached, _)) = result {
                self.clock.time = reached;
                self.clock.last_successful_time = reached;
                return StepEnd::Failed { reached, target };
            }
        }
        self.clock.time = target;
        self.clock.last_successful_time = target;
        StepEnd::Completed
    }
}

impl<M: Model> Default for Simulation<M> {
    fn default() -> Self {
        Self::new()
    }
}
