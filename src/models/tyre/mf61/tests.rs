//! Tests of the Magic Formula against its closed-form properties, on an asymmetric test file
//! (every shift non-zero), a symmetric one, the shipped files, and (when present) the two
//! external reference files.

use super::*;
use crate::models::tyre::TyreInput;
use std::path::{Path, PathBuf};

/// An MF 6.1 test file with every shift, asymmetry and pressure term read non-zero.
const ASYMMETRIC: &str = "\
[MODEL]
FITTYP = 61
TYRESIDE = 'LEFT'
LONGVL = 16.7
[DIMENSION]
UNLOADED_RADIUS = 0.32
[OPERATING_CONDITIONS]
NOMPRES = 220000
INFLPRES = 240000
[VERTICAL]
FNOMIN = 4000
[SCALING_COEFFICIENTS]
LFZO = 1
[LONGITUDINAL_COEFFICIENTS]
PCX1 = 1.6
PDX1 = 1.1
PDX2 = -0.08
PEX1 = 0.3
PEX2 = 0.1
PEX3 = 0.05
PEX4 = 0.1
PKX1 = 22
PKX2 = 5
PKX3 = -0.2
PHX1 = 0.002
PHX2 = 0.001
PVX1 = 0.01
PVX2 = 0.005
PPX1 = -0.5
PPX2 = 0.3
PPX3 = -0.05
PPX4 = 0.1
RBX1 = 13
RBX2 = 10
RCX1 = 1.0
REX1 = -0.3
REX2 = 0.1
RHX1 = 0.003
[LATERAL_COEFFICIENTS]
PCY1 = 1.4
PDY1 = 0.95
PDY2 = -0.15
PEY1 = -0.5
PEY2 = -0.4
PEY3 = 0.1
PKY1 = -20
PKY2 = 2.5
PKY4 = 2.2
PHY1 = 0.003
PHY2 = 0.002
PVY1 = 0.02
PVY2 = 0.01
PPY1 = 0.3
PPY2 = 0.8
PPY3 = 0.1
PPY4 = -0.1
RBY1 = 10
RBY2 = 8
RBY3 = 0.002
RCY1 = 1.05
REY1 = 0.2
REY2 = 0.1
RHY1 = 0.002
RHY2 = 0.001
RVY1 = 0.01
RVY2 = 0.02
RVY4 = 50
RVY5 = 1.9
RVY6 = 10
[ROLLING_COEFFICIENTS]
QSY1 = 0.01
QSY2 = 0.002
QSY3 = 0.001
QSY4 = 0.0001
QSY7 = 0.85
QSY8 = -0.4
[ALIGNING_COEFFICIENTS]
QBZ1 = 10
QBZ2 = -1
QBZ3 = -0.5
QBZ9 = 15
QBZ10 = 0.2
QCZ1 = 1.15
QDZ1 = 0.1
QDZ2 = -0.005
QDZ6 = 0.002
QDZ7 = 0.001
QEZ1 = -2
QEZ2 = -0.5
QEZ3 = 0.1
QEZ4 = 0.3
QHZ1 = 0.002
QHZ2 = 0.001
SSZ1 = 0.02
SSZ2 = -0.01
PPZ1 = 0.5
";

/// The asymmetric file with every shift and asymmetry removed.
fn symmetric_text() -> String {
    let zero = [
        "PHX1", "PHX2", "PVX1", "PVX2", "RHX1", "PHY1", "PHY2", "PVY1", "PVY2", "PEY3", "RBY3",
        "RHY1", "RHY2", "RVY1", "RVY2", "QDZ6", "QDZ7", "QEZ4", "QHZ1", "QHZ2", "PEX4", "SSZ1",
    ];
    ASYMMETRIC
        .lines()
        .map(|l| match l.split_once(" = ") {
            Some((k, _)) if zero.contains(&k) => format!("{k} = 0"),
            _ => l.to_string(),
        })
        .collect::<Vec<_>>()
        .join("\n")
}

fn tyre(text: &str) -> Mf61 {
    Mf61::from_tir(&TirFile::parse("test.tir", text).unwrap()).unwrap()
}

