//! String variables and tyre property files through the C ABI of the packaged
//! Vehicle4WS.fmu (FMI 2.0 section 2.1.7 for `fmi2GetString`/`fmi2SetString`, 2.1.5 for
//! `fmuResourceLocation`): every refused call is `fmi2Error` with one log line and leaves
//! the instance usable; tyre files resolve relative to the resources folder (with
//! `%`-escapes decoded) or as absolute paths, and FMU states carry the names; what is no
//! tyre's file (not a regular file, larger than 1 MiB, coefficients whose forces are not
//! finite) is refused in one line naming the file and the key at fault.

mod common;

use common::*;
use std::ffi::{CString, c_char, c_int};
use std::path::{Path, PathBuf};

const VEHICLE: &str = "Vehicle4WS";

fn repo_resources() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("resources")
}

fn uri_of(path: &Path) -> CString {
    CString::new(format!("file://{}", path.display())).unwrap()
}

/// A Co-Simulation instance whose `fmuResourceLocation` is `resources` (NULL for `None`).
fn vehicle_at(resources: Option<&CString>) -> Instance {
    let f = fmu(VEHICLE);
    Instance::try_new_at(
        f,
        "tyres",
        CO_SIMULATION,
        &f.guid.clone(),
        resources.map(CString::as_c_str),
    )
    .expect("instantiate")
}

/// Set up and in initialization mode, where values can be read (and parameters set).
fn enter_initialization(i: &Instance) {
    assert_eq!(i.setup(), OK);
    // SAFETY: a live instance.
    assert_eq!(unsafe { (i.fmu.api.fmi2EnterInitializationMode)(i.c) }, OK);
}

fn leave_initialization(i: &Instance) -> c_int {
    // SAFETY: a live instance.
    unsafe { (i.fmu.api.fmi2ExitInitializationMode)(i.c) }
}

fn exit_initialization(i: &Instance) -> c_int {
    enter_initialization(i);
    leave_initialization(i)
}

/// A lane-change-like run: 1 s of front steer 0.05 rad at 20 m/s, outputs as bits.
fn run(i: &Instance) -> Vec<u64> {
    let outputs = ["ay", "yaw_rate", "Fy_fl", "Fy_rl", "omega_fl"].map(|n| vr(i.fmu, n));
    assert_eq!(i.set_real("delta_fl", 0.05), OK);
    assert_eq!(i.set_real("delta_fr", 0.05), OK);
    let mut bits = Vec::new();
    for k in 0..100 {
        assert_eq!(i.step(k as f64 * 0.01, 0.01), OK, "{:?}", i.messages());
        bits.extend(i.reals(&outputs).iter().map(|v| v.to_bits()));
    }
    bits
}

/// One FMI call on an instance, as a test case.
type Call<'a> = Box<dyn Fn() -> c_int + 'a>;

/// The log lines added by `call`.
fn new_lines(i: &Instance, call: impl FnOnce() -> c_int) -> (c_int, Vec<String>) {
    i.clear_log();
    let status = call();
    (status, i.messages())
}

#[test]
fn strings_start_empty_and_read_back_what_was_set() {
    let i = vehicle_at(None);
    enter_initialization(&i);
    assert_eq!(i.string("tyre_file_front"), (OK, String::new()));
    let name = "tyres/räder front.tir";
    assert_eq!(i.set_string("tyre_file_front", name), OK);
    assert_eq!(i.set_string("tyre_file_rear", "b"), OK);
    // Both in one call: two pointers into the instance's buffer, each its own string.
    let vrs = [vr(i.fmu, "tyre_file_front"), vr(i.fmu, "tyre_file_rear")];
    let mut out: [*const c_char; 2] = [std::ptr::null(); 2];
    // SAFETY: arrays of two elements.
    let status = unsafe { (i.fmu.api.fmi2GetString)(i.c, vrs.as_ptr(), 2, out.as_mut_ptr()) };
    assert_eq!(status, OK);
    // SAFETY: under fmi2OK the pointers are valid until the next fmi2GetString.
    let texts = out.map(|p| {
        unsafe { std::ffi::CStr::from_ptr(p) }
            .to_str()
            .unwrap()
            .to_string()
    });
    assert_eq!(texts, [name.to_string(), "b".to_string()]);
}

