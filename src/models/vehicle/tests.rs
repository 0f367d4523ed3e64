//! Manoeuvre tests of the Vehicle4WS model, integrated with `crate::solver::Rk4` at the
//! 1 ms step of Co-Simulation (the physics checks of `docs/vehicle.md`, section 10).

use super::*;
use crate::models::tyre::TyreModel;
use crate::solver::Rk4;

const H: f64 = 1e-3;

/// A car being integrated.
struct Run {
    car: Vehicle,
    x: [f64; N_STATES],
    rk: Rk4,
    t: f64,
}

impl Run {
    fn new(params: VehicleParams) -> Self {
        assert_eq!(params.validate(), Ok(()));
        Self {
            car: Vehicle::new(params),
            x: initial_state(&params),
            rk: Rk4::new(N_STATES),
            t: 0.0,
        }
    }

    fn step(&mut self) {
        self.rk
            .step(&mut self.car, self.t, H, &mut self.x)
            .unwrap_or_else(|e| panic!("step at t = {}: {e:?}", self.t));
        self.t += H;
    }

    fn out(&self) -> VehicleOutputs {
        self.car.outputs(&self.x)
    }

    /// Equal drive torque on all four wheels holding `v` against drag and rolling
    /// resistance (feed-forward plus a proportional term of 2 1/s).
    fn hold_speed(&mut self, v: f64) {
        let p = self.car.params();
        let vx = self.x[VX];
        let resist = 0.5 * p.rho_air * p.cd * p.frontal_area * vx * vx + p.f_roll * p.m * GRAVITY;
        let total = p.rw * (resist + p.m * 2.0 * (v - vx));
        self.car.inputs.torque = [0.25 * total; 4];
    }
}

fn params_at(v: f64, model: TyreModel) -> VehicleParams {
    VehicleParams {
        vx0: v,
        tire_model: model,
        ..Default::default()
    }
}

/// Steady-state yaw-rate gain with front steer `delta`, speed held at `v`; returns the gain,
/// the speed and the mean pneumatic trails `-sum Mz / sum Fy` of the front and rear axle.
fn steady_yaw_gain(model: TyreModel, v: f64, delta: f64) -> (f64, f64, f64, f64) {
    let mut run = Run::new(params_at(v, model));
    run.car.inputs.delta = [delta, delta, 0.0, 0.0];
    let (mut r_sum, mut v_sum, mut n) = (0.0, 0.0, 0.0);
    let mut trails = (0.0, 0.0);
    for k in 0..5000 {
        run.hold_speed(v);
        run.step();
        if k >= 4000 {
            let o = run.out();
            r_sum += o.yaw_rate;
            v_sum += o.vx;
            n += 1.0;
            trails = (
                -(o.mz[0] + o.mz[1]) / (o.fy[0] + o.fy[1]),
                -(o.mz[2] + o.mz[3]) / (o.fy[2] + o.fy[3]),
            );
        }
    }
    (r_sum / n / delta, v_sum / n, trails.0, trails.1)
}

/// Linear bicycle model `V / (L + K V^2)` with axle stiffnesses `2 C_alpha` and
/// `K = m / L' ((lr + t_r + e) / C_f - (lf - t_f - e) / C_r)`, `L' = L - t_f + t_r`: the
/// axle forces act `t_f` behind the front and `t_r` behind the rear axle (pneumatic trails),
/// and a yaw moment `-e m ay` opposes the turn. With `t_f = t_r = e = 0` it is the textbook
/// `K_us = (m / L) (lr / C_f - lf / C_r)`.
fn bicycle_gain(p: &VehicleParams, v: f64, t_f: f64, t_r: f64, e: f64) -> f64 {
    let l = p.lf + p.lr;
    let (cf, cr) = (2.0 * p.c_alpha_f, 2.0 * p.c_alpha_r);
    let k = p.m / (l - t_f + t_r) * ((p.lr + t_r + e) / cf - (p.lf - t_f - e) / cr);
    v / (l + k * v * v)
}

