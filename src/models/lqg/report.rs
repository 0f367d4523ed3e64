//! A plain JSON dump of an [`LqgDesign`] (no serde): every matrix the design used, so that
//! an outside tool (`scipy.linalg.solve_discrete_are`, `scipy.signal.cont2discrete`) can
//! recompute and compare it. Matrices are lists of rows; numbers are printed with Rust's
//! shortest round-trip formatting, so parsing them gives back the same `f64`.

use super::design::LqgDesign;
use crate::models::steer_by_wire::Architecture;
use nalgebra::{Complex, Dim, Matrix, RawStorage};

/// The design as a JSON object.
///
/// Keys: `Ts`, `architecture`, `use_kalman`, `sigma_theta`, `sigma_design`; the plant
/// `A`, `B` (continuous, inputs `T_hum, u1, u2, T_ext`), `Ad`, `Bd`, `C`; the LQR problem
/// `A_lqr`, `B_lqr`, `Q_lqr`, `R_lqr` with its solution `X_lqr` and gain `K`
/// (`u = -K [x; xi]`); the Kalman problem `A_kf`, `B_kf`, `C_kf`, `Q_kf` (= G Q_w G'),
/// `R_kf` with the prior covariance `P_kf`, the update gain `M` and the predictor gain
/// `L = A_kf M`; the poles as `[re, im]` pairs (`poles`, `regulator_poles`,
/// `estimator_poles`); the DARE `iterations` and `residuals`.
pub fn design_report(design: &LqgDesign) -> String {
    let p = &design.params;
    let plant = crate::models::steer_by_wire::SteerByWire {
        params: p.plant,
        ..Default::default()
    };
    let (a, b) = plant.linear_system();
    let architecture = match p.plant.architecture {
        Architecture::Mechanical => "Mechanical",
        Architecture::SteerByWire => "SteerByWire",
    };
    let mut fields: Vec<(&str, String)> = vec![
        ("Ts", number(p.ts)),
        ("architecture", format!("\"{architecture}\"")),
        ("use_kalman", p.use_kalman.to_string()),
        ("sigma_theta", number(p.sigma_theta)),
        ("sigma_design", number(p.sigma_design())),
        ("A", matrix(&a)),
        ("B", matrix(&b)),
        ("Ad", matrix(&design.ad)),
        ("Bd", matrix(&design.bd)),
        ("C", matrix(&design.c)),
        ("A_lqr", matrix(&design.a_r)),
        ("B_lqr", matrix(&design.b_r)),
        ("Q_lqr", matrix(&design.q_r)),
        ("R_lqr", matrix(&design.r_r)),
        ("X_lqr", matrix(&design.x_r)),
        ("K", matrix(&design.k)),
        ("A_kf", matrix(&design.a_e)),
        ("B_kf", matrix(&design.b_e)),
        ("C_kf", matrix(&design.c_e)),
        ("Q_kf", matrix(&design.q_e)),
        ("R_kf", matrix(&design.r_v)),
        ("P_kf", matrix(&design.p_e)),
        ("M", matrix(&design.m)),
        ("L", matrix(&design.l)),
    ];
    fields.push(("poles", complex_list(&design.poles)));
    fields.push(("regulator_poles", complex_list(&design.regulator_poles)));
    fields.push(("estimator_poles", complex_list(&design.estimator_poles)));
    fields.push((
        "iterations",
        format!("[{}, {}]", design.iterations.0, design.iterations.1),
    ));
    fields.push((
        "residuals",
        format!(
            "[{}, {}]",
            number(design.residuals.0),
            number(design.residuals.1)
        ),
    ));
    let body: Vec<String> = fields
        .iter()
        .map(|(key, value)| format!("  \"{key}\": {value}"))
        .collect();
    format!("{{\n{}\n}}", body.join(",\n"))
}

/// A finite number in shortest round-trip form; JSON has no NaN or infinity, so those
/// become `null`.
fn number(v: f64) -> String {
    if v.is_finite() {
        format!("{v:e}")
    } else {
        "null".to_string()
    }
}

/// A matrix as a list of rows.
fn matrix<R: Dim, C: Dim, S: RawStorage<f64, R, C>>(m: &Matrix<f64, R, C, S>) -> String {
    let rows: Vec<String> = (0..m.nrows())
        .map(|i| {
            let row: Vec<String> = (0..m.ncols()).map(|j| number(m[(i, j)])).collect();
            format!("[{}]", row.join(", "))
        })
        .collect();
    format!("[{}]", rows.join(", "))
}

/// Complex numbers as `[re, im]` pairs.
fn complex_list(values: &[Complex<f64>]) -> String {
    let pairs: Vec<String> = values
        .iter()
        .map(|z| format!("[{}, {}]", number(z.re), number(z.im)))
        .collect();
    format!("[{}]", pairs.join(", "))
}
