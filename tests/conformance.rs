//! Conformance of the packaged SteerByWire FMU through its C ABI, called as an importer does:
//! the state machine of FMI 2.0 (3.2.3, 4.2.4), argument checks, logging, FMU states and
//! their serialization, independent instances, and a random call-sequence fuzzer.

mod common;

use common::*;
use std::ffi::{CStr, CString, c_char, c_int, c_void};

const SBW: &str = "SteerByWire";

#[derive(Debug, Clone, Copy, PartialEq)]
enum St {
    Instantiated,
    Init,
    Event,
    Continuous,
    StepComplete,
    StepFailed,
    Terminated,
}
use St::*;

/// An instance driven into `state`.
fn in_state(state: St) -> Instance {
    let fmu = fmu(SBW);
    let me = matches!(state, Event | Continuous);
    let kind = if me { MODEL_EXCHANGE } else { CO_SIMULATION };
    let i = Instance::new(fmu, kind);
    let api = &fmu.api;
    // SAFETY: calls on a live instance with valid arguments.
    unsafe {
        if state == Instantiated {
            return i;
        }
        assert_eq!(i.setup(), OK);
        assert_eq!((api.fmi2EnterInitializationMode)(i.c), OK);
        if state == Init {
            return i;
        }
        assert_eq!((api.fmi2ExitInitializationMode)(i.c), OK);
        match state {
            Continuous => assert_eq!((api.fmi2EnterContinuousTimeMode)(i.c), OK),
            StepFailed => {
                // A hand-wheel stiffness of 1e308 against a turned wheel overflows the
                // first stage of the next step (the inputs themselves are bounded).
                assert_eq!(i.set_real("T_hum", 200.0), OK);
                assert_eq!(i.step(0.0, 0.01), OK);
                assert_eq!(i.set_real("K1", 1e308), OK);
                assert_eq!(i.step(0.01, 0.01), DISCARD);
            }
            Terminated => assert_eq!((api.fmi2Terminate)(i.c), OK),
            _ => {}
        }
    }
    i
}

type Call = fn(&Instance) -> c_int;

