//! Tests of the LQG design and of the controller in closed loop with the nonlinear plant.

use super::design::{NE, NR, NX, NY, spectral_radius};
use super::*;
use crate::models::steer_by_wire::{
    Architecture, I1, I2, N_STATES, OMEGA1, OMEGA2, SbwParams, SteerByWire, THETA1, THETA2,
};
use crate::solver::Rk4;
use nalgebra::{SMatrix, SVector};

/// Plant integration step in the closed-loop tests [s].
const PLANT_STEP: f64 = 1e-4;

/// One closed-loop run: time, plant state and controller output at each sample.
struct Run {
    t: Vec<f64>,
    x: Vec<[f64; N_STATES]>,
    out: Vec<LqgOutput>,
    t_hum: Vec<f64>,
}

impl Run {
    fn column(&self, i: usize) -> Vec<f64> {
        self.x.iter().map(|x| x[i]).collect()
    }
}

/// Closes the loop: the controller samples the plant every `Ts`; the plant (nonlinear
/// `SteerByWire`, voltage clip included) runs RK4 at 0.1 ms with the voltages and the
/// torques `torques(t, x) -> (T_hum, T_ext)` held over the sample.
fn simulate(
    params: &LqgParams,
    seconds: f64,
    torques: impl Fn(f64, &[f64; N_STATES]) -> (f64, f64),
) -> Run {
    let mut controller = LqgController::from_params(params).unwrap();
    let mut plant = SteerByWire {
        params: params.plant,
        ..Default::default()
    };
    let mut rk = Rk4::new(N_STATES);
    let mut x = [0.0; N_STATES];
    let samples = (seconds / params.ts).round() as usize;
    let mut run = Run {
        t: Vec::with_capacity(samples),
        x: Vec::with_capacity(samples),
        out: Vec::with_capacity(samples),
        t_hum: Vec::with_capacity(samples),
    };
    for k in 0..samples {
        let t = k as f64 * params.ts;
        let out = controller.step(x[THETA1], x[THETA2]);
        let (t_hum, t_ext) = torques(t, &x);
        plant.inputs.u1 = out.u1;
        plant.inputs.u2 = out.u2;
        plant.inputs.t_hum = t_hum;
        plant.inputs.t_ext = t_ext;
        run.t.push(t);
        run.x.push(x);
        run.out.push(out);
        run.t_hum.push(t_hum);
        rk.integrate(&mut plant, t, params.ts, PLANT_STEP, &mut x)
            .unwrap();
    }
    run
}

fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len() as f64
}

fn variance(v: &[f64]) -> f64 {
    let m = mean(v);
    v.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / v.len() as f64
}

/// First time `v` reaches `level` (rising).
fn crossing(t: &[f64], v: &[f64], level: f64) -> f64 {
    t.iter()
        .zip(v)
        .find(|(_, x)| **x >= level)
        .map(|(t, _)| *t)
        .unwrap_or(f64::INFINITY)
}

/// The last `n` entries.
fn tail(v: &[f64], n: usize) -> &[f64] {
    &v[v.len() - n..]
}

/// Relative distance of two matrices.
fn rel<const R: usize, const C: usize>(a: &SMatrix<f64, R, C>, b: &SMatrix<f64, R, C>) -> f64 {
    (a - b).norm() / b.norm().max(1e-300)
}

struct LinearOde {
    a: SMatrix<f64, NX, NX>,
    bu: SVector<f64, NX>,
}

impl crate::solver::Ode for LinearOde {
    fn dimension(&self) -> usize {
        NX
    }
    fn derivatives(&mut self, _t: f64, x: &[f64], dx: &mut [f64]) {
        let dxv = self.a * SVector::<f64, NX>::from_column_slice(x) + self.bu;
        dx.copy_from_slice(dxv.as_slice());
    }
}

