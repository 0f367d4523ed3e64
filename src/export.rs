//! The `extern "C"` edge: every function of `fmi2Functions.h` (FMI 2.0 sections 2.1, 3.2 and
//! 4.2), the only place with `#[no_mangle]` and raw pointers.
//!
//! Each function turns its pointer arguments into safe Rust values (a NULL pointer where the
//! count says there is data becomes `None`), looks up the instance, and hands the call to
//! `fmi/` inside `catch_unwind`, so no panic ever crosses the C boundary: a panic returns
//! `fmi2Fatal` and poisons the instance, whose every later call then returns `fmi2Fatal`
//! without touching it again (only `fmi2FreeInstance` still works). A NULL instance gets
//! `fmi2Error`; `fmi2FreeInstance(NULL)` does nothing; `fmi2Instantiate` with NULL
//! callback functions or a NULL logger returns NULL (there is no way to report anything).
//!
//! The contract is in the types: every function that takes an `fmi2Component` is an
//! `unsafe extern "C" fn` whose safety condition, *the instance contract*, is that `c` is
//! NULL or an instance returned by `fmi2Instantiate` and not yet freed, called by one thread
//! at a time (FMI 2.0 section 2.1.5), with pointer arguments valid for the counts given;
//! the private helper [`with`] that dereferences `c` is an `unsafe fn` with the same
//! contract. Every `unsafe` block says why it holds (`clippy::undocumented_unsafe_blocks`).

use crate::fmi::types::{CallbackFunctions, EventInfo, Fmi2Boolean, Interface, StatusKind};
use crate::fmi::{Component, InstantiateArgs, Status, logger::Logger, required_str};
use crate::fmus;
use std::ffi::{CStr, c_char, c_int, c_uint, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};

type Fmi2Component = *mut c_void;
type Fmi2FmuState = *mut c_void;
type Fmi2ValueReference = c_uint;
type Fmi2String = *const c_char;

/// What an `fmi2Component` points to.
struct Handle {
    component: Box<dyn Component>,
    poisoned: bool,
}

/// Runs `body` on the instance behind `c`, catching panics.
///
/// # Safety
/// `c` is NULL or a pointer returned by `fmi2Instantiate` and not yet freed, and no other
/// call on the same instance runs at the same time (FMI 2.0 section 2.1.5: one instance is
/// called from one thread at a time).
unsafe fn with(c: Fmi2Component, body: impl FnOnce(&mut dyn Component) -> Status) -> Status {
    if c.is_null() {
        return Status::Error;
    }
    // SAFETY: by this function's contract a non-NULL `c` is a live `Handle` that nobody
    // else borrows during the call, so this exclusive borrow is unique.
    let handle = unsafe { &mut *c.cast::<Handle>() };
    if handle.poisoned {
        return Status::Fatal;
    }
    match catch_unwind(AssertUnwindSafe(|| body(handle.component.as_mut()))) {
        Ok(status) => status,
        Err(_) => {
            handle.poisoned = true;
            let _ = catch_unwind(AssertUnwindSafe(|| {
                handle
                    .component
                    .log_error("internal error (panic); the instance is unusable, free it")
            }));
            Status::Fatal
        }
    }
}

/// A read-only view of `n` elements at `ptr`; `None` if `ptr` is NULL while `n > 0`.
///
/// # Safety
/// A non-NULL `ptr` must point to `n` readable elements that outlive `'a`.
unsafe fn slice<'a, T>(ptr: *const T, n: usize) -> Option<&'a [T]> {
    if n == 0 {
        return Some(&[]);
    }
    if ptr.is_null() || n > isize::MAX as usize / size_of::<T>().max(1) {
        return None;
    }
    // SAFETY: non-NULL and, by the caller's contract, valid for n elements.
    Some(unsafe { std::slice::from_raw_parts(ptr, n) })
}

/// A writable view of `n` elements at `ptr`; `None` if `ptr` is NULL while `n > 0`.
///
/// # Safety
/// A non-NULL `ptr` must point to `n` writable elements, not aliased, that outlive `'a`.
unsafe fn slice_mut<'a, T>(ptr: *mut T, n: usize) -> Option<&'a mut [T]> {
    if n == 0 {
        return Some(&mut []);
    }
    if ptr.is_null() || n > isize::MAX as usize / size_of::<T>().max(1) {
        return None;
    }
    // SAFETY: non-NULL and, by the caller's contract, valid and unaliased for n elements.
    Some(unsafe { std::slice::from_raw_parts_mut(ptr, n) })
}