/// Every function with harmless valid arguments, and the states where the standard allows
/// it (restated here from the FMI 2.0 tables, independently of the implementation).
fn calls() -> Vec<(&'static str, Call, &'static [St])> {
    const ALL: &[St] = &[
        Instantiated,
        Init,
        Event,
        Continuous,
        StepComplete,
        StepFailed,
        Terminated,
    ];
    const GET: &[St] = &[
        Init,
        Event,
        Continuous,
        StepComplete,
        StepFailed,
        Terminated,
    ];
    // SAFETY (all closures): valid one-element arrays or NULL with count 0.
    vec![
        (
            "fmi2SetDebugLogging",
            |i| unsafe { (i.fmu.api.fmi2SetDebugLogging)(i.c, 0, 0, std::ptr::null()) },
            ALL,
        ),
        ("fmi2SetupExperiment", |i| i.setup(), &[Instantiated]),
        (
            "fmi2EnterInitializationMode",
            |i| unsafe { (i.fmu.api.fmi2EnterInitializationMode)(i.c) },
            &[Instantiated],
        ),
        (
            "fmi2ExitInitializationMode",
            |i| unsafe { (i.fmu.api.fmi2ExitInitializationMode)(i.c) },
            &[Init],
        ),
        (
            "fmi2Terminate",
            |i| unsafe { (i.fmu.api.fmi2Terminate)(i.c) },
            &[Event, Continuous, StepComplete, StepFailed],
        ),
        ("fmi2Reset", |i| unsafe { (i.fmu.api.fmi2Reset)(i.c) }, ALL),
        (
            "fmi2GetReal",
            |i| {
                let mut v = 0.0;
                unsafe { (i.fmu.api.fmi2GetReal)(i.c, &vr(i.fmu, "theta1"), 1, &mut v) }
            },
            GET,
        ),
        (
            "fmi2GetInteger",
            |i| {
                let mut v = 0;
                unsafe { (i.fmu.api.fmi2GetInteger)(i.c, &vr(i.fmu, "architecture"), 1, &mut v) }
            },
            GET,
        ),
        (
            "fmi2GetBoolean",
            |i| unsafe {
                (i.fmu.api.fmi2GetBoolean)(i.c, std::ptr::null(), 0, std::ptr::null_mut())
            },
            GET,
        ),
        (
            "fmi2GetString",
            |i| unsafe {
                (i.fmu.api.fmi2GetString)(i.c, std::ptr::null(), 0, std::ptr::null_mut())
            },
            GET,
        ),
        (
            "fmi2SetReal",
            |i| i.set_real("T_hum", 0.5),
            &[Instantiated, Init, Event, Continuous, StepComplete],
        ),
        (
            "fmi2SetInteger",
            |i| unsafe { (i.fmu.api.fmi2SetInteger)(i.c, std::ptr::null(), 0, std::ptr::null()) },
            &[Instantiated, Init, Event, StepComplete],
        ),
        (
            "fmi2SetBoolean",
            |i| unsafe { (i.fmu.api.fmi2SetBoolean)(i.c, std::ptr::null(), 0, std::ptr::null()) },
            &[Instantiated, Init, Event, StepComplete],
        ),
        (
            "fmi2SetString",
            |i| unsafe { (i.fmu.api.fmi2SetString)(i.c, std::ptr::null(), 0, std::ptr::null()) },
            &[Instantiated, Init, Event, StepComplete],
        ),
        (
            "fmi2GetFMUstate",
            |i| {
                let mut s = std::ptr::null_mut();
                unsafe { (i.fmu.api.fmi2GetFMUstate)(i.c, &mut s) }
            },
            ALL,
        ),
        (
            "fmi2GetDirectionalDerivative",
            |i| unsafe {
                (i.fmu.api.fmi2GetDirectionalDerivative)(
                    i.c,
                    std::ptr::null(),
                    0,
                    std::ptr::null(),
                    0,
                    std::ptr::null(),
                    std::ptr::null_mut(),
                )
            },
            GET,
        ),
        (
            "fmi2EnterEventMode",
            |i| unsafe { (i.fmu.api.fmi2EnterEventMode)(i.c) },
            &[Event, Continuous],
        ),
        (
            "fmi2NewDiscreteStates",
            |i| {
                let mut e = [0; 8];
                unsafe { (i.fmu.api.fmi2NewDiscreteStates)(i.c, &mut e) }
            },
            &[Event],
        ),
        (
            "fmi2EnterContinuousTimeMode",
            |i| unsafe { (i.fmu.api.fmi2EnterContinuousTimeMode)(i.c) },
            &[Event],
        ),
        (
            "fmi2CompletedIntegratorStep",
            |i| {
                let (mut a, mut b) = (0, 0);
                unsafe { (i.fmu.api.fmi2CompletedIntegratorStep)(i.c, 1, &mut a, &mut b) }
            },
            &[Continuous],
        ),
        (
            "fmi2SetTime",
            |i| unsafe { (i.fmu.api.fmi2SetTime)(i.c, 0.0) },
            &[Event, Continuous],
        ),
        (
            "fmi2SetContinuousStates",
            |i| {
                let x = [0.0; 6];
                unsafe { (i.fmu.api.fmi2SetContinuousStates)(i.c, x.as_ptr(), 6) }
            },
            &[Continuous],
        ),
        (
            "fmi2GetDerivatives",
            |i| {
                let mut x = [0.0; 6];
                unsafe { (i.fmu.api.fmi2GetDerivatives)(i.c, x.as_mut_ptr(), 6) }
            },
            &[Event, Continuous, Terminated],
        ),
        (
            "fmi2GetEventIndicators",
            |i| unsafe { (i.fmu.api.fmi2GetEventIndicators)(i.c, std::ptr::null_mut(), 0) },
            &[Init, Event, Continuous, Terminated],
        ),
        (
            "fmi2GetContinuousStates",
            |i| {
                let mut x = [0.0; 6];
                unsafe { (i.fmu.api.fmi2GetContinuousStates)(i.c, x.as_mut_ptr(), 6) }
            },
            &[Init, Event, Continuous, Terminated],
        ),
        (
            "fmi2GetNominalsOfContinuousStates",
            |i| {
                let mut x = [0.0; 6];
                unsafe { (i.fmu.api.fmi2GetNominalsOfContinuousStates)(i.c, x.as_mut_ptr(), 6) }
            },
            &[Instantiated, Event, Continuous, Terminated],
        ),
        (
            "fmi2SetRealInputDerivatives",
            |i| unsafe {
                (i.fmu.api.fmi2SetRealInputDerivatives)(
                    i.c,
                    std::ptr::null(),
                    0,
                    std::ptr::null(),
                    std::ptr::null(),
                )
            },
            &[Instantiated, Init, StepComplete],
        ),
        (
            "fmi2GetRealOutputDerivatives",
            |i| unsafe {
                (i.fmu.api.fmi2GetRealOutputDerivatives)(
                    i.c,
                    std::ptr::null(),
                    0,
                    std::ptr::null(),
                    std::ptr::null_mut(),
                )
            },
            &[StepComplete, StepFailed, Terminated],
        ),
        ("fmi2DoStep", |i| i.step(0.0, 0.001), &[StepComplete]),
        (
            "fmi2CancelStep",
            |i| unsafe { (i.fmu.api.fmi2CancelStep)(i.c) },
            &[],
        ),
        (
            "fmi2GetRealStatus",
            |i| {
                let mut v = 0.0;
                unsafe { (i.fmu.api.fmi2GetRealStatus)(i.c, 2, &mut v) }
            },
            &[StepComplete, StepFailed, Terminated],
        ),
        (
            "fmi2GetBooleanStatus",
            |i| {
                let mut v = 0;
                unsafe { (i.fmu.api.fmi2GetBooleanStatus)(i.c, 3, &mut v) }
            },
            &[StepComplete, StepFailed, Terminated],
        ),
    ]
}

fn is_me_function(name: &str) -> bool {
    [
        "fmi2EnterEventMode",
        "fmi2NewDiscreteStates",
        "fmi2EnterContinuousTimeMode",
        "fmi2CompletedIntegratorStep",
        "fmi2SetTime",
        "fmi2SetContinuousStates",
        "fmi2GetDerivatives",
        "fmi2GetEventIndicators",
        "fmi2GetContinuousStates",
        "fmi2GetNominalsOfContinuousStates",
    ]
    .contains(&name)
}

fn is_cs_function(name: &str) -> bool {
    name.contains("InputDerivatives")
        || name.contains("OutputDerivatives")
        || name.contains("Step")
        || name.contains("Status")
}

