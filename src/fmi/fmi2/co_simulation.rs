//! The Co-Simulation functions (FMI 2.0 section 4.2): `fmi2DoStep` integrates the model's
//! continuous states with RK4 in equal sub-steps no longer than the model's `solver_step`,
//! and the status queries. Steps are synchronous; input interpolation and output derivatives
//! are not provided (`canInterpolateInputs="false"`, `maxOutputDerivativeOrder="0"`).
//! The loop itself is version-neutral: [`crate::fmi::stepping`].

use super::instance::Instance;
use super::state::{ModelState, allowed};
use super::types::{FMI2_FALSE, FMI2_TRUE, Fmi2Boolean, Interface, Status, StatusKind};
use crate::fmi::model::Model;
use crate::fmi::stepping::StepEnd;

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
            |s| match s.sim.step(current_communication_point, step)? {
                StepEnd::Completed => Ok(Status::Ok),
                StepEnd::Failed { reached, target } => {
                    s.state = ModelState::StepFailed;
                    s.log.warning(
                        Status::Discard,
                        &format!(
                            "fmi2DoStep: a state became non-finite after t = {reached}; \
                             the step stops there instead of at {target}"
                        ),
                    );
                    Ok(Status::Discard)
                }
                StepEnd::SampleFailed { time, target, why } => {
                    s.state = ModelState::StepFailed;
                    s.log.warning(
                        Status::Discard,
                        &format!(
                            "fmi2DoStep: the update at t = {time} failed: {why}; the step \
                             stops there instead of at {target}"
                        ),
                    );
                    Ok(Status::Discard)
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
                    *value.ok_or("value is NULL")? = s.sim.clock.last_successful_time;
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