/// A C string argument, `None` if NULL.
///
/// # Safety
/// A non-NULL `ptr` must point to a NUL-terminated string that outlives `'a`.
unsafe fn c_str<'a>(ptr: *const c_char) -> Option<&'a CStr> {
    // SAFETY: NULL was excluded; the caller guarantees termination and lifetime.
    (!ptr.is_null()).then(|| unsafe { CStr::from_ptr(ptr) })
}

/// An output argument, `None` if NULL.
///
/// # Safety
/// A non-NULL `ptr` must be valid for writes and unaliased for `'a`.
unsafe fn out<'a, T>(ptr: *mut T) -> Option<&'a mut T> {
    // SAFETY: NULL was excluded; the caller guarantees validity.
    unsafe { ptr.as_mut() }
}

fn boolean(b: Fmi2Boolean) -> bool {
    b != 0
}

// ---------------------------------------------------------------- inquiry and creation

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

/// # Safety
/// Pointer arguments as in FMI 2.0 section 2.1.5.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Instantiate(
    instance_name: Fmi2String,
    fmu_type: c_int,
    fmu_guid: Fmi2String,
    fmu_resource_location: Fmi2String,
    functions: *const CallbackFunctions,
    _visible: Fmi2Boolean,
    logging_on: Fmi2Boolean,
) -> Fmi2Component {
    let result = catch_unwind(|| {
        // SAFETY: the importer passes NULL or a valid fmi2CallbackFunctions; it is copied.
        let callbacks = unsafe { functions.as_ref() }.copied();
        // Without callbacks, or without a logger, nothing could ever be reported to the
        // host (FMI 2.0 section 2.1.5 makes the logger mandatory): no instance.
        if callbacks.is_none_or(|c| c.logger.is_none()) {
            return std::ptr::null_mut();
        }
        // SAFETY: NULL or NUL-terminated strings valid for the call (FMI 2.0 2.1.5).
        let (name, guid, resources) = unsafe {
            (
                c_str(instance_name),
                c_str(fmu_guid),
                c_str(fmu_resource_location),
            )
        };
        let refuse = |name: &str, message: String| {
            Logger::new(callbacks.as_ref(), name, true)
                .error(&format!("fmi2Instantiate: {message}"));
            std::ptr::null_mut()
        };
        let name = match required_str(name, "instanceName") {
            Ok(n) => n,
            Err(m) => return refuse("?", m),
        };
        let guid = match required_str(guid, "fmuGUID") {
            Ok(g) => g,
            Err(m) => return refuse(name, m),
        };
        let Some(interface) = Interface::from_c(fmu_type) else {
            return refuse(
                name,
                format!(
                    "fmuType {fmu_type} is neither fmi2ModelExchange (0) nor fmi2CoSimulation (1)"
                ),
            );
        };
        let Some(registration) = fmus::find(guid) else {
            let known: Vec<String> = fmus::REGISTRY
                .iter()
                .map(|r| format!("{} {}", r.description.identifier, r.description.guid))
                .collect();
            return refuse(
                name,
                format!(
                    "unknown GUID {guid}; this library serves {}",
                    known.join(", ")
                ),
            );
        };
        let resource_location = match resources.map(CStr::to_str).transpose() {
            Ok(location) => location,
            Err(_) => return refuse(name, "fmuResourceLocation is not UTF-8".into()),
        };
        let args = InstantiateArgs {
            instance_name: name,
            interface,
            callbacks: callbacks.as_ref(),
            logging_on: boolean(logging_on),
            resource_location,
        };
        match (registration.instantiate)(&args) {
            Some(component) => Box::into_raw(Box::new(Handle {
                component,
                poisoned: false,
            }))
            .cast::<c_void>(),
            None => std::ptr::null_mut(),
        }
    });
    result.unwrap_or(std::ptr::null_mut())
}