#[test]
fn bad_string_calls_are_refused_with_one_log_line_and_the_instance_works() {
    let i = vehicle_at(Some(&uri_of(&repo_resources())));
    enter_initialization(&i);
    assert_eq!(i.set_string("tyre_file_front", "tyres/paper_front.tir"), OK);
    let api = &i.fmu.api;
    let front = vr(i.fmu, "tyre_file_front");
    let good = c"tyres/paper_front.tir".as_ptr();
    let non_utf8 = CString::new(vec![b't', 0xff, b'r']).unwrap();
    let long = CString::new(vec![b'a'; 4097]).unwrap();
    let fitting = CString::new(vec![b'a'; 4096]).unwrap();
    let mut out: *const c_char = std::ptr::null();
    // SAFETY: every pointer is NULL or valid for the count given.
    let cases: Vec<(&str, Call)> = vec![
        (
            "vr is NULL",
            Box::new(|| unsafe { (api.fmi2SetString)(i.c, std::ptr::null(), 1, &good) }),
        ),
        (
            "value is NULL",
            Box::new(|| unsafe { (api.fmi2SetString)(i.c, &front, 1, std::ptr::null()) }),
        ),
        (
            "value[0] for tyre_file_front is NULL",
            Box::new(|| unsafe { (api.fmi2SetString)(i.c, &front, 1, &std::ptr::null()) }),
        ),
        (
            "unknown value reference 9999",
            Box::new(|| unsafe { (api.fmi2SetString)(i.c, &9999, 1, &good) }),
        ),
        (
            "is a Real, not a String",
            Box::new(|| unsafe { (api.fmi2SetString)(i.c, &vr(i.fmu, "m"), 1, &good) }),
        ),
        (
            "not UTF-8",
            Box::new(|| unsafe { (api.fmi2SetString)(i.c, &front, 1, &non_utf8.as_ptr()) }),
        ),
        (
            "4097 bytes is longer than 4096",
            Box::new(|| unsafe { (api.fmi2SetString)(i.c, &front, 1, &long.as_ptr()) }),
        ),
        (
            "unknown value reference 9999",
            Box::new(|| unsafe {
                let mut p = std::ptr::null();
                (api.fmi2GetString)(i.c, &9999, 1, &mut p)
            }),
        ),
        (
            "value is NULL",
            Box::new(|| unsafe { (api.fmi2GetString)(i.c, &front, 1, std::ptr::null_mut()) }),
        ),
        (
            "is a String, not a Real",
            Box::new(|| unsafe {
                let mut v = 0.0;
                (api.fmi2GetReal)(i.c, &front, 1, &mut v)
            }),
        ),
    ];
    for (why, call) in &cases {
        let (status, lines) = new_lines(&i, call);
        assert_eq!(status, ERROR, "{why}");
        assert_eq!(lines.len(), 1, "{why}: {lines:?}");
        assert!(lines[0].contains(why), "{why}: {}", lines[0]);
        assert_eq!(
            i.string("tyre_file_front"),
            (OK, "tyres/paper_front.tir".into()),
            "{why}: the value is kept"
        );
    }
    // SAFETY: one value reference, one valid string, room for one pointer.
    unsafe {
        assert_eq!((api.fmi2SetString)(i.c, &front, 1, &fitting.as_ptr()), OK);
        assert_eq!((api.fmi2GetString)(i.c, &front, 1, &mut out), OK);
        assert_eq!(std::ffi::CStr::from_ptr(out).to_bytes().len(), 4096);
        assert_eq!((api.fmi2SetString)(i.c, &front, 1, &good), OK);
    }
    assert_eq!(leave_initialization(&i), OK, "{:?}", i.messages());
    // Past initialization a fixed parameter is refused, whatever the string.
    let (status, lines) = new_lines(&i, || i.set_string("tyre_file_front", ""));
    assert_eq!(status, ERROR);
    assert_eq!(lines.len(), 1, "{lines:?}");
    assert!(
        lines[0].contains("may not be set in state StepComplete"),
        "{}",
        lines[0]
    );
    assert_eq!(i.step(0.0, 0.01), OK, "still usable: {:?}", i.messages());
}

