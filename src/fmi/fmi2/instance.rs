//! One FMU instance: a model, its FMI state, its logger and snapshots, and the functions
//! common to Model Exchange and Co-Simulation (FMI 2.0 section 2.1: creation, debug logging,
//! initialization, getting and setting values, FMU states).
//!
//! String values (section 2.1.7): `fmi2GetString` hands out pointers into a buffer the
//! instance owns, valid until its next `fmi2GetString` (the standard asks the importer to
//! copy them before its next call); `fmi2SetString` takes UTF-8 strings of at most
//! [`checks::MAX_STRING_BYTES`] bytes.
//!
//! Every call goes through [`Instance::run`], which checks the state machine, traces the
//! call and turns a refused argument into `fmi2Error` with a log line. A refused call leaves
//! the instance in the state it was in, with its previous values, so the importer may correct
//! the call and go on; only a failed computation moves it to the `Error` state.

use super::logger::Logger;
use super::state::{ModelState, States, allowed, settable_in};
use super::types::{Fmi2Boolean, Interface, Status};
use crate::fmi::checks;
use crate::fmi::derivatives::{self, Phase, Seed, Sensitivities};
use crate::fmi::model::Model;
use crate::fmi::snapshot::{self, Clock, Snapshot, SnapshotStore};
use crate::fmi::stepping::Simulation;
use crate::fmi::variables::{Kind, ModelDescription, VariableInfo};
use std::ffi::{CStr, CString, c_char};
use std::path::PathBuf;

/// What a call body returns: the status to hand back, or why the call is refused.
pub type CallResult = Result<Status, String>;

/// An instance of model `M`.
pub struct Instance<M: Model> {
    pub(super) interface: Interface,
    pub(super) log: Logger,
    pub(super) state: ModelState,
    /// The model, its clock and solver: the version-neutral part.
    pub(super) sim: Simulation<M>,
    snapshots: SnapshotStore<M>,
    /// The FMU's resources folder from `fmuResourceLocation`, handed to every model.
    resources: Option<PathBuf>,
    /// The strings of the last `fmi2GetString`, which its returned pointers point into.
    strings_out: Vec<CString>,
    /// One slot per variable, for the derivatives of `fmi2GetDirectionalDerivative`
    /// ([`Sensitivities`]): allocated here so that the call allocates nothing.
    sensitivities: Vec<f64>,
}

impl<M: Model> Instance<M> {
    /// Creates an instance for `interface` whose models read their files from `resources`,
    /// or explains why the model cannot serve it.
    pub fn new(
        interface: Interface,
        log: Logger,
        resources: Option<PathBuf>,
    ) -> Result<Self, String> {
        let description = M::DESCRIPTION;
        let supported = match interface {
            Interface::ModelExchange => description.model_exchange,
            Interface::CoSimulation => description.co_simulation,
        };
        if !supported {
            return Err(format!(
                "{} does not support {interface:?}",
                description.identifier
            ));
        }
        let mut instance = Self {
            interface,
            log,
            state: ModelState::Instantiated,
            sim: Simulation::new(),
            snapshots: SnapshotStore::default(),
            resources,
            strings_out: Vec::new(),
            sensitivities: vec![f64::NAN; description.variables.len()],
        };
        instance.fresh_simulation();
        Ok(instance)
    }

    /// The simulation at the model's start values, as after `fmi2Instantiate`.
    fn fresh_simulation(&mut self) {
        self.sim = Simulation::new();
        self.sim
            .model
            .set_resource_location(self.resources.as_deref());
    }

    /// A model at its start values that knows the resources folder.
    fn fresh_model(&self) -> M {
        let mut model = M::new();
        model.set_resource_location(self.resources.as_deref());
        model
    }