/// # Safety
/// `c` is NULL or an instance from `fmi2Instantiate` not yet freed.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeInstance(c: Fmi2Component) {
    if c.is_null() {
        return;
    }
    // SAFETY: by the FMI contract c came from Box::into_raw in fmi2Instantiate and is freed
    // exactly once, here.
    let handle = unsafe { Box::from_raw(c.cast::<Handle>()) };
    let _ = catch_unwind(AssertUnwindSafe(|| drop(handle)));
}

/// # Safety
/// The instance contract of this module; `categories` points to `n` C strings when `n > 0`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: Fmi2Component,
    logging_on: Fmi2Boolean,
    n: usize,
    categories: *const Fmi2String,
) -> Status {
    let call = |i: &mut dyn Component| {
        // SAFETY: the importer passes n valid C-string pointers (FMI 2.0 2.1.5).
        let Some(list) = (unsafe { slice(categories, n) }) else {
            i.log_error("fmi2SetDebugLogging: categories is NULL");
            return Status::Error;
        };
        // SAFETY: each entry is NULL or a NUL-terminated string valid for the call.
        let names: Vec<Option<&CStr>> = list.iter().map(|&p| unsafe { c_str(p) }).collect();
        i.set_debug_logging(boolean(logging_on), &names)
    };
    // SAFETY: `c` is NULL or live and unshared: the instance contract of this function.
    unsafe { with(c, call) }
}

// ---------------------------------------------------------------- initialization

/// # Safety
/// The instance contract of this module.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: Fmi2Component,
    tolerance_defined: Fmi2Boolean,
    tolerance: f64,
    start_time: f64,
    stop_time_defined: Fmi2Boolean,
    stop_time: f64,
) -> Status {
    let tolerance = boolean(tolerance_defined).then_some(tolerance);
    let stop = boolean(stop_time_defined).then_some(stop_time);
    let call = |i: &mut dyn Component| i.setup_experiment(tolerance, start_time, stop);
    // SAFETY: `c` is NULL or live and unshared: the instance contract of this function.
    unsafe { with(c, call) }
}

/// # Safety
/// The instance contract of this module.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: Fmi2Component) -> Status {
    let call = |i: &mut dyn Component| i.enter_initialization_mode();
    // SAFETY: `c` is NULL or live and unshared: the instance contract of this function.
    unsafe { with(c, call) }
}

/// # Safety
/// The instance contract of this module.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: Fmi2Component) -> Status {
    let call = |i: &mut dyn Component| i.exit_initialization_mode();
    // SAFETY: `c` is NULL or live and unshared: the instance contract of this function.
    unsafe { with(c, call) }
}

/// # Safety
/// The instance contract of this module.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Terminate(c: Fmi2Component) -> Status {
    let call = |i: &mut dyn Component| i.terminate();
    // SAFETY: `c` is NULL or live and unshared: the instance contract of this function.
    unsafe { with(c, call) }
}

/// # Safety
/// The instance contract of this module.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Reset(c: Fmi2Component) -> Status {
    let call = |i: &mut dyn Component| i.reset();
    // SAFETY: `c` is NULL or live and unshared: the instance contract of this function.
    unsafe { with(c, call) }
}

// ---------------------------------------------------------------- values

/// # Safety
/// The instance contract of this module; `vr` and `value` point to `nvr` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetReal(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut f64,
) -> Status {
    // SAFETY: the importer passes arrays of nvr elements (FMI 2.0 2.1.7).
    let call = |i: &mut dyn Component| unsafe { i.get_real(slice(vr, nvr), slice_mut(value, nvr)) };
    // SAFETY: `c` is NULL or live and unshared: the instance contract of this function.
    unsafe { with(c, call) }
}

/// # Safety
/// The instance contract of this module; `vr` and `value` point to `nvr` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetInteger(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut c_int,
) -> Status {
    // SAFETY: the importer passes arrays of nvr elements (FMI 2.0 2.1.7).
    let call =
        |i: &mut dyn Component| unsafe { i.get_integer(slice(vr, nvr), slice_mut(value, nvr)) };
    // SAFETY: `c` is NULL or live and unshared: the instance contract of this function.
    unsafe { with(c, call) }
}