#[test]
fn linear_range_yaw_gain_matches_the_bicycle_model() {
    let p = VehicleParams::default();
    let expected = [(10.0, 4.18), (20.0, 6.61), (30.0, 7.36)];
    for (v, printed) in expected {
        let plain = bicycle_gain(&p, v, 0.0, 0.0, 0.0);
        assert!((plain - printed).abs() < 0.01, "bicycle {plain} at {v} m/s");
    }
    // Rolling resistance grows with the load, so the outer wheels, loaded by the lateral
    // transfer m ay h, roll harder: a yaw moment -f_r m h ay against the turn.
    let rolling = p.f_roll * p.h_cg;
    for model in [TyreModel::MagicFormula, TyreModel::Dugoff] {
        for (v, _) in expected {
            let (gain, vx, t_f, t_r) = steady_yaw_gain(model, v, 0.01);
            assert!((vx - v).abs() < 0.01 * v, "speed held: {vx}");
            let plain = bicycle_gain(&p, vx, 0.0, 0.0, 0.0);
            let trailed = bicycle_gain(&p, vx, t_f, t_r, rolling);
            eprintln!(
                "{model:?} V={v}: r/delta = {gain:.4} 1/s, bicycle {plain:.4} ({:+.2} %), \
                 with trails {t_f:.4}/{t_r:.4} m and rolling moment {trailed:.4} ({:+.2} %)",
                100.0 * (gain / plain - 1.0),
                100.0 * (gain / trailed - 1.0)
            );
            // The aligning moments move the axle forces back by the pneumatic trail, which
            // adds understeer (Gillespie's aligning-torque understeer gradient): the gain
            // falls below the plain bicycle, by 2 % at 10 m/s and 9-10 % at 30 m/s.
            assert!(gain < plain && gain > 0.90 * plain, "{model:?} V={v}");
            // With the trails and the rolling-resistance moment, what remains is load
            // transfer on the degressive cornering stiffness and the curvature of the tyre
            // curves, both growing with ay^2: at most 2 % at 30 m/s (ay = 2 m/s2).
            assert!((gain / trailed - 1.0).abs() < 0.02, "{model:?} V={v}");
        }
        // Those remainders vanish in the linear limit: halving the steer angle at 30 m/s
        // divides the difference by about four.
        let dev = |delta: f64| {
            let (gain, vx, t_f, t_r) = steady_yaw_gain(model, 30.0, delta);
            (gain / bicycle_gain(&p, vx, t_f, t_r, rolling) - 1.0).abs()
        };
        let (full, half) = (dev(0.01), dev(0.005));
        eprintln!(
            "{model:?} V=30: difference {:.2} % at 0.01 rad, {:.2} % at 0.005 rad",
            100.0 * full,
            100.0 * half
        );
        assert!(half < 0.35 * full && half < 0.005, "{full} {half}");
    }
}

/// The mirror image of a set of per-wheel values: left and right swapped.
fn swap(a: [f64; 4]) -> [f64; 4] {
    [a[1], a[0], a[3], a[2]]
}

#[test]
fn mirrored_manoeuvre_gives_mirrored_motion() {
    let drive = |run: &mut Run, sign: f64| {
        let t = run.t;
        let ramp = (t / 0.5).min(1.0);
        let delta = [0.05 * ramp, 0.045 * ramp, 0.01 * ramp, 0.012 * ramp];
        let torque = if t < 1.5 {
            [100.0, 80.0, 300.0, 250.0]
        } else {
            [-600.0, -700.0, -300.0, -200.0]
        };
        let mu = [0.9, 0.7, 0.85, 0.6];
        if sign > 0.0 {
            run.car.inputs = VehicleInputs { delta, torque, mu };
        } else {
            let d = swap(delta);
            run.car.inputs = VehicleInputs {
                delta: [-d[0], -d[1], -d[2], -d[3]],
                torque: swap(torque),
                mu: swap(mu),
            };
        }
    };
    let mut left = Run::new(VehicleParams::default());
    let mut right = Run::new(VehicleParams::default());
    let mut worst: f64 = 0.0;
    for _ in 0..3000 {
        drive(&mut left, 1.0);
        drive(&mut right, -1.0);
        left.step();
        right.step();
        for i in [Y, R, VY, ROLL, ROLL_RATE, PSI, AY_LAG] {
            worst = worst.max((left.x[i] + right.x[i]).abs() / left.x[i].abs().max(1.0));
        }
        for i in [X, VX, PITCH, AX_LAG] {
            worst = worst.max((left.x[i] - right.x[i]).abs() / left.x[i].abs().max(1.0));
        }
    }
    assert!(
        left.x[Y] > 1.0 && left.x[R] > 0.05,
        "the manoeuvre turns left"
    );
    eprintln!("mirror: largest relative mismatch {worst:e}");
    assert!(worst <= 1e-12, "mirror mismatch {worst:e}");
}