    pub(super) fn description() -> &'static ModelDescription {
        M::DESCRIPTION
    }

    /// Runs `body` if `function` is allowed in the current state, logging the call and any
    /// refusal. `fmi2Error` from a refusal leaves the state unchanged.
    pub(super) fn run(
        &mut self,
        function: &str,
        states: States,
        body: impl FnOnce(&mut Self) -> CallResult,
    ) -> Status {
        self.log.call(|| function.to_string());
        if !states.contains(self.state) {
            self.log.error(&format!(
                "{function}: illegal call sequence: not allowed in state {:?}",
                self.state
            ));
            return Status::Error;
        }
        match body(self) {
            Ok(status) => status,
            Err(message) => {
                self.log.error(&format!("{function}: {message}"));
                Status::Error
            }
        }
    }

    /// Like [`Instance::run`], for functions of one interface only.
    pub(super) fn run_for(
        &mut self,
        interface: Interface,
        function: &str,
        states: States,
        body: impl FnOnce(&mut Self) -> CallResult,
    ) -> Status {
        if self.interface != interface {
            self.log.error(&format!(
                "{function}: not available: the instance was created for {:?}",
                self.interface
            ));
            return Status::Error;
        }
        self.run(function, states, body)
    }

    fn variable(vr: u32, kinds: &[Kind]) -> Result<&'static VariableInfo, String> {
        let v = M::DESCRIPTION
            .variable(vr)
            .ok_or_else(|| format!("unknown value reference {vr}"))?;
        if !kinds.contains(&v.kind) {
            return Err(format!(
                "value reference {vr} ({}) is {}, not {}",
                v.name,
                with_article(v.kind),
                with_article(kinds[0])
            ));
        }
        Ok(v)
    }

    fn settable(&self, v: &VariableInfo) -> Result<(), String> {
        if settable_in(v, self.state) {
            Ok(())
        } else {
            Err(format!(
                "{} ({:?} {:?}) may not be set in state {:?}",
                v.name, v.causality, v.variability, self.state
            ))
        }
    }

    /// The common checks of every setter: the value reference, the state, the range.
    fn check_value(&self, vr: u32, kinds: &[Kind], value: f64) -> Result<(), String> {
        let v = Self::variable(vr, kinds)?;
        self.settable(v)?;
        checks::real_in_range(v, value)
    }

    /// Logs the creation of the instance (category `logEvents`).
    pub fn log_event_instantiated(&self) {
        self.log.event(&format!(
            "fmi2Instantiate: {} {} as {:?}",
            M::DESCRIPTION.identifier,
            M::DESCRIPTION.guid,
            self.interface
        ));
    }

    fn snapshot(&self) -> Snapshot<M> {
        Snapshot {
            model: self.sim.model.clone(),
            clock: self.sim.clock,
            state_code: self.state.code(),
        }
    }

    fn restore(&mut self, snapshot: &Snapshot<M>) -> Result<(), String> {
        let state = ModelState::from_code(snapshot.state_code)
            .ok_or_else(|| format!("unknown state code {}", snapshot.state_code))?;
        self.sim.model = snapshot.model.clone();
        self.sim.clock = snapshot.clock;
        self.state = state;
        self.sim.dirty = true;
        Ok(())
    }
}

/// The two arrays of a get/set call: present whenever `n > 0`.
fn arrays<A: ?Sized, B>(vrs: Option<&A>, values: Option<B>) -> Result<(&A, B), String> {
    match (vrs, values) {
        (Some(v), Some(x)) => Ok((v, x)),
        (None, _) => Err("vr is NULL".into()),
        (_, None) => Err("value is NULL".into()),
    }
}