/// # Safety
/// The instance contract of this module; `vr` and `value` point to `nvr` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetBoolean(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut Fmi2Boolean,
) -> Status {
    // SAFETY: the importer passes arrays of nvr elements (FMI 2.0 2.1.7).
    let call =
        |i: &mut dyn Component| unsafe { i.get_boolean(slice(vr, nvr), slice_mut(value, nvr)) };
    // SAFETY: `c` is NULL or live and unshared: the instance contract of this function.
    unsafe { with(c, call) }
}

/// # Safety
/// The instance contract of this module; `vr` and `value` point to `nvr` elements. The
/// strings written to `value` stay valid until the next `fmi2GetString` on the instance.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetString(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut Fmi2String,
) -> Status {
    // SAFETY: the importer passes arrays of nvr elements (FMI 2.0 2.1.7).
    let call =
        |i: &mut dyn Component| unsafe { i.get_string(slice(vr, nvr), slice_mut(value, nvr)) };
    // SAFETY: `c` is NULL or live and unshared: the instance contract of this function.
    unsafe { with(c, call) }
}

/// # Safety
/// The instance contract of this module; `vr` and `value` point to `nvr` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetReal(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const f64,
) -> Status {
    // SAFETY: the importer passes arrays of nvr elements (FMI 2.0 2.1.7).
    let call = |i: &mut dyn Component| unsafe { i.set_real(slice(vr, nvr), slice(value, nvr)) };
    // SAFETY: `c` is NULL or live and unshared: the instance contract of this function.
    unsafe { with(c, call) }
}

/// # Safety
/// The instance contract of this module; `vr` and `value` point to `nvr` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetInteger(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const c_int,
) -> Status {
    // SAFETY: the importer passes arrays of nvr elements (FMI 2.0 2.1.7).
    let call = |i: &mut dyn Component| unsafe { i.set_integer(slice(vr, nvr), slice(value, nvr)) };
    // SAFETY: `c` is NULL or live and unshared: the instance contract of this function.
    unsafe { with(c, call) }
}

/// # Safety
/// The instance contract of this module; `vr` and `value` point to `nvr` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetBoolean(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const Fmi2Boolean,
) -> Status {
    // SAFETY: the importer passes arrays of nvr elements (FMI 2.0 2.1.7).
    let call = |i: &mut dyn Component| unsafe { i.set_boolean(slice(vr, nvr), slice(value, nvr)) };
    // SAFETY: `c` is NULL or live and unshared: the instance contract of this function.
    unsafe { with(c, call) }
}

/// # Safety
/// The instance contract of this module; `vr` and `value` point to `nvr` elements, each
/// string NULL or NUL-terminated and valid for the call.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetString(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const Fmi2String,
) -> Status {
    let call = |i: &mut dyn Component| {
        // SAFETY: the importer passes arrays of nvr elements (FMI 2.0 2.1.7).
        let (vrs, pointers) = unsafe { (slice(vr, nvr), slice(value, nvr)) };
        // SAFETY: each string is NULL or NUL-terminated and valid for the call (FMI 2.0
        // 2.1.7); strings are set before initialization only, so this allocation is off the
        // hot paths.
        let texts: Option<Vec<Option<&CStr>>> =
            pointers.map(|list| list.iter().map(|&p| unsafe { c_str(p) }).collect());
        i.set_string(vrs, texts.as_deref())
    };
    // SAFETY: `c` is NULL or live and unshared: the instance contract of this function.
    unsafe { with(c, call) }
}

// ---------------------------------------------------------------- FMU states

/// # Safety
/// The instance contract of this module; `state` is NULL or valid for reads and writes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetFMUstate(c: Fmi2Component, state: *mut Fmi2FmuState) -> Status {
    let call = |i: &mut dyn Component| {
        // SAFETY: NULL or a valid fmi2FMUstate slot of the importer.
        let slot = unsafe { out(state) };
        let mut token = slot.as_ref().map_or(0, |s| **s as usize);
        let status = i.get_fmu_state(slot.is_some().then_some(&mut token));
        if let Some(slot) = slot {
            *slot = token as Fmi2FmuState;
        }
        status
    };
    // SAFETY: `c` is NULL or live and unshared: the instance contract of this function.
    unsafe { with(c, call) }
}