/// `text` with `key = value` (replaced, or added to the scaling coefficients).
fn set(text: &str, key: &str, value: f64) -> String {
    let replaced = text
        .lines()
        .map(|l| match l.split_once(" = ") {
            Some((k, _)) if k == key => format!("{k} = {value}"),
            _ => l.to_string(),
        })
        .collect::<Vec<_>>()
        .join("\n");
    if replaced.contains(&format!("\n{key} = ")) {
        replaced
    } else {
        replaced.replace(
            "[SCALING_COEFFICIENTS]\n",
            &format!("[SCALING_COEFFICIENTS]\n{key} = {value}\n"),
        )
    }
}

fn with(text: &str, key: &str, value: f64) -> Mf61 {
    tyre(&set(text, key, value))
}

const LOADS: [f64; 3] = [2000.0, 4000.0, 7000.0];

/// Normalised load change `dfz` of the test file.
fn dfz(t: &Mf61, fz: f64) -> f64 {
    (fz - t.nominal_load()) / t.nominal_load()
}

const DPI: f64 = (240000.0 - 220000.0) / 220000.0;

#[test]
fn zero_slip_gives_the_shifts() {
    let t = tyre(ASYMMETRIC);
    for fz in LOADS {
        let d = dfz(&t, fz);
        let shx = 0.002 + 0.001 * d;
        let svx = fz * (0.01 + 0.005 * d) * degressive(0.9);
        assert!(
            (t.iso_forces(0.0, -shx, fz, 0.9).fx - svx).abs() < 1e-9 * fz,
            "{fz}"
        );
        let shy = 0.003 + 0.002 * d;
        let svy = fz * (0.02 + 0.01 * d) * degressive(0.9);
        let alpha = (-shy).atan();
        assert!(
            (t.iso_forces(alpha, 0.0, fz, 0.9).fy - svy).abs() < 1e-9 * fz,
            "{fz}"
        );
    }
}

#[test]
fn slip_stiffnesses_are_their_closed_forms_at_three_loads() {
    let t = tyre(ASYMMETRIC);
    let h = 1e-6;
    for fz in LOADS {
        let d = dfz(&t, fz);
        let kx = fz * (22.0 + 5.0 * d) * (-0.2 * d).exp() * (1.0 - 0.5 * DPI + 0.3 * DPI * DPI);
        let ky = -20.0
            * 4000.0
            * (1.0 + 0.3 * DPI)
            * (2.2 * (fz / (2.5 * (1.0 + 0.8 * DPI) * 4000.0)).atan()).sin();
        assert!((t.longitudinal_stiffness(fz) / kx - 1.0).abs() < 1e-14);
        assert!((t.cornering_stiffness(fz) / ky - 1.0).abs() < 1e-14);
        // And they are the slopes of the curves at the shifted origin.
        let k0 = -(0.002 + 0.001 * d);
        let fx = |k: f64| t.iso_forces(0.0, k, fz, 1.0).fx;
        let slope_x = (fx(k0 + h) - fx(k0 - h)) / (2.0 * h);
        assert!((slope_x / kx - 1.0).abs() < 1e-5, "{fz}: {slope_x} vs {kx}");
        let a0 = -(0.003 + 0.002 * d);
        let fy = |a: f64| t.iso_forces(a.atan(), 0.0, fz, 1.0).fy;
        let slope_y = (fy(a0 + h) - fy(a0 - h)) / (2.0 * h);
        assert!((slope_y / ky - 1.0).abs() < 1e-5, "{fz}: {slope_y} vs {ky}");
    }
}