#[test]
fn discretisation_matches_a_fine_runge_kutta_integration() {
    for architecture in [Architecture::SteerByWire, Architecture::Mechanical] {
        let params = LqgParams {
            plant: SbwParams {
                architecture,
                ..Default::default()
            },
            ..Default::default()
        };
        let design = LqgDesign::new(&params).unwrap();
        let plant = SteerByWire {
            params: params.plant,
            ..Default::default()
        };
        let (a, b) = plant.linear_system();
        let x0 = SVector::<f64, NX>::from_column_slice(&[0.1, -2.0, 0.05, 3.0, 20.0, -15.0]);
        let u = SVector::<f64, 4>::new(1.5, 2.0, -3.0, 40.0);
        let mut ode = LinearOde { a, bu: b * u };
        let mut x = [0.0; NX];
        x.copy_from_slice(x0.as_slice());
        Rk4::new(NX)
            .integrate(&mut ode, 0.0, params.ts, 1e-7, &mut x)
            .unwrap();
        let exact = design.ad * x0 + design.bd * u;
        let fine = SVector::<f64, NX>::from_column_slice(&x);
        let error = rel(&exact, &fine);
        println!("{architecture:?}: ZOH vs RK4(1e-7 s) relative difference {error:e}");
        assert!(error < 1e-10, "{architecture:?}: {error:e}");
    }
}

#[test]
fn zoh_of_a_scalar_system_is_the_textbook_formula() {
    let a = SMatrix::<f64, 1, 1>::new(-3.0);
    let b = SMatrix::<f64, 1, 1>::new(2.0);
    let (ad, bd) = zoh(&a, &b, 0.1);
    assert!((ad[0] - (-0.3f64).exp()).abs() < 1e-15);
    assert!((bd[0] - 2.0 / 3.0 * (1.0 - (-0.3f64).exp())).abs() < 1e-15);
}

#[test]
fn dare_solutions_satisfy_the_riccati_equations() {
    let design = LqgDesign::new(&LqgParams::default()).unwrap();
    let lqr = relative_residual(
        &design.a_r,
        &design.b_r,
        &design.q_r,
        &design.r_r,
        &design.x_r,
    );
    let kf = relative_residual(
        &design.a_e.transpose(),
        &design.c_e.transpose(),
        &design.q_e,
        &design.r_v,
        &design.p_e,
    );
    println!(
        "relative residuals: LQR {lqr:e}, Kalman {kf:e}; SDA iterations {:?}",
        design.iterations
    );
    assert!(lqr < 1e-9 && kf < 1e-9);
    // The gain is the Riccati gain of X, and the filter gain that of P.
    let bt_x = design.b_r.transpose() * design.x_r;
    let k = (design.r_r + bt_x * design.b_r).try_inverse().unwrap() * bt_x * design.a_r;
    assert!(rel(&design.k, &k) < 1e-12);
    let s = design.c_e * design.p_e * design.c_e.transpose() + design.r_v;
    let m = design.p_e * design.c_e.transpose() * s.try_inverse().unwrap();
    assert!(rel(&design.m, &m) < 1e-12);
    // Both solutions are symmetric positive semi-definite.
    assert!(rel(&design.x_r.transpose(), &design.x_r) < 1e-14);
    assert!(design.x_r.symmetric_eigenvalues().min() > -1e-9 * design.x_r.norm());
    assert!(design.p_e.symmetric_eigenvalues().min() > -1e-9 * design.p_e.norm());
}

#[test]
fn dare_of_a_scalar_problem_matches_the_closed_form() {
    // x = a^2 x - a^2 b^2 x^2 / (r + b^2 x) + q, solved by hand for a = 1.2, b = q = r = 1.
    let a = SMatrix::<f64, 1, 1>::new(1.2);
    let one = SMatrix::<f64, 1, 1>::new(1.0);
    let sol = solve_dare(&a, &one, &one, &one, "scalar").unwrap();
    // x^2 - (a^2 + q - 1) x - q = 0 with r = b = 1: x^2 - 1.44 x - 1 = 0.
    let exact = (1.44 + (1.44f64 * 1.44 + 4.0).sqrt()) / 2.0;
    assert!((sol.x[0] - exact).abs() < 1e-13 * exact);
}