/// The FMI functions common to both interfaces, on safe arguments. `None` stands for a NULL
/// pointer where the importer passed a non-zero count.
pub trait Common {
    fn set_debug_logging(&mut self, on: bool, categories: &[Option<&CStr>]) -> Status;
    fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> Status;
    fn enter_initialization_mode(&mut self) -> Status;
    fn exit_initialization_mode(&mut self) -> Status;
    fn terminate(&mut self) -> Status;
    fn reset(&mut self) -> Status;
    fn get_real(&mut self, vrs: Option<&[u32]>, values: Option<&mut [f64]>) -> Status;
    fn get_integer(&mut self, vrs: Option<&[u32]>, values: Option<&mut [i32]>) -> Status;
    fn get_boolean(&mut self, vrs: Option<&[u32]>, values: Option<&mut [Fmi2Boolean]>) -> Status;
    /// Writes pointers to NUL-terminated copies, owned by the instance and valid until its
    /// next `fmi2GetString`.
    fn get_string(&mut self, vrs: Option<&[u32]>, values: Option<&mut [*const c_char]>) -> Status;
    fn set_real(&mut self, vrs: Option<&[u32]>, values: Option<&[f64]>) -> Status;
    fn set_integer(&mut self, vrs: Option<&[u32]>, values: Option<&[i32]>) -> Status;
    fn set_boolean(&mut self, vrs: Option<&[u32]>, values: Option<&[Fmi2Boolean]>) -> Status;
    /// `values[i]` is `None` for a NULL pointer.
    fn set_string(&mut self, vrs: Option<&[u32]>, values: Option<&[Option<&CStr>]>) -> Status;
    /// `token` is 0 for a new snapshot, or the token of one to overwrite.
    fn get_fmu_state(&mut self, token: Option<&mut usize>) -> Status;
    fn set_fmu_state(&mut self, token: usize) -> Status;
    fn free_fmu_state(&mut self, token: Option<&mut usize>) -> Status;
    fn serialized_fmu_state_size(&mut self, token: usize, size: Option<&mut usize>) -> Status;
    fn serialize_fmu_state(&mut self, token: usize, bytes: Option<&mut [u8]>) -> Status;
    fn deserialize_fmu_state(&mut self, bytes: Option<&[u8]>, token: Option<&mut usize>) -> Status;
    /// `vUnknown_ref`, `vKnown_ref`, `dvKnown`, `dvUnknown` with the counts they came with.
    fn get_directional_derivative(
        &mut self,
        unknowns: Option<&[u32]>,
        knowns: Option<&[u32]>,
        seed: Option<&[f64]>,
        out: Option<&mut [f64]>,
    ) -> Status;
    /// Number of live FMU-state snapshots (for tests and diagnostics).
    fn snapshot_count(&self) -> usize;
    /// Logs a message in the instance's name.
    fn log_error(&self, message: &str);
}

impl<M: Model> Common for Instance<M> {
    fn set_debug_logging(&mut self, on: bool, categories: &[Option<&CStr>]) -> Status {
        self.run("fmi2SetDebugLogging", allowed::SET_DEBUG_LOGGING, |s| {
            let mut names = Vec::with_capacity(categories.len());
            for (i, c) in categories.iter().enumerate() {
                let c = c.ok_or_else(|| format!("categories[{i}] is NULL"))?;
                names.push(
                    c.to_str()
                        .map_err(|_| format!("categories[{i}] is not UTF-8"))?,
                );
            }
            s.log.set_debug_logging(on, &names)?;
            Ok(Status::Ok)
        })
    }

    fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> Status {
        self.run("fmi2SetupExperiment", allowed::SETUP_EXPERIMENT, |s| {
            if !start_time.is_finite() {
                return Err(format!("startTime = {start_time} is not finite"));
            }
            if let Some(stop) = stop_time
                && (stop.is_nan() || stop < start_time)
            {
                return Err(format!(
                    "stopTime = {stop} is before startTime = {start_time}"
                ));
            }
            if let Some(tol) = tolerance
                && (tol.is_nan() || tol <= 0.0)
            {
                return Err(format!("tolerance = {tol} must be > 0"));
            }
            s.sim.clock = Clock {
                time: start_time,
                last_successful_time: start_time,
                ..Clock::default()
            };
            s.sim.stop_time = stop_time;
            s.sim.dirty = true;
            Ok(Status::Ok)
        })
    }

    fn enter_initialization_mode(&mut self) -> Status {
        self.run(
            "fmi2EnterInitializationMode",
            allowed::ENTER_INITIALIZATION_MODE,
            |s| {
                s.state = ModelState::InitializationMode;
                s.log.event("entered initialization mode");
                Ok(Status::Ok)
            },
        )
    }

