//! The Model Exchange functions (FMI 2.0 section 3.2): time, continuous states, derivatives,
//! nominals, and the event-mode handshake. The models of this crate have no state events and
//! no time events, so event mode only passes the importer through.

use super::instance::Instance;
use super::state::{ModelState, allowed};
use super::types::{EventInfo, FMI2_FALSE, Fmi2Boolean, Interface, Status};
use crate::fmi::model::Model;

/// The Model Exchange functions on safe arguments (`None` = a NULL pointer).
pub trait ModelExchange {
    fn enter_event_mode(&mut self) -> Status;
    fn new_discrete_states(&mut self, info: Option<&mut EventInfo>) -> Status;
    fn enter_continuous_time_mode(&mut self) -> Status;
    fn completed_integrator_step(
        &mut self,
        enter_event_mode: Option<&mut Fmi2Boolean>,
        terminate_simulation: Option<&mut Fmi2Boolean>,
    ) -> Status;
    fn set_time(&mut self, time: f64) -> Status;
    fn set_continuous_states(&mut self, x: Option<&[f64]>) -> Status;
    fn get_derivatives(&mut self, dx: Option<&mut [f64]>) -> Status;
    fn get_event_indicators(&mut self, indicators: Option<&mut [f64]>) -> Status;
    fn get_continuous_states(&mut self, x: Option<&mut [f64]>) -> Status;
    fn get_nominals_of_continuous_states(&mut self, nominal: Option<&mut [f64]>) -> Status;
}

/// Checks that the importer's array has exactly the model's number of states.
fn state_array<T>(array: Option<T>, len: usize, expected: usize, what: &str) -> Result<T, String> {
    if len != expected {
        return Err(format!(
            "{what} has {len} elements, the model has {expected} states"
        ));
    }
    array.ok_or_else(|| format!("{what} is NULL"))
}

impl<M: Model> ModelExchange for Instance<M> {
    fn enter_event_mode(&mut self) -> Status {
        self.run_for(
            Interface::ModelExchange,
            "fmi2EnterEventMode",
            allowed::ENTER_EVENT_MODE,
            |s| {
                s.state = ModelState::EventMode;
                Ok(Status::Ok)
            },
        )
    }

    fn new_discrete_states(&mut self, info: Option<&mut EventInfo>) -> Status {
        self.run_for(
            Interface::ModelExchange,
            "fmi2NewDiscreteStates",
            allowed::NEW_DISCRETE_STATES,
            |_| {
                let info = info.ok_or("fmi2EventInfo is NULL")?;
                *info = EventInfo::default();
                Ok(Status::Ok)
            },
        )
    }

    fn enter_continuous_time_mode(&mut self) -> Status {
        self.run_for(
            Interface::ModelExchange,
            "fmi2EnterContinuousTimeMode",
            allowed::ENTER_CONTINUOUS_TIME_MODE,
            |s| {
                s.state = ModelState::ContinuousTimeMode;
                Ok(Status::Ok)
            },
        )
    }

    fn completed_integrator_step(
        &mut self,
        enter_event_mode: Option<&mut Fmi2Boolean>,
        terminate_simulation: Option<&mut Fmi2Boolean>,
    ) -> Status {
        self.run_for(
            Interface::ModelExchange,
            "fmi2CompletedIntegratorStep",
            allowed::COMPLETED_INTEGRATOR_STEP,
            |_| {
                *enter_event_mode.ok_or("enterEventMode is NULL")? = FMI2_FALSE;
                *terminate_simulation.ok_or("terminateSimulation is NULL")? = FMI2_FALSE;
                Ok(Status::Ok)
            },
        )
    }

    fn set_time(&mut self, time: f64) -> Status {
        self.run_for(
            Interface::ModelExchange,
            "fmi2SetTime",
            allowed::SET_TIME,
            |s| {
                if !time.is_finite() {
                    return Err(format!("time = {time} is not finite"));
                }
                s.sim.clock.time = time;
                s.sim.dirty = true;
                Ok(Status::Ok)
            },
        )
    }

    fn set_continuous_states(&mut self, x: Option<&[f64]>) -> Status {
        let len = x.map_or(0, <[f64]>::len);
        self.run_for(
            Interface::ModelExchange,
            "fmi2SetContinuousStates",
            allowed::SET_CONTINUOUS_STATES,
            |s| {
                let n = Self::description().states.len();
                let x = state_array(x, len, n, "x")?;
                if let Some(i) = x.iter().position(|v| !v.is_finite()) {
                    let name =
                        Self::description().variables[Self::description().states[i] as usize].name;
                    return Err(format!("x[{i}] ({name}) = {} refused: not finite", x[i]));
                }
                s.sim.model.set_continuous_states(x);
                s.sim.dirty = true;
                Ok(Status::Ok)
            },
        )
    }

    fn get_derivatives(&mut self, dx: Option<&mut [f64]>) -> Status {
        let len = dx.as_ref().map_or(0, |d| d.len());
        self.run_for(
            Interface::ModelExchange,
            "fmi2GetDerivatives",
            allowed::GET_DERIVATIVES,
            |s| {
                let n = Self::description().states.len();
                let dx = state_array(dx, len, n, "derivatives")?;
                s.sim.refresh();
                s.sim.model.derivatives(s.sim.clock.time, dx);
                if let Some(i) = dx.iter().position(|v| !v.is_finite()) {
                    s.log.warning(
                        Status::Discard,
                        &format!(
                            "fmi2GetDerivatives: derivative {i} is {} at t = {}",
                            dx[i], s.sim.clock.time
                        ),
                    );
                    return Ok(Status::Discard);
                }
                Ok(Status::Ok)
            },
        )
    }

    fn get_event_indicators(&mut self, indicators: Option<&mut [f64]>) -> Status {
        let len = indicators.as_ref().map_or(0, |d| d.len());
        self.run_for(
            Interface::ModelExchange,
            "fmi2GetEventIndicators",
            allowed::GET_EVENT_INDICATORS,
            |_| {
                if len != 0 {
                    return Err(format!("ni = {len}, but the model has no event indicators"));
                }
                Ok(Status::Ok)
            },
        )
    }

    fn get_continuous_states(&mut self, x: Option<&mut [f64]>) -> Status {
        let len = x.as_ref().map_or(0, |d| d.len());
        self.run_for(
            Interface::ModelExchange,
            "fmi2GetContinuousStates",
            allowed::GET_CONTINUOUS_STATES,
            |s| {
                let n = Self::description().states.len();
                s.sim.model.continuous_states(state_array(x, len, n, "x")?);
                Ok(Status::Ok)
            },
        )
    }

    fn get_nominals_of_continuous_states(&mut self, nominal: Option<&mut [f64]>) -> Status {
        let len = nominal.as_ref().map_or(0, |d| d.len());
        self.run_for(
            Interface::ModelExchange,
            "fmi2GetNominalsOfContinuousStates",
            allowed::GET_NOMINALS,
            |s| {
                let n = Self::description().states.len();
                s.sim
                    .model
                    .nominals(state_array(nominal, len, n, "x_nominal")?);
                Ok(Status::Ok)
            },
        )
    }
}
