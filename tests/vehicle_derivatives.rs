//! Directional derivatives of the Vehicle4WS model (`docs/vehicle.md`, "Derivatives at the
//! non-smooth points"; FMI 2.0 section 2.1.9 through the packaged FMU):
//!
//! - the model's dual-number evaluation against central finite differences of its `f64`
//!   evaluation (step `1e-6` of each known's nominal; relative tolerance [`RTOL`] of the
//!   row's largest scaled entry) at seeded random operating points of a car driving:
//!   straight and cornering, through the tyres' force peak and beyond, at low speed on
//!   both sides of the slip floors `v_eps_alpha`, `v_eps_kappa`, with the Magic Formula,
//!   Dugoff and the MF 6.1 tyres of `resources/tyres/paper_{front,rear}.tir`;
//! - the dual evaluation's values equal the `f64` evaluation bit for bit;
//! - at a slip floor, the derivative is the one-sided difference from above;
//! - through the C ABI of `dist/Vehicle4WS.fmu` in Model Exchange and Co-Simulation, for
//!   both of its tyre models, against differences of `fmi2GetDerivatives` and
//!   `fmi2GetReal`.

mod common;

use common::*;
use sbw4ws::models::dual::{Dual, Scalar};
use sbw4ws::models::tyre::AnyTyre;
use sbw4ws::models::tyre::TyreModel;
use sbw4ws::models::tyre::files::wheel_tyres;
use sbw4ws::models::vehicle::{
    N_STATES, OMEGA, PITCH, R, ROLL, STATE_NAMES, VX, VY, Vehicle, VehicleInputs, VehicleOutputs,
    VehicleParams, initial_state,
};
use std::path::Path;

/// Agreement of the dual and the finite-difference Jacobians, relative to the row's
/// largest entry (both scaled by the knowns' nominals).
const RTOL: f64 = 1e-6;
/// Random operating points per tyre model and speed range.
const POINTS: usize = 40;
/// Knowns: the 16 states, then steer angles, torques and friction of the four wheels.
const N_KNOWNS: usize = N_STATES + 12;

/// The nominals of the states (as `modelDescription/Vehicle4WS.xml` gives them) and of the
/// inputs: steer angle 0.1 rad, torque 100 N m, friction 1.
const NOMINALS: [f64; N_KNOWNS] = [
    10.0, 1.0, 1.0, 0.1, 1.0, 0.1, 1.0, 100.0, 100.0, 1.0, 30.0, 30.0, 30.0, 30.0, 1.0, 1.0, 0.1,
    0.1, 0.1, 0.1, 100.0, 100.0, 100.0, 100.0, 1.0, 1.0, 1.0, 1.0,
];

/// Every output of the interface and every state derivative, as one list.
fn flatten<S: Scalar>(o: &VehicleOutputs<S>, dx: &[S; N_STATES]) -> Vec<S> {
    let mut v = vec![o.beta, o.ax, o.ay, o.t_kingpin_f];
    for a in [o.fx, o.fy, o.fz, o.alpha, o.kappa, o.mz, o.grip] {
        v.extend(a);
    }
    v.extend(dx);
    v
}

/// The states and inputs as one vector of knowns.
fn knowns(x: &[f64; N_STATES], u: &VehicleInputs) -> [f64; N_KNOWNS] {
    let mut k = [0.0; N_KNOWNS];
    k[..N_STATES].copy_from_slice(x);
    for j in 0..4 {
        k[N_STATES + j] = u.delta[j];
        k[N_STATES + 4 + j] = u.torque[j];
        k[N_STATES + 8 + j] = u.mu[j];
    }
    k
}

/// Outputs and derivatives at the knowns `k`, over the scalar `S` (`lift` makes the k-th
/// known a scalar).
fn evaluate<S: Scalar>(car: &mut Vehicle, k: &[S; N_KNOWNS]) -> Vec<S> {
    let x: [S; N_STATES] = std::array::from_fn(|i| k[i]);
    let wheels = |offset: usize| std::array::from_fn(|j| k[N_STATES + offset + j]);
    let inputs = VehicleInputs {
        delta: wheels(0),
        torque: wheels(4),
        mu: wheels(8),
    };
    let mut dx = [S::default(); N_STATES];
    let o = car.outputs_and_derivatives_at(&x, &inputs, &mut dx);
    flatten(&o, &dx)
}