#[test]
fn dare_failure_is_an_error_with_a_message() {
    // An unstable mode the input cannot reach: no stabilising solution.
    let a = SMatrix::<f64, 2, 2>::new(1.5, 0.0, 0.0, 0.5);
    let b = SMatrix::<f64, 2, 1>::new(0.0, 1.0);
    let q = SMatrix::<f64, 2, 2>::identity();
    let r = SMatrix::<f64, 1, 1>::new(1.0);
    let err = solve_dare(&a, &b, &q, &r, "test").unwrap_err();
    println!("{err}");
    assert!(err.starts_with("test DARE"), "{err}");
    let zero_r = SMatrix::<f64, 1, 1>::new(0.0);
    let err = solve_dare(&a, &b, &q, &zero_r, "test").unwrap_err();
    assert!(err.contains("singular"), "{err}");
}

#[test]
fn invalid_parameters_are_refused_by_name() {
    let p = LqgParams {
        ts: 0.0,
        ..Default::default()
    };
    assert!(LqgDesign::new(&p).unwrap_err().starts_with("Ts"));
    let p = LqgParams {
        sigma_theta: -1.0,
        ..Default::default()
    };
    assert!(p.validate().unwrap_err().starts_with("sigma_theta"));
    let mut p = LqgParams::default();
    p.weights.r_u2 = f64::NAN;
    assert!(p.validate().unwrap_err().starts_with("r_u2"));
    let mut p = LqgParams::default();
    p.plant.j2 = -1.0;
    assert!(p.validate().unwrap_err().starts_with("J2"));
}

/// Largest pole modulus of the nominal loop, Kalman and raw.
fn radii(design: &LqgDesign, plant: &SbwParams) -> (f64, f64) {
    let kf = design.closed_loop_poles(plant, true).unwrap();
    let raw = design.closed_loop_poles(plant, false).unwrap();
    (spectral_radius(&kf), spectral_radius(&raw))
}

#[test]
fn nominal_poles_are_inside_the_unit_circle() {
    let design = LqgDesign::new(&LqgParams::default()).unwrap();
    assert_eq!(design.poles.len(), NX + NE + 1);
    let (kf, raw) = radii(&design, &design.params.plant);
    let reg = spectral_radius(&design.regulator_poles);
    let est = spectral_radius(&design.estimator_poles);
    println!("pole radii: loop {kf:.5} (raw {raw:.5}), LQR {reg:.5}, Kalman {est:.5}");
    assert!(kf < 1.0 && raw < 1.0);
    // Separation: the loop's poles are the regulator's and the estimator's.
    let mut all: Vec<f64> = design.regulator_poles.iter().map(|z| z.norm()).collect();
    all.extend(design.estimator_poles.iter().map(|z| z.norm()));
    all.sort_by(f64::total_cmp);
    let mut loop_radii: Vec<f64> = design.poles.iter().map(|z| z.norm()).collect();
    loop_radii.sort_by(f64::total_cmp);
    for (a, b) in all.iter().zip(&loop_radii) {
        assert!((a - b).abs() < 1e-6, "{a} vs {b}");
    }
}

#[test]
fn redesigned_poles_stay_inside_over_the_documented_range() {
    let mut worst: f64 = 0.0;
    for j1 in [0.5, 1.0, 2.0] {
        for j2 in [0.5, 1.0, 2.0] {
            for sigma in [1e-4, 1e-3, 1e-2] {
                let mut p = LqgParams::default();
                p.plant.j1 *= j1;
                p.plant.j2 *= j2;
                p.sigma_theta = sigma;
                let design = LqgDesign::new(&p).unwrap();
                let (kf, raw) = radii(&design, &p.plant);
                assert!(
                    kf < 1.0 && raw < 1.0,
                    "J1 x{j1} J2 x{j2} sigma {sigma}: {kf} {raw}"
                );
                worst = worst.max(kf).max(raw);
            }
        }
    }
    println!("redesigned over J1, J2 x0.5..x2, sigma 1e-4..1e-2: largest radius {worst:.5}");
}

