//! The four-wheel-steering controller: Horiuchi's law (Wideberg eqs 1.20–1.21) and the
//! per-wheel saturation guard (eqs 1.22–1.24), as a discrete controller called every `Ts`.
//!
//! Horiuchi (1.20–1.21), with per-tyre cornering stiffnesses `Cf`, `Cr` (the axle has twice
//! that) and the zero-sideslip choice of the linear two-track model:
//!
//! ```text
//! delta_r = k_delta delta_f + k_Omega(V) r
//! k_delta = -Cf / Cr
//! k_Omega = (m V^2 + 2 (lf Cf - lr Cr)) / (2 Cr V)
//! ```
//!
//! `k_Omega ~ (lf Cf - lr Cr) / (Cr V)` diverges as `V -> 0`. Below `v_min` it is faded out
//! with the smoothstep `s(x) = x^2 (3 - 2x)`, `x = V / v_min`: `k_Omega_used = s k_Omega`,
//! which is exactly `k_Omega` for `V >= v_min`, continuous with a continuous slope there,
//! and goes to zero like `V` at stand-still. In reverse (`vx < 0`) the yaw-rate term is off.
//! The rear command is then clipped to `|delta_r| <= delta_r_max`.
//!
//! Guard (1.22–1.24 as `docs/four_ws.md` reads the garbled text): for each wheel
//!
//! ```text
//! B_ij = mu Fz_ij / (1 + (2 Fz_ij / (m g))^3)
//! ```
//!
//! is the lateral force the wheel may use. While `|Fy_ij| <= B_ij` the wheel gets its
//! command (`delta_f` at the front, `delta_r` at the rear). When `|Fy_ij| > B_ij` its angle
//! moves towards `guard_factor` (3/5) of its command, at most `guard_max_step` (1 deg) per
//! sample, and stays cut while the wheel rolls `guard_hold_revs` (2) revolutions,
//! `2 pi Rw guard_hold_revs` metres, counted from the last sample at which the condition
//! held and travelled at `max(|vx|, v_hold_floor)`; it then returns to its command at the same
//! rate limit.

use crate::models::memory::MemoryVisitor;
use crate::models::numeric::ClampSafe;
use std::f64::consts::TAU;

/// Gravity [m/s^2], the value of the vehicle model.
pub const GRAVITY: f64 = 9.81;

/// Which control law runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum FourWsMode {
    /// Front steer only (2WS): the rear wheels stay straight.
    FrontOnly,
    /// Horiuchi's 4WS law.
    Horiuchi,
    /// Horiuchi's law with the per-wheel saturation guard.
    #[default]
    HoriuchiGuard,
}

/// Parameters, SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FourWsParams {
    pub mode: FourWsMode,
    /// Sample time [s].
    pub ts: f64,
    /// Vehicle mass [kg].
    pub m: f64,
    /// CG to front and to rear axle [m].
    pub lf: f64,
    pub lr: f64,
    /// Cornering stiffness of one front and one rear tyre [N/rad].
    pub c_alpha_f: f64,
    pub c_alpha_r: f64,
    /// Tyre rolling radius [m].
    pub rw: f64,
    /// Limit of the rear steer angle [rad].
    pub delta_r_max: f64,
    /// Speed below which `k_Omega` fades out [m/s].
    pub v_min: f64,
    /// Fraction of the command a guarded wheel is cut to [1].
    pub guard_factor: f64,
    /// Largest change of a guarded wheel's angle per sample [rad].
    pub guard_max_step: f64,
    /// Tyre revolutions the cut is held [1].
    pub guard_hold_revs: f64,
    /// Speed floor for counting the hold distance [m/s].
    pub v_hold_floor: f64,
}