#[test]
fn coasting_straight_stays_straight() {
    let mut run = Run::new(params_at(25.0, TyreModel::MagicFormula));
    let mut last_vx = 25.0;
    for _ in 0..5000 {
        run.step();
        for i in [Y, R, VY, ROLL, ROLL_RATE, PSI] {
            assert_eq!(run.x[i], 0.0, "state {}", STATE_NAMES[i]);
        }
        assert!(run.x[VX] < last_vx);
        last_vx = run.x[VX];
    }
    // Drag and rolling resistance: about 0.3 m/s2 at 25 m/s.
    assert!(run.x[VX] > 23.0 && run.x[VX] < 24.5, "{}", run.x[VX]);
    assert!(run.x[PITCH] > 0.0, "decelerating: nose slightly down");
}

#[test]
fn loads_sum_to_the_weight_and_never_go_negative() {
    // A tall car on a grippy road, turning hard while braking, so that wheels lift.
    let params = VehicleParams {
        h_cg: 0.9,
        vx0: 22.0,
        ..Default::default()
    };
    let weight = params.m * GRAVITY;
    let mut run = Run::new(params);
    run.car.inputs.mu = [1.4; 4];
    let mut lifted_steps = 0;
    for k in 0..4000 {
        let t = k as f64 * H;
        let steer = 0.12 * (t / 0.3).min(1.0);
        run.car.inputs.delta = [steer, steer, 0.0, 0.0];
        run.car.inputs.torque = if t > 1.5 {
            [-900.0, -900.0, -400.0, -400.0]
        } else {
            [0.0; 4]
        };
        run.step();
        let fz = run.out().fz;
        let sum = (fz[0] + fz[1]) + (fz[2] + fz[3]);
        assert!((sum / weight - 1.0).abs() < 1e-9, "t={t}: {sum}");
        assert!(fz.iter().all(|f| *f >= 0.0), "t={t}: {fz:?}");
        if fz.contains(&0.0) {
            lifted_steps += 1;
        }
    }
    assert!(
        lifted_steps > 100,
        "the manoeuvre lifts a wheel ({lifted_steps} steps)"
    );
}

#[test]
fn steady_lateral_transfer_follows_the_roll_stiffness_distribution() {
    let p = VehicleParams::default();
    let mut run = Run::new(params_at(20.0, TyreModel::MagicFormula));
    run.car.inputs.delta = [0.03, 0.03, 0.0, 0.0];
    for _ in 0..6000 {
        run.hold_speed(20.0);
        run.step();
    }
    let o = run.out();
    let g = p.geometry();
    assert!(o.ay > 3.0, "{}", o.ay);
    let dfz_f = 0.5 * (o.fz[1] - o.fz[0]);
    let dfz_r = 0.5 * (o.fz[3] - o.fz[2]);
    // Whole car: the rigid-body m ay h plus the shift of the rolled sprung CG.
    let total = dfz_f * p.track_f + dfz_r * p.track_r;
    let rigid = p.m * o.ay * p.h_cg + g.ms * GRAVITY * g.h_r * o.roll.sin();
    assert!((total / rigid - 1.0).abs() < 0.005, "{total} vs {rigid}");
    // Per axle: the suspension part split by roll stiffness, the roll-centre and unsprung
    // parts by axle; roll angle from the steady roll equation, not from the state.
    let k = p.k_roll_f + p.k_roll_r;
    let roll = g.ms * g.h_r * o.ay / (k - g.ms * GRAVITY * g.h_r);
    let suspension = g.ms * g.h_r * (o.ay + GRAVITY * roll);
    let front = (p.k_roll_f / k * suspension
        + (g.ms * (g.l - g.a_s) / g.l * p.h_rc_f + p.m_us_f * p.rw) * o.ay)
        / p.track_f;
    let rear = (p.k_roll_r / k * suspension
        + (g.ms * g.a_s / g.l * p.h_rc_r + p.m_us_r * p.rw) * o.ay)
        / p.track_r;
    assert!(
        (dfz_f / front - 1.0).abs() < 0.01,
        "front {dfz_f} vs {front}"
    );
    assert!((dfz_r / rear - 1.0).abs() < 0.01, "rear {dfz_r} vs {rear}");
    assert!(
        (o.roll / roll - 1.0).abs() < 0.01,
        "roll {} vs {roll}",
        o.roll
    );
    // 60 % roll stiffness at the front: the front carries more than its weight share.
    assert!(dfz_f * p.track_f > 1.2 * dfz_r * p.track_r);
}