#[test]
fn nominal_design_is_robust_to_plant_errors() {
    let design = LqgDesign::new(&LqgParams::default()).unwrap();
    let mut worst: (f64, f64) = (0.0, 0.0);
    let scales = [0.5, 0.75, 1.0, 1.5, 2.0];
    let mut check = |plant: SbwParams, what: String| {
        let (kf, raw) = radii(&design, &plant);
        assert!(kf < 1.0, "Kalman loop, {what}: {kf}");
        assert!(raw < 1.0, "raw loop, {what}: {raw}");
        worst = (worst.0.max(kf), worst.1.max(raw));
    };
    for j1 in scales {
        for j2 in scales {
            let mut plant = SbwParams::default();
            plant.j1 *= j1;
            plant.j2 *= j2;
            check(plant, format!("J1 x{j1} J2 x{j2}"));
        }
    }
    for s in scales {
        let mut plant = SbwParams::default();
        plant.k2 *= s;
        plant.b2 *= s;
        check(plant, format!("K2, B2 x{s}"));
        let mut plant = SbwParams::default();
        plant.r1 *= s;
        plant.r2 *= s;
        check(plant, format!("R1, R2 x{s}"));
    }
    println!(
        "nominal design on plants with J1, J2 x0.5..x2 (and K2, B2, R x0.5..x2): largest \
         radius {:.5} (raw {:.5})",
        worst.0, worst.1
    );
}

#[test]
fn noise_free_sensor_still_designs() {
    let p = LqgParams {
        sigma_theta: 0.0,
        ..Default::default()
    };
    let design = LqgDesign::new(&p).unwrap();
    assert!(spectral_radius(&design.poles) < 1.0);
}

/// A hand-wheel torque step of 2 N m at t = 0.05 s, nothing on the road wheel.
fn torque_step(t: f64, _x: &[f64; N_STATES]) -> (f64, f64) {
    (if t >= 0.05 { 2.0 } else { 0.0 }, 0.0)
}

#[test]
fn road_wheel_follows_the_hand_wheel_under_a_torque_step() {
    let p = LqgParams::default();
    let run = simulate(&p, 3.0, torque_step);
    let theta1 = run.column(THETA1);
    let theta2 = run.column(THETA2);
    let n = 500;
    let final2 = mean(tail(&theta2, n));
    let final1 = mean(tail(&theta1, n));
    let rise = crossing(&run.t, &theta2, 0.9 * final2) - crossing(&run.t, &theta2, 0.1 * final2);
    let overshoot = theta2.iter().cloned().fold(f64::MIN, f64::max) / final2 - 1.0;
    let lag = (0..theta1.len())
        .map(|k| (theta2[k] - theta1[k]).abs())
        .fold(0.0, f64::max);
    let steady = (final2 - final1).abs();
    let delay = crossing(&run.t, &theta2, 0.5 * final2) - crossing(&run.t, &theta1, 0.5 * final1);
    // With no road torque the driver holds 2 N m against the linkage's centring as the
    // feedback motor reproduces it, g K2 theta2 with g = n / (eta Q).
    let expected = 2.0 / (p.feel_gain() * p.plant.k2);
    println!(
        "torque step 2 N m: theta1 -> {final1:.5} rad, theta2 -> {final2:.5} rad \
         (2/(g K2) = {expected:.5}); rise 10-90 % {:.1} ms, overshoot {:.1} %, theta2 crosses \
         50 % {:.1} ms after theta1, largest |theta2 - theta1| {lag:.2e} rad, steady error \
         {steady:.2e} rad",
        rise * 1e3,
        overshoot * 100.0,
        delay * 1e3
    );
    assert!(delay < 0.01, "delay {delay}");
    // The hand wheel creeps against the soft feel spring g K2 = 1.1 N m/rad like the column
    // of the Mechanical plant against K2 (time constants of about half a second).
    assert!(rise < 2.0, "rise time {rise}");
    assert!(overshoot < 0.05, "overshoot {overshoot}");
    assert!(steady < 1e-3 * final2.abs(), "steady error {steady}");
    assert!(lag < 0.05 * final2.abs(), "tracking lag {lag}");
    assert!((final2 - expected).abs() < 0.02 * expected);
}