/// # Safety
/// The instance contract of this module.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetFMUstate(c: Fmi2Component, state: Fmi2FmuState) -> Status {
    let call = |i: &mut dyn Component| i.set_fmu_state(state as usize);
    // SAFETY: `c` is NULL or live and unshared: the instance contract of this function.
    unsafe { with(c, call) }
}

/// # Safety
/// The instance contract of this module; `state` is NULL or valid for reads and writes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeFMUstate(c: Fmi2Component, state: *mut Fmi2FmuState) -> Status {
    let call = |i: &mut dyn Component| {
        // SAFETY: NULL or a valid fmi2FMUstate slot of the importer.
        let slot = unsafe { out(state) };
        let mut token = slot.as_ref().map_or(0, |s| **s as usize);
        let status = i.free_fmu_state(slot.is_some().then_some(&mut token));
        if let Some(slot) = slot {
            *slot = token as Fmi2FmuState;
        }
        status
    };
    // SAFETY: `c` is NULL or live and unshared: the instance contract of this function.
    unsafe { with(c, call) }
}

/// # Safety
/// The instance contract of this module; `size` is NULL or valid for writes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: Fmi2Component,
    state: Fmi2FmuState,
    size: *mut usize,
) -> Status {
    // SAFETY: NULL or a valid size_t the importer owns.
    let call =
        |i: &mut dyn Component| i.serialized_fmu_state_size(state as usize, unsafe { out(size) });
    // SAFETY: `c` is NULL or live and unshared: the instance contract of this function.
    unsafe { with(c, call) }
}

/// # Safety
/// The instance contract of this module; `bytes` points to `size` writable bytes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: Fmi2Component,
    state: Fmi2FmuState,
    bytes: *mut c_char,
    size: usize,
) -> Status {
    let call = |i: &mut dyn Component| {
        // SAFETY: the importer passes a buffer of `size` bytes (FMI 2.0 2.1.8).
        i.serialize_fmu_state(state as usize, unsafe {
            slice_mut(bytes.cast::<u8>(), size)
        })
    };
    // SAFETY: `c` is NULL or live and unshared: the instance contract of this function.
    unsafe { with(c, call) }
}

/// # Safety
/// The instance contract of this module; `bytes` points to `size` readable bytes; `state` is NULL or valid for writes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: Fmi2Component,
    bytes: *const c_char,
    size: usize,
    state: *mut Fmi2FmuState,
) -> Status {
    let call = |i: &mut dyn Component| {
        // SAFETY: a buffer of `size` bytes and NULL or a valid fmi2FMUstate slot.
        let (data, slot) = unsafe { (slice(bytes.cast::<u8>(), size), out(state)) };
        let mut token = slot.as_ref().map_or(0, |s| **s as usize);
        let status = i.deserialize_fmu_state(data, slot.is_some().then_some(&mut token));
        if let Some(slot) = slot {
            *slot = token as Fmi2FmuState;
        }
        status
    };
    // SAFETY: `c` is NULL or live and unshared: the instance contract of this function.
    unsafe { with(c, call) }
}

/// # Safety
/// The instance contract of this module; `v_unknown` and `dv_unknown` point to `n_unknown`
/// elements (readable, writable), `v_known` and `dv_known` to `n_known` readable ones.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: Fmi2Component,
    v_unknown: *const Fmi2ValueReference,
    n_unknown: usize,
    v_known: *const Fmi2ValueReference,
    n_known: usize,
    dv_known: *const f64,
    dv_unknown: *mut f64,
) -> Status {
    let call = |i: &mut dyn Component| {
        // SAFETY: the importer's four arrays of the counts it gives (FMI 2.0 2.1.9).
        let (unknowns, knowns, seed, out) = unsafe {
            (
                slice(v_unknown, n_unknown),
                slice(v_known, n_known),
                slice(dv_known, n_known),
                slice_mut(dv_unknown, n_unknown),
            )
        };
        i.get_directional_derivative(unknowns, knowns, seed, out)
    };
    // SAFETY: `c` is NULL or live and unshared: the instance contract of this function.
    unsafe { with(c, call) }
}

// ---------------------------------------------------------------- Model Exchange