#[test]
fn relative_names_resolve_in_the_resources_folder_and_absolute_names_anywhere() {
    let reference = {
        let i = vehicle_at(None);
        assert_eq!(exit_initialization(&i), OK);
        run(&i)
    };
    let relative = {
        let i = vehicle_at(Some(&uri_of(&repo_resources())));
        assert_eq!(i.set_string("tyre_file_front", "tyres/paper_front.tir"), OK);
        assert_eq!(i.set_string("tyre_file_rear", "tyres/paper_rear.tir"), OK);
        assert_eq!(exit_initialization(&i), OK, "{:?}", i.messages());
        run(&i)
    };
    assert_ne!(relative, reference, "the files' tyres run, not the default");

    // Absolute names need no resources folder.
    let i = vehicle_at(None);
    let tyres = repo_resources().join("tyres");
    assert_eq!(
        i.set_string(
            "tyre_file_front",
            tyres.join("paper_front.tir").to_str().unwrap()
        ),
        OK
    );
    assert_eq!(
        i.set_string(
            "tyre_file_rear",
            tyres.join("paper_rear.tir").to_str().unwrap()
        ),
        OK
    );
    assert_eq!(exit_initialization(&i), OK, "{:?}", i.messages());
    assert_eq!(run(&i), relative);

    // A folder whose name needs %-escapes in its URI.
    let folder = std::env::temp_dir().join(format!("sbw4ws résources {}", std::process::id()));
    std::fs::create_dir_all(folder.join("tyres")).unwrap();
    for file in ["paper_front.tir", "paper_rear.tir"] {
        std::fs::copy(tyres.join(file), folder.join("tyres").join(file)).unwrap();
    }
    let escaped: String = folder
        .to_str()
        .unwrap()
        .bytes()
        .map(|b| match b {
            b'/' | b'a'..=b'z' | b'A'..=b'Z' | b'0'..=b'9' | b'_' | b'.' | b'-' => {
                (b as char).to_string()
            }
            _ => format!("%{b:02X}"),
        })
        .collect();
    assert!(
        escaped.contains("%20") && escaped.contains("%C3%A9"),
        "{escaped}"
    );
    let i = vehicle_at(Some(&CString::new(format!("file://{escaped}")).unwrap()));
    assert_eq!(i.set_string("tyre_file_front", "tyres/paper_front.tir"), OK);
    assert_eq!(i.set_string("tyre_file_rear", "tyres/paper_rear.tir"), OK);
    assert_eq!(exit_initialization(&i), OK, "{:?}", i.messages());
    assert_eq!(run(&i), relative);
    std::fs::remove_dir_all(&folder).unwrap();
}

#[test]
fn a_relative_name_without_a_resources_folder_is_refused_and_reset_recovers() {
    let i = vehicle_at(None);
    assert_eq!(i.set_string("tyre_file_rear", "tyres/paper_rear.tir"), OK);
    let (status, lines) = new_lines(&i, || exit_initialization(&i));
    assert_eq!(status, ERROR);
    assert_eq!(lines.len(), 1, "{lines:?}");
    assert!(
        lines[0].contains("tyre file tyres/paper_rear.tir")
            && lines[0].contains("no resources folder"),
        "{}",
        lines[0]
    );
    // SAFETY: a live instance.
    assert_eq!(unsafe { (i.fmu.api.fmi2Reset)(i.c) }, OK);
    enter_initialization(&i);
    assert_eq!(
        i.string("tyre_file_rear"),
        (OK, String::new()),
        "reset restores the start"
    );
    let absolute = repo_resources().join("tyres/paper_rear.tir");
    assert_eq!(
        i.set_string("tyre_file_rear", absolute.to_str().unwrap()),
        OK
    );
    assert_eq!(leave_initialization(&i), OK, "{:?}", i.messages());
    assert_eq!(i.step(0.0, 0.01), OK);
}