#[test]
fn peaks_equal_d() {
    let t = tyre(ASYMMETRIC);
    for fz in LOADS {
        let d = dfz(&t, fz);
        let dy = (0.95 - 0.15 * d) * (1.0 + 0.1 * DPI - 0.1 * DPI * DPI) * 0.8 * fz;
        let dx = (1.1 - 0.08 * d) * (1.0 - 0.05 * DPI + 0.1 * DPI * DPI) * 0.8 * fz;
        assert!((t.lateral_peak(fz, 0.8) / dy - 1.0).abs() < 1e-14);
        assert!((t.longitudinal_peak(fz, 0.8) / dx - 1.0).abs() < 1e-14);
        let svy = t.iso_forces((-(0.003 + 0.002 * d)).atan(), 0.0, fz, 0.8).fy;
        let svx = t.iso_forces(0.0, -(0.002 + 0.001 * d), fz, 0.8).fx;
        let (mut best_y, mut best_x) = (0.0f64, 0.0f64);
        for i in -40000..=40000 {
            let s = i as f64 * 1e-5;
            best_y = best_y.max((t.iso_forces(s.atan(), 0.0, fz, 0.8).fy - svy).abs());
            best_x = best_x.max((t.iso_forces(0.0, s, fz, 0.8).fx - svx).abs());
        }
        assert!((best_y / dy - 1.0).abs() < 1e-6, "{fz}: {best_y} vs {dy}");
        assert!((best_x / dx - 1.0).abs() < 1e-6, "{fz}: {best_x} vs {dx}");
    }
}

#[test]
fn scaling_factors_scale_what_the_standard_says() {
    let text = symmetric_text();
    let base = tyre(&text);
    let fz = 5000.0;
    // LKY, LKX: the slip stiffnesses, not the peaks.
    let t = with(&text, "LKY", 1.3);
    assert!((t.cornering_stiffness(fz) / base.cornering_stiffness(fz) - 1.3).abs() < 1e-14);
    assert_eq!(t.lateral_peak(fz, 1.0), base.lateral_peak(fz, 1.0));
    let t = with(&text, "LKX", 0.7);
    assert!((t.longitudinal_stiffness(fz) / base.longitudinal_stiffness(fz) - 0.7).abs() < 1e-14);
    // LMUY, LMUX: the peaks, not the stiffnesses.
    let t = with(&text, "LMUY", 0.6);
    assert!((t.lateral_peak(fz, 1.0) / base.lateral_peak(fz, 1.0) - 0.6).abs() < 1e-14);
    assert_eq!(t.cornering_stiffness(fz), base.cornering_stiffness(fz));
    let t = with(&text, "LMUX", 0.6);
    assert!((t.longitudinal_peak(fz, 1.0) / base.longitudinal_peak(fz, 1.0) - 0.6).abs() < 1e-14);
    // The road friction acts as LMUX and LMUY together.
    let t = with(&set(&text, "LMUX", 0.6), "LMUY", 0.6);
    for (a, k) in [(0.05, 0.0), (0.1, -0.05), (-0.2, 0.3)] {
        let road = base.iso_forces(a, k, fz, 0.6);
        let scaled = t.iso_forces(a, k, fz, 1.0);
        for (x, y) in [
            (road.fx, scaled.fx),
            (road.fy, scaled.fy),
            (road.mz, scaled.mz),
        ] {
            assert!((x - y).abs() <= 1e-9 * fz, "{a} {k}: {x} vs {y}");
        }
    }
    // LFZO: the nominal load.
    let t = with(&text, "LFZO", 1.5);
    assert_eq!(t.nominal_load(), 6000.0);
    // LTR: the pneumatic trail, hence Mz at small slip with no residual moment.
    let t = with(&text, "LTR", 2.0);
    let mz = |t: &Mf61| t.iso_forces(0.01, 0.0, fz, 1.0).mz;
    assert!((mz(&t) / mz(&base) - 2.0).abs() < 1e-9);
}

#[test]
fn combined_slip_reduces_both_forces() {
    let t = tyre(&symmetric_text());
    let fz = 4500.0;
    for i in 1..=12 {
        for j in 1..=12 {
            let a = i as f64 * 0.02;
            let k = j as f64 * 0.03;
            let both = t.iso_forces(a, k, fz, 0.9);
            let pure_x = t.iso_forces(0.0, k, fz, 0.9).fx;
            let pure_y = t.iso_forces(a, 0.0, fz, 0.9).fy;
            assert!(both.fx.abs() < pure_x.abs(), "a={a} k={k}");
            assert!(both.fy.abs() < pure_y.abs(), "a={a} k={k}");
        }
    }
}