/// Sign changes per second of the step-to-step increments of `series` (sampled every
/// step), counting only increments larger than `floor`: a numerical chatter, an oscillation
/// at or near the step frequency, gives hundreds; a smooth response gives a few.
fn chatter_rate(series: &[f64], floor: f64) -> f64 {
    let mut changes = 0;
    let mut last_sign = 0.0;
    for w in series.windows(2) {
        let d = w[1] - w[0];
        if d.abs() > floor {
            let s = d.signum();
            if last_sign != 0.0 && s != last_sign {
                changes += 1;
            }
            last_sign = s;
        }
    }
    changes as f64 / (series.len() as f64 * H)
}

#[test]
fn stand_still_start_at_full_lock_is_smooth() {
    let mut run = Run::new(params_at(0.0, TyreModel::MagicFormula));
    run.car.inputs.delta = [0.5, 0.5, 0.0, 0.0];
    // At rest with no torque nothing moves.
    let mut dx = [1.0; N_STATES];
    run.car.derivatives(0.0, &run.x, &mut dx);
    assert!(dx.iter().all(|d| *d == 0.0), "{dx:?}");

    run.car.inputs.torque = [0.0, 0.0, 150.0, 150.0];
    let (mut r, mut fy, mut kappa) = (Vec::new(), Vec::new(), Vec::new());
    for _ in 0..10_000 {
        run.step();
        let o = run.out();
        if run.t > 3.0 {
            r.push(o.yaw_rate);
            fy.push(o.fy[0]);
            kappa.push(o.kappa[2]);
        }
    }
    let o = run.out();
    assert!(
        o.vx > 1.0 && o.yaw_rate > 0.1,
        "drives off in a left circle: {o:?}"
    );
    let radius = o.vx / o.yaw_rate;
    assert!(radius > 3.5 && radius < 8.0, "radius {radius}");
    for (name, series, floor) in [
        ("r", &r, 1e-7),
        ("Fy_fl", &fy, 1e-3),
        ("kappa_rl", &kappa, 1e-8),
    ] {
        let rate = chatter_rate(series, floor);
        assert!(rate <= 1.0, "{name}: {rate} sign changes per second");
    }
}

#[test]
fn the_chatter_metric_sees_a_too_small_slip_floor() {
    // Negative control: with v_eps_kappa = 0.5 m/s the wheel-spin mode at stand-still,
    // Rw^2 K_kappa / (Jw v_eps) ~ 7300 1/s, is outside RK4's stability region at 1 ms and
    // the wheels chatter; the default 3 m/s keeps it at ~1200 1/s.
    let params = VehicleParams {
        vx0: 0.0,
        v_eps_kappa: 0.5,
        ..Default::default()
    };
    let mut run = Run::new(params);
    run.car.inputs.delta = [0.5, 0.5, 0.0, 0.0];
    run.car.inputs.torque = [0.0, 0.0, 150.0, 150.0];
    let mut kappa = Vec::new();
    for _ in 0..3000 {
        run.step();
        if run.t > 1.0 {
            kappa.push(run.out().kappa[2]);
        }
    }
    assert!(chatter_rate(&kappa, 1e-8) > 20.0);
}

#[test]
fn braking_to_a_stop_stays_at_rest() {
    let mut run = Run::new(params_at(15.0, TyreModel::MagicFormula));
    run.car.inputs.torque = [-1500.0, -1500.0, -700.0, -700.0];
    let mut ax = Vec::new();
    for _ in 0..6000 {
        run.step();
        if run.t > 4.0 {
            ax.push(run.out().ax);
        }
    }
    assert!(run.x[VX].abs() < 0.05, "stopped: {}", run.x[VX]);
    assert!(OMEGA.iter().all(|&j| run.x[j].abs() < 0.5));
    assert!(chatter_rate(&ax, 1e-6) <= 1.0);
}