#[test]
fn every_call_in_a_forbidden_state_is_an_illegal_call_sequence() {
    let me_states = [Instantiated, Init, Event, Continuous, Terminated];
    let cs_states = [Instantiated, Init, StepComplete, StepFailed, Terminated];
    let mut checked = 0;
    for (name, call, allowed) in calls() {
        let states: Vec<(St, bool)> = if is_me_function(name) {
            me_states.iter().map(|&s| (s, true)).collect()
        } else if is_cs_function(name) && name != "fmi2CompletedIntegratorStep" {
            cs_states.iter().map(|&s| (s, false)).collect()
        } else {
            let mut v: Vec<(St, bool)> = me_states.iter().map(|&s| (s, true)).collect();
            v.extend(cs_states.iter().map(|&s| (s, false)));
            v
        };
        for (state, me) in states {
            let i = if me && matches!(state, Instantiated | Init | Terminated) {
                me_instance_in(state)
            } else {
                in_state(state)
            };
            i.clear_log();
            let status = call(&i);
            let illegal = i
                .messages()
                .iter()
                .any(|m| m.contains("illegal call sequence"));
            if allowed.contains(&state) {
                assert!(!illegal, "{name} in {state:?} refused: {:?}", i.messages());
            } else {
                assert_eq!(status, ERROR, "{name} in {state:?} returned {status}");
                assert!(illegal, "{name} in {state:?}: {:?}", i.messages());
                assert!(i.last_message().starts_with(name), "{:?}", i.messages());
            }
            checked += 1;
        }
    }
    assert!(checked > 200, "{checked}");
}

/// A Model Exchange instance in one of the states both interfaces share.
fn me_instance_in(state: St) -> Instance {
    let fmu = fmu(SBW);
    let i = Instance::new(fmu, MODEL_EXCHANGE);
    // SAFETY: calls on a live instance.
    unsafe {
        if state != Instantiated {
            assert_eq!(i.setup(), OK);
            assert_eq!((fmu.api.fmi2EnterInitializationMode)(i.c), OK);
        }
        if state == Terminated {
            assert_eq!((fmu.api.fmi2ExitInitializationMode)(i.c), OK);
            assert_eq!((fmu.api.fmi2Terminate)(i.c), OK);
        }
    }
    i
}

#[test]
fn interface_functions_of_the_other_kind_are_refused() {
    let cs = in_state(StepComplete);
    let mut x = [0.0; 6];
    // SAFETY: a 6-element buffer.
    let status = unsafe { (cs.fmu.api.fmi2GetDerivatives)(cs.c, x.as_mut_ptr(), 6) };
    assert_eq!(status, ERROR);
    assert!(
        cs.last_message().contains("CoSimulation"),
        "{}",
        cs.last_message()
    );
    let me = in_state(Event);
    assert_eq!(me.step(0.0, 0.01), ERROR);
}

#[test]
fn null_instance_and_null_arrays_are_refused() {
    let api = &fmu(SBW).api;
    let r = 0;
    let mut v = 0.0;
    // SAFETY: NULL instance and NULL arrays are what is being tested; the FMU must check.
    unsafe {
        assert_eq!(
            (api.fmi2GetReal)(std::ptr::null_mut(), &r, 1, &mut v),
            ERROR
        );
        assert_eq!((api.fmi2DoStep)(std::ptr::null_mut(), 0.0, 0.1, 1), ERROR);
        (api.fmi2FreeInstance)(std::ptr::null_mut());
    }
    let i = in_state(StepComplete);
    // SAFETY: as above, on a live instance.
    unsafe {
        assert_eq!((api.fmi2GetReal)(i.c, std::ptr::null(), 1, &mut v), ERROR);
        assert!(i.last_message().contains("vr is NULL"));
        assert_eq!((api.fmi2GetReal)(i.c, &r, 1, std::ptr::null_mut()), ERROR);
        assert!(i.last_message().contains("value is NULL"));
        assert_eq!(
            (api.fmi2SetReal)(i.c, std::ptr::null(), 3, std::ptr::null()),
            ERROR
        );
        assert_eq!((api.fmi2GetFMUstate)(i.c, std::ptr::null_mut()), ERROR);
        assert_eq!((api.fmi2GetRealStatus)(i.c, 2, std::ptr::null_mut()), ERROR);
        assert_eq!(
            (api.fmi2GetReal)(i.c, std::ptr::null(), 0, std::ptr::null_mut()),
            OK
        );
    }
    assert_eq!(i.step(0.0, 0.01), OK, "still usable");
}

#[test]
fn unknown_value_references_and_wrong_types_are_refused() {
    let i = in_state(StepComplete);
    let api = &i.fmu.api;
    let mut v = 0.0;
    let mut k = 0;
    // SAFETY: one-element arrays.
    unsafe {
        assert_eq!((api.fmi2GetReal)(i.c, &999, 1, &mut v), ERROR);
        assert!(
            i.last_message().contains("unknown value reference 999"),
            "{}",
            i.last_message()
        );
        assert_eq!(
            (api.fmi2GetInteger)(i.c, &vr(i.fmu, "J1"), 1, &mut k),
            ERROR
        );
        assert!(i.last_message().contains("J1"), "{}", i.last_message());
        assert_eq!(
            (api.fmi2GetReal)(i.c, &vr(i.fmu, "architecture"), 1, &mut v),
            ERROR
        );
    }
}

#[test]
fn size_mismatches_are_refused() {
    let i = in_state(Continuous);
    let mut x = [0.0; 10];
    // SAFETY: buffers at least as large as the counts given.
    unsafe {
        assert_eq!(
            (i.fmu.api.fmi2GetContinuousStates)(i.c, x.as_mut_ptr(), 5),
            ERROR
        );
        assert!(
            i.last_message().contains("6 states"),
            "{}",
            i.last_message()
        );
        assert_eq!(
            (i.fmu.api.fmi2SetContinuousStates)(i.c, x.as_ptr(), 7),
            ERROR
        );
        assert_eq!(
            (i.fmu.api.fmi2GetEventIndicators)(i.c, x.as_mut_ptr(), 1),
            ERROR
        );
        assert_eq!((i.fmu.api.fmi2GetDerivatives)(i.c, x.as_mut_ptr(), 6), OK);
    }
}

