//! Bounded work and no panics, through the C ABI of every packaged FMU: huge, tiny, negative
//! and non-finite step sizes, communication points off the instance time, stop times, the
//! `max_substeps` limit, states and parameters at the edge of the models' domains, the
//! input ranges, NULL callbacks, and crafted FMU-state buffers whose checksum is right but
//! whose content is impossible.

mod common;

use common::*;
use std::ffi::{c_char, c_int, c_void};
use std::time::{Duration, Instant};

/// Every FMU of the library, from the registry.
fn identifiers() -> impl Iterator<Item = &'static str> {
    sbw4ws::fmus::REGISTRY
        .iter()
        .map(|r| r.description.identifier)
}

/// A step of 1e9 s is refused before any work: at once, with a log line naming the step
/// size, the limit and the parameter, and the instance goes on as if it had not been asked.
#[test]
fn a_huge_step_is_refused_at_once_and_the_instance_works_after() {
    for id in identifiers() {
        let i = Instance::initialized(fmu(id), CO_SIMULATION);
        assert_eq!(i.step(0.0, 0.01), OK, "{id}");
        let started = Instant::now();
        assert_eq!(i.step(0.01, 1e9), ERROR, "{id}");
        let took = started.elapsed();
        assert!(
            took < Duration::from_millis(500),
            "{id}: refusing took {took:?}"
        );
        let m = i.last_message();
        assert!(
            m.starts_with("fmi2DoStep")
                && m.contains("communicationStepSize = 1000000000")
                && m.contains("max_substeps = 100000")
                && m.contains("raise the parameter max_substeps"),
            "{id}: {m}"
        );
        assert_eq!(i.last_successful_time(), 0.01, "{id}: time unchanged");
        assert_eq!(i.step(0.01, 0.01), OK, "{id}: usable after the refusal");
    }
}

/// The limit is the parameter: ten sub-steps (or samples) need `max_substeps >= 10`.
#[test]
fn max_substeps_is_a_tunable_parameter() {
    for id in identifiers() {
        let i = Instance::initialized(fmu(id), CO_SIMULATION);
        assert_eq!(i.set_integer("max_substeps", 9), OK, "{id}");
        assert_eq!(i.step(0.0, 0.01), ERROR, "{id}: 10 sub-steps > 9");
        assert!(i.last_message().contains("max_substeps = 9"), "{id}");
        assert_eq!(i.set_integer("max_substeps", 10), OK);
        assert_eq!(i.step(0.0, 0.01), OK, "{id}: {:?}", i.messages());
        assert_eq!(
            i.set_integer("max_substeps", 0),
            ERROR,
            "{id}: below its minimum"
        );
    }
}

#[test]
fn tiny_negative_and_non_finite_steps() {
    for id in identifiers() {
        let i = Instance::initialized(fmu(id), CO_SIMULATION);
        for h in [
            0.0,
            -0.0,
            -1e-3,
            -1e300,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ] {
            assert_eq!(i.step(0.0, h), ERROR, "{id}: h = {h}");
            assert!(i.last_message().contains("communicationStepSize"), "{id}");
        }
        for h in [5e-324, 1e-300, 1e-12] {
            let t = i.last_successful_time();
            assert_eq!(i.step(t, h), OK, "{id}: h = {h}");
        }
        let t = i.last_successful_time();
        assert_eq!(i.step(t, 0.01), OK, "{id}");
    }
}

/// The tolerance on the communication point is relative to the time, not to the step: a
/// huge step does not widen it.
#[test]
fn off_time_communication_points_are_refused_whatever_the_step() {
    for id in identifiers() {
        let i = Instance::initialized(fmu(id), CO_SIMULATION);
        for (t, h) in [(0.5, 1e6), (1.0, 100.0), (1e-6, 0.01), (-1e-6, 0.01)] {
            assert_eq!(i.step(t, h), ERROR, "{id}: t = {t}, h = {h}");
            assert!(
                i.last_message()
                    .contains("does not match the instance time 0"),
                "{id}: {}",
                i.last_message()
            );
        }
        for k in 0..100 {
            assert_eq!(
                i.step(k as f64 * 0.001, 0.001),
                OK,
                "{id}: t = k h rounding"
            );
        }
        assert_eq!(
            i.step(0.1 + 1e-13, 0.001),
            OK,
            "{id}: rounding of the master's time"
        );
    }
}

