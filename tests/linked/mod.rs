//! The FMI functions of the library linked into the test or bench binary (the same
//! `#[no_mangle]` symbols the packaged `.so` exports), for measurements where loading the
//! FMU through libloading would only add noise.

#![allow(dead_code)]

use std::ffi::{c_char, c_int, c_uint, c_void};

use sbw4ws as _;

pub type Component = *mut c_void;

unsafe extern "C" {
    pub fn fmi2Instantiate(
        name: *const c_char,
        kind: c_int,
        guid: *const c_char,
        resources: *const c_char,
        callbacks: *const c_void,
        visible: c_int,
        logging_on: c_int,
    ) -> Component;
    pub fn fmi2FreeInstance(c: Component);
    pub fn fmi2SetupExperiment(
        c: Component,
        td: c_int,
        tol: f64,
        start: f64,
        sd: c_int,
        stop: f64,
    ) -> c_int;
    pub fn fmi2EnterInitializationMode(c: Component) -> c_int;
    pub fn fmi2ExitInitializationMode(c: Component) -> c_int;
    pub fn fmi2EnterContinuousTimeMode(c: Component) -> c_int;
    pub fn fmi2GetReal(c: Component, vr: *const c_uint, n: usize, v: *mut f64) -> c_int;
    pub fn fmi2SetReal(c: Component, vr: *const c_uint, n: usize, v: *const f64) -> c_int;
    pub fn fmi2DoStep(c: Component, t: f64, h: f64, no_prior: c_int) -> c_int;
    pub fn fmi2SetTime(c: Component, t: f64) -> c_int;
    pub fn fmi2SetContinuousStates(c: Component, x: *const f64, n: usize) -> c_int;
    pub fn fmi2GetDerivatives(c: Component, dx: *mut f64, n: usize) -> c_int;
}

/// An initialized instance of the FMU `identifier` for interface `kind` (0 ME, 1 CS).
pub fn initialized(identifier: &str, kind: c_int) -> Component {
    let registration = sbw4ws::fmus::find_by_identifier(identifier).expect("registered FMU");
    let guid = std::ffi::CString::new(registration.description.guid).unwrap();
    // SAFETY: valid C strings; NULL callbacks are allowed (no logging).
    unsafe {
        let c = fmi2Instantiate(
            c"bench".as_ptr(),
            kind,
            guid.as_ptr(),
            std::ptr::null(),
            std::ptr::null(),
            0,
            0,
        );
        assert!(!c.is_null());
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), 0);
        assert_eq!(fmi2EnterInitializationMode(c), 0);
        assert_eq!(fmi2ExitInitializationMode(c), 0);
        c
    }
}

/// Value references of the Real variables of `identifier` with this causality, in XML order.
pub fn vrs_with(identifier: &str, causality: sbw4ws::fmi::variables::Causality) -> Vec<c_uint> {
    let registration = sbw4ws::fmus::find_by_identifier(identifier).unwrap();
    registration
        .description
        .variables
        .iter()
        .filter(|v| v.causality == causality && v.kind == sbw4ws::fmi::variables::Kind::Real)
        .map(|v| v.value_reference)
        .collect()
}

/// Value references of the Real outputs of `identifier`.
pub fn output_vrs(identifier: &str) -> Vec<c_uint> {
    vrs_with(identifier, sbw4ws::fmi::variables::Causality::Output)
}

/// Value references of the Real inputs of `identifier`.
pub fn input_vrs(identifier: &str) -> Vec<c_uint> {
    vrs_with(identifier, sbw4ws::fmi::variables::Causality::Input)
}