    fn exit_initialization_mode(&mut self) -> Status {
        self.run(
            "fmi2ExitInitializationMode",
            allowed::EXIT_INITIALIZATION_MODE,
            |s| {
                s.sim.model.validate()?;
                s.sim.model.exit_initialization()?;
                s.sim.start();
                s.state = match s.interface {
                    Interface::ModelExchange => ModelState::EventMode,
                    Interface::CoSimulation => ModelState::StepComplete,
                };
                s.log.event(&format!("initialized, now in {:?}", s.state));
                Ok(Status::Ok)
            },
        )
    }

    fn terminate(&mut self) -> Status {
        self.run("fmi2Terminate", allowed::TERMINATE, |s| {
            s.state = ModelState::Terminated;
            s.log.event("terminated");
            Ok(Status::Ok)
        })
    }

    fn reset(&mut self) -> Status {
        self.run("fmi2Reset", allowed::RESET, |s| {
            s.fresh_simulation();
            s.state = ModelState::Instantiated;
            s.log.event("reset to the state after fmi2Instantiate");
            Ok(Status::Ok)
        })
    }

    fn get_real(&mut self, vrs: Option<&[u32]>, values: Option<&mut [f64]>) -> Status {
        self.run("fmi2GetReal", allowed::GET_VALUES, |s| {
            let (vrs, values) = arrays(vrs, values)?;
            s.sim.refresh();
            for &vr in vrs {
                Self::variable(vr, &[Kind::Real])?;
            }
            for (&vr, out) in vrs.iter().zip(values.iter_mut()) {
                *out = s.sim.model.get_real(vr);
            }
            if let Some((&vr, value)) = vrs.iter().zip(values.iter()).find(|(_, v)| !v.is_finite())
            {
                s.log.warning(
                    Status::Discard,
                    &format!(
                        "fmi2GetReal: {} is {value} at t = {}: the states have left the \
                         model's domain",
                        M::DESCRIPTION.variables[vr as usize].name,
                        s.sim.clock.time
                    ),
                );
                return Ok(Status::Discard);
            }
            Ok(Status::Ok)
        })
    }

    fn get_integer(&mut self, vrs: Option<&[u32]>, values: Option<&mut [i32]>) -> Status {
        self.run("fmi2GetInteger", allowed::GET_VALUES, |s| {
            let (vrs, values) = arrays(vrs, values)?;
            s.sim.refresh();
            for (&vr, out) in vrs.iter().zip(values.iter_mut()) {
                Self::variable(vr, &[Kind::Integer, Kind::Enumeration])?;
                *out = s.sim.model.get_integer(vr);
            }
            Ok(Status::Ok)
        })
    }

    fn get_boolean(&mut self, vrs: Option<&[u32]>, values: Option<&mut [Fmi2Boolean]>) -> Status {
        self.run("fmi2GetBoolean", allowed::GET_VALUES, |s| {
            let (vrs, values) = arrays(vrs, values)?;
            s.sim.refresh();
            for (&vr, out) in vrs.iter().zip(values.iter_mut()) {
                Self::variable(vr, &[Kind::Boolean])?;
                *out = Fmi2Boolean::from(s.sim.model.get_boolean(vr));
            }
            Ok(Status::Ok)
        })
    }

    fn get_string(&mut self, vrs: Option<&[u32]>, values: Option<&mut [*const c_char]>) -> Status {
        self.run("fmi2GetString", allowed::GET_VALUES, |s| {
            let (vrs, values) = arrays(vrs, values)?;
            for &vr in vrs {
                Self::variable(vr, &[Kind::String])?;
            }
            s.sim.refresh();
            s.strings_out.clear();
            for &vr in vrs {
                // A stored string passed `fmi2SetString`'s checks, which refuse NUL bytes.
                let text = CString::new(s.sim.model.get_string(vr))
                    .map_err(|_| format!("value reference {vr} holds a NUL byte"))?;
                s.strings_out.push(text);
            }
            for (out, text) in values.iter_mut().zip(&s.strings_out) {
                *out = text.as_ptr();
            }
            Ok(Status::Ok)
        })
    }