/// A driver holding the hand wheel at 0.5 rad by a stiff PD, and a road torque of -20 N m
/// from t = 0.5 s.
fn held_against_the_road(t: f64, x: &[f64; N_STATES]) -> (f64, f64) {
    let target = 0.5 * (t / 0.3).min(1.0);
    let t_hum = 30.0 * (target - x[THETA1]) - 1.0 * x[OMEGA1];
    (t_hum, if t >= 0.5 { -20.0 } else { 0.0 })
}

#[test]
fn the_driver_feels_the_road_torque() {
    for q in [10.0, 20.0] {
        let mut p = LqgParams::default();
        p.plant.q = q;
        let feel_gain = p.feel_gain();
        let run = simulate(&p, 3.0, held_against_the_road);
        let window = 500;
        let average = |f: &dyn Fn(&LqgOutput, &[f64; N_STATES]) -> f64| {
            let start = run.out.len() - window;
            mean(
                &(start..run.out.len())
                    .map(|k| f(&run.out[k], &run.x[k]))
                    .collect::<Vec<_>>(),
            )
        };
        let t_hum = mean(tail(&run.t_hum, window));
        let t_m1 = average(&|_, x| p.plant.kt1 * x[I1]);
        let t_m2 = average(&|_, x| p.plant.kt2 * x[I2]);
        let theta2 = average(&|_, x| x[THETA2]);
        let t_ext_hat = average(&|o, _| o.t_ext_hat);
        // Steady state: T_m2 = K2 theta2 - eta T_ext/n holds the road wheel, the feedback
        // motor reflects it scaled by g = n/(eta Q), and the driver holds what the motor
        // pushes: g K2 theta2 - T_ext/Q, the road's 20 N m at the feel ratio Q.
        let holding = p.plant.k2 * theta2 + p.plant.eta * 20.0 / p.plant.n;
        let reflected = -feel_gain * t_m2;
        let felt = feel_gain * p.plant.k2 * theta2 + 20.0 / q;
        println!(
            "Q {q}: T_m2 {t_m2:.4} (K2 theta2 - eta T_ext/n = {holding:.4}), \
             T_m1 {t_m1:.4} (-g T_m2 = {reflected:.4}), driver {t_hum:.4} N m \
             (g K2 theta2 - T_ext/Q = {felt:.4}); T_ext estimate {t_ext_hat:.3} N m (true -20)"
        );
        assert!((t_m2 - holding).abs() < 0.01 * holding);
        assert!((t_m1 - reflected).abs() < 0.02 * reflected.abs());
        assert!((t_hum + t_m1).abs() < 0.01 * reflected.abs());
        assert!((t_hum - felt).abs() < 0.02 * felt);
        assert!((t_ext_hat + 20.0).abs() < 0.2);
    }
}

/// Steady-state window of a run with the torque step: the last 1.5 s.
fn steady<'a>(run: &'a Run, f: impl Fn(&LqgOutput, &[f64; N_STATES]) -> f64 + 'a) -> Vec<f64> {
    let start = run.out.len() - 1500;
    (start..run.out.len())
        .map(|k| f(&run.out[k], &run.x[k]))
        .collect()
}