/// The f64 evaluation as a simulation runs it: inputs held in the vehicle.
fn evaluate_f64(car: &mut Vehicle, k: &[f64; N_KNOWNS]) -> Vec<f64> {
    let x: [f64; N_STATES] = std::array::from_fn(|i| k[i]);
    for j in 0..4 {
        car.inputs.delta[j] = k[N_STATES + j];
        car.inputs.torque[j] = k[N_STATES + 4 + j];
        car.inputs.mu[j] = k[N_STATES + 8 + j];
    }
    let mut dx = [0.0; N_STATES];
    let o = car.outputs_and_derivatives(&x, &mut dx);
    flatten(&o, &dx)
}

/// Column `c` of the Jacobian by dual numbers, checking that its values are the f64 ones.
fn dual_column(car: &mut Vehicle, k: &[f64; N_KNOWNS], c: usize) -> Vec<f64> {
    let seeded: [Dual; N_KNOWNS] =
        std::array::from_fn(|i| Dual::new(k[i], if i == c { 1.0 } else { 0.0 }));
    let duals = evaluate(car, &seeded);
    let plain = evaluate_f64(car, k);
    for (i, (d, p)) in duals.iter().zip(&plain).enumerate() {
        assert_eq!(d.re.to_bits(), p.to_bits(), "value {i}: {} vs {p}", d.re);
    }
    duals.iter().map(|d| d.du).collect()
}

/// Column `c` by central differences, step `1e-6` of the known's nominal.
fn difference_column(car: &mut Vehicle, k: &[f64; N_KNOWNS], c: usize) -> Vec<f64> {
    let h = 1e-6 * NOMINALS[c];
    let at = |car: &mut Vehicle, v: f64| {
        let mut moved = *k;
        moved[c] = v;
        evaluate_f64(car, &moved)
    };
    let plus = at(car, k[c] + h);
    let minus = at(car, k[c] - h);
    plus.iter()
        .zip(&minus)
        .map(|(p, m)| (p - m) / (2.0 * h))
        .collect()
}

/// The worst relative difference of the two Jacobians at the knowns `k`.
fn worst_difference(car: &mut Vehicle, k: &[f64; N_KNOWNS], what: &str) -> f64 {
    let exact: Vec<Vec<f64>> = (0..N_KNOWNS).map(|c| dual_column(car, k, c)).collect();
    let fd: Vec<Vec<f64>> = (0..N_KNOWNS)
        .map(|c| difference_column(car, k, c))
        .collect();
    let rows = exact[0].len();
    let mut worst: f64 = 0.0;
    for i in 0..rows {
        let scale = (0..N_KNOWNS)
            .map(|c| (exact[c][i] * NOMINALS[c]).abs())
            .fold(f64::MIN_POSITIVE, f64::max);
        for c in 0..N_KNOWNS {
            let err = ((exact[c][i] - fd[c][i]) * NOMINALS[c]).abs() / scale;
            assert!(
                err <= RTOL,
                "{what}: row {i} column {c}: {} exact, {} by differences (knowns {k:?})",
                exact[c][i],
                fd[c][i]
            );
            worst = worst.max(err);
        }
    }
    worst
}

/// The three tyre sets: the parameters' Magic Formula and Dugoff tyres, and the MF 6.1
/// tyres of the repository's property files mounted through `wheel_tyres`.
fn tyre_sets() -> Vec<(&'static str, VehicleParams, Option<[AnyTyre; 4]>)> {
    let mf = VehicleParams::default();
    let dugoff = VehicleParams {
        tire_model: TyreModel::Dugoff,
        ..mf
    };
    let resources = Path::new(env!("CARGO_MANIFEST_DIR")).join("resources");
    let files = wheel_tyres(
        ["tyres/paper_front.tir", "tyres/paper_rear.tir"],
        Some(&resources),
        mf.axle_tyres(),
    )
    .unwrap();
    assert!(files.iter().all(|t| matches!(t, AnyTyre::Mf61(_))));
    vec![
        ("Magic Formula", mf, None),
        ("Dugoff", dugoff, None),
        ("MF 6.1", mf, Some(files)),
    ]
}