/// A non-file `fmuResourceLocation` is logged as a warning at instantiation; the instance
/// works and only a relative name is refused.
#[test]
fn a_resource_location_that_is_not_a_file_uri_is_a_warning() {
    let i = vehicle_at(Some(&CString::new("http://example.org/resources").unwrap()));
    let warnings: Vec<LogLine> = i.log.lock().unwrap().clone();
    assert!(
        warnings
            .iter()
            .any(|l| l.status == WARNING && l.message.contains("not a file: URI")),
        "{warnings:?}"
    );
    assert_eq!(exit_initialization(&i), OK);
    assert_eq!(i.step(0.0, 0.01), OK);
}

#[test]
fn fmu_states_carry_the_tyre_files_and_their_tyres() {
    let location = uri_of(&repo_resources());
    let a = vehicle_at(Some(&location));
    assert_eq!(a.set_string("tyre_file_front", "tyres/paper_front.tir"), OK);
    assert_eq!(a.set_string("tyre_file_rear", "tyres/paper_rear.tir"), OK);
    assert_eq!(exit_initialization(&a), OK);
    for k in 0..50 {
        assert_eq!(a.step(k as f64 * 0.01, 0.01), OK);
    }
    let bytes = a.serialized_state();

    // Into a fresh instance with the same resources folder: the names, and the same run.
    let b = vehicle_at(Some(&location));
    assert_eq!(exit_initialization(&b), OK);
    assert_eq!(b.restore(&bytes), OK, "{:?}", b.messages());
    assert_eq!(
        b.string("tyre_file_front"),
        (OK, "tyres/paper_front.tir".into())
    );
    let outputs = ["ay", "yaw_rate", "Fy_fl", "omega_rr"].map(|n| vr(a.fmu, n));
    for k in 50..80 {
        let t = k as f64 * 0.01;
        assert_eq!(a.step(t, 0.01), OK);
        assert_eq!(b.step(t, 0.01), OK);
        assert_eq!(a.reals(&outputs), b.reals(&outputs), "t = {t}");
    }

    // Into an instance without one: the relative names cannot be read, so the state is
    // refused, naming the file, and the instance keeps its own state.
    let c = vehicle_at(None);
    assert_eq!(exit_initialization(&c), OK);
    let (status, lines) = new_lines(&c, || c.restore(&bytes));
    assert_eq!(status, ERROR);
    assert_eq!(lines.len(), 1, "{lines:?}");
    assert!(lines[0].contains("tyres/paper_front.tir"), "{}", lines[0]);
    assert_eq!(c.string("tyre_file_front"), (OK, String::new()));
    assert_eq!(c.step(0.0, 0.01), OK);
}

/// A copy of the repository's `paper_rear.tir` in the temp folder, edited by `edit`.
fn edited_tyre_file(tag: &str, edit: impl Fn(&str) -> String) -> PathBuf {
    let text = std::fs::read_to_string(repo_resources().join("tyres/paper_rear.tir")).unwrap();
    let edited = edit(&text);
    assert_ne!(edited, text, "{tag}: the edit changed nothing");
    let path = std::env::temp_dir().join(format!("sbw4ws-{tag}-{}.tir", std::process::id()));
    std::fs::write(&path, edited).unwrap();
    path
}