/// # Safety
/// The instance contract of this module.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2EnterEventMode(c: Fmi2Component) -> Status {
    let call = |i: &mut dyn Component| i.enter_event_mode();
    // SAFETY: `c` is NULL or live and unshared: the instance contract of this function.
    unsafe { with(c, call) }
}

/// # Safety
/// The instance contract of this module; `info` is NULL or valid for writes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2NewDiscreteStates(c: Fmi2Component, info: *mut EventInfo) -> Status {
    // SAFETY: NULL or the importer's fmi2EventInfo.
    let call = |i: &mut dyn Component| i.new_discrete_states(unsafe { out(info) });
    // SAFETY: `c` is NULL or live and unshared: the instance contract of this function.
    unsafe { with(c, call) }
}

/// # Safety
/// The instance contract of this module.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2EnterContinuousTimeMode(c: Fmi2Component) -> Status {
    let call = |i: &mut dyn Component| i.enter_continuous_time_mode();
    // SAFETY: `c` is NULL or live and unshared: the instance contract of this function.
    unsafe { with(c, call) }
}

/// # Safety
/// The instance contract of this module; the two flags are NULL or valid for writes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2CompletedIntegratorStep(
    c: Fmi2Component,
    _no_set_fmu_state_prior: Fmi2Boolean,
    enter_event_mode: *mut Fmi2Boolean,
    terminate_simulation: *mut Fmi2Boolean,
) -> Status {
    // SAFETY: NULL or the importer's fmi2Boolean flags.
    let call = |i: &mut dyn Component| unsafe {
        i.completed_integrator_step(out(enter_event_mode), out(terminate_simulation))
    };
    // SAFETY: `c` is NULL or live and unshared: the instance contract of this function.
    unsafe { with(c, call) }
}

/// # Safety
/// The instance contract of this module.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetTime(c: Fmi2Component, time: f64) -> Status {
    let call = |i: &mut dyn Component| i.set_time(time);
    // SAFETY: `c` is NULL or live and unshared: the instance contract of this function.
    unsafe { with(c, call) }
}

/// # Safety
/// The instance contract of this module; `x` points to `nx` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetContinuousStates(
    c: Fmi2Component,
    x: *const f64,
    nx: usize,
) -> Status {
    // SAFETY: the importer passes nx elements (FMI 2.0 3.2.2).
    let call = |i: &mut dyn Component| i.set_continuous_states(unsafe { slice(x, nx) });
    // SAFETY: `c` is NULL or live and unshared: the instance contract of this function.
    unsafe { with(c, call) }
}

/// # Safety
/// The instance contract of this module; `dx` points to `nx` writable elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetDerivatives(c: Fmi2Component, dx: *mut f64, nx: usize) -> Status {
    // SAFETY: the importer passes nx elements (FMI 2.0 3.2.2).
    let call = |i: &mut dyn Component| i.get_derivatives(unsafe { slice_mut(dx, nx) });
    // SAFETY: `c` is NULL or live and unshared: the instance contract of this function.
    unsafe { with(c, call) }
}

/// # Safety
/// The instance contract of this module; `indicators` points to `ni` writable elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetEventIndicators(
    c: Fmi2Component,
    indicators: *mut f64,
    ni: usize,
) -> Status {
    // SAFETY: the importer passes ni elements (FMI 2.0 3.2.2).
    let call = |i: &mut dyn Component| i.get_event_indicators(unsafe { slice_mut(indicators, ni) });
    // SAFETY: `c` is NULL or live and unshared: the instance contract of this function.
    unsafe { with(c, call) }
}

/// # Safety
/// The instance contract of this module; `x` points to `nx` writable elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetContinuousStates(
    c: Fmi2Component,
    x: *mut f64,
    nx: usize,
) -> Status {
    // SAFETY: the importer passes nx elements (FMI 2.0 3.2.2).
    let call = |i: &mut dyn Component| i.get_continuous_states(unsafe { slice_mut(x, nx) });
    // SAFETY: `c` is NULL or live and unshared: the instance contract of this function.
    unsafe { with(c, call) }
}