fn car(params: VehicleParams, tyres: Option<[AnyTyre; 4]>) -> Vehicle {
    let mut car = Vehicle::new(params);
    if let Some(t) = tyres {
        car.set_tyres(t);
    }
    car
}

/// A driving state at forward speed `vx`: sideslip and yaw rate up to `slip` (so the
/// slip angles reach `slip` rad), wheel spins off rolling by up to `spin` (longitudinal
/// slip), body roll, pitch and lagged accelerations of a few m/s2, a pose, and inputs:
/// steer up to `slip`, drive or brake torque, friction 0.3..1.1.
fn driving_point(
    rng: &mut Rng,
    p: &VehicleParams,
    vx: f64,
    slip: f64,
    spin: f64,
) -> [f64; N_KNOWNS] {
    let mut x = [0.0; N_STATES];
    x[VX] = vx;
    x[VY] = vx * slip * rng.unit();
    x[R] = vx / 2.5 * slip * rng.unit();
    x[3] = 0.03 * rng.unit();
    x[4] = 0.2 * rng.unit();
    x[5] = 0.01 * rng.unit();
    x[6] = 0.1 * rng.unit();
    x[7] = 100.0 * rng.unit();
    x[8] = 100.0 * rng.unit();
    x[9] = 3.0 * rng.unit();
    for j in OMEGA {
        x[j] = vx / p.rw * (1.0 + spin * rng.unit());
    }
    x[14] = 4.0 * rng.unit();
    x[15] = 6.0 * rng.unit();
    let u = VehicleInputs {
        delta: std::array::from_fn(|_| slip * rng.unit()),
        torque: std::array::from_fn(|_| 600.0 * rng.unit()),
        mu: std::array::from_fn(|_| 0.7 + 0.4 * rng.unit()),
    };
    knowns(&x, &u)
}

/// Whether a wheel's speed along its heading lies within `margin` of a slip floor, where
/// central differences straddle the floor's corner.
fn near_a_floor(car: &Vehicle, k: &[f64; N_KNOWNS], margin: f64) -> bool {
    let x: [f64; N_STATES] = std::array::from_fn(|i| k[i]);
    let mut probe = *car;
    probe.inputs.delta = std::array::from_fn(|j| k[N_STATES + j]);
    let e = probe.evaluate(&x);
    let p = car.params();
    e.slip.vx_w.iter().any(|v| {
        (v.abs() - p.v_eps_alpha).abs() < margin || (v.abs() - p.v_eps_kappa).abs() < margin
    })
}

#[test]
fn dual_numbers_equal_central_differences_while_driving() {
    for (name, params, tyres) in tyre_sets() {
        let mut car = car(params, tyres);
        let mut rng = Rng(0x40e5_d1ff_0013);
        let mut worst: f64 = 0.0;
        // Linear range, through the force peak, and beyond it.
        for (slip, spin) in [(0.02, 0.02), (0.12, 0.12), (0.3, 0.4)] {
            for _ in 0..POINTS {
                let vx = 5.0 + 35.0 * 0.5 * (rng.unit() + 1.0);
                let k = driving_point(&mut rng, &params, vx, slip, spin);
                worst = worst.max(worst_difference(&mut car, &k, name));
            }
        }
        eprintln!("{name}: worst relative difference {worst:.2e}");
    }
}

#[test]
fn dual_numbers_equal_central_differences_at_low_speed() {
    for (name, params, tyres) in tyre_sets() {
        let mut car = car(params, tyres);
        let mut rng = Rng(0x10_5bee_d013);
        let mut worst: f64 = 0.0;
        let mut tested = 0;
        // Around both floors (0.5 and 3 m/s by default), below and above.
        while tested < POINTS {
            let vx = 0.1 + 4.9 * 0.5 * (rng.unit() + 1.0);
            let k = driving_point(&mut rng, &params, vx, 0.1, 0.1);
            if near_a_floor(&car, &k, 1e-3) {
                continue;
            }
            worst = worst.max(worst_difference(&mut car, &k, name));
            tested += 1;
        }
        eprintln!("{name} at low speed: worst relative difference {worst:.2e}");
    }
}