/// Files that are no tyre's: not regular files (`/dev/zero`, `/dev/urandom`, a folder),
/// one larger than the 1 MiB bound, and finite but absurd coefficients (`LMUX = -1e308`,
/// `RHY1 = -1e308`, whose forces overflow to NaN at the first evaluation). Each is refused
/// by `fmi2ExitInitializationMode` at once, in one log line naming the file (and the key at
/// fault); the instance stays in Initialization Mode, and a valid file is then accepted and
/// runs.
#[test]
fn files_that_are_no_tyres_are_refused_in_one_line_and_a_valid_one_then_accepted() {
    let large = edited_tyre_file("large", |t| {
        let mut t = t.to_string();
        while t.len() <= 1 << 20 {
            t.push_str("! padding of a tyre property file larger than the bound\n");
        }
        t
    });
    let lmux = edited_tyre_file("lmux", |t| t.replace("LMUX = 1\n", "LMUX = -1e308\n"));
    let rhy1 = edited_tyre_file("rhy1", |t| {
        t.replace(
            "[LATERAL_COEFFICIENTS]\n",
            "[LATERAL_COEFFICIENTS]\nRHY1 = -1e308\n",
        )
    });
    let folder = std::env::temp_dir();
    let name = |p: &Path| p.to_str().unwrap().to_string();
    let cases = [
        ("/dev/zero".to_string(), "not a regular file", None),
        ("/dev/urandom".to_string(), "not a regular file", None),
        (name(&folder), "a directory", None),
        (name(&large), "larger than the 1048576 bytes", None),
        (name(&lmux), "non-finite", Some("SCALING_COEFFICIENTS.LMUX")),
        (name(&rhy1), "non-finite", Some("LATERAL_COEFFICIENTS.RHY1")),
    ];
    let valid = repo_resources().join("tyres/paper_rear.tir");
    for (file, why, key) in &cases {
        let i = vehicle_at(None);
        enter_initialization(&i);
        assert_eq!(i.set_string("tyre_file_rear", file), OK);
        let started = std::time::Instant::now();
        let (status, lines) = new_lines(&i, || leave_initialization(&i));
        assert!(
            started.elapsed().as_secs_f64() < 1.0,
            "{file}: took {:?}",
            started.elapsed()
        );
        assert_eq!(status, ERROR, "{file}: {lines:?}");
        assert_eq!(lines.len(), 1, "{file}: {lines:?}");
        let line = &lines[0];
        eprintln!("{line}");
        assert!(
            line.contains(&format!("tyre file {file}")) && line.contains(why),
            "{file}: {line}"
        );
        if let Some(key) = key {
            assert!(line.contains(&format!("key {key}")), "{file}: {line}");
        }
        // Still in Initialization Mode: another file is accepted and the car runs.
        assert_eq!(i.set_string("tyre_file_rear", valid.to_str().unwrap()), OK);
        assert_eq!(leave_initialization(&i), OK, "{file}: {:?}", i.messages());
        assert_eq!(i.step(0.0, 0.01), OK, "{file}");
        let (status, ay) = i.try_real("Fy_rl");
        assert!(status == OK && ay.is_finite(), "{file}: {status} {ay}");
    }
    for p in [large, lmux, rhy1] {
        std::fs::remove_file(p).unwrap();
    }
}

/// The whole car reads its vehicle's tyre files the same way: `vehicle.tyre_file_rear`
/// naming `/dev/zero` is refused in one line, and a valid file is then accepted.
#[test]
fn the_whole_car_refuses_a_device_as_a_tyre_file() {
    let f = fmu("SbwVehicle");
    let i = Instance::new(f, CO_SIMULATION);
    enter_initialization(&i);
    assert_eq!(i.set_string("vehicle.tyre_file_rear", "/dev/zero"), OK);
    let (status, lines) = new_lines(&i, || leave_initialization(&i));
    assert_eq!(status, ERROR, "{lines:?}");
    assert_eq!(lines.len(), 1, "{lines:?}");
    assert!(
        lines[0].contains("tyre file /dev/zero") && lines[0].contains("not a regular file"),
        "{}",
        lines[0]
    );
    let valid = repo_resources().join("tyres/paper_rear.tir");
    assert_eq!(
        i.set_string("vehicle.tyre_file_rear", valid.to_str().unwrap()),
        OK
    );
    assert_eq!(leave_initialization(&i), OK, "{:?}", i.messages());
    assert_eq!(i.step(0.0, 0.01), OK);
}