#[test]
fn kalman_estimate_beats_the_sensor_and_quiets_the_motors() {
    let p = LqgParams::default();
    let kalman = simulate(&p, 3.0, torque_step);
    let raw = simulate(
        &LqgParams {
            use_kalman: false,
            ..p
        },
        3.0,
        torque_step,
    );
    let sigma2 = p.sigma_theta * p.sigma_theta;
    let e1 = variance(&steady(&kalman, |o, x| o.theta1_hat - x[THETA1])) / sigma2;
    let e2 = variance(&steady(&kalman, |o, x| o.theta2_hat - x[THETA2])) / sigma2;
    let m1 = variance(&steady(&kalman, |o, x| o.theta1_meas - x[THETA1])) / sigma2;
    let u_kf = [
        variance(&steady(&kalman, |o, _| o.u1)),
        variance(&steady(&kalman, |o, _| o.u2)),
    ];
    let u_raw = [
        variance(&steady(&raw, |o, _| o.u1)),
        variance(&steady(&raw, |o, _| o.u2)),
    ];
    let track_kf = variance(&steady(&kalman, |_, x| x[THETA2] - x[THETA1])).sqrt();
    let track_raw = variance(&steady(&raw, |_, x| x[THETA2] - x[THETA1])).sqrt();
    println!(
        "sigma = {} rad: var(theta_hat - theta)/sigma^2 = {e1:.4} (theta1), {e2:.4} (theta2); \
         sensor {m1:.3}",
        p.sigma_theta
    );
    println!(
        "voltage std with Kalman {:.4} V, {:.4} V; on raw measurements {:.4} V, {:.4} V; \
         tracking-error std {track_kf:.2e} vs {track_raw:.2e} rad",
        u_kf[0].sqrt(),
        u_kf[1].sqrt(),
        u_raw[0].sqrt(),
        u_raw[1].sqrt()
    );
    assert!((m1 - 1.0).abs() < 0.1, "the sensor has the stated noise");
    assert!(e1 < 0.5 && e2 < 0.5);
    assert!(u_kf[0] < 0.1 * u_raw[0] && u_kf[1] < 0.1 * u_raw[1]);
    assert!(track_kf < 0.01 * mean(&steady(&kalman, |_, x| x[THETA2])));
}

#[test]
fn same_seed_same_bits_different_seed_different_noise() {
    let run = |seed: u64| {
        let p = LqgParams {
            seed,
            ..Default::default()
        };
        let mut c = LqgController::from_params(&p).unwrap();
        (0..1000)
            .map(|k| c.step(1e-3 * k as f64, 0.0))
            .collect::<Vec<_>>()
    };
    let (a, b, c) = (run(42), run(42), run(43));
    let bits = |v: &[LqgOutput]| -> Vec<u64> {
        v.iter()
            .flat_map(|o| [o.theta1_meas, o.theta2_meas, o.u1, o.u2])
            .map(f64::to_bits)
            .collect()
    };
    assert_eq!(bits(&a), bits(&b));
    let differing = a
        .iter()
        .zip(&c)
        .filter(|(x, y)| x.theta1_meas != y.theta1_meas)
        .count();
    assert_eq!(differing, 1000);
    let noise = |v: &[LqgOutput]| -> Vec<f64> {
        v.iter()
            .enumerate()
            .map(|(k, o)| o.theta1_meas - 1e-3 * k as f64)
            .collect()
    };
    let (na, nc) = (noise(&a), noise(&c));
    let correlation = na.iter().zip(&nc).map(|(x, y)| x * y).sum::<f64>()
        / (na.iter().map(|x| x * x).sum::<f64>() * nc.iter().map(|y| y * y).sum::<f64>()).sqrt();
    assert!(
        correlation.abs() < 0.1,
        "seeds 42 and 43 correlate by {correlation}"
    );
}

#[test]
fn reset_replays_the_same_sequence() {
    let mut c = LqgController::from_params(&LqgParams::default()).unwrap();
    let first: Vec<_> = (0..50).map(|k| c.step(0.01 * k as f64, 0.0)).collect();
    c.reset();
    let second: Vec<_> = (0..50).map(|k| c.step(0.01 * k as f64, 0.0)).collect();
    assert_eq!(first, second);
}