#[test]
fn no_step_passes_a_defined_stop_time() {
    for id in identifiers() {
        let i = Instance::new(fmu(id), CO_SIMULATION);
        assert_eq!(i.setup_until(0.02), OK);
        i.initialize();
        assert_eq!(i.step(0.0, 0.01), OK, "{id}");
        assert_eq!(i.step(0.01, 5.0), ERROR, "{id}");
        let m = i.last_message();
        assert!(m.contains("after the stop time 0.02"), "{id}: {m}");
        assert_eq!(i.last_successful_time(), 0.01, "{id}");
        // 0.01 + 0.01 lands on 0.02 up to rounding: accepted.
        assert_eq!(i.step(0.01, 0.01 + 1e-15), OK, "{id}");
        assert_eq!(i.step(i.last_successful_time(), 0.001), ERROR, "{id}");
    }
}

/// A finite state of 1e308 used to panic in `f64::clamp` with NaN bounds (wheel loads from
/// pitch and pitch rate); now the derivatives are fmi2Discard and so are the outputs.
#[test]
fn huge_model_exchange_states_give_discard_never_fatal_or_non_finite_ok() {
    let f = fmu("Vehicle4WS");
    let i = Instance::initialized(f, MODEL_EXCHANGE);
    let n = f.xml.matches("derivative=\"").count();
    // SAFETY: arrays of n elements on a live ME instance.
    unsafe {
        assert_eq!((f.api.fmi2EnterContinuousTimeMode)(i.c), OK);
        let mut x = vec![0.0; n];
        assert_eq!((f.api.fmi2GetContinuousStates)(i.c, x.as_mut_ptr(), n), OK);
        for (name, value) in [("pitch", 1e308), ("pitch_rate", -1e308), ("vx", 1e300)] {
            let k = state_index(f, name);
            x[k] = value;
        }
        assert_eq!((f.api.fmi2SetContinuousStates)(i.c, x.as_ptr(), n), OK);
        let mut dx = vec![0.0; n];
        assert_eq!((f.api.fmi2GetDerivatives)(i.c, dx.as_mut_ptr(), n), DISCARD);
    }
    for name in ["ax", "Fz_fl", "ay"] {
        let (status, value) = i.try_real(name);
        assert!(
            status == DISCARD || (status == OK && value.is_finite()),
            "{name} = {value} under status {status}"
        );
    }
    let (status, _) = i.try_real("ax");
    assert_eq!(status, DISCARD);
    assert!(
        i.last_message().contains("fmi2GetReal: "),
        "{}",
        i.last_message()
    );
    // The instance is not poisoned: it still answers.
    // SAFETY: a live instance.
    unsafe { assert_eq!((f.api.fmi2Reset)(i.c), OK) };
}

/// Position of the state `name` in the `Derivatives` order of the FMU's XML.
fn state_index(f: &Fmu, name: &str) -> usize {
    let index = vr(f, name) as usize + 1;
    let derivatives =
        &f.xml[f.xml.find("<Derivatives>").unwrap()..f.xml.find("</Derivatives>").unwrap()];
    let der_indices: Vec<usize> = derivatives
        .split("index=\"")
        .skip(1)
        .map(|s| s[..s.find('"').unwrap()].parse().unwrap())
        .collect();
    let state_of = |der_index: usize| {
        let vr = der_index - 1;
        let key = format!("valueReference=\"{vr}\"");
        let at = f.xml.find(&key).unwrap();
        let rest = &f.xml[at..];
        let d = rest.find("derivative=\"").unwrap() + 12;
        rest[d..d + rest[d..].find('"').unwrap()]
            .parse::<usize>()
            .unwrap()
    };
    der_indices
        .iter()
        .position(|&d| state_of(d) == index)
        .unwrap_or_else(|| panic!("{name} is not a state"))
}