impl Default for FourWsParams {
    fn default() -> Self {
        Self {
            mode: FourWsMode::HoriuchiGuard,
            ts: 1e-3,
            m: 1573.0,
            lf: 0.96,
            lr: 1.225,
            c_alpha_f: 58000.0,
            c_alpha_r: 62812.0,
            rw: 0.31,
            delta_r_max: 5f64.to_radians(),
            v_min: 5.0,
            guard_factor: 0.6,
            guard_max_step: 1f64.to_radians(),
            guard_hold_revs: 2.0,
            v_hold_floor: 1.0,
        }
    }
}

impl FourWsParams {
    /// Checks ranges; the message names the first bad parameter and its value.
    pub fn validate(&self) -> Result<(), String> {
        let positive = [
            ("Ts", self.ts),
            ("m", self.m),
            ("lf", self.lf),
            ("lr", self.lr),
            ("C_alpha_f", self.c_alpha_f),
            ("C_alpha_r", self.c_alpha_r),
            ("Rw", self.rw),
            ("guard_max_step", self.guard_max_step),
            ("v_hold_floor", self.v_hold_floor),
        ];
        crate::models::checks::all_positive(&positive)?;
        let ranged = [
            (
                "delta_r_max",
                self.delta_r_max,
                0.0,
                std::f64::consts::FRAC_PI_2,
            ),
            ("v_min", self.v_min, 0.0, 100.0),
            ("guard_factor", self.guard_factor, 0.0, 1.0),
            ("guard_hold_revs", self.guard_hold_revs, 0.0, 1000.0),
        ];
        for (name, v, lo, hi) in ranged {
            if !(v >= lo && v <= hi) {
                return Err(format!("{name} = {v} must be in [{lo}, {hi}]"));
            }
        }
        Ok(())
    }

    /// Horiuchi's gains `(k_delta, k_Omega)` at speed `v > 0`, without the low-speed fade.
    pub fn horiuchi_gains(&self, v: f64) -> (f64, f64) {
        let k_delta = -self.c_alpha_f / self.c_alpha_r;
        let num = self.m * v * v + 2.0 * (self.lf * self.c_alpha_f - self.lr * self.c_alpha_r);
        (k_delta, num / (2.0 * self.c_alpha_r * v))
    }

    /// `k_Omega` as used: faded out below `v_min`, zero at and below stand-still.
    pub fn k_omega_used(&self, vx: f64) -> f64 {
        if vx.is_nan() || vx <= 0.0 {
            return 0.0;
        }
        let fade = if vx >= self.v_min {
            1.0
        } else {
            let x = vx / self.v_min;
            x * x * (3.0 - 2.0 * x)
        };
        fade * self.horiuchi_gains(vx).1
    }

    /// The rear steer command of the active law, within `±delta_r_max`.
    pub fn rear_command(&self, delta_f: f64, vx: f64, yaw_rate: f64) -> f64 {
        if self.mode == FourWsMode::FrontOnly {
            return 0.0;
        }
        let k_delta = -self.c_alpha_f / self.c_alpha_r;
        let raw = k_delta * delta_f + self.k_omega_used(vx) * yaw_rate;
        raw.clamp_safe(-self.delta_r_max, self.delta_r_max)
    }

    /// The guard's threshold `B = mu Fz / (1 + (2 Fz / (m g))^3)` (eq. 1.22) [N].
    pub fn guard_threshold(&self, mu: f64, fz: f64) -> f64 {
        let fz = fz.max(0.0);
        let ratio = 2.0 * fz / (self.m * GRAVITY);
        mu * fz / (1.0 + ratio * ratio * ratio)
    }

    /// Distance the wheel rolls during a hold [m].
    pub fn hold_distance(&self) -> f64 {
        self.guard_hold_revs * TAU * self.rw
    }
}

/// Inputs of one sample; wheel order `fl, fr, rl, rr`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FourWsInputs {
    /// Front road-wheel angle from the steering [rad].
    pub delta_f: f64,
    /// Forward speed [m/s].
    pub vx: f64,
    /// Yaw rate [rad/s].
    pub yaw_rate: f64,
    /// Vertical and lateral tyre forces [N].
    pub fz: [f64; 4],
    pub fy: [f64; 4],
    /// Road friction [1].
    pub mu: f64,
}

