//! The stated range of `solver_step` is one in which classical RK4 is stable for the model:
//! at the start values of every FMU with continuous states, the XML's maximum `solver_step`
//! `h` keeps `|R(h lambda)| <= 1` for every decaying mode `lambda` of the Jacobian, where
//! `R(z) = 1 + z + z^2/2 + z^3/6 + z^4/24` is RK4's stability function (Hairer, Nørsett,
//! Wanner, *Solving Ordinary Differential Equations I*, section IV.2). Checked at the start
//! values with every item of every Enumeration parameter (SteerByWire's Mechanical column is
//! its stiffest case) and at the operating points of [`EXTRA_POINTS`] (a standing vehicle,
//! whose wheel-spin modes are the stiffest); the range is not loose: twice the maximum
//! leaves the stability region somewhere.

use nalgebra::{Complex, DMatrix};
use sbw4ws::fmi::model::AnyModel;
use sbw4ws::fmus::REGISTRY;

/// Forward-difference Jacobian of the derivatives at the model's current states.
fn jacobian(m: &mut dyn AnyModel) -> DMatrix<f64> {
    let n = m.description().states.len();
    let mut x = vec![0.0; n];
    m.continuous_states(&mut x);
    let mut f0 = vec![0.0; n];
    m.derivatives(0.0, &mut f0);
    let mut j = DMatrix::zeros(n, n);
    for k in 0..n {
        let mut xp = x.clone();
        let d = 1e-6 * (1.0 + x[k].abs());
        xp[k] += d;
        let mut f = vec![0.0; n];
        m.set_continuous_states(&xp);
        m.derivatives(0.0, &mut f);
        for i in 0..n {
            j[(i, k)] = (f[i] - f0[i]) / d;
        }
    }
    m.set_continuous_states(&x);
    j
}

fn rk4_amplification(z: Complex<f64>) -> f64 {
    (1.0 + z + z * z / 2.0 + z * z * z / 6.0 + z * z * z * z / 24.0).norm()
}

/// The decaying modes of the model at its start values.
fn decaying_modes(m: &mut dyn AnyModel) -> Vec<Complex<f64>> {
    let eigenvalues = jacobian(m).complex_eigenvalues();
    let fastest = eigenvalues.iter().map(|l| l.norm()).fold(0.0, f64::max);
    eigenvalues
        .iter()
        .copied()
        .filter(|l| l.re < -1e-6 * fastest)
        .collect()
}

/// Operating points beyond the start values: `(FMU, parameter, value)`.
const EXTRA_POINTS: [(&str, &str, f64); 1] = [("Vehicle4WS", "vx0", 0.0)];

/// The models to check for one FMU: start values, each enumeration item, the extra points.
fn operating_points(r: &sbw4ws::fmus::Registration) -> Vec<Box<dyn AnyModel>> {
    use sbw4ws::fmi::variables::{Causality, Kind};
    let md = r.description;
    let mut points = vec![(r.new_model)()];
    for v in md.variables {
        if v.kind == Kind::Enumeration && v.causality == Causality::Parameter {
            for item in v.items {
                let mut m = (r.new_model)();
                m.set_integer(v.value_reference, item.value);
                points.push(m);
            }
        }
    }
    for (id, name, value) in EXTRA_POINTS {
        if id == md.identifier {
            let v = md.variables.iter().find(|v| v.name == name).unwrap();
            let mut m = (r.new_model)();
            m.set_real(v.value_reference, value);
            points.push(m);
        }
    }
    points
}

#[test]
fn the_largest_solver_step_is_inside_the_rk4_stability_region() {
    let mut tight = false;
    for r in REGISTRY.iter().filter(|r| !r.description.states.is_empty()) {
        let md = r.description;
        let h_max = md
            .variables
            .iter()
            .find(|v| v.name == "solver_step")
            .unwrap_or_else(|| panic!("{} has states but no solver_step", md.identifier))
            .max;
        assert!(
            h_max.is_finite(),
            "{}: solver_step has no maximum",
            md.identifier
        );
        for mut m in operating_points(r) {
            let modes = decaying_modes(m.as_mut());
            for l in &modes {
                let a = rk4_amplification(l * h_max);
                assert!(
                    a <= 1.0,
                    "{}: mode {l} is unstable at solver_step = {h_max} (|R| = {a})",
                    md.identifier
                );
            }
            tight |= modes
                .iter()
                .any(|l| rk4_amplification(l * 2.0 * h_max) > 1.0);
        }
    }
    assert!(
        tight,
        "the stated maximum is far below the stability limit of every FMU"
    );
}