#[test]
fn parameter_writes_follow_causality_and_variability() {
    let i = in_state(StepComplete);
    assert_eq!(i.set_real("solver_step", 0.0005), ERROR, "fixed after init");
    assert!(
        i.last_message().contains("solver_step"),
        "{}",
        i.last_message()
    );
    assert_eq!(i.set_integer("architecture", 1), ERROR);
    assert!(i.last_message().contains("architecture"));
    assert_eq!(i.set_real("theta1", 1.0), ERROR, "a state output");
    assert_eq!(i.set_real("delta_f", 1.0), ERROR, "a calculated output");
    assert_eq!(i.set_real("J1", 0.05), OK, "tunable");
    assert_eq!(i.real("J1"), 0.05);
    let fresh = in_state(Instantiated);
    assert_eq!(
        fresh.set_real("theta1", 0.3),
        OK,
        "initial state before init"
    );
    assert_eq!(fresh.set_integer("architecture", 1), OK);
}

#[test]
fn non_finite_and_out_of_range_values_are_refused_and_old_values_kept() {
    let i = in_state(StepComplete);
    assert_eq!(i.set_real("T_hum", 1.5), OK);
    assert_eq!(i.set_real("T_hum", f64::NAN), ERROR);
    assert!(
        i.last_message().contains("T_hum = NaN"),
        "{}",
        i.last_message()
    );
    assert_eq!(i.set_real("T_hum", f64::INFINITY), ERROR);
    assert_eq!(i.real("T_hum"), 1.5);
    for value in [0.0, -1.0] {
        assert_eq!(i.set_real("J1", value), ERROR);
        let m = i.last_message();
        assert!(m.contains("J1") && m.contains("below its minimum"), "{m}");
    }
    assert_eq!(i.real("J1"), 0.04);
    let fresh = in_state(Instantiated);
    assert_eq!(fresh.set_integer("architecture", 7), ERROR);
    assert!(
        fresh.last_message().contains("Mechanical=1"),
        "{}",
        fresh.last_message()
    );
    assert_eq!(fresh.set_real("solver_step", 1.0), ERROR);
    assert!(fresh.last_message().contains("above its maximum"));
    // Arrays are all or nothing: a bad element leaves the good ones unwritten.
    let vrs = [vr(i.fmu, "u1"), vr(i.fmu, "u2")];
    let values = [3.0, f64::NAN];
    // SAFETY: two-element arrays.
    let status = unsafe { (i.fmu.api.fmi2SetReal)(i.c, vrs.as_ptr(), 2, values.as_ptr()) };
    assert_eq!(status, ERROR);
    assert_eq!(i.real("u1"), 0.0);
    assert_eq!(i.step(0.0, 0.01), OK);
}

#[test]
fn wrong_guid_and_bad_arguments_give_null_with_a_log_line() {
    let fmu = fmu(SBW);
    let log = Instance::try_new(fmu, "x", CO_SIMULATION, "{not-a-guid}")
        .err()
        .unwrap();
    assert!(
        log.iter()
            .any(|l| l.message.contains("unknown GUID {not-a-guid}")),
        "{log:?}"
    );
    let log = Instance::try_new(fmu, "x", 7, &fmu.guid).err().unwrap();
    assert!(
        log.iter().any(|l| l.message.contains("fmuType 7")),
        "{log:?}"
    );
    // SAFETY: NULL name and GUID are what is being tested.
    let c = unsafe {
        (fmu.api.fmi2Instantiate)(
            std::ptr::null(),
            1,
            std::ptr::null(),
            std::ptr::null(),
            std::ptr::null(),
            0,
            0,
        )
    };
    assert!(c.is_null());
}

#[test]
fn discard_reports_the_last_successful_time() {
    let i = in_state(StepComplete);
    assert_eq!(i.set_real("T_hum", 1.0), OK);
    assert_eq!(i.step(0.0, 0.1), OK);
    assert_eq!(i.set_real("K1", 1e308), OK);
    assert_eq!(i.step(0.1, 0.1), DISCARD);
    let mut t = f64::NAN;
    // SAFETY: a valid out pointer.
    let status = unsafe { (i.fmu.api.fmi2GetRealStatus)(i.c, 2, &mut t) };
    assert_eq!(status, OK);
    assert!((t - 0.1).abs() < 1e-12, "{t}");
    assert!(i.real("theta1").is_finite());
    assert!(i.messages().iter().any(|m| m.contains("non-finite")));
}

#[test]
fn do_step_checks_its_arguments() {
    let i = in_state(StepComplete);
    assert_eq!(i.step(0.0, 0.0), ERROR);
    assert_eq!(i.step(0.0, -0.1), ERROR);
    assert_eq!(i.step(0.0, f64::NAN), ERROR);
    assert_eq!(i.step(0.5, 0.01), ERROR);
    assert!(
        i.last_message().contains("currentCommunicationPoint = 0.5"),
        "{}",
        i.last_message()
    );
    assert_eq!(i.step(0.0, 0.01), OK);
    assert_eq!(
        i.step(0.01 + 1e-12, 0.01),
        OK,
        "rounding of the master's time"
    );
    assert_eq!(i.step(0.02, 0.0037), OK, "variable step sizes");
}