/// `Iz` at its XML minimum: the RK4 stages overflow inside a sub-step. That is fmi2Discard
/// (it used to panic at 6 ms), and fmi2Reset brings the instance back.
#[test]
fn stages_that_overflow_are_discard_not_a_panic() {
    let f = fmu("Vehicle4WS");
    let i = Instance::new(f, CO_SIMULATION);
    assert_eq!(i.setup(), OK);
    assert_eq!(i.set_real("Iz", 0.001), OK);
    assert_eq!(i.set_real("vx0", 30.0), OK);
    i.initialize();
    for w in ["fl", "fr"] {
        assert_eq!(i.set_real(&format!("delta_{w}"), 0.5), OK);
    }
    let mut t = 0.0;
    let mut last = OK;
    while t < 1.0 && last == OK {
        last = i.step(t, 0.001);
        t += 0.001;
    }
    assert_eq!(last, DISCARD, "{:?}", i.messages());
    assert!(i.messages().iter().all(|m| !m.contains("panic")));
    // SAFETY: a live instance.
    unsafe { assert_eq!((f.api.fmi2Reset)(i.c), OK) };
    assert_eq!(i.setup(), OK);
    i.initialize();
    assert_eq!(i.step(0.0, 0.01), OK);
}

/// Every input has the finite range it physically has, and a value outside it is refused.
#[test]
fn every_input_has_a_finite_range_that_is_enforced() {
    use sbw4ws::fmi::variables::{Causality, Kind};
    for registration in sbw4ws::fmus::REGISTRY {
        let md = registration.description;
        let i = Instance::initialized(fmu(md.identifier), CO_SIMULATION);
        for v in md
            .variables
            .iter()
            .filter(|v| v.causality == Causality::Input)
        {
            assert_eq!(v.kind, Kind::Real);
            assert!(
                v.min.is_finite() && v.max.is_finite(),
                "{}.{} has no finite range",
                md.identifier,
                v.name
            );
            assert_eq!(i.set_real(v.name, v.max), OK);
            assert_eq!(
                i.set_real(v.name, 1e300),
                ERROR,
                "{}.{}",
                md.identifier,
                v.name
            );
            assert!(i.last_message().contains("above its maximum"));
            assert_eq!(i.set_real(v.name, -1e300), ERROR);
            assert!(i.last_message().contains("below its minimum"));
        }
    }
    let i = Instance::initialized(fmu("Vehicle4WS"), CO_SIMULATION);
    assert_eq!(i.set_real("T_fl", 1e300), ERROR);
    let m = i.last_message();
    assert!(
        m.contains("T_fl = ") && m.contains("above its maximum 100000"),
        "{m}"
    );
}

/// The solver step has a stated range; a step outside it is refused.
#[test]
fn solver_step_is_refused_outside_its_range() {
    for id in ["SteerByWire", "Vehicle4WS"] {
        let i = Instance::new(fmu(id), CO_SIMULATION);
        for h in [1e-300, 0.0, -1e-3, 0.003, 0.5] {
            assert_eq!(i.set_real("solver_step", h), ERROR, "{id}: {h}");
            assert!(i.last_message().contains("solver_step"));
        }
        assert_eq!(i.set_real("solver_step", 5e-4), OK);
    }
}

#[repr(C)]
struct NullableCallbacks {
    logger: *const c_void,
    allocate: *const c_void,
    free: *const c_void,
    step_finished: *const c_void,
    environment: *mut c_void,
}

/// With no callback functions, or no logger in them, an instance could never report
/// anything: fmi2Instantiate returns NULL.
#[test]
fn instantiate_without_callbacks_or_logger_returns_null() {
    for id in identifiers() {
        let f = fmu(id);
        let guid = std::ffi::CString::new(f.guid.clone()).unwrap();
        let no_logger = NullableCallbacks {
            logger: std::ptr::null(),
            allocate: std::ptr::null(),
            free: std::ptr::null(),
            step_finished: std::ptr::null(),
            environment: std::ptr::null_mut(),
        };
        for callbacks in [std::ptr::null(), (&raw const no_logger).cast::<Callbacks>()] {
            // SAFETY: valid strings; the callbacks are NULL or a struct of NULL pointers,
            // which is what is being tested.
            let c = unsafe {
                (f.api.fmi2Instantiate)(
                    c"x".as_ptr(),
                    CO_SIMULATION,
                    guid.as_ptr(),
                    std::ptr::null::<c_char>(),
                    callbacks,
                    0,
                    0,
                )
            };
            assert!(c.is_null(), "{id}");
        }
    }
}

// ------------------------------------------------------------------ crafted state buffers