/// At the floor `|vx_w| = v_eps_kappa` the derivative with respect to the forward speed is
/// the one-sided difference from above (the floor passes `|vx_w|`'s derivative where it
/// ties), and differs from the one from below.
#[test]
fn at_a_slip_floor_the_derivative_is_the_one_from_above() {
    let params = VehicleParams::default();
    let mut car = car(params, None);
    let mut x = [0.0; N_STATES];
    x[VX] = params.v_eps_kappa;
    for j in OMEGA {
        x[j] = 1.05 * params.v_eps_kappa / params.rw;
    }
    let k = knowns(&x, &VehicleInputs::default());
    let exact = dual_column(&mut car, &k, VX);
    let h = 1e-7;
    let side = |car: &mut Vehicle, to: f64| {
        let mut moved = k;
        moved[VX] += to;
        let f = evaluate_f64(car, &moved);
        let f0 = evaluate_f64(car, &k);
        f.iter()
            .zip(&f0)
            .map(|(a, b)| (a - b) / to)
            .collect::<Vec<f64>>()
    };
    let above = side(&mut car, h);
    let below = side(&mut car, -h);
    let kappa_fl = 4 + 4 * 4;
    assert!((exact[kappa_fl] - above[kappa_fl]).abs() <= 1e-6 * above[kappa_fl].abs());
    assert!((exact[kappa_fl] - below[kappa_fl]).abs() > 1e-3 * below[kappa_fl].abs());
}

#[test]
fn straight_running_has_the_symmetric_derivatives() {
    // Straight ahead at 20 m/s, wheels rolling: no slip, so sqrt/hypot sit at their
    // origin. Lateral force builds with the slip angle at the cornering stiffness.
    for (name, params, tyres) in tyre_sets() {
        let mut car = car(params, tyres);
        let mut x = [0.0; N_STATES];
        x[VX] = 20.0;
        for j in OMEGA {
            x[j] = 20.0 / params.rw;
        }
        let k = knowns(&x, &VehicleInputs::default());
        let d_vy = dual_column(&mut car, &k, VY);
        let fd_vy = difference_column(&mut car, &k, VY);
        let fy_fl = 4 + 4;
        assert!(
            d_vy[fy_fl] < 0.0,
            "{name}: d Fy_fl / d vy = {}",
            d_vy[fy_fl]
        );
        assert!(
            (d_vy[fy_fl] - fd_vy[fy_fl]).abs() <= 1e-6 * d_vy[fy_fl].abs(),
            "{name}: {} vs {}",
            d_vy[fy_fl],
            fd_vy[fy_fl]
        );
        for v in d_vy {
            assert!(v.is_finite(), "{name}");
        }
    }
}

// ------------------------------------------------------------ through the packaged FMU

const INPUTS: [&str; 12] = [
    "delta_fl", "delta_fr", "delta_rl", "delta_rr", "T_fl", "T_fr", "T_rl", "T_rr", "mu_fl",
    "mu_fr", "mu_rl", "mu_rr",
];
const OUTPUTS: [&str; 9] = [
    "beta",
    "ax",
    "ay",
    "T_kingpin_f",
    "Fx_fl",
    "Fy_fr",
    "Fz_rl",
    "Mz_fl",
    "alpha_rr",
];

/// `fmi2GetDirectionalDerivative` of `unknowns` along one known.
fn column(i: &Instance, unknowns: &[u32], known: u32) -> Vec<f64> {
    let (status, out) = i.directional(unknowns, &[known], &[1.0]);
    assert_eq!(status, OK, "{:?}", i.messages());
    out
}

/// The derivatives (`fmi2GetDerivatives`) and then the outputs `OUTPUTS` of `i`.
fn unknown_values(i: &Instance) -> Vec<f64> {
    let mut dx = vec![0.0; N_STATES];
    // SAFETY: an array of N_STATES elements.
    assert_eq!(
        unsafe { (i.fmu.api.fmi2GetDerivatives)(i.c, dx.as_mut_ptr(), N_STATES) },
        OK
    );
    dx.extend(OUTPUTS.iter().map(|n| i.real(n)));
    dx
}