/// Outputs after `steps` steps of 10 ms under a torque input.
fn run(i: &Instance, t0: f64, steps: usize) -> Vec<u64> {
    let outputs: Vec<u32> = [
        "theta1", "omega1", "theta2", "omega2", "i1", "i2", "delta_f",
    ]
    .iter()
    .map(|n| vr(i.fmu, n))
    .collect();
    let mut t = t0;
    let mut bits = Vec::new();
    for k in 0..steps {
        assert_eq!(i.set_real("u2", 0.01 * (k as f64).sin()), OK);
        assert_eq!(i.step(t, 0.01), OK);
        t += 0.01;
        bits.extend(i.reals(&outputs).iter().map(|v| v.to_bits()));
    }
    bits
}

#[test]
fn snapshot_step_restore_step_is_bit_identical() {
    let i = in_state(StepComplete);
    assert_eq!(i.set_real("T_hum", 1.0), OK);
    run(&i, 0.0, 10);
    let api = &i.fmu.api;
    let mut state: *mut c_void = std::ptr::null_mut();
    // SAFETY: valid state slot.
    unsafe { assert_eq!((api.fmi2GetFMUstate)(i.c, &mut state), OK) };
    let first = run(&i, 0.1, 20);
    // SAFETY: the state came from this instance.
    unsafe { assert_eq!((api.fmi2SetFMUstate)(i.c, state), OK) };
    let second = run(&i, 0.1, 20);
    assert_eq!(first, second);
    // SAFETY: freeing it twice: the second time must be refused, not crash.
    unsafe {
        let mut copy = state;
        assert_eq!((api.fmi2FreeFMUstate)(i.c, &mut state), OK);
        assert!(state.is_null());
        assert_eq!((api.fmi2FreeFMUstate)(i.c, &mut copy), ERROR);
        assert_eq!((api.fmi2SetFMUstate)(i.c, copy), ERROR);
    }
}

fn serialize(i: &Instance, state: *mut c_void) -> Vec<u8> {
    let api = &i.fmu.api;
    let mut size = 0;
    // SAFETY: valid out pointers and a buffer of the reported size.
    unsafe {
        assert_eq!((api.fmi2SerializedFMUstateSize)(i.c, state, &mut size), OK);
        let mut bytes = vec![0u8; size];
        assert_eq!(
            (api.fmi2SerializeFMUstate)(i.c, state, bytes.as_mut_ptr().cast(), size),
            OK
        );
        bytes
    }
}

fn deserialize(i: &Instance, bytes: &[u8]) -> (c_int, *mut c_void) {
    let mut state = std::ptr::null_mut();
    // SAFETY: a buffer of bytes.len() bytes and a valid state slot.
    let status = unsafe {
        (i.fmu.api.fmi2DeSerializeFMUstate)(i.c, bytes.as_ptr().cast(), bytes.len(), &mut state)
    };
    (status, state)
}

/// FNV-1a 64, the checksum of the format (to forge a well-formed foreign buffer).
fn fnv(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    })
}

#[test]
fn serialization_round_trips_and_refuses_damaged_buffers() {
    let i = in_state(StepComplete);
    assert_eq!(i.set_real("T_hum", 2.0), OK);
    run(&i, 0.0, 7);
    let mut state = std::ptr::null_mut();
    // SAFETY: valid state slot.
    unsafe { assert_eq!((i.fmu.api.fmi2GetFMUstate)(i.c, &mut state), OK) };
    let bytes = serialize(&i, state);
    let expected = run(&i, 0.07, 15);

    let other = in_state(StepComplete);
    let (status, restored) = deserialize(&other, &bytes);
    assert_eq!(status, OK);
    // SAFETY: the state now belongs to `other`.
    unsafe { assert_eq!((other.fmu.api.fmi2SetFMUstate)(other.c, restored), OK) };
    assert_eq!(
        run(&other, 0.07, 15),
        expected,
        "bit-identical after round trip"
    );
    assert_eq!(serialize(&other, restored), bytes);

    for n in [0, 1, 8, 20, bytes.len() / 2, bytes.len() - 1] {
        assert_eq!(
            deserialize(&other, &bytes[..n]).0,
            ERROR,
            "truncated to {n}"
        );
    }
    for byte in (0..bytes.len()).step_by(7) {
        let mut b = bytes.clone();
        b[byte] ^= 0x10;
        assert_eq!(deserialize(&other, &b).0, ERROR, "flipped byte {byte}");
    }
    let mut foreign = bytes[..bytes.len() - 8].to_vec();
    let guid_at = 12;
    foreign[guid_at + 1] = if foreign[guid_at + 1] == b'0' {
        b'1'
    } else {
        b'0'
    };
    let sum = fnv(&foreign);
    foreign.extend_from_slice(&sum.to_le_bytes());
    assert_eq!(deserialize(&other, &foreign).0, ERROR);
    assert!(
        other.last_message().contains("belongs to model"),
        "{}",
        other.last_message()
    );
    assert_eq!(deserialize(&other, &[0xAB; 300]).0, ERROR);
    assert!(other.step(0.22, 0.01) == OK, "still usable");
}

fn resident_kib() -> u64 {
    let status = std::fs::read_to_string("/proc/self/status").unwrap();
    let line = status.lines().find(|l| l.starts_with("VmRSS:")).unwrap();
    line.split_whitespace().nth(1).unwrap().parse().unwrap()
}

fn cycle(fmu: &'static Fmu) {
    let i = Instance::new(fmu, CO_SIMULATION);
    assert_eq!(i.setup(), OK);
    let mut s = std::ptr::null_mut();
    // SAFETY: live instance, valid slot.
    unsafe { assert_eq!((fmu.api.fmi2GetFMUstate)(i.c, &mut s), OK) };
}