fn deserialize(i: &Instance, bytes: &[u8]) -> c_int {
    let mut state = std::ptr::null_mut();
    // SAFETY: a buffer of bytes.len() bytes and a valid state slot.
    unsafe {
        (i.fmu.api.fmi2DeSerializeFMUstate)(i.c, bytes.as_ptr().cast(), bytes.len(), &mut state)
    }
}

/// FNV-1a 64, the checksum of the format, to forge buffers that pass the integrity checks.
fn fnv(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    })
}

/// Where the fields of a version-3 buffer start: after magic, version, GUID length, GUID,
/// layout hash and payload length. The payload begins with time, state code, last
/// successful time, sample origin, samples taken; then the value store: one f64 per
/// variable, one i32 per variable, one byte per variable (then the String variables).
struct Offsets {
    payload: usize,
    variables: usize,
}

impl Offsets {
    fn of(bytes: &[u8]) -> Self {
        let guid = usize::from(u16::from_le_bytes([bytes[10], bytes[11]]));
        let payload = 12 + guid + 8 + 8;
        let count = sbw4ws::fmus::REGISTRY
            .iter()
            .find(|r| r.description.guid.as_bytes() == &bytes[12..12 + guid])
            .unwrap()
            .description
            .variables
            .len();
        Offsets {
            payload,
            variables: count,
        }
    }
    fn time(&self) -> usize {
        self.payload
    }
    fn state_code(&self) -> usize {
        self.payload + 8
    }
    fn last_successful_time(&self) -> usize {
        self.payload + 16
    }
    fn samples_taken(&self) -> usize {
        self.payload + 32
    }
    fn real(&self, vr: u32) -> usize {
        self.payload + 40 + 8 * vr as usize
    }
    fn integer(&self, vr: u32) -> usize {
        self.payload + 40 + 8 * self.variables + 4 * vr as usize
    }
}

/// `bytes` with `value` written at `at` and the checksum recomputed.
fn forge(bytes: &[u8], at: usize, value: &[u8]) -> Vec<u8> {
    let mut b = bytes[..bytes.len() - 8].to_vec();
    b[at..at + value.len()].copy_from_slice(value);
    let sum = fnv(&b);
    b.extend_from_slice(&sum.to_le_bytes());
    b
}