/// Outputs of one sample; wheel order `fl, fr, rl, rr`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FourWsOutput {
    /// Steer angle of each wheel [rad].
    pub delta: [f64; 4],
    /// Whether the guard is changing that wheel's angle (cut, held or returning).
    pub guard: [bool; 4],
    /// The rear command of the law before the guard [rad].
    pub delta_r_cmd: f64,
}

/// Where a wheel's guard is.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Phase {
    /// The wheel gets its command.
    Off,
    /// Cut towards `guard_factor` times the command; metres still to roll.
    Cut { remaining: f64 },
    /// Returning to the command, rate-limited.
    Restoring,
}

/// One wheel's guard: phase and the angle it put out last.
#[derive(Debug, Clone, Copy, PartialEq)]
struct WheelGuard {
    phase: Phase,
    angle: f64,
}

impl WheelGuard {
    const IDLE: WheelGuard = WheelGuard {
        phase: Phase::Off,
        angle: 0.0,
    };

    /// Phase as a code (0 off, 1 cut, 2 restoring) and the distance still to roll.
    fn visit_memory(&mut self, v: &mut dyn MemoryVisitor) {
        let (mut code, mut remaining) = match self.phase {
            Phase::Off => (0u64, 0.0),
            Phase::Cut { remaining } => (1, remaining),
            Phase::Restoring => (2, 0.0),
        };
        v.word(&mut code);
        v.real(&mut remaining);
        v.real(&mut self.angle);
        self.phase = match code {
            1 => Phase::Cut { remaining },
            2 => Phase::Restoring,
            _ => Phase::Off,
        };
    }

    /// Advances one sample and returns the wheel's angle.
    fn step(&mut self, p: &FourWsParams, command: f64, triggered: bool, rolled: f64) -> f64 {
        if triggered {
            self.phase = Phase::Cut {
                remaining: p.hold_distance(),
            };
        }
        match self.phase {
            Phase::Off => self.angle = command,
            Phase::Cut { remaining } => {
                self.angle = approach(self.angle, p.guard_factor * command, p.guard_max_step);
                let remaining = remaining - rolled;
                self.phase = if remaining > 0.0 {
                    Phase::Cut { remaining }
                } else {
                    Phase::Restoring
                };
            }
            Phase::Restoring => {
                self.angle = approach(self.angle, command, p.guard_max_step);
                if self.angle == command {
                    self.phase = Phase::Off;
                }
            }
        }
        self.angle
    }

    fn active(&self) -> bool {
        self.phase != Phase::Off
    }
}

/// `from` moved towards `to` by at most `max_step`; exactly `to` once within reach.
fn approach(from: f64, to: f64, max_step: f64) -> f64 {
    let change = to - from;
    if change.abs() <= max_step {
        to
    } else {
        from + max_step.copysign(change)
    }
}

/// The discrete 4WS controller.
#[derive(Debug, Clone, PartialEq)]
pub struct FourWsController {
    pub params: FourWsParams,
    guards: [WheelGuard; 4],
}

impl FourWsController {
    /// A controller with every guard idle.
    pub fn new(params: FourWsParams) -> Self {
        Self {
            params,
            guards: [WheelGuard::IDLE; 4],
        }
    }

    /// Back to the state of [`FourWsController::new`].
    pub fn reset(&mut self) {
        self.guards = [WheelGuard::IDLE; 4];
    }

    /// Visits the guards' memory (phase, distance to roll, last angle of each wheel).
    pub fn visit_memory(&mut self, visitor: &mut dyn MemoryVisitor) {
        for guard in &mut self.guards {
            guard.visit_memory(visitor);
        }
    }