#[test]
fn thousand_instantiate_free_cycles_leave_memory_flat() {
    let fmu = fmu(SBW);
    for _ in 0..200 {
        cycle(fmu);
    }
    let before = resident_kib();
    for _ in 0..1000 {
        cycle(fmu);
    }
    let growth = resident_kib().saturating_sub(before);
    assert!(
        growth < 512,
        "resident memory grew by {growth} KiB over 1000 cycles"
    );
}

fn trajectory(seed: usize) -> Vec<u64> {
    let i = in_state(StepComplete);
    assert_eq!(i.set_real("T_hum", 0.1 * seed as f64), OK);
    run(&i, 0.0, 300)
}

#[test]
fn eight_threads_give_the_serial_results() {
    let serial: Vec<Vec<u64>> = (0..8).map(trajectory).collect();
    let threads: Vec<_> = (0..8)
        .map(|k| std::thread::spawn(move || trajectory(k)))
        .collect();
    let parallel: Vec<Vec<u64>> = threads.into_iter().map(|t| t.join().unwrap()).collect();
    assert_eq!(serial, parallel);
}

#[test]
fn percent_signs_in_names_and_messages_come_back_verbatim() {
    let fmu = fmu(SBW);
    let name = "car %s %d %n %% 100%";
    let i = Instance::try_new(fmu, name, CO_SIMULATION, &fmu.guid)
        .ok()
        .unwrap();
    assert_eq!(i.set_real("J1", -1.0), ERROR);
    let log = i.log.lock().unwrap().clone();
    assert!(!log.is_empty());
    for line in &log {
        assert_eq!(line.instance, name);
        assert_eq!(line.format, "%s", "the format is always %s");
    }
    let category = CString::new("logNothing%s").unwrap();
    let ptr: *const c_char = category.as_ptr();
    // SAFETY: one valid C string.
    unsafe { assert_eq!((fmu.api.fmi2SetDebugLogging)(i.c, 1, 1, &ptr), ERROR) };
    assert!(
        i.last_message().contains("logNothing%s"),
        "{}",
        i.last_message()
    );
}

#[test]
fn debug_logging_switches_categories() {
    let i = in_state(StepComplete);
    i.clear_log();
    assert_eq!(i.step(0.0, 0.01), OK);
    assert!(i.messages().is_empty(), "logCalls off by default");
    let calls = CString::new("logCalls").unwrap();
    let ptr = calls.as_ptr();
    // SAFETY: one valid C string.
    unsafe { assert_eq!((i.fmu.api.fmi2SetDebugLogging)(i.c, 1, 1, &ptr), OK) };
    assert_eq!(i.step(0.01, 0.01), OK);
    let log = i.log.lock().unwrap().clone();
    assert!(
        log.iter()
            .any(|l| l.category == "logCalls" && l.message.contains("fmi2DoStep")),
        "{log:?}"
    );
}

#[test]
fn reset_returns_to_the_instantiated_state() {
    let i = in_state(StepComplete);
    assert_eq!(i.set_real("T_hum", 3.0), OK);
    run(&i, 0.0, 10);
    // SAFETY: a live instance.
    unsafe { assert_eq!((i.fmu.api.fmi2Reset)(i.c), OK) };
    assert_eq!(i.setup(), OK, "setup is allowed again");
    // SAFETY: a live instance.
    unsafe {
        assert_eq!((i.fmu.api.fmi2EnterInitializationMode)(i.c), OK);
        assert_eq!((i.fmu.api.fmi2ExitInitializationMode)(i.c), OK);
    }
    assert_eq!(i.real("T_hum"), 0.0);
    assert_eq!(i.real("theta1"), 0.0);
}

/// Random reals for the fuzzer: a third of them special (NaN, infinities, extremes).
trait FuzzReal {
    fn real(&mut self) -> f64;
}

impl FuzzReal for Rng {
    fn real(&mut self) -> f64 {
        const SPECIAL: [f64; 8] = [0.0, -0.0, 1.0, -1.0, f64::NAN, f64::INFINITY, 1e308, 1e-300];
        if self.below(3) == 0 {
            SPECIAL[self.below(8)]
        } else {
            (self.next() as f64 / u64::MAX as f64 - 0.5) * 20.0
        }
    }
}