#[test]
fn a_symmetric_file_gives_mirror_symmetric_forces() {
    let t = tyre(&symmetric_text());
    for (a, k) in [(0.01, 0.0), (0.1, 0.05), (0.3, -0.4), (0.02, 0.8)] {
        let p = t.iso_forces(a, k, 4200.0, 0.9);
        let m = t.iso_forces(-a, k, 4200.0, 0.9);
        assert_eq!(p.fx, m.fx);
        assert!((p.fy + m.fy).abs() < 1e-9, "{a} {k}");
        assert!((p.mz + m.mz).abs() < 1e-9, "{a} {k}");
    }
}

#[test]
fn tyreside_mirrors_the_opposite_side() {
    let left = tyre(ASYMMETRIC);
    assert_eq!(left.tyre_side, Side::Left);
    let right = left.mounted(Side::Right);
    assert!(right.mirrored && !left.mounted(Side::Left).mirrored);
    for (alpha, kappa) in [(0.03, 0.0), (-0.1, 0.05), (0.2, -0.3)] {
        let input = |alpha| TyreInput {
            alpha,
            kappa,
            fz: 4000.0,
            mu: 0.9,
            vx_wheel: 20.0,
        };
        let l = left.forces(&input(-alpha));
        let r = right.forces(&input(alpha));
        assert_eq!((r.fx, r.fy, r.mz), (l.fx, -l.fy, -l.mz));
    }
}

#[test]
fn vehicle_signs_positive_slip_angle_gives_positive_force_and_restoring_moment() {
    let t = tyre(&symmetric_text());
    let f = t.forces(&TyreInput {
        alpha: 0.02,
        kappa: 0.0,
        fz: 4000.0,
        mu: 0.85,
        vx_wheel: 20.0,
    });
    assert!(
        f.fy > 0.0 && f.mz < 0.0 && f.grip > 0.0 && f.grip < 1.0,
        "{f:?}"
    );
    let none = t.forces(&TyreInput {
        alpha: 0.02,
        kappa: 0.0,
        fz: 0.0,
        mu: 0.85,
        vx_wheel: 20.0,
    });
    assert_eq!(none, TyreForces::default());
}

#[test]
fn mf52_uses_the_angle_and_mf61_its_tangent() {
    let mf61 = tyre(&symmetric_text());
    let mf52 = tyre(&symmetric_text().replace("FITTYP = 61", "FITTYP = 6"));
    let a: f64 = 0.3;
    let f61 = mf61.iso_forces(a, 0.0, 4000.0, 1.0).fy;
    let f52 = mf52.iso_forces(a.tan(), 0.0, 4000.0, 1.0).fy;
    // Equal up to the shifts' friction scaling, which is 1 at mu = 1 in both.
    assert!((f61 - f52).abs() < 1e-9 * 4000.0, "{f61} {f52}");
}

#[test]
fn rolling_resistance_is_its_closed_form() {
    let t = tyre(ASYMMETRIC);
    let (fz, fx, vx) = (5000.0, 300.0, 25.0);
    let v: f64 = vx / 16.7;
    let expected = 4000.0
        * 0.32
        * (0.01 + 0.002 * fx / 4000.0 + 0.001 * v + 0.0001 * v.powi(4))
        * (fz / 4000.0f64).powf(0.85)
        * (240000.0f64 / 220000.0).powf(-0.4);
    assert!((t.rolling_resistance(fz, fx, vx) / expected - 1.0).abs() < 1e-14);
    assert_eq!(t.rolling_resistance(0.0, fx, vx), 0.0);
}