    fn set_real(&mut self, vrs: Option<&[u32]>, values: Option<&[f64]>) -> Status {
        self.run("fmi2SetReal", allowed::SET_REAL, |s| {
            let (vrs, values) = arrays(vrs, values)?;
            for (&vr, &value) in vrs.iter().zip(values) {
                s.check_value(vr, &[Kind::Real], value)?;
                s.sim.model.check_real(vr, value).map_err(|why| {
                    let name = M::DESCRIPTION.variables[vr as usize].name;
                    format!("{name} = {value} refused: {why}")
                })?;
            }
            for (&vr, &value) in vrs.iter().zip(values) {
                s.sim.model.set_real(vr, value);
            }
            s.sim.dirty = true;
            Ok(Status::Ok)
        })
    }

    fn set_integer(&mut self, vrs: Option<&[u32]>, values: Option<&[i32]>) -> Status {
        self.run("fmi2SetInteger", allowed::SET_DISCRETE, |s| {
            let (vrs, values) = arrays(vrs, values)?;
            for (&vr, &value) in vrs.iter().zip(values) {
                let v = Self::variable(vr, &[Kind::Integer, Kind::Enumeration])?;
                s.settable(v)?;
                checks::integer_allowed(v, value)?;
                s.sim
                    .model
                    .check_integer(vr, value)
                    .map_err(|why| format!("{} = {value} refused: {why}", v.name))?;
            }
            for (&vr, &value) in vrs.iter().zip(values) {
                s.sim.model.set_integer(vr, value);
            }
            s.sim.dirty = true;
            Ok(Status::Ok)
        })
    }

    fn set_boolean(&mut self, vrs: Option<&[u32]>, values: Option<&[Fmi2Boolean]>) -> Status {
        self.run("fmi2SetBoolean", allowed::SET_DISCRETE, |s| {
            let (vrs, values) = arrays(vrs, values)?;
            for &vr in vrs {
                let v = Self::variable(vr, &[Kind::Boolean])?;
                s.settable(v)?;
            }
            for (&vr, &value) in vrs.iter().zip(values) {
                s.sim.model.set_boolean(vr, value != 0);
            }
            s.sim.dirty = true;
            Ok(Status::Ok)
        })
    }

    fn set_string(&mut self, vrs: Option<&[u32]>, values: Option<&[Option<&CStr>]>) -> Status {
        self.run("fmi2SetString", allowed::SET_DISCRETE, |s| {
            let (vrs, values) = arrays(vrs, values)?;
            let mut texts = Vec::with_capacity(vrs.len());
            for (i, (&vr, value)) in vrs.iter().zip(values).enumerate() {
                let v = Self::variable(vr, &[Kind::String])?;
                s.settable(v)?;
                let text = value
                    .ok_or_else(|| format!("value[{i}] for {} is NULL", v.name))?
                    .to_str()
                    .map_err(|_| format!("{} refused: value[{i}] is not UTF-8", v.name))?;
                checks::string_allowed(v, text)?;
                s.sim
                    .model
                    .check_string(vr, text)
                    .map_err(|why| format!("{} = {text:?} refused: {why}", v.name))?;
                texts.push(text);
            }
            for (&vr, text) in vrs.iter().zip(texts) {
                s.sim.model.set_string(vr, text);
            }
            s.sim.dirty = true;
            Ok(Status::Ok)
        })
    }