#[test]
fn spin_on_ice_stays_finite() {
    let params = VehicleParams {
        vx0: 20.0,
        ..Default::default()
    };
    let mut run = Run::new(params);
    run.x[R] = 1.5;
    run.car.inputs.mu = [0.1; 4];
    run.car.inputs.delta = [0.2, 0.2, 0.0, 0.0];
    let mut max_beta: f64 = 0.0;
    for _ in 0..20_000 {
        run.step();
        let o = run.out();
        max_beta = max_beta.max(o.beta.abs());
        assert!(o.vx.hypot(o.vy) < 20.5 && o.yaw_rate.abs() < 3.0 && o.roll.abs() < 0.05);
    }
    assert!(
        run.x[PSI].abs() > std::f64::consts::FRAC_PI_2,
        "psi {}",
        run.x[PSI]
    );
    assert!(max_beta > 1.0, "sideslip {max_beta}");
    assert!(run.x[VX].hypot(run.x[VY]) < 15.0);
}

#[test]
fn split_mu_braking_yaws_towards_the_high_friction_side() {
    let mut run = Run::new(params_at(25.0, TyreModel::MagicFormula));
    run.car.inputs.mu = [0.2, 0.9, 0.2, 0.9];
    run.car.inputs.torque = [-900.0, -900.0, -400.0, -400.0];
    let mut min_r: f64 = 0.0;
    let mut kingpin_max: f64 = f64::MIN;
    let mut early = run.out();
    for k in 0..1500 {
        run.step();
        let o = run.out();
        min_r = min_r.min(o.yaw_rate);
        if k < 500 {
            kingpin_max = kingpin_max.max(o.t_kingpin_f);
            early = o;
        }
    }
    assert!(min_r < -0.05, "yaw rate {min_r}");
    assert!(run.x[PSI] < -0.02, "heading {}", run.x[PSI]);
    assert!(run.x[Y] < 0.0);
    // The stronger braking force on the right acts at the scrub radius and the yawing car
    // gives the front tyres positive slip: the steering is pulled to the right.
    assert!(
        kingpin_max < 0.0,
        "steering pulled to the right: {kingpin_max}"
    );
    // Within 0.5 s the low-friction wheels lock, the high-friction ones keep rolling.
    let rw = run.car.params().rw;
    assert!(early.omega[0] * rw < 0.05 * early.vx && early.omega[2] * rw < 0.05 * early.vx);
    assert!(early.omega[1] * rw > 0.8 * early.vx && early.omega[3] * rw > 0.8 * early.vx);
}

#[test]
fn kingpin_torque_opposes_steer_in_a_steady_turn() {
    for (delta, v) in [(0.02, 20.0), (0.1, 5.56), (-0.05, 10.0)] {
        let mut run = Run::new(params_at(v, TyreModel::MagicFormula));
        run.car.inputs.delta = [delta, delta, 0.0, 0.0];
        for _ in 0..3000 {
            run.hold_speed(v);
            run.step();
        }
        let t = run.out().t_kingpin_f;
        assert!(t * delta < 0.0, "delta {delta}: {t}");
    }
}

#[test]
fn outputs_are_consistent_with_the_derivatives() {
    let mut run = Run::new(params_at(18.0, TyreModel::Dugoff));
    run.car.inputs.delta = [0.04, 0.035, -0.01, -0.01];
    run.car.inputs.torque = [50.0, 50.0, 200.0, 200.0];
    for _ in 0..700 {
        run.step();
    }
    let o = run.out();
    let mut dx = [0.0; N_STATES];
    run.car.derivatives(run.t, &run.x, &mut dx);
    assert!((o.ax - (dx[VX] - o.vy * o.yaw_rate)).abs() < 1e-12);
    assert!((o.ay - (dx[VY] + o.vx * o.yaw_rate)).abs() < 1e-12);
    assert!((o.beta - (o.vy / o.vx).atan()).abs() < 1e-15);
    assert!(o.grip.iter().all(|g| (0.0..=1.0).contains(g)));
    assert!(o.alpha[0] > 0.0 && o.fy[0] > 0.0 && o.mz[0] < 0.0);
    assert!(o.kappa[2] > 0.0 && o.fx[2] > 0.0);
}