/// One random FMI call with random (but honest about buffer sizes) arguments.
fn random_call(rng: &mut Rng, i: &Instance, states: &mut Vec<*mut c_void>) -> c_int {
    let api = &i.fmu.api;
    let n = rng.below(5);
    let vrs: Vec<u32> = (0..n).map(|_| rng.below(45) as u32).collect();
    let reals: Vec<f64> = (0..n).map(|_| rng.real()).collect();
    let ints: Vec<c_int> = (0..n).map(|_| rng.below(4) as c_int).collect();
    let mut out = vec![0.0; 8];
    let mut iout = vec![0; 8];
    let null = rng.below(6) == 0;
    let vp = if null { std::ptr::null() } else { vrs.as_ptr() };
    let t = [0.0, 0.01, 0.02, -1.0, f64::NAN, 1e9, 1e-300, 0.0105][rng.below(8)];
    let h = [
        0.01,
        0.001,
        0.0,
        -0.01,
        1.0,
        1e9,
        1e300,
        1e-300,
        5e-324,
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
        100.0,
    ][rng.below(13)];
    let token = |rng: &mut Rng, states: &Vec<*mut c_void>| {
        if states.is_empty() || rng.below(4) == 0 {
            (rng.next() % 64) as usize as *mut c_void
        } else {
            states[rng.below(states.len() as u64)]
        }
    };
    let strings = string_arguments(rng, i.fmu, n);
    let string_vrs: Vec<u32> = strings.iter().map(|(vr, _)| *vr).collect();
    let string_pointers: Vec<*const c_char> = strings
        .iter()
        .map(|(_, s)| s.as_ref().map_or(std::ptr::null(), |s| s.as_ptr()))
        .collect();
    let mut string_out = vec![std::ptr::null::<c_char>(); 8];
    let svp = if null {
        std::ptr::null()
    } else {
        string_vrs.as_ptr()
    };
    // SAFETY: every pointer is NULL or points to a buffer at least as long as the count.
    unsafe {
        match rng.below(31) {
            29 => {
                let status = (api.fmi2GetString)(i.c, svp, n, string_out.as_mut_ptr());
                if status == OK {
                    for &p in &string_out[..n] {
                        assert!(!p.is_null(), "a NULL string under fmi2OK");
                        CStr::from_ptr(p).to_str().expect("UTF-8 under fmi2OK");
                    }
                }
                status
            }
            30 => (api.fmi2SetString)(i.c, svp, n, string_pointers.as_ptr()),
            0 => i.setup(),
            26 => {
                let stop = [0.05, 1.0, 0.0, f64::NAN, -1.0, 1e300][rng.below(6)];
                (api.fmi2SetupExperiment)(i.c, 0, 0.0, 0.0, 1, stop)
            }
            27 => instantiate_without_logger(i.fmu),
            1 => (api.fmi2EnterInitializationMode)(i.c),
            2 => (api.fmi2ExitInitializationMode)(i.c),
            3 => (api.fmi2Terminate)(i.c),
            4 => (api.fmi2Reset)(i.c),
            5 => (api.fmi2GetReal)(i.c, vp, n, out.as_mut_ptr()),
            6 => (api.fmi2SetReal)(i.c, vp, n, reals.as_ptr()),
            7 => (api.fmi2GetInteger)(i.c, vp, n, iout.as_mut_ptr()),
            8 => (api.fmi2SetInteger)(i.c, vp, n, ints.as_ptr()),
            9 => (api.fmi2SetBoolean)(i.c, vp, n, ints.as_ptr()),
            10 => (api.fmi2DoStep)(i.c, t, h, 1),
            11 => {
                let mut s = std::ptr::null_mut();
                let status = (api.fmi2GetFMUstate)(i.c, &mut s);
                if status == OK {
                    states.push(s);
                }
                status
            }
            12 => (api.fmi2SetFMUstate)(i.c, token(rng, states)),
            13 => {
                let mut s = token(rng, states);
                (api.fmi2FreeFMUstate)(i.c, &mut s)
            }
            14 => {
                let s = token(rng, states);
                let mut size = 0;
                let status = (api.fmi2SerializedFMUstateSize)(i.c, s, &mut size);
                if status != OK {
                    return status;
                }
                let mut bytes = vec![0u8; size];
                let status = (api.fmi2SerializeFMUstate)(i.c, s, bytes.as_mut_ptr().cast(), size);
                if status == OK && !bytes.is_empty() {
                    let mut cut = rng.below(bytes.len() as u64 + 1);
                    match rng.below(3) {
                        0 => {
                            let at = rng.below(bytes.len() as u64);
                            bytes[at] ^= 1 << rng.below(8);
                        }
                        1 => {
                            bytes = forge_field(rng, &bytes);
                            cut = bytes.len();
                        }
                        _ => {}
                    }
                    let mut new = std::ptr::null_mut();
                    let back =
                        (api.fmi2DeSerializeFMUstate)(i.c, bytes.as_ptr().cast(), cut, &mut new);
                    if back == OK {
                        states.push(new);
                    }
                }
                status
            }
            15 => (api.fmi2SetTime)(i.c, t),
            16 => (api.fmi2EnterEventMode)(i.c),
            17 => (api.fmi2EnterContinuousTimeMode)(i.c),
            18 => (api.fmi2SetContinuousStates)(i.c, reals.as_ptr(), n),
            19 => (api.fmi2GetDerivatives)(i.c, out.as_mut_ptr(), rng.below(8)),
            20 => (api.fmi2GetContinuousStates)(i.c, out.as_mut_ptr(), rng.below(8)),
            21 => {
                let mut e = [0; 8];
                (api.fmi2NewDiscreteStates)(i.c, if null { std::ptr::null_mut() } else { &mut e })
            }
            22 => {
                let mut v = 0.0;
                (api.fmi2GetRealStatus)(i.c, rng.below(5) as c_int, &mut v)
            }
            23 => (api.fmi2SetDebugLogging)(i.c, 1, 0, std::ptr::null()),
            24 => {
                let (mut a, mut b) = (0, 0);
                (api.fmi2CompletedIntegratorStep)(i.c, 1, &mut a, &mut b)
            }
            28 => {
                // Value references over the whole range of the larger models (Vehicle4WS's
                // states, inputs and outputs lie past 45) and beyond.
                let pick = |rng: &mut Rng, count: usize| -> Vec<u32> {
                    (0..count).map(|_| rng.below(140) as u32).collect()
                };
                let unknowns = pick(rng, n);
                let m = rng.below(5);
                let knowns = pick(rng, m);
                let seed: Vec<f64> = (0..m).map(|_| rng.real()).collect();
                let up = if null {
                    std::ptr::null()
                } else {
                    unknowns.as_ptr()
                };
                let status = (api.fmi2GetDirectionalDerivative)(
                    i.c,
                    up,
                    n,
                    knowns.as_ptr(),
                    m,
                    seed.as_ptr(),
                    out.as_mut_ptr(),
                );
                if status == OK {
                    assert!(
                        out[..n].iter().all(|v| v.is_finite()),
                        "{out:?} under fmi2OK"
                    );
                }
                status
            }
            _ => (api.fmi2GetNominalsOfContinuousStates)(i.c, out.as_mut_ptr(), rng.below(8)),
        }
    }
}