#[test]
fn voltages_never_exceed_the_supply() {
    let p = LqgParams::default();
    let run = simulate(&p, 0.5, |t, _| (if t > 0.01 { 200.0 } else { 0.0 }, 0.0));
    assert!(run.out.iter().any(|o| o.u1.abs() == p.plant.u_max));
    assert!(
        run.out
            .iter()
            .all(|o| o.u1.abs() <= p.plant.u_max && o.u2.abs() <= p.plant.u_max)
    );
    assert!(run.x.iter().flatten().all(|v| v.is_finite()));
}

#[test]
fn mechanical_architecture_only_estimates() {
    let p = LqgParams {
        plant: SbwParams {
            architecture: Architecture::Mechanical,
            ..Default::default()
        },
        ..Default::default()
    };
    let design = LqgDesign::new(&p).unwrap();
    assert_eq!(design.k, SMatrix::<f64, NY, NR>::zeros());
    assert_eq!(design.poles.len(), NX + NE);
    let run = simulate(&p, 2.0, torque_step);
    assert!(run.out.iter().all(|o| o.u1 == 0.0 && o.u2 == 0.0));
    let sigma2 = p.sigma_theta * p.sigma_theta;
    let e2 = variance(&steady(&run, |o, x| o.theta2_hat - x[THETA2])) / sigma2;
    let speed = steady(&run, |o, x| o.omega1_hat - x[OMEGA1]);
    println!(
        "mechanical: var(theta2_hat - theta2)/sigma^2 = {e2:.4}, omega1 error rms {:.4} rad/s",
        variance(&speed).sqrt()
    );
    assert!(e2 < 0.5);
    let final2 = mean(tail(&run.column(THETA2), 200));
    assert!((final2 - 2.0 / p.plant.k2).abs() < 0.01 * final2);
}

#[test]
fn raw_mode_reports_the_measurements_it_used() {
    let p = LqgParams {
        use_kalman: false,
        ..Default::default()
    };
    let mut c = LqgController::from_params(&p).unwrap();
    let a = c.step(0.1, 0.2);
    assert_eq!((a.theta1_hat, a.theta2_hat), (a.theta1_meas, a.theta2_meas));
    assert_eq!((a.omega1_hat, a.omega2_hat), (0.0, 0.0));
    let b = c.step(0.1, 0.2);
    assert!((b.omega1_hat - (b.theta1_meas - a.theta1_meas) / p.ts).abs() < 1e-9);
    assert!((b.omega2_hat - (b.theta2_meas - a.theta2_meas) / p.ts).abs() < 1e-9);
    assert_eq!((b.t_hum_hat, b.t_ext_hat), (0.0, 0.0));
    assert_eq!(c.estimate[OMEGA2], b.omega2_hat);
}

#[test]
fn report_lists_every_matrix_as_json() {
    let design = LqgDesign::new(&LqgParams::default()).unwrap();
    let text = design_report(&design);
    for key in [
        "\"Ad\"",
        "\"Bd\"",
        "\"C\"",
        "\"K\"",
        "\"L\"",
        "\"M\"",
        "\"Q_lqr\"",
        "\"R_lqr\"",
        "\"A_kf\"",
        "\"Q_kf\"",
        "\"R_kf\"",
        "\"P_kf\"",
        "\"X_lqr\"",
        "\"poles\"",
    ] {
        assert!(text.contains(key), "missing {key}");
    }
    assert!(text.starts_with('{') && text.ends_with('}'));
    assert_eq!(text.matches('[').count(), text.matches(']').count());
    assert!(!text.contains("NaN") && !text.contains("inf"));
    // Round trip of one entry.
    let k00 = format!("{:e}", design.k[(0, 0)]);
    assert!(text.contains(&k00));
}