/// # Safety
/// The instance contract of this module; `nominal` points to `nx` writable elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetNominalsOfContinuousStates(
    c: Fmi2Component,
    nominal: *mut f64,
    nx: usize,
) -> Status {
    let call = |i: &mut dyn Component| {
        // SAFETY: the importer passes nx elements (FMI 2.0 3.2.2).
        i.get_nominals_of_continuous_states(unsafe { slice_mut(nominal, nx) })
    };
    // SAFETY: `c` is NULL or live and unshared: the instance contract of this function.
    unsafe { with(c, call) }
}

// ---------------------------------------------------------------- Co-Simulation

/// # Safety
/// The instance contract of this module.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: Fmi2Component,
    _vr: *const Fmi2ValueReference,
    _nvr: usize,
    _order: *const c_int,
    _value: *const f64,
) -> Status {
    let call = |i: &mut dyn Component| i.set_real_input_derivatives();
    // SAFETY: `c` is NULL or live and unshared: the instance contract of this function.
    unsafe { with(c, call) }
}

/// # Safety
/// The instance contract of this module.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: Fmi2Component,
    _vr: *const Fmi2ValueReference,
    _nvr: usize,
    _order: *const c_int,
    _value: *mut f64,
) -> Status {
    let call = |i: &mut dyn Component| i.get_real_output_derivatives();
    // SAFETY: `c` is NULL or live and unshared: the instance contract of this function.
    unsafe { with(c, call) }
}

/// # Safety
/// The instance contract of this module.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2DoStep(
    c: Fmi2Component,
    current_communication_point: f64,
    communication_step_size: f64,
    _no_set_fmu_state_prior: Fmi2Boolean,
) -> Status {
    let call =
        |i: &mut dyn Component| i.do_step(current_communication_point, communication_step_size);
    // SAFETY: `c` is NULL or live and unshared: the instance contract of this function.
    unsafe { with(c, call) }
}

/// # Safety
/// The instance contract of this module.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2CancelStep(c: Fmi2Component) -> Status {
    let call = |i: &mut dyn Component| i.cancel_step();
    // SAFETY: `c` is NULL or live and unshared: the instance contract of this function.
    unsafe { with(c, call) }
}

/// # Safety
/// The instance contract of this module; `value` is NULL or valid for writes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetStatus(
    c: Fmi2Component,
    kind: c_int,
    value: *mut Status,
) -> Status {
    // SAFETY: NULL or the importer's fmi2Status.
    let call =
        |i: &mut dyn Component| i.get_status(StatusKind::from_c(kind), unsafe { out(value) });
    // SAFETY: `c` is NULL or live and unshared: the instance contract of this function.
    unsafe { with(c, call) }
}

/// # Safety
/// The instance contract of this module; `value` is NULL or valid for writes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetRealStatus(
    c: Fmi2Component,
    kind: c_int,
    value: *mut f64,
) -> Status {
    // SAFETY: NULL or the importer's fmi2Real.
    let call =
        |i: &mut dyn Component| i.get_real_status(StatusKind::from_c(kind), unsafe { out(value) });
    // SAFETY: `c` is NULL or live and unshared: the instance contract of this function.
    unsafe { with(c, call) }
}

/// # Safety
/// The instance contract of this module.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetIntegerStatus(
    c: Fmi2Component,
    kind: c_int,
    _value: *mut c_int,
) -> Status {
    let call = |i: &mut dyn Component| i.get_integer_status(StatusKind::from_c(kind));
    // SAFETY: `c` is NULL or live and unshared: the instance contract of this function.
    unsafe { with(c, call) }
}

/// # Safety
/// The instance contract of this module; `value` is NULL or valid for writes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: Fmi2Component,
    kind: c_int,
    value: *mut Fmi2Boolean,
) -> Status {
    let call = |i: &mut dyn Component| {
        // SAFETY: NULL or the importer's fmi2Boolean.
        i.get_boolean_status(StatusKind::from_c(kind), unsafe { out(value) })
    };
    // SAFETY: `c` is NULL or live and unshared: the instance contract of this function.
    unsafe { with(c, call) }
}

/// # Safety
/// The instance contract of this module.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetStringStatus(
    c: Fmi2Component,
    kind: c_int,
    _value: *mut Fmi2String,
) -> Status {
    let call = |i: &mut dyn Component| i.get_string_status(StatusKind::from_c(kind));
    // SAFETY: `c` is NULL or live and unshared: the instance contract of this function.
    unsafe { with(c, call) }
}