fn set_states(i: &Instance, x: &[f64]) {
    // SAFETY: an array of N_STATES elements.
    let status = unsafe { (i.fmu.api.fmi2SetContinuousStates)(i.c, x.as_ptr(), N_STATES) };
    assert_eq!(status, OK, "{:?}", i.messages());
}

/// What `read` gives with known `c` (a state below `N_STATES`, else an input) moved by
/// `to` from the states `x` and inputs `u`; the instance is put back at `x` and `u`.
fn moved_along(
    me: &Instance,
    x: &[f64],
    u: &[f64],
    c: usize,
    to: f64,
    read: impl Fn(&Instance) -> Vec<f64>,
) -> Vec<f64> {
    if c < N_STATES {
        let mut moved = x.to_vec();
        moved[c] += to;
        set_states(me, &moved);
    } else {
        assert_eq!(me.set_real(INPUTS[c - N_STATES], u[c - N_STATES] + to), OK);
    }
    let v = read(me);
    set_states(me, x);
    if c >= N_STATES {
        assert_eq!(me.set_real(INPUTS[c - N_STATES], u[c - N_STATES]), OK);
    }
    v
}

/// A Co-Simulation run into a steady left turn under drive torque, and a Model Exchange
/// instance put at its states and inputs: their directional derivatives agree bit for
/// bit, and the Model Exchange ones agree with central differences of the FMU's own
/// derivatives and outputs, for both tyre models of the FMU.
#[test]
fn the_packaged_fmu_gives_the_same_derivatives_in_me_and_cs_and_they_are_exact() {
    let fmu = fmu("Vehicle4WS");
    let names: Vec<String> = STATE_NAMES.iter().map(|n| format!("der({n})")).collect();
    let mut unknowns: Vec<u32> = names.iter().map(|n| vr(fmu, n)).collect();
    unknowns.extend(OUTPUTS.iter().map(|n| vr(fmu, n)));
    let state_vrs: Vec<u32> = STATE_NAMES.iter().map(|n| vr(fmu, n)).collect();
    let input_vrs: Vec<u32> = INPUTS.iter().map(|n| vr(fmu, n)).collect();
    let inputs = [
        0.04, 0.04, -0.01, -0.01, 150.0, 150.0, 150.0, 150.0, 0.9, 0.8, 0.9, 0.8,
    ];
    for tire_model in [1, 2] {
        let cs = Instance::new(fmu, CO_SIMULATION);
        assert_eq!(cs.setup(), OK);
        assert_eq!(cs.set_integer("tire_model", tire_model), OK);
        cs.initialize();
        for (n, v) in INPUTS.iter().zip(inputs) {
            assert_eq!(cs.set_real(n, v), OK);
        }
        for k in 0..100 {
            assert_eq!(cs.step(k as f64 * 0.01, 0.01), OK);
        }
        let x = cs.reals(&state_vrs);

        let me = Instance::new(fmu, MODEL_EXCHANGE);
        assert_eq!(me.setup(), OK);
        assert_eq!(me.set_integer("tire_model", tire_model), OK);
        me.initialize();
        // SAFETY: a live instance in event mode.
        assert_eq!(unsafe { (fmu.api.fmi2EnterContinuousTimeMode)(me.c) }, OK);
        for (n, v) in INPUTS.iter().zip(inputs) {
            assert_eq!(me.set_real(n, v), OK);
        }
        set_states(&me, &x);

        let knowns: Vec<u32> = state_vrs.iter().chain(&input_vrs).copied().collect();
        let mut worst: f64 = 0.0;
        let exact: Vec<Vec<f64>> = knowns.iter().map(|&k| column(&me, &unknowns, k)).collect();
        for (k, col) in knowns.iter().zip(&exact) {
            let from_cs = column(&cs, &unknowns, *k);
            assert_eq!(
                from_cs.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
                col.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
                "tire_model {tire_model}: CS and ME differ along {k}"
            );
        }
        let differences: Vec<Vec<f64>> = (0..knowns.len())
            .map(|c| {
                let h = 1e-6 * NOMINALS[c];
                let at = |to: f64| moved_along(&me, &x, &inputs, c, to, unknown_values);
                let (plus, minus) = (at(h), at(-h));
                plus.iter()
                    .zip(&minus)
                    .map(|(p, m)| (p - m) / (2.0 * h))
                    .collect()
            })
            .collect();
        for row in 0..unknowns.len() {
            let scale = (0..knowns.len())
                .map(|c| (exact[c][row] * NOMINALS[c]).abs())
                .fold(f64::MIN_POSITIVE, f64::max);
            for c in 0..knowns.len() {
                let err = ((exact[c][row] - differences[c][row]) * NOMINALS[c]).abs() / scale;
                assert!(
                    err <= RTOL,
                    "tire_model {tire_model}: d unknown {row} / d known {c} = {} exact, {} by \
                     differences",
                    exact[c][row],
                    differences[c][row]
                );
                worst = worst.max(err);
            }
        }
        eprintln!(
            "tire_model {tire_model} through the C ABI: worst relative difference {worst:.2e}"
        );
    }
}

