//! The Co-Simulation functions (FMI 2.0 section 4.2): `fmi2DoStep` integrates the model's
//! continuous states with RK4 in equal sub-steps no longer than the model's `solver_step`,
//! and the status queries. Steps are synchronous; input interpolation and output derivatives
//! are not provided (`canInterpolateInputs="false"`, `maxOutputDerivativeOrder="0"`).

use super::instance::Instance;
use super::model::Model;
use super::state::{ModelState, allowed};
use super::types::{FMI2_FALSE, FMI2_TRUE, Fmi2Boolean, Interface, Status, StatusKind};
use crate::solver::Ode;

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

/// How far the master's communication point may lie from the instance's time: a millionth
/// of the step, plus rounding of the time itself.
fn time_tolerance(time: f64, step: f64) -> f64 {
    1e-6 * step + 8.0 * f64::EPSILON * time.abs()
}

impl<M: Model> Instance<M> {
    /// Time of the next sample of a sampled model.
    fn next_sample(&self) -> Option<f64> {
        let period = self.model.sample_period()?;
        Some(self.clock.sample_origin + self.clock.samples_taken as f64 * period)
    }

    /// Integrates the continuous states from the instance time to `target`. When a state
    /// turns non-finite, stops at the last good sub-step, enters `StepFailed` and returns
    /// the `fmi2Discard` to report.
    fn advance(&mut self, target: f64) -> Result<(), Status> {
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
                self.state = ModelState::StepFailed;
                self.log.warning(
                    Status::Discard,
                    &format!(
                        "fmi2DoStep: a state became non-finite after t = {reached}; \
                         the step stops there instead of at {target}"
                    ),
                );
                return Err(Status::Discard);
            }
        }
        self.clock.time = target;
        self.clock.last_successful_time = target;
        Ok(())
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
                if !t.is_finite() || (t - s.clock.time).abs() > time_tolerance(s.clock.time, step) {
                    return Err(format!(
                        "currentCommunicationPoint = {t} does not match the instance time {}",
                        s.clock.time
                    ));
                }
                let end = t + step;
                let tolerance = time_tolerance(end, step);
                while let Some(sample_time) = s.next_sample().filter(|&ts| ts <= end + tolerance) {
                    if let Err(status) = s.advance(sample_time.max(s.clock.time)) {
                        return Ok(status);
                    }
                    s.model.sample(sample_time);
                    s.clock.samples_taken += 1;
                    s.dirty = true;
                }
                match s.advance(end) {
                    Ok(()) => Ok(Status::Ok),
                    Err(status) => Ok(status),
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