    fn get_fmu_state(&mut self, token: Option<&mut usize>) -> Status {
        self.run("fmi2GetFMUstate", allowed::FMU_STATE, |s| {
            let token = token.ok_or("FMUstate is NULL")?;
            let snapshot = s.snapshot();
            if *token == 0 {
                *token = s.snapshots.insert(snapshot);
            } else if !s.snapshots.replace(*token, snapshot) {
                return Err(format!(
                    "FMUstate {token:#x} is not a state of this instance"
                ));
            }
            s.log.event(&format!(
                "stored FMU state {token:#x} at t = {}",
                s.sim.clock.time
            ));
            Ok(Status::Ok)
        })
    }

    fn set_fmu_state(&mut self, token: usize) -> Status {
        self.run("fmi2SetFMUstate", allowed::FMU_STATE, |s| {
            let snapshot =
                s.snapshots.get(token).cloned().ok_or_else(|| {
                    format!("FMUstate {token:#x} is not a state of this instance")
                })?;
            s.restore(&snapshot)?;
            s.log.event(&format!(
                "restored FMU state {token:#x}, t = {}",
                s.sim.clock.time
            ));
            Ok(Status::Ok)
        })
    }

    fn free_fmu_state(&mut self, token: Option<&mut usize>) -> Status {
        self.run("fmi2FreeFMUstate", allowed::FMU_STATE, |s| {
            let token = token.ok_or("FMUstate is NULL")?;
            if *token == 0 {
                return Ok(Status::Ok);
            }
            if !s.snapshots.remove(*token) {
                return Err(format!(
                    "FMUstate {token:#x} is not a state of this instance"
                ));
            }
            *token = 0;
            Ok(Status::Ok)
        })
    }

    fn serialized_fmu_state_size(&mut self, token: usize, size: Option<&mut usize>) -> Status {
        self.run("fmi2SerializedFMUstateSize", allowed::FMU_STATE, |s| {
            let size = size.ok_or("size is NULL")?;
            *size = s.serialized(token)?.len();
            Ok(Status::Ok)
        })
    }

    fn serialize_fmu_state(&mut self, token: usize, bytes: Option<&mut [u8]>) -> Status {
        self.run("fmi2SerializeFMUstate", allowed::FMU_STATE, |s| {
            let bytes = bytes.ok_or("serializedState is NULL")?;
            let data = s.serialized(token)?;
            if bytes.len() < data.len() {
                return Err(format!(
                    "size {} is smaller than the {} bytes of the state",
                    bytes.len(),
                    data.len()
                ));
            }
            bytes[..data.len()].copy_from_slice(&data);
            Ok(Status::Ok)
        })
    }

    fn deserialize_fmu_state(&mut self, bytes: Option<&[u8]>, token: Option<&mut usize>) -> Status {
        self.run("fmi2DeSerializeFMUstate", allowed::FMU_STATE, |s| {
            let bytes = bytes.ok_or("serializedState is NULL")?;
            let token = token.ok_or("FMUstate is NULL")?;
            let layout = snapshot::layout_of(M::DESCRIPTION);
            let snapshot = snapshot::deserialize(
                M::DESCRIPTION.guid,
                layout,
                bytes,
                s.fresh_model(),
                |m, v| m.visit_state(v),
            )?;
            restorable(s.interface, &snapshot)
                .map_err(|why| format!("the state is refused as a whole: {why}"))?;
            if *token != 0 && s.snapshots.replace(*token, snapshot.clone()) {
                return Ok(Status::Ok);
            }
            *token = s.snapshots.insert(snapshot);
            Ok(Status::Ok)
        })
    }