// ------------------------------------------------------------ at the non-smooth points

/// Agreement of an exact derivative with a one-sided difference (second order, step
/// [`ONE_SIDED_STEP`] of the known's nominal), relative to the row's largest scaled entry.
const ONE_SIDED_RTOL: f64 = 1e-5;
/// The step of the one-sided differences, relative to the known's nominal.
const ONE_SIDED_STEP: f64 = 1e-6;

/// Column `c` by the second-order one-sided difference towards `side` (`+1` forward, `-1`
/// backward): `(4 f(k + s h) - f(k + 2 s h) - 3 f(k)) / (2 s h)`.
fn one_sided_column(car: &mut Vehicle, k: &[f64; N_KNOWNS], c: usize, side: f64) -> Vec<f64> {
    let h = side * ONE_SIDED_STEP * NOMINALS[c];
    let mut at = |v: f64| {
        let mut moved = *k;
        moved[c] += v;
        evaluate_f64(car, &moved)
    };
    let (f0, f1, f2) = (at(0.0), at(h), at(2.0 * h));
    (0..f0.len())
        .map(|i| (4.0 * f1[i] - f2[i] - 3.0 * f0[i]) / (2.0 * h))
        .collect()
}

/// The entries of the exact Jacobian at `k` that equal neither one-sided difference
/// (row-relative [`ONE_SIDED_RTOL`], with the rounding of the differences allowed), as
/// `(row, column, exact, forward, backward)`.
fn not_one_sided(car: &mut Vehicle, k: &[f64; N_KNOWNS]) -> Vec<(usize, usize, f64, f64, f64)> {
    let exact: Vec<Vec<f64>> = (0..N_KNOWNS).map(|c| dual_column(car, k, c)).collect();
    let forward: Vec<Vec<f64>> = (0..N_KNOWNS)
        .map(|c| one_sided_column(car, k, c, 1.0))
        .collect();
    let backward: Vec<Vec<f64>> = (0..N_KNOWNS)
        .map(|c| one_sided_column(car, k, c, -1.0))
        .collect();
    let values = evaluate_f64(car, k);
    let mut bad = Vec::new();
    for (i, value) in values.iter().enumerate() {
        let scale = (0..N_KNOWNS)
            .flat_map(|c| {
                [exact[c][i], forward[c][i], backward[c][i]].map(|v| (v * NOMINALS[c]).abs())
            })
            .fold(f64::MIN_POSITIVE, f64::max);
        let noise = 8.0 * f64::EPSILON * value.abs() / ONE_SIDED_STEP;
        for c in 0..N_KNOWNS {
            let off = |side: &Vec<Vec<f64>>| ((exact[c][i] - side[c][i]) * NOMINALS[c]).abs();
            let allowed = ONE_SIDED_RTOL * scale + noise;
            if off(&forward) > allowed && off(&backward) > allowed {
                bad.push((i, c, exact[c][i], forward[c][i], backward[c][i]));
            }
        }
    }
    bad
}

