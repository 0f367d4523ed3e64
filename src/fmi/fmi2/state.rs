//! The FMI 2.0 instance state machine: the states of sections 3.2.3 (Model Exchange) and
//! 4.2.4 (Co-Simulation), and for each function the set of states in which the standard
//! allows it to be called, and when a variable may be set.

use crate::fmi::variables::{Causality, Initial, Variability, VariableInfo};

/// The state of an instance.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ModelState {
    Instantiated,
    InitializationMode,
    /// Model Exchange only.
    EventMode,
    /// Model Exchange only.
    ContinuousTimeMode,
    /// Co-Simulation only: between steps.
    StepComplete,
    /// Co-Simulation only: the last `fmi2DoStep` returned `fmi2Discard`.
    StepFailed,
    Terminated,
    Error,
    Fatal,
}

impl ModelState {
    fn bit(self) -> u16 {
        1 << self as u16
    }

    /// Code used in serialized FMU states.
    pub fn code(self) -> u8 {
        self as u8
    }

    /// Inverse of [`ModelState::code`].
    pub fn from_code(code: u8) -> Option<Self> {
        use ModelState::*;
        [
            Instantiated,
            InitializationMode,
            EventMode,
            ContinuousTimeMode,
            StepComplete,
            StepFailed,
            Terminated,
            Error,
            Fatal,
        ]
        .into_iter()
        .find(|s| s.code() == code)
    }
}

/// A set of states.
#[derive(Debug, Clone, Copy)]
pub struct States(u16);

impl States {
    const fn of(states: &[ModelState]) -> Self {
        let mut bits = 0u16;
        let mut i = 0;
        while i < states.len() {
            bits |= 1 << states[i] as u16;
            i += 1;
        }
        States(bits)
    }

    /// Whether `state` is in the set.
    pub fn contains(self, state: ModelState) -> bool {
        self.0 & state.bit() != 0
    }
}

use ModelState::*;

/// Whether `fmi2Set*` may write the variable `v` in `state` (FMI 2.0 tables in 3.2.3 and
/// 4.2.4). In the Model Exchange continuous-time mode only continuous inputs may change.
pub fn settable_in(v: &VariableInfo, state: ModelState) -> bool {
    if v.variability == Variability::Constant {
        return false;
    }
    let input = v.causality == Causality::Input;
    let has_start = matches!(v.initial, Initial::Exact | Initial::Approx);
    match state {
        Instantiated => has_start || input,
        InitializationMode => v.initial == Initial::Exact || input,
        EventMode | StepComplete => {
            input || (v.causality == Causality::Parameter && v.variability == Variability::Tunable)
        }
        ContinuousTimeMode => input && v.variability == Variability::Continuous,
        _ => false,
    }
}

/// Where each FMI function may be called (the tables closing sections 3.2.3 and 4.2.4).
pub mod allowed {
    use super::*;

    pub const SET_DEBUG_LOGGING: States = States::of(&[
        Instantiated,
        InitializationMode,
        EventMode,
        ContinuousTimeMode,
        StepComplete,
        StepFailed,
        Terminated,
        Error,
    ]);
    pub const SETUP_EXPERIMENT: States = States::of(&[Instantiated]);
    pub const ENTER_INITIALIZATION_MODE: States = States::of(&[Instantiated]);
    pub const EXIT_INITIALIZATION_MODE: States = States::of(&[InitializationMode]);
    pub const TERMINATE: States =
        States::of(&[EventMode, ContinuousTimeMode, StepComplete, StepFailed]);
    pub const RESET: States = SET_DEBUG_LOGGING;
    pub const GET_VALUES: States = States::of(&[
        InitializationMode,
        EventMode,
        ContinuousTimeMode,
        StepComplete,
        StepFailed,
        Terminated,
        Error,
    ]);
    pub const SET_REAL: States = States::of(&[
        Instantiated,
        InitializationMode,
        EventMode,
        ContinuousTimeMode,
        StepComplete,
    ]);
    pub const SET_DISCRETE: States =
        States::of(&[Instantiated, InitializationMode, EventMode, StepComplete]);
    pub const FMU_STATE: States = SET_DEBUG_LOGGING;
    pub const DIRECTIONAL_DERIVATIVE: States = GET_VALUES;

    pub const ENTER_EVENT_MODE: States = States::of(&[EventMode, ContinuousTimeMode]);
    pub const NEW_DISCRETE_STATES: States = States::of(&[EventMode]);
    pub const ENTER_CONTINUOUS_TIME_MODE: States = States::of(&[EventMode]);
    pub const COMPLETED_INTEGRATOR_STEP: States = States::of(&[ContinuousTimeMode]);
    pub const SET_TIME: States = States::of(&[EventMode, ContinuousTimeMode]);
    pub const SET_CONTINUOUS_STATES: States = States::of(&[ContinuousTimeMode]);
    pub const GET_EVENT_INDICATORS: States = States::of(&[
        InitializationMode,
        EventMode,
        ContinuousTimeMode,
        Terminated,
        Error,
    ]);
    pub const GET_CONTINUOUS_STATES: States = GET_EVENT_INDICATORS;
    pub const GET_DERIVATIVES: States =
        States::of(&[EventMode, ContinuousTimeMode, Terminated, Error]);
    pub const GET_NOMINALS: States = States::of(&[
        Instantiated,
        EventMode,
        ContinuousTimeMode,
        Terminated,
        Error,
    ]);

    pub const SET_REAL_INPUT_DERIVATIVES: States =
        States::of(&[Instantiated, InitializationMode, StepComplete]);
    pub const GET_REAL_OUTPUT_DERIVATIVES: States =
        States::of(&[StepComplete, StepFailed, Terminated, Error]);
    pub const DO_STEP: States = States::of(&[StepComplete]);
    pub const CANCEL_STEP: States = States::of(&[]);
    pub const GET_STATUS: States = States::of(&[StepComplete, StepFailed, Terminated]);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_round_trip() {
        for s in [Instantiated, StepFailed, Fatal] {
            assert_eq!(ModelState::from_code(s.code()), Some(s));
        }
        assert_eq!(ModelState::from_code(200), None);
    }

    #[test]
    fn do_step_only_between_steps() {
        assert!(allowed::DO_STEP.contains(StepComplete));
        assert!(!allowed::DO_STEP.contains(InitializationMode));
        assert!(!allowed::DO_STEP.contains(StepFailed));
    }
}