/// A field of a serialized state to overwrite.
enum Field {
    Real(&'static str),
    Integer(&'static str),
    Time,
    StateCode,
    LastSuccessfulTime,
    SamplesTaken,
}

impl Field {
    fn offset(&self, o: &Offsets, f: &Fmu) -> usize {
        match self {
            Field::Real(name) => o.real(vr(f, name)),
            Field::Integer(name) => o.integer(vr(f, name)),
            Field::Time => o.time(),
            Field::StateCode => o.state_code(),
            Field::LastSuccessfulTime => o.last_successful_time(),
            Field::SamplesTaken => o.samples_taken(),
        }
    }
}

/// Buffers with valid checksums, GUIDs and layouts but impossible content are refused as a
/// whole, naming what is wrong; the untouched buffer is accepted, and the instance works.
#[test]
fn crafted_states_with_impossible_content_are_refused() {
    use Field::*;
    let real = |x: f64| x.to_le_bytes().to_vec();
    let int = |k: i32| k.to_le_bytes().to_vec();
    let word = |k: u64| k.to_le_bytes().to_vec();
    let cases = [
        (
            "SteerByWire",
            Real("solver_step"),
            real(1e-300),
            "solver_step",
        ),
        ("Vehicle4WS", Real("solver_step"), real(10.0), "solver_step"),
        ("LqgController", Real("Ts"), real(0.0), "Ts"),
        ("FourWsController", Real("Ts"), real(-1.0), "Ts"),
        ("Vehicle4WS", Real("m"), real(f64::NAN), "non-finite"),
        ("Vehicle4WS", Real("T_fl"), real(1e300), "T_fl"),
        ("SteerByWire", Real("J1"), real(-1.0), "J1"),
        ("SteerByWire", Time, real(f64::NAN), "non-finite"),
        ("Driver", Time, real(f64::INFINITY), "non-finite"),
        (
            "SteerByWire",
            Integer("architecture"),
            int(7),
            "architecture",
        ),
        ("FourWsController", Integer("mode"), int(0), "mode"),
        ("Driver", Integer("max_substeps"), int(0), "max_substeps"),
        ("SteerByWire", StateCode, word(99), "state code"),
        ("SteerByWire", StateCode, word(2), "EventMode"),
        // After one step of 0.01 s the time and the last successful time are both 0.01: a
        // time before the last successful one is reached by no step.
        (
            "SteerByWire",
            Time,
            real(0.005),
            "before the last successful time",
        ),
        (
            "Vehicle4WS",
            LastSuccessfulTime,
            real(0.02),
            "before the last successful time",
        ),
        // Only a model with a sample period takes samples.
        ("Vehicle4WS", SamplesTaken, word(3), "has no sample period"),
        ("SteerByWire", SamplesTaken, word(1), "has no sample period"),
    ];
    for (id, field, value, named) in cases {
        let f = fmu(id);
        let i = Instance::initialized(f, CO_SIMULATION);
        assert_eq!(i.step(0.0, 0.01), OK);
        let bytes = i.serialized_state();
        let offsets = Offsets::of(&bytes);
        let forged = forge(&bytes, field.offset(&offsets, f), &value);
        let before = i.serialized_state();
        i.clear_log();
        assert_eq!(deserialize(&i, &forged), ERROR, "{id}: {named} accepted");
        let m = i.last_message();
        assert!(m.contains(named), "{id}: {named}: {m}");
        assert_eq!(
            i.messages().len(),
            1,
            "{id}: {named}: one line: {:?}",
            i.messages()
        );
        assert_eq!(
            i.serialized_state(),
            before,
            "{id}: {named}: the instance changed"
        );
        assert_eq!(deserialize(&i, &bytes), OK, "{id}: the honest buffer");
        assert_eq!(i.step(0.01, 0.01), OK, "{id}: usable after the refusal");
    }
}

/// In Model Exchange the importer sets the time (`fmi2SetTime`, back to before the end of
/// initialization if it likes), so a state whose time lies before its last successful time
/// is one it can reach and restore; a Co-Simulation instance refuses the same buffer.
#[test]
fn a_model_exchange_time_before_the_last_successful_time_is_restored() {
    let f = fmu("Vehicle4WS");
    let me = Instance::initialized(f, MODEL_EXCHANGE);
    // SAFETY: a live instance in event mode.
    assert_eq!(unsafe { (f.api.fmi2SetTime)(me.c, -1.0) }, OK);
    let bytes = me.serialized_state();
    assert_eq!(me.restore(&bytes), OK, "{:?}", me.messages());
    let cs = Instance::initialized(f, CO_SIMULATION);
    // The state code of Event Mode does not exist in Co-Simulation; Terminated does.
    // SAFETY: a live instance in event mode.
    assert_eq!(unsafe { (f.api.fmi2Terminate)(me.c) }, OK);
    let terminated = me.serialized_state();
    assert_eq!(deserialize(&cs, &terminated), ERROR);
    assert!(
        cs.last_message()
            .contains("before the last successful time"),
        "{}",
        cs.last_message()
    );
}

/// Parameters each inside their range but inconsistent together are refused by the
/// model's validation when the state is past initialization.
#[test]
fn crafted_states_failing_the_models_validation_are_refused() {
    let f = fmu("Vehicle4WS");
    let i = Instance::initialized(f, CO_SIMULATION);
    let bytes = i.serialized_state();
    let o = Offsets::of(&bytes);
    // m_us_f = 1600 kg lies inside the XML range [0, inf) but outweighs the whole car.
    let forged = forge(&bytes, o.real(vr(f, "m_us_f")), &1600.0f64.to_le_bytes());
    assert_eq!(deserialize(&i, &forged), ERROR, "{:?}", i.messages());
    assert!(
        i.last_message().contains("refused as a whole"),
        "{}",
        i.last_message()
    );
}

/// A buffer of an old format version (2, before String fields) is refused by its version,
/// never misread, even with a valid checksum.
#[test]
fn a_buffer_of_another_format_version_is_refused_by_its_version() {
    let i = Instance::initialized(fmu("SteerByWire"), CO_SIMULATION);
    let bytes = i.serialized_state();
    let old = forge(&bytes, 8, &2u16.to_le_bytes());
    assert_eq!(deserialize(&i, &old), ERROR);
    assert!(
        i.last_message().contains("format version 2 is not 3"),
        "{}",
        i.last_message()
    );
}