    fn get_directional_derivative(
        &mut self,
        unknowns: Option<&[u32]>,
        knowns: Option<&[u32]>,
        seed: Option<&[f64]>,
        out: Option<&mut [f64]>,
    ) -> Status {
        self.run(
            "fmi2GetDirectionalDerivative",
            allowed::DIRECTIONAL_DERIVATIVE,
            |s| {
                let unknowns = unknowns.ok_or("vUnknown_ref is NULL")?;
                let knowns = knowns.ok_or("vKnown_ref is NULL")?;
                let seed = seed.ok_or("dvKnown is NULL")?;
                let out = out.ok_or("dvUnknown is NULL")?;
                let phase = if s.state == ModelState::InitializationMode {
                    Phase::Initialization
                } else {
                    Phase::Running
                };
                derivatives::check_arguments(M::DESCRIPTION, phase, unknowns, knowns, seed)?;
                s.sim.refresh();
                let mut sensitivities = Sensitivities::new(unknowns, out, &mut s.sensitivities);
                let seed = Seed::new(knowns, seed);
                match phase {
                    Phase::Initialization => {
                        s.sim
                            .model
                            .validate()
                            .map_err(|why| format!("not at the parameters set so far: {why}"))?;
                        s.sim
                            .model
                            .initial_directional_derivative(&seed, &mut sensitivities)?
                    }
                    Phase::Running => s.sim.model.directional_derivative(
                        s.sim.clock.time,
                        &seed,
                        &mut sensitivities,
                    )?,
                }
                sensitivities.finish();
                if let Some((&vr, value)) = unknowns
                    .iter()
                    .zip(out.iter())
                    .find(|(_, v)| !v.is_finite())
                {
                    s.log.warning(
                        Status::Discard,
                        &format!(
                            "fmi2GetDirectionalDerivative: the derivative of {} is {value} at \
                             t = {}",
                            M::DESCRIPTION.variables[vr as usize].name,
                            s.sim.clock.time
                        ),
                    );
                    return Ok(Status::Discard);
                }
                Ok(Status::Ok)
            },
        )
    }

    fn snapshot_count(&self) -> usize {
        self.snapshots.len()
    }

    fn log_error(&self, message: &str) {
        self.log.error(message);
    }
}

impl<M: Model> Instance<M> {
    fn serialized(&self, token: usize) -> Result<Vec<u8>, String> {
        let snapshot = self
            .snapshots
            .get(token)
            .ok_or_else(|| format!("FMUstate {token:#x} is not a state of this instance"))?;
        Ok(snapshot::serialize(
            M::DESCRIPTION.guid,
            snapshot::layout_of(M::DESCRIPTION),
            snapshot,
            |m, v| m.visit_state(v),
        ))
    }
}

/// The states an instance of `interface` can be in when it takes a snapshot.
fn reachable(interface: Interface, state: ModelState) -> bool {
    use ModelState::*;
    match state {
        Instantiated | InitializationMode | Terminated | Error => true,
        EventMode | ContinuousTimeMode => interface == Interface::ModelExchange,
        StepComplete | StepFailed => interface == Interface::CoSimulation,
        Fatal => false,
    }
}

/// A deserialized snapshot is one this instance could have reached: a state code of its
/// interface, and content that passes the version-neutral checks of [`checks`].
fn restorable<M: Model>(interface: Interface, snapshot: &Snapshot<M>) -> Result<(), String> {
    let state = ModelState::from_code(snapshot.state_code)
        .ok_or_else(|| format!("unknown state code {}", snapshot.state_code))?;
    if !reachable(interface, state) {
        return Err(format!(
            "state {state:?} does not exist for a {interface:?} instance"
        ));
    }
    let initialized = !matches!(
        state,
        ModelState::Instantiated | ModelState::InitializationMode
    );
    checks::restored_content(snapshot, initialized, interface == Interface::CoSimulation)
}

/// A variable type with its indefinite article: "a Real", "an Integer".
fn with_article(kind: Kind) -> String {
    let article = match kind {
        Kind::Integer | Kind::Enumeration => "an",
        Kind::Real | Kind::Boolean | Kind::String => "a",
    };
    format!("{article} {kind:?}")
}

#[cfg(test)]
mod article_tests {
    use super::{Kind, with_article};

    #[test]
    fn type_names_take_their_article() {
        assert_eq!(with_article(Kind::Integer), "an Integer");
        assert_eq!(with_article(Kind::Enumeration), "an Enumeration");
        assert_eq!(with_article(Kind::Real), "a Real");
        assert_eq!(with_article(Kind::Boolean), "a Boolean");
        assert_eq!(with_article(Kind::String), "a String");
    }
}