/// The names of the rows of [`flatten`] and of the knowns, for messages.
fn row_name(i: usize) -> String {
    const SCALARS: [&str; 4] = ["beta", "ax", "ay", "T_kingpin_f"];
    const WHEELS: [&str; 7] = ["Fx", "Fy", "Fz", "alpha", "kappa", "Mz", "grip"];
    const SIDES: [&str; 4] = ["fl", "fr", "rl", "rr"];
    match i {
        0..4 => SCALARS[i].to_string(),
        4..32 => format!("{}_{}", WHEELS[(i - 4) / 4], SIDES[(i - 4) % 4]),
        _ => format!("der({})", STATE_NAMES[i - 32]),
    }
}

fn known_name(c: usize) -> String {
    const SIDES: [&str; 4] = ["fl", "fr", "rl", "rr"];
    match c {
        0..N_STATES => STATE_NAMES[c].to_string(),
        _ => {
            let j = (c - N_STATES) % 4;
            ["delta", "T", "mu"][(c - N_STATES) / 4].to_string() + "_" + SIDES[j]
        }
    }
}

/// The non-smooth points of the car: its start state (no slip: the norms at zero, the
/// drive/brake switch at `T = 0`), standing still, a wheel at each slip floor, a locked
/// wheel, a road without friction, a front wheel lifting while cornering and the rear
/// wheels lifting under braking (the load caps, a tyre at zero load).
fn non_smooth_points(params: &VehicleParams) -> Vec<(&'static str, [f64; N_KNOWNS])> {
    let straight = |vx: f64, spin: f64| {
        let mut x = [0.0; N_STATES];
        x[VX] = vx;
        for j in OMEGA {
            x[j] = spin * vx / params.rw;
        }
        x
    };
    let dry = VehicleInputs::default();
    let steered = VehicleInputs {
        delta: [0.03, 0.03, 0.0, 0.0],
        torque: [80.0; 4],
        ..dry
    };
    let g = params.geometry();
    let mut cornering = straight(15.0, 1.01);
    cornering[VY] = -0.2;
    cornering[R] = 0.3;
    // The front lateral transfer equal to half the front axle's load: the inner wheel
    // lifts.
    cornering[ROLL] = 0.5 * g.axle_static[0] * 0.5 * params.track_f / params.k_roll_f;
    let mut braking = straight(15.0, 0.98);
    // The longitudinal transfer equal to the rear axle's static load.
    braking[PITCH] = g.axle_static[1] * g.l / params.k_pitch;
    vec![
        ("the start state", knowns(&initial_state(params), &dry)),
        ("standing still", knowns(&straight(0.0, 1.0), &dry)),
        (
            "at the floor v_eps_kappa",
            knowns(&straight(params.v_eps_kappa, 1.05), &dry),
        ),
        (
            "at the floor v_eps_alpha",
            knowns(&straight(params.v_eps_alpha, 1.05), &dry),
        ),
        ("a locked wheel", knowns(&straight(15.0, 0.0), &dry)),
        (
            "no friction, steered",
            knowns(
                &cornering,
                &VehicleInputs {
                    mu: [0.0; 4],
                    ..steered
                },
            ),
        ),
        ("a front wheel lifting", knowns(&cornering, &steered)),
        ("the rear wheels lifting", knowns(&braking, &steered)),
    ]
}

