//! The Co-Simulation functions (FMI 2.0 section 4.2): `fmi2DoStep` integrates the model's
//! continuous states with RK4 in equal sub-steps no longer than the model's `solver_step`,
//! and the status queries. Steps are synchronous; input interpolation and output derivatives
//! are not provided (`canInterpolateInputs="false"`, `maxOutputDerivativeOrder="0"`).
//!
//! Every step is checked before any work is done: the step size is finite and positive, the
//! communication point is the instance's time (within [`time_tolerance`], relative to the
//! time and not to the step), the step does not pass a stop time given to
//! `fmi2SetupExperiment`, and its work — RK4 sub-steps plus samples — stays within the
//! model's `max_substeps` parameter, as CVODE's `mxstep` bounds an integrator's steps. A
//! refused step returns `fmi2Error` with a log line and leaves the instance as it was.

use super::instance::Instance;
use super::model::Model;
use super::state::{ModelState, allowed};
use super::submodel::{StepFailure, next_sample, sample_tolerance};
use super::types::{FMI2_FALSE, FMI2_TRUE, Fmi2Boolean, Interface, Status, StatusKind};

/// The Co-Simulation functions on safe arguments (`None` = a NULL pointer).
pub trait CoSimulation {
    fn set_real_input_derivatives(&mut self) -> Status;
    fn get_real_output_derivatives(&mut self) -> Status;
    fn do_step(&mut self, current_communication_point: f64, step: f64) -> Status;
    fn cancel_step(&mut self) -> Status;
    fn get_status(&mut self, kind: Option<StatusKind>, value: Option<&mut Status>) -> Status;
    fn get_real_status(&mut self, kind: Option<StatusKind>, value: Option<&mut f64>) -> Status;
    fn get_integer_status(&mut self, kind: Option<StatusKind>) -> Status;
    fn get_boolean_status(
        &mut self,
        kind: Option<StatusKind>,
        value: Option<&mut Fmi2Boolean>,
    ) -> Status;
    fn get_string_status(&mut self, kind: Option<StatusKind>) -> Status;
}

/// How far the master's communication point may lie from the instance's time, and the end
/// of a step beyond the stop time: a billionth of the time, at least of one second. That
/// covers a master that computes `t = k h` instead of adding `h` up (or rounds its time to
/// 12 digits), and never a whole step: the tolerance does not grow with the step size.
pub fn time_tolerance(time: f64) -> f64 {
    1e-9 * time.abs().max(1.0)
}

impl<M: Model> Instance<M> {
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
                "communicationStepSize = {step} needs {work:e} solver sub-steps and samples \
                 ({substeps:e} sub-steps of at most {} s, {samples:e} samples), more than \
                 the limit max_substeps = {limit}; take shorter steps or raise the parameter \
                 max_substeps",
                self.model.solver_step()
            ));
        }
        Ok(())
    }

    /// Logs a step that stopped early, enters `StepFailed` and gives the status to return.
    fn step_failed(&mut self, failure: StepFailure, target: f64) -> Status {
        self.state = ModelState::StepFailed;
        let why = match failure {
            StepFailure::NonFinite(reached) => {
                format!("a state became non-finite after t = {reached}")
            }
            StepFailure::Sample(time, why) => format!("the update at t = {time} failed: {why}"),
        };
        self.log.warning(
            Status::Discard,
            &format!(
                "fmi2DoStep: {why}; the step stops at t = {} instead of {target}",
                self.clock.time
            ),
        );
        Status::Discard
    }
}

impl<M: Model> CoSimulation for Instance<M> {
    fn set_real_input_derivatives(&mut self) -> Status {
        self.run_for(
            Interface::CoSimulation,
            "fmi2SetRealInputDerivatives",
            allowed::SET_REAL_INPUT_DERIVATIVES,
            |_| Err("inputs are not interpolated (canInterpolateInputs=\"false\")".into()),
        )
    }

    fn get_real_output_derivatives(&mut self) -> Status {
        self.run_for(
            Interface::CoSimulation,
            "fmi2GetRealOutputDerivatives",
            allowed::GET_REAL_OUTPUT_DERIVATIVES,
            |_| Err("output derivatives are not provided (maxOutputDerivativeOrder=\"0\")".into()),
        )
    }