#[test]
fn bad_coefficients_are_refused_with_file_line_and_key() {
    let e = Mf61::from_tir(
        &TirFile::parse("t.tir", &ASYMMETRIC.replace("PKY2 = 2.5", "PKY2 = -1")).unwrap(),
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.starts_with("tyre file t.tir, line ")
            && e.contains("LATERAL_COEFFICIENTS.PKY2: -1 must be > 0"),
        "{e}"
    );
    let e = Mf61::from_tir(
        &TirFile::parse("t.tir", &ASYMMETRIC.replace("FNOMIN = 4000\n", "")).unwrap(),
    )
    .unwrap_err()
    .to_string();
    assert_eq!(
        e,
        "tyre file t.tir, key VERTICAL.FNOMIN: missing (required)"
    );
    let e = Mf61::from_tir(
        &TirFile::parse("t.tir", &ASYMMETRIC.replace("PCY1 = 1.4", "PCY1 = one")).unwrap(),
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("LATERAL_COEFFICIENTS.PCY1: value 'one' is not a number"),
        "{e}"
    );
    let e = Mf61::from_tir(
        &TirFile::parse("t.tir", &ASYMMETRIC.replace("FITTYP = 61", "FITTYP = 62")).unwrap(),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("FITTYP 62 is not supported"), "{e}");
    let e =
        Mf61::from_tir(&TirFile::parse("t.tir", &ASYMMETRIC.replace("'LEFT'", "'UP'")).unwrap())
            .unwrap_err()
            .to_string();
    assert!(e.contains("MODEL.TYRESIDE"), "{e}");
}

/// The tyre files this repository ships.
pub(crate) fn shipped_files() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("resources/tyres");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "tir"))
        .collect();
    files.sort();
    files
}

#[test]
fn every_shipped_file_reads_and_gives_finite_forces() {
    let files = shipped_files();
    assert!(files.len() >= 2, "{files:?}");
    for path in files {
        let t = Mf61::read(&path).unwrap_or_else(|e| panic!("{e}"));
        let fz = t.nominal_load();
        for (a, k) in [(0.0, 0.0), (0.1, 0.0), (0.0, 0.1), (-0.3, -0.5), (1.5, 3.0)] {
            let f = t.iso_forces(a, k, fz, 0.85);
            assert!(
                f.fx.is_finite() && f.fy.is_finite() && f.mz.is_finite(),
                "{path:?}"
            );
        }
        // ISO-W: PKY1 < 0, a positive slip angle gives a negative side force.
        assert!(t.iso_forces(0.05, 0.0, fz, 0.85).fy < 0.0, "{path:?}");
    }
}

#[test]
fn paper_files_are_the_paper_tyre_in_pure_slip() {
    use crate::models::tyre::AnyTyre;
    use crate::models::vehicle::VehicleParams;
    let params = VehicleParams::default();
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("resources/tyres");
    let axles = params.axle_tyres();
    for (file, paper) in [("paper_front.tir", axles[0]), ("paper_rear.tir", axles[1])] {
        let AnyTyre::MagicFormula(paper) = paper else {
            panic!("default tyre")
        };
        let mf = Mf61::read(&dir.join(file)).unwrap();
        let fz0 = paper.stiffness.fz0;
        assert!((mf.nominal_load() / fz0 - 1.0).abs() < 1e-12);
        for ratio in [0.5, 1.0, 1.5] {
            let fz = ratio * fz0;
            let ky = paper.stiffness.cornering(fz);
            assert!(
                (-mf.cornering_stiffness(fz) / ky - 1.0).abs() < 1e-12,
                "{file}"
            );
            let kx = paper.stiffness.longitudinal(fz);
            assert!(
                (mf.longitudinal_stiffness(fz) / kx - 1.0).abs() < 1e-12,
                "{file}"
            );
            assert!((mf.lateral_peak(fz, 0.85) / paper.peak_force(fz, 0.85) - 1.0).abs() < 1e-12);
            // Pure side slip differs only by tan(alpha) against alpha: within 1.5 % of the
            // peak up to 12 degrees.
            for i in 1..=24 {
                let alpha = i as f64 * 0.5 * std::f64::consts::PI / 180.0;
                let input = TyreInput {
                    alpha,
                    kappa: 0.0,
                    fz,
                    mu: 0.85,
                    vx_wheel: 20.0,
                };
                let d = mf.forces(&input).fy - paper.forces(&input).fy;
                assert!(d.abs() < 0.015 * 0.85 * fz, "{file} {alpha}: {d}");
            }
        }
    }
}