#[test]
fn inputs_are_validated() {
    assert_eq!(VehicleInputs::default().validate(), Ok(()));
    let mut i = VehicleInputs::default();
    i.mu[3] = 2.5;
    assert!(i.validate().unwrap_err().contains("mu_rr = 2.5"));
    let mut i = VehicleInputs::default();
    i.torque[1] = f64::NAN;
    assert!(i.validate().unwrap_err().contains("T_fr"));
    let mut i = VehicleInputs::default();
    i.delta[0] = 3.0;
    assert!(i.validate().unwrap_err().contains("delta_fl"));
}

/// FNV-1a over the bits of `values`, continuing from `hash`.
fn fnv(hash: u64, values: &[f64]) -> u64 {
    values.iter().fold(hash, |h, v| {
        v.to_bits()
            .to_le_bytes()
            .iter()
            .fold(h, |h, b| (h ^ u64::from(*b)).wrapping_mul(0x100_0000_01b3))
    })
}

/// Every state, derivative and output bit of a 4 s manoeuvre (accelerate from walking
/// pace through the slip floors, steer a sine to beyond the tyres' peak on split friction,
/// brake), with the tyres `tyres` mounted.
fn manoeuvre_bits(tyres: Option<[crate::models::tyre::AnyTyre; 4]>) -> u64 {
    let mut run = Run::new(params_at(0.3, TyreModel::MagicFormula));
    if let Some(t) = tyres {
        run.car.set_tyres(t);
    }
    let mut hash = 0xcbf2_9ce4_8422_2325;
    for k in 0..4000 {
        let t = k as f64 * H;
        let steer = 0.12 * (3.0 * t).sin();
        run.car.inputs.delta = [steer, steer * 0.97, -0.3 * steer, -0.29 * steer];
        run.car.inputs.torque = if t < 2.5 { [350.0; 4] } else { [-900.0; 4] };
        run.car.inputs.mu = [0.9, 0.5, 0.9, 0.5];
        run.step();
        let mut dx = [0.0; N_STATES];
        let o = run.car.outputs_and_derivatives(&run.x, &mut dx);
        hash = fnv(hash, &run.x);
        hash = fnv(hash, &dx);
        let scalars = [o.vx, o.vy, o.yaw_rate, o.beta, o.ax, o.ay, o.x, o.y, o.psi];
        hash = fnv(hash, &scalars);
        hash = fnv(hash, &[o.roll, o.pitch, o.t_kingpin_f]);
        for a in [o.fx, o.fy, o.fz, o.alpha, o.kappa, o.mz, o.omega, o.grip] {
            hash = fnv(hash, &a);
        }
    }
    hash
}

/// The f64 results, bit for bit, of the three tyre models, as they were before the
/// equations became generic over the scalar (computed on x86_64 Linux with glibc's libm):
/// a change of any equation's arithmetic, or of its order, changes these.
#[test]
fn f64_results_are_pinned_bit_for_bit() {
    let files = |name: &str| {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("resources/tyres");
        crate::models::tyre::mf61::Mf61::read(&path.join(name)).unwrap()
    };
    let (front, rear) = (files("paper_front.tir"), files("paper_rear.tir"));
    use crate::models::tyre::{AnyTyre, mf61::Side};
    let mf61 = [
        AnyTyre::Mf61(front.mounted(Side::Left)),
        AnyTyre::Mf61(front.mounted(Side::Right)),
        AnyTyre::Mf61(rear.mounted(Side::Left)),
        AnyTyre::Mf61(rear.mounted(Side::Right)),
    ];
    let dugoff = params_at(0.3, TyreModel::Dugoff).wheel_tyres();
    let got = [
        manoeuvre_bits(None),
        manoeuvre_bits(Some(dugoff)),
        manoeuvre_bits(Some(mf61)),
    ];
    assert_eq!(
        got,
        [
            0x5d81_f4e3_b373_1f52,
            0x6a97_4f3a_900d_35d1,
            0x4b92_b163_ac7c_81e1
        ],
        "{got:#018x?}"
    );
}