    fn do_step(&mut self, current_communication_point: f64, step: f64) -> Status {
        self.run_for(
            Interface::CoSimulation,
            "fmi2DoStep",
            allowed::DO_STEP,
            |s| {
                if step.is_nan() || step <= 0.0 || step.is_infinite() {
                    return Err(format!(
                        "communicationStepSize = {step} must be > 0 and finite"
                    ));
                }
                let t = current_communication_point;
                if !t.is_finite() || (t - s.clock.time).abs() > time_tolerance(s.clock.time) {
                    return Err(format!(
                        "currentCommunicationPoint = {t} does not match the instance time {}",
                        s.clock.time
                    ));
                }
                let end = t + step;
                if let Some(stop) = s.stop_time
                    && end > stop + 2.0 * time_tolerance(stop)
                {
                    return Err(format!(
                        "the step from {t} by {step} ends at {end}, after the stop time {stop} \
                         given to fmi2SetupExperiment"
                    ));
                }
                s.check_work(step, end)?;
                let result = s.integrator.step(&mut s.model, &mut s.clock, t, step);
                s.dirty = true;
                match result {
                    Ok(()) => Ok(Status::Ok),
                    Err(failure) => Ok(s.step_failed(failure, end)),
                }
            },
        )
    }

    fn cancel_step(&mut self) -> Status {
        self.run_for(
            Interface::CoSimulation,
            "fmi2CancelStep",
            allowed::CANCEL_STEP,
            |_| Err("steps are synchronous: nothing to cancel".into()),
        )
    }

    fn get_status(&mut self, kind: Option<StatusKind>, value: Option<&mut Status>) -> Status {
        self.run_for(
            Interface::CoSimulation,
            "fmi2GetStatus",
            allowed::GET_STATUS,
            |_| match kind {
                Some(StatusKind::DoStepStatus) => Err(
                    "fmi2DoStepStatus is only defined after fmi2Pending; steps are synchronous"
                        .into(),
                ),
                _ => {
                    let _ = value;
                    Err(format!("status kind {kind:?} has no fmi2Status value"))
                }
            },
        )
    }

    fn get_real_status(&mut self, kind: Option<StatusKind>, value: Option<&mut f64>) -> Status {
        self.run_for(
            Interface::CoSimulation,
            "fmi2GetRealStatus",
            allowed::GET_STATUS,
            |s| match kind {
                Some(StatusKind::LastSuccessfulTime) => {
                    *value.ok_or("value is NULL")? = s.clock.last_successful_time;
                    Ok(Status::Ok)
                }
                _ => Err(format!("status kind {kind:?} has no Real value")),
            },
        )
    }

    fn get_integer_status(&mut self, kind: Option<StatusKind>) -> Status {
        self.run_for(
            Interface::CoSimulation,
            "fmi2GetIntegerStatus",
            allowed::GET_STATUS,
            |_| Err(format!("status kind {kind:?} has no Integer value")),
        )
    }

    fn get_boolean_status(
        &mut self,
        kind: Option<StatusKind>,
        value: Option<&mut Fmi2Boolean>,
    ) -> Status {
        self.run_for(
            Interface::CoSimulation,
            "fmi2GetBooleanStatus",
            allowed::GET_STATUS,
            |s| match kind {
                Some(StatusKind::Terminated) => {
                    let terminated = s.state == ModelState::Terminated;
                    *value.ok_or("value is NULL")? =
                        if terminated { FMI2_TRUE } else { FMI2_FALSE };
                    Ok(Status::Ok)
                }
                _ => Err(format!("status kind {kind:?} has no Boolean value")),
            },
        )
    }

    fn get_string_status(&mut self, kind: Option<StatusKind>) -> Status {
        self.run_for(
            Interface::CoSimulation,
            "fmi2GetStringStatus",
            allowed::GET_STATUS,
            |_| {
                Err(format!(
                    "status kind {kind:?} has no String value; steps are synchronous"
                ))
            },
        )
    }
}