/// The value references of the FMU's String variables.
fn string_variables(fmu: &Fmu) -> Vec<u32> {
    fmu.xml
        .split("<ScalarVariable ")
        .skip(1)
        .filter(|v| {
            v.split("</ScalarVariable>")
                .next()
                .unwrap_or("")
                .contains("<String")
        })
        .map(|v| {
            attribute(&format!(" {v}"), "valueReference")
                .parse()
                .unwrap()
        })
        .collect()
}

/// `n` (value reference, string) pairs for Get/SetString: mostly the FMU's String variables
/// (or any value reference when it has none), with strings that are valid, NULL, not UTF-8,
/// longer than an instance takes, or name tyre files that exist, are bad or are missing.
fn string_arguments(rng: &mut Rng, fmu: &Fmu, n: usize) -> Vec<(u32, Option<CString>)> {
    let variables = string_variables(fmu);
    let absolute = format!(
        "{}/resources/tyres/paper_rear.tir",
        env!("CARGO_MANIFEST_DIR")
    );
    (0..n)
        .map(|_| {
            let vr = if variables.is_empty() || rng.below(4) == 0 {
                rng.below(200) as u32
            } else {
                variables[rng.below(variables.len() as u64)]
            };
            let text: Option<Vec<u8>> = match rng.below(7) {
                0 => None,
                1 => Some(b"\xff\xfe not UTF-8".to_vec()),
                2 => Some(vec![b'a'; 5000]),
                3 => Some(absolute.clone().into_bytes()),
                4 => Some(b"tyres/paper_front.tir".to_vec()),
                5 => Some(b"tyres/none.tir".to_vec()),
                _ => Some(Vec::new()),
            };
            (vr, text.map(|t| CString::new(t).unwrap()))
        })
        .collect()
}

/// A buffer with an 8-byte field after the header overwritten by an impossible or extreme
/// value and the checksum made right again: it passes the integrity checks, so only the
/// content checks stand between it and the model.
fn forge_field(rng: &mut Rng, bytes: &[u8]) -> Vec<u8> {
    const VALUES: [f64; 8] = [
        f64::NAN,
        f64::INFINITY,
        1e-300,
        0.0,
        -1.0,
        1e308,
        -1e308,
        7.0,
    ];
    let guid = usize::from(u16::from_le_bytes([bytes[10], bytes[11]]));
    let payload = 12 + guid + 16;
    let mut b = bytes[..bytes.len() - 8].to_vec();
    let last = b.len().saturating_sub(8 + 8);
    if last <= payload {
        return bytes.to_vec();
    }
    let at = payload + rng.below((last - payload) as u64);
    let value = VALUES[rng.below(8)];
    if rng.below(2) == 0 {
        b[at..at + 8].copy_from_slice(&value.to_le_bytes());
    } else {
        b[at..at + 4].copy_from_slice(&(value as i32).to_le_bytes());
    }
    let sum = fnv(&b);
    b.extend_from_slice(&sum.to_le_bytes());
    b
}

/// `fmi2Instantiate` with NULL callback functions: OK if it returns NULL, else a status
/// the fuzzer counts as a failure.
fn instantiate_without_logger(fmu: &Fmu) -> c_int {
    let guid = CString::new(fmu.guid.clone()).unwrap();
    // SAFETY: valid strings and NULL callbacks, which the FMU must refuse.
    let c = unsafe {
        (fmu.api.fmi2Instantiate)(
            c"fuzz".as_ptr(),
            CO_SIMULATION,
            guid.as_ptr(),
            std::ptr::null(),
            std::ptr::null(),
            0,
            0,
        )
    };
    if c.is_null() { OK } else { FATAL }
}

#[test]
fn random_call_sequences_never_crash_or_panic() {
    for registration in sbw4ws::fmus::REGISTRY {
        let md = registration.description;
        fuzz(md.identifier, md.model_exchange);
    }
}

fn fuzz(identifier: &'static str, has_me: bool) {
    let fmu = fmu(identifier);
    let mut rng = Rng(0x5eed_cafe_f00d_0001);
    let mut statuses = [0usize; 5];
    for sequence in 0..400 {
        let kind = if sequence % 2 == 0 || !has_me {
            CO_SIMULATION
        } else {
            MODEL_EXCHANGE
        };
        let i = Instance::new(fmu, kind);
        let mut states = Vec::new();
        for _ in 0..60 {
            let started = std::time::Instant::now();
            let status = random_call(&mut rng, &i, &mut states);
            assert_ne!(status, FATAL, "{identifier}: fmi2Fatal: {:?}", i.messages());
            assert!(
                (OK..=ERROR).contains(&status),
                "{identifier}: status {status}: {:?}",
                i.messages()
            );
            let took = started.elapsed();
            assert!(
                took < std::time::Duration::from_secs(5),
                "{identifier}: one call took {took:?}"
            );
            statuses[status as usize] += 1;
        }
        for line in i.log.lock().unwrap().iter() {
            assert_eq!(line.format, "%s");
            assert!(!line.message.contains("panic"), "{}", line.message);
        }
    }
    assert!(
        statuses[OK as usize] > 1000 && statuses[ERROR as usize] > 1000,
        "{identifier}: {statuses:?}"
    );
}