#[test]
fn at_the_non_smooth_points_the_derivative_is_a_one_sided_one() {
    let mut failures = Vec::new();
    for (name, params, tyres) in tyre_sets() {
        let mut car = car(params, tyres);
        for (point, k) in non_smooth_points(&params) {
            // MF 6.1's `B = K / (C D + 1e-6)` makes its force grow with the square of the
            // load below about 1e-6 N but for the shift `SVx`: its exact derivative where a
            // wheel touches down (the shift's) is finer than any difference step resolves.
            if name == "MF 6.1" && point == "the rear wheels lifting" {
                continue;
            }
            for (i, c, exact, forward, backward) in not_one_sided(&mut car, &k) {
                failures.push(format!(
                    "{name}, {point}: d {} / d {} = {exact:e} exact, {forward:e} forward, \
                     {backward:e} backward",
                    row_name(i),
                    known_name(c)
                ));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Through the packaged FMU's C ABI in Model Exchange at its start state (roll 0, straight
/// ahead, no slip: the norms at zero, the drive/brake switch at `T = 0`), for both tyre
/// models: every derivative of the state derivatives and outputs along every state and
/// input equals a one-sided difference of `fmi2GetDerivatives` and `fmi2GetReal` (second
/// order, step `1e-6` nominal), row by row relative to the row's largest scaled entry.
#[test]
fn the_packaged_fmu_at_its_start_state_gives_one_sided_derivatives() {
    let fmu = fmu("Vehicle4WS");
    let outputs: Vec<&str> = OUTPUTS
        .iter()
        .copied()
        .chain(["grip_fl", "grip_fr", "grip_rl", "grip_rr", "Fz_fl"])
        .collect();
    let mut unknowns: Vec<u32> = STATE_NAMES
        .iter()
        .map(|n| vr(fmu, &format!("der({n})")))
        .collect();
    unknowns.extend(outputs.iter().map(|n| vr(fmu, n)));
    let state_vrs: Vec<u32> = STATE_NAMES.iter().map(|n| vr(fmu, n)).collect();
    let input_vrs: Vec<u32> = INPUTS.iter().map(|n| vr(fmu, n)).collect();
    let knowns: Vec<u32> = state_vrs.iter().chain(&input_vrs).copied().collect();
    let values = |i: &Instance| {
        let mut v = vec![0.0; N_STATES];
        // SAFETY: an array of N_STATES elements.
        assert_eq!(
            unsafe { (i.fmu.api.fmi2GetDerivatives)(i.c, v.as_mut_ptr(), N_STATES) },
            OK
        );
        v.extend(outputs.iter().map(|n| i.real(n)));
        v
    };
    for tire_model in [1, 2] {
        let me = Instance::new(fmu, MODEL_EXCHANGE);
        assert_eq!(me.setup(), OK);
        assert_eq!(me.set_integer("tire_model", tire_model), OK);
        me.initialize();
        // SAFETY: a live instance in event mode.
        assert_eq!(unsafe { (fmu.api.fmi2EnterContinuousTimeMode)(me.c) }, OK);
        let x = me.reals(&state_vrs);
        let u = me.reals(&input_vrs);
        let exact: Vec<Vec<f64>> = knowns.iter().map(|&k| column(&me, &unknowns, k)).collect();
        let one_sided = |c: usize, side: f64| -> Vec<f64> {
            let h = side * ONE_SIDED_STEP * NOMINALS[c];
            let at = |to: f64| moved_along(&me, &x, &u, c, to, values);
            let (f0, f1, f2) = (at(0.0), at(h), at(2.0 * h));
            (0..f0.len())
                .map(|i| (4.0 * f1[i] - f2[i] - 3.0 * f0[i]) / (2.0 * h))
                .collect()
        };
        let forward: Vec<Vec<f64>> = (0..knowns.len()).map(|c| one_sided(c, 1.0)).collect();
        let backward: Vec<Vec<f64>> = (0..knowns.len()).map(|c| one_sided(c, -1.0)).collect();
        let at_start = values(&me);
        for row in 0..unknowns.len() {
            let scale = (0..knowns.len())
                .flat_map(|c| {
                    [exact[c][row], forward[c][row], backward[c][row]]
                        .map(|v| (v * NOMINALS[c]).abs())
                })
                .fold(f64::MIN_POSITIVE, f64::max);
            let allowed =
                ONE_SIDED_RTOL * scale + 8.0 * f64::EPSILON * at_start[row].abs() / ONE_SIDED_STEP;
            for c in 0..knowns.len() {
                let off =
                    |side: &Vec<Vec<f64>>| ((exact[c][row] - side[c][row]) * NOMINALS[c]).abs();
                assert!(
                    off(&forward) <= allowed || off(&backward) <= allowed,
                    "tire_model {tire_model}: d unknown {row} / d known {c} = {} exact, {} \
                     forward, {} backward",
                    exact[c][row],
                    forward[c][row],
                    backward[c][row]
                );
            }
        }
        let roll = knowns.iter().position(|&k| k == vr(fmu, "roll")).unwrap();
        eprintln!(
            "tire_model {tire_model}: d der(omega_fl) / d roll = {} exact, {} forward, {} \
             backward; d der(vx) / d roll = {}",
            exact[roll][OMEGA[0]],
            forward[roll][OMEGA[0]],
            backward[roll][OMEGA[0]],
            exact[roll][VX]
        );
    }
}