    /// One sample of the law and the guard.
    pub fn step(&mut self, inputs: &FourWsInputs) -> FourWsOutput {
        let p = self.params;
        let delta_r = p.rear_command(inputs.delta_f, inputs.vx, inputs.yaw_rate);
        let commands = [inputs.delta_f, inputs.delta_f, delta_r, delta_r];
        if p.mode != FourWsMode::HoriuchiGuard {
            self.reset();
            return FourWsOutput {
                delta: commands,
                guard: [false; 4],
                delta_r_cmd: delta_r,
            };
        }
        let rolled = inputs.vx.abs().max(p.v_hold_floor) * p.ts;
        let mut out = FourWsOutput {
            delta_r_cmd: delta_r,
            ..Default::default()
        };
        for (j, (guard, &command)) in self.guards.iter_mut().zip(&commands).enumerate() {
            let threshold = p.guard_threshold(inputs.mu, inputs.fz[j]);
            let triggered = inputs.fy[j].abs() > threshold;
            out.delta[j] = guard.step(&p, command, triggered, rolled);
            out.guard[j] = guard.active();
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const DEG: f64 = std::f64::consts::PI / 180.0;

    /// Inputs at speed `vx` with static loads and no lateral force.
    fn quiet(delta_f: f64, vx: f64) -> FourWsInputs {
        FourWsInputs {
            delta_f,
            vx,
            yaw_rate: 0.0,
            fz: [3800.0, 3800.0, 3900.0, 3900.0],
            fy: [0.0; 4],
            mu: 0.9,
        }
    }

    #[test]
    fn horiuchi_gains_match_the_hand_values() {
        let p = FourWsParams::default();
        let (k_delta, _) = p.horiuchi_gains(10.0);
        assert!((k_delta + 0.9234).abs() < 5e-5, "k_delta {k_delta}");
        for (v, expected) in [(10.0, 0.0914), (20.0, 0.2335), (30.0, 0.3644)] {
            let (_, k_omega) = p.horiuchi_gains(v);
            assert!(
                (k_omega - expected).abs() < 5e-5,
                "k_Omega({v}) = {k_omega}"
            );
            assert_eq!(p.k_omega_used(v), k_omega);
        }
    }

    #[test]
    fn zero_sideslip_of_the_linear_model() {
        // Linear single-track model with axle stiffness 2C, steady state in (beta, r):
        //   2Cf (df - beta - lf r/V) + 2Cr (dr - beta + lr r/V) = m V r
        //   lf 2Cf (df - beta - lf r/V) = lr 2Cr (dr - beta + lr r/V),  dr = kd df + kO r
        let p = FourWsParams::default();
        let (cf, cr) = (2.0 * p.c_alpha_f, 2.0 * p.c_alpha_r);
        let delta_f = 0.01;
        for v in [10.0, 20.0, 30.0] {
            let (kd, ko) = p.horiuchi_gains(v);
            // a11 beta + a12 r = b1, a21 beta + a22 r = b2.
            let a11 = -(cf + cr);
            let a12 = -cf * p.lf / v + cr * (ko + p.lr / v) - p.m * v;
            let b1 = -(cf + cr * kd) * delta_f;
            let a21 = -p.lf * cf + p.lr * cr;
            let a22 = -p.lf * cf * p.lf / v - p.lr * cr * (ko + p.lr / v);
            let b2 = -(p.lf * cf - p.lr * cr * kd) * delta_f;
            let det = a11 * a22 - a12 * a21;
            let beta = (b1 * a22 - a12 * b2) / det;
            let r = (a11 * b2 - a21 * b1) / det;
            assert!(r > 0.0);
            assert!(beta.abs() < 1e-12 * r.abs(), "beta {beta} at {v} m/s");
        }
    }

    #[test]
    fn low_speed_bound_is_finite_and_continuous() {
        let p = FourWsParams::default();
        assert_eq!(p.k_omega_used(0.0), 0.0);
        assert_eq!(p.k_omega_used(-3.0), 0.0);
        let mut worst: f64 = 0.0;
        for i in 1..=1000 {
            let v = p.v_min * i as f64 / 1000.0;
            let k = p.k_omega_used(v);
            assert!(k.is_finite());
            worst = worst.max(k.abs());
        }
        assert!(worst < 0.1, "largest |k_Omega| below v_min: {worst}");
        let below = p.k_omega_used(p.v_min * (1.0 - 1e-9));
        let at = p.k_omega_used(p.v_min);
        assert!((below - at).abs() < 1e-9);
        let out = FourWsController::new(p).step(&FourWsInputs {
            yaw_rate: 1.0,
            ..quiet(0.3, 0.0)
        });
        assert!(out.delta.iter().all(|d| d.is_finite()));
    }

    #[test]
    fn front_only_keeps_the_rear_straight() {
        let p = FourWsParams {
            mode: FourWsMode::FrontOnly,
            ..Default::default()
        };
        let mut c = FourWsController::new(p);
        let mut inputs = quiet(0.05, 20.0);
        inputs.yaw_rate = 0.3;
        inputs.fy = [1e5; 4];
        let out = c.step(&inputs);
        assert_eq!(out.delta, [0.05, 0.05, 0.0, 0.0]);
        assert_eq!(out.delta_r_cmd, 0.0);
        assert_eq!(out.guard, [false; 4]);
    }

    #[test]
    fn rear_limit_is_respected() {
        let p = FourWsParams::default();
        let mut c = FourWsController::new(p);
        for (delta_f, yaw_rate, vx) in [(0.5, 0.0, 3.0), (-0.5, 0.0, 10.0), (0.0, 2.0, 30.0)] {
            let mut inputs = quiet(delta_f, vx);
            inputs.yaw_rate = yaw_rate;
            let out = c.step(&inputs);
            assert!((out.delta_r_cmd.abs() - p.delta_r_max).abs() < 1e-15);
            assert!(out.delta[2].abs() <= p.delta_r_max && out.delta[3].abs() <= p.delta_r_max);
        }
    }

    #[test]
    fn horiuchi_mode_applies_the_law_to_both_rear_wheels() {
        let p = FourWsParams {
            mode: FourWsMode::Horiuchi,
            ..Default::default()
        };
        let mut inputs = quiet(0.02, 20.0);
        inputs.yaw_rate = 0.1;
        inputs.fy = [1e5; 4];
        let out = FourWsController::new(p).step(&inputs);
        let expected = -p.c_alpha_f / p.c_alpha_r * 0.02 + p.horiuchi_gains(20.0).1 * 0.1;
        assert!((out.delta[2] - expected).abs() < 1e-15);
        assert_eq!(out.delta[2], out.delta[3]);
        assert_eq!(out.guard, [false; 4]);
    }

    #[test]
    fn threshold_matches_eq_1_22() {
        let p = FourWsParams::default();
        let weight = p.m * GRAVITY;
        let b = p.guard_threshold(0.8, weight / 4.0);
        assert!((b - 0.8 * weight / 4.0 / 1.125).abs() < 1e-9);
        assert_eq!(p.guard_threshold(0.8, 0.0), 0.0);
        assert_eq!(p.guard_threshold(0.8, -10.0), 0.0);
    }

    /// Front-left wheel at exactly its threshold, plus `excess` newtons.
    fn loaded(delta_f: f64, vx: f64, excess: f64) -> FourWsInputs {
        let mut inputs = quiet(delta_f, vx);
        let p = FourWsParams::default();
        inputs.fy[0] = p.guard_threshold(inputs.mu, inputs.fz[0]) + excess;
        inputs
    }

    #[test]
    fn triggers_only_above_the_threshold() {
        let mut c = FourWsController::new(FourWsParams::default());
        let at = c.step(&loaded(0.1, 20.0, 0.0));
        assert_eq!(at.guard, [false; 4]);
        assert_eq!(at.delta[0], 0.1);
        let mut negative = loaded(0.1, 20.0, 0.0);
        negative.fy[0] = -negative.fy[0];
        assert_eq!(c.step(&negative).guard, [false; 4]);
        let above = c.step(&loaded(0.1, 20.0, 1e-6));
        assert_eq!(above.guard, [true, false, false, false]);
        negative.fy[0] -= 1e-6;
        let mut c2 = FourWsController::new(FourWsParams::default());
        assert_eq!(c2.step(&negative).guard, [true, false, false, false]);
    }

    #[test]
    fn cut_is_rate_limited_held_for_two_revolutions_and_restored() {
        let p = FourWsParams::default();
        let vx = 20.0;
        let delta_f = 5.0 * DEG;
        let mut c = FourWsController::new(p);
        assert_eq!(c.step(&quiet(delta_f, vx)).delta[0], delta_f);
        // Sample 1 triggers: one degree down, the other wheels untouched.
        let out = c.step(&loaded(delta_f, vx, 1.0));
        assert!((out.delta[0] - 4.0 * DEG).abs() < 1e-12);
        assert_eq!(out.delta[1], delta_f);
        assert_eq!([out.delta[2], out.delta[3]], [out.delta_r_cmd; 2]);
        assert!(out.guard[0]);
        // Hold: 2 revolutions = 2 * 2 pi * 0.31 m = 3.896 m at 20 mm per sample: samples
        // 1..=195 are cut (ceil(194.8)), counted from and including the trigger sample.
        let hold = (p.hold_distance() / (vx * p.ts)).ceil() as usize;
        assert_eq!(hold, 195);
        for k in 2..=hold {
            let out = c.step(&quiet(delta_f, vx));
            assert!((out.delta[0] - 3.0 * DEG).abs() < 1e-12, "sample {k}");
            assert!(out.guard[0]);
        }
        // Back up at one degree per sample; the flag drops with the command reached.
        let out = c.step(&quiet(delta_f, vx));
        assert!((out.delta[0] - 4.0 * DEG).abs() < 1e-12);
        assert!(out.guard[0]);
        let out = c.step(&quiet(delta_f, vx));
        assert_eq!(out.delta[0], delta_f);
        assert!(!out.guard[0]);
    }

    #[test]
    fn retrigger_restarts_the_hold() {
        let p = FourWsParams::default();
        let vx = 20.0;
        let mut c = FourWsController::new(p);
        for _ in 0..100 {
            c.step(&loaded(0.02, vx, 1.0));
        }
        let hold = (p.hold_distance() / (vx * p.ts)).ceil() as usize;
        let mut cut = 1;
        while c.step(&quiet(0.02, vx)).delta[0] == 0.6 * 0.02 {
            cut += 1;
        }
        assert_eq!(cut, hold);
    }

    #[test]
    fn cut_follows_a_moving_command() {
        let mut c = FourWsController::new(FourWsParams::default());
        let out = c.step(&loaded(0.01, 20.0, 1.0));
        assert!(
            (out.delta[0] - 0.006).abs() < 1e-15,
            "small cut reached in one step"
        );
        let out = c.step(&quiet(0.02, 20.0));
        assert!((out.delta[0] - 0.012).abs() < 1e-15);
    }

    #[test]
    fn hold_at_stand_still_uses_the_speed_floor() {
        let p = FourWsParams::default();
        let mut c = FourWsController::new(p);
        c.step(&loaded(0.01, 0.0, 1.0));
        let mut n = 1;
        while c.step(&quiet(0.01, 0.0)).delta[0] != 0.01 {
            n += 1;
            assert!(n < 100_000);
        }
        let expected = (p.hold_distance() / (p.v_hold_floor * p.ts)).ceil() as usize;
        assert!(n >= expected && n <= expected + 1, "{n} vs {expected}");
    }

    #[test]
    fn validate_names_the_parameter() {
        assert!(FourWsParams::default().validate().is_ok());
        let p = FourWsParams {
            guard_factor: 1.5,
            ..Default::default()
        };
        assert!(p.validate().unwrap_err().starts_with("guard_factor"));
        let p = FourWsParams {
            rw: f64::NAN,
            ..Default::default()
        };
        assert!(p.validate().unwrap_err().starts_with("Rw"));
    }
}
