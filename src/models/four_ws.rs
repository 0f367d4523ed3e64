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
//! Guard (1.22–1.24 and the Results, as `docs/four_ws.md` reads them): for each wheel
//!
//! ```text
//! B_ij = mu Fz_ij / (1 + (2 Fz_ij / (m g))^3)        utilisation u_ij = |Fy_ij| / B_ij
//! ```
//!
//! `B_ij` is the lateral force the wheel may use; `u > 1` is eq. 1.24's condition. Every
//! wheel has an angle offset `o` (at most `guard_max_offset`, 1 deg, in magnitude: the
//! Results' "between 0 and 1 degrees") added to its command, and a balancing offset `c`:
//!
//! - Only the wheel with the largest `u`, and only while `u > 1`, moves its offset towards
//!   `-sign(Fy) guard_max_offset` (less slip, less lateral force), at `guard_rate`, and only
//!   while the other wheel of its axle has margin of its own (its utilisation without its
//!   balancing offset below 1). When both wheels of an axle are saturated the axle's force
//!   cannot be moved to a wheel with margin; cutting would only lower the axle's force and
//!   break the balance of the axles, so the offsets of that axle return at `guard_rate`.
//! - While the car yaws faster than any steady turn on the road allows, `|r vx| > mu g`, the
//!   tyres are past their peak and `|Fy| / B` no longer says which wheel has margin (a
//!   sliding tyre's force falls): every offset returns at `guard_rate`.
//! - A wheel's offset comes back only once its margin has returned: the utilisation it would
//!   have without its offsets, `|Fy - C (o + c)| / B` (a linear estimate, `C` the tyre's
//!   cornering stiffness), below `guard_release` (0.9) while the wheel rolls `guard_hold_revs`
//!   (2) revolutions; then it returns at `guard_rate`. Otherwise it holds. This is the
//!   hysteresis: no cut, release, cut cycle in a steady turn.
//! - The other wheel of the same axle takes over the force the guarded wheel gives up:
//!   `c -> -o_partner Fz_partner / Fz` (the same force if the cornering stiffness grows
//!   with the load; at most `guard_max_offset`) while its own `u < guard_release`, held
//!   between `guard_release` and 1, back to 0 above 1, and never beyond that value. The
//!   guarded wheel's own offset never exceeds what its partner takes up (plus one step, so
//!   that the pair can start): the axle's force, and with it Horiuchi's balance of the axles,
//!   stays as far as the tyres allow. Horiuchi's law itself is unchanged.
//!   The axle's force, and so Horiuchi's balance of the axles, is kept as far as the tyres
//!   allow.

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
    /// Tyre rolling radius, for the guard's hold [m].
    pub rw: f64,
    /// Limit of the rear steer angle [rad].
    pub delta_r_max: f64,
    /// Speed below which `k_Omega` fades out [m/s].
    pub v_min: f64,
    /// Utilisation below which a guarded wheel's margin counts as returned [1].
    pub guard_release: f64,
    /// Largest magnitude of a wheel's guard offset [rad].
    pub guard_max_offset: f64,
    /// Rate at which the offsets move [rad/s].
    pub guard_rate: f64,
    /// Tyre revolutions the margin must stay returned before an offset comes back [1].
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
            guard_release: 0.9,
            guard_max_offset: 1f64.to_radians(),
            guard_rate: 10f64.to_radians(),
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
            ("guard_rate", self.guard_rate),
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
            ("guard_release", self.guard_release, 0.0, 1.0),
            ("guard_max_offset", self.guard_max_offset, 0.0, 0.1),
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

    /// Utilisation `|fy| / B` of a wheel's allowance (eq. 1.22); a wheel with no allowance
    /// is at 0 without force and infinitely used with any.
    pub fn utilisation(&self, mu: f64, fz: f64, fy: f64) -> f64 {
        let b = self.guard_threshold(mu, fz);
        if b > 0.0 {
            fy.abs() / b
        } else if fy == 0.0 {
            0.0
        } else {
            f64::INFINITY
        }
    }

    /// Cornering stiffness of one tyre of wheel `j` (`fl, fr, rl, rr`) [N/rad].
    fn stiffness(&self, j: usize) -> f64 {
        if j < 2 {
            self.c_alpha_f
        } else {
            self.c_alpha_r
        }
    }

    /// The offset with which wheel `j` takes up the side force its axle partner gives up
    /// with `partner_offset`: the same force if the cornering stiffness grows with the load,
    /// `-partner_offset Fz_partner / Fz_j`, within `guard_max_offset`.
    pub fn balancing_offset(&self, j: usize, partner_offset: f64, fz: &[f64; 4]) -> f64 {
        let (own, partner) = (fz[j].max(0.0), fz[j ^ 1].max(0.0));
        if own <= 0.0 {
            return 0.0;
        }
        let wanted = -partner_offset * partner / own;
        wanted.clamp(-self.guard_max_offset, self.guard_max_offset)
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
    /// Whether the guard is changing that wheel's angle (its own or a balancing offset).
    pub guard: [bool; 4],
    /// The rear command of the law, before the rear wheels' guard offsets [rad].
    pub delta_r_cmd: f64,
}

/// One wheel's guard: its own offset, the offset balancing its axle partner, and the
/// distance still to roll with the margin back before the own offset may return.
#[derive(Debug, Clone, Copy, PartialEq)]
struct WheelGuard {
    offset: f64,
    balance: f64,
    calm_left: f64,
}

impl WheelGuard {
    const IDLE: WheelGuard = WheelGuard {
        offset: 0.0,
        balance: 0.0,
        calm_left: 0.0,
    };

    fn visit_memory(&mut self, v: &mut dyn MemoryVisitor) {
        v.real(&mut self.offset);
        v.real(&mut self.balance);
        v.real(&mut self.calm_left);
    }

    fn active(&self) -> bool {
        self.offset != 0.0 || self.balance != 0.0
    }
}

/// The largest own offset of wheel `j` that its partner's `partner_balance` takes up:
/// `|partner_balance| Fz_partner / Fz_j` (the inverse of
/// [`FourWsParams::balancing_offset`]).
fn partner_cover(p: &FourWsParams, j: usize, partner_balance: f64, fz: &[f64; 4]) -> f64 {
    let (own, partner) = (fz[j].max(0.0), fz[j ^ 1].max(0.0));
    if own <= 0.0 {
        return p.guard_max_offset;
    }
    partner_balance.abs() * partner / own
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
        self.guard(inputs);
        let offset = |j: usize| self.guards[j].offset + self.guards[j].balance;
        let front = [inputs.delta_f + offset(0), inputs.delta_f + offset(1)];
        FourWsOutput {
            delta: [front[0], front[1], delta_r + offset(2), delta_r + offset(3)],
            guard: std::array::from_fn(|j| self.guards[j].active()),
            delta_r_cmd: delta_r,
        }
    }

    /// One sample of the guard: moves every wheel's offsets (module doc comment).
    fn guard(&mut self, inputs: &FourWsInputs) {
        let p = self.params;
        let rolled = inputs.vx.abs().max(p.v_hold_floor) * p.ts;
        let max_move = p.guard_rate * p.ts;
        let used: [f64; 4] =
            std::array::from_fn(|j| p.utilisation(inputs.mu, inputs.fz[j], inputs.fy[j]));
        let mut most = None;
        for j in 0..4 {
            if used[j] > 1.0 && most.is_none_or(|b: usize| used[j] > used[b]) {
                most = Some(j);
            }
        }
        // Each wheel's utilisation without its balancing offset: whether it has margin of
        // its own to take over its partner's force.
        let alone: [f64; 4] = std::array::from_fn(|j| {
            let fy = inputs.fy[j] - p.stiffness(j) * self.guards[j].balance;
            p.utilisation(inputs.mu, inputs.fz[j], fy)
        });
        // Yawing faster than any steady turn on this road allows: the tyres are past their
        // peak and |Fy| / B no longer says which wheel has margin.
        let sliding = inputs.yaw_rate.abs() * inputs.vx.abs() > inputs.mu * GRAVITY;
        let self_balance: [f64; 4] = std::array::from_fn(|j| self.guards[j].balance);
        for (j, guard) in self.guards.iter_mut().enumerate() {
            let own_change = p.stiffness(j) * (guard.offset + guard.balance);
            let unguarded = p.utilisation(inputs.mu, inputs.fz[j], inputs.fy[j] - own_change);
            let axle_saturated = alone[j ^ 1] >= 1.0 || sliding;
            let target = if most == Some(j) && !axle_saturated {
                guard.calm_left = p.hold_distance();
                -p.guard_max_offset.copysign(inputs.fy[j])
            } else if axle_saturated {
                guard.calm_left = 0.0;
                0.0
            } else if unguarded < p.guard_release {
                guard.calm_left -= rolled;
                if guard.calm_left <= 0.0 {
                    0.0
                } else {
                    guard.offset
                }
            } else {
                guard.calm_left = p.hold_distance();
                guard.offset
            };
            // Never more than its partner takes up (plus the step that leads it on): the
            // axle's force stays.
            let covered = partner_cover(&p, j, self_balance[j ^ 1], &inputs.fz) + max_move;
            guard.offset = approach(guard.offset, target, max_move).clamp(-covered, covered);
        }
        let own: [f64; 4] = std::array::from_fn(|j| self.guards[j].offset);
        for (j, (guard, &u)) in self.guards.iter_mut().zip(&used).enumerate() {
            let wanted = p.balancing_offset(j, own[j ^ 1], &inputs.fz);
            let target = if sliding {
                0.0
            } else if u < p.guard_release {
                wanted
            } else if u > 1.0 {
                0.0
            } else {
                guard.balance
            };
            let moved = approach(guard.balance, target, max_move);
            guard.balance = moved.clamp(wanted.min(0.0), wanted.max(0.0));
        }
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

    /// Degrees of offset moved per sample at the default rate.
    fn per_sample(p: &FourWsParams) -> f64 {
        p.guard_rate * p.ts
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
        assert!(above.guard[0] && !above.guard[2] && !above.guard[3]);
        negative.fy[0] -= 1e-6;
        let mut c2 = FourWsController::new(FourWsParams::default());
        assert!(c2.step(&negative).guard[0]);
    }

    #[test]
    fn offset_ramps_to_the_bound_against_the_force_and_holds_while_saturated() {
        let p = FourWsParams::default();
        let mut c = FourWsController::new(p);
        let delta_f = 5.0 * DEG;
        let out = c.step(&loaded(delta_f, 20.0, 100.0));
        assert!((out.delta[0] - (delta_f - per_sample(&p))).abs() < 1e-15);
        // Ten seconds of a wheel that stays saturated: at the bound, never released.
        let mut last = out;
        for _ in 0..10_000 {
            last = c.step(&loaded(delta_f, 20.0, 100.0));
            assert!(last.guard[0]);
            assert!(last.delta[0] >= delta_f - p.guard_max_offset - 1e-15);
        }
        assert!((last.delta[0] - (delta_f - p.guard_max_offset)).abs() < 1e-12);
        // A force to the right is relieved by steering to the left.
        let mut c = FourWsController::new(p);
        let mut right = loaded(-delta_f, 20.0, 100.0);
        right.fy[0] = -right.fy[0];
        assert!(c.step(&right).delta[0] > -delta_f);
    }

    #[test]
    fn only_the_wheel_closest_to_saturation_moves() {
        let mut c = FourWsController::new(FourWsParams::default());
        let mut inputs = loaded(0.05, 20.0, 50.0);
        let p = FourWsParams::default();
        inputs.fy[2] = p.guard_threshold(inputs.mu, inputs.fz[2]) * 1.2;
        let out = c.step(&inputs);
        // rl is the more used (1.2 against 1.01): only it gets its own offset.
        assert_eq!(c.guards[0].offset, 0.0);
        assert!(c.guards[2].offset < 0.0);
        assert!(out.delta[2] < out.delta_r_cmd);
    }

    #[test]
    fn offset_returns_only_after_the_margin_has_been_back_for_two_revolutions() {
        let p = FourWsParams::default();
        let vx = 20.0;
        let delta_f = 5.0 * DEG;
        let mut c = FourWsController::new(p);
        for _ in 0..200 {
            c.step(&loaded(delta_f, vx, 100.0));
        }
        assert!((c.guards[0].offset + p.guard_max_offset).abs() < 1e-12);
        // Just above the threshold with the offset's force added back: the margin has not
        // returned, so the offset holds, whatever the time.
        let offset_force = p.c_alpha_f * p.guard_max_offset;
        let threshold = p.guard_threshold(0.9, 3800.0);
        let mut near = quiet(delta_f, vx);
        near.fy[0] = p.guard_release * threshold - offset_force + 1.0;
        for _ in 0..5000 {
            let out = c.step(&near);
            assert!((out.delta[0] - (delta_f - p.guard_max_offset)).abs() < 1e-12);
        }
        // Margin back: held for two revolutions (3.896 m at 20 mm per sample), then back at
        // the rate.
        near.fy[0] -= 2.0;
        let hold = (p.hold_distance() / (vx * p.ts)).ceil() as usize;
        for k in 1..hold {
            let out = c.step(&near);
            assert!(
                (out.delta[0] - (delta_f - p.guard_max_offset)).abs() < 1e-12,
                "sample {k}"
            );
        }
        let out = c.step(&near);
        assert!((out.delta[0] - (delta_f - p.guard_max_offset + per_sample(&p))).abs() < 1e-12);
        let ramp = (p.guard_max_offset / per_sample(&p)).ceil() as usize;
        let mut out = out;
        for _ in 0..ramp {
            out = c.step(&near);
        }
        assert_eq!(out.delta[0], delta_f);
        assert!(!out.guard[0]);
    }

    #[test]
    fn the_axle_partner_takes_up_the_offset_while_it_has_margin() {
        let p = FourWsParams::default();
        let mut c = FourWsController::new(p);
        let delta_f = 5.0 * DEG;
        let mut out = c.step(&loaded(delta_f, 20.0, 100.0));
        for _ in 0..200 {
            out = c.step(&loaded(delta_f, 20.0, 100.0));
        }
        // fr (no force: full margin) steers 1 deg more, the rear is untouched.
        assert!((out.delta[1] - (delta_f + p.guard_max_offset)).abs() < 1e-12);
        assert!(out.guard[1]);
        assert_eq!([out.delta[2], out.delta[3]], [out.delta_r_cmd; 2]);
        // A saturated partner gives its balancing offset back.
        let mut both = loaded(delta_f, 20.0, 100.0);
        both.fy[1] = p.guard_threshold(both.mu, both.fz[1]) * 1.005;
        for _ in 0..200 {
            out = c.step(&both);
        }
        assert_eq!(c.guards[1].balance, 0.0);
        // With the partner saturated from the start the guarded wheel gets no more than the
        // one leading step: a cut nobody takes up would only lower the axle's force.
        let mut c = FourWsController::new(p);
        for _ in 0..500 {
            out = c.step(&both);
        }
        assert!((out.delta[0] - delta_f).abs() <= per_sample(&p) + 1e-15);
        // Unequal loads: the lighter partner steers Fz ratio times as much (the same force),
        // so the heavy wheel's cut stops at half the bound when the partner reaches it.
        let mut c = FourWsController::new(p);
        let mut uneven = loaded(delta_f, 20.0, 0.0);
        uneven.fz = [5000.0, 2500.0, 3900.0, 3900.0];
        uneven.fy[0] = p.guard_threshold(uneven.mu, 5000.0) + 100.0;
        for _ in 0..500 {
            c.step(&uneven);
            let balance = c.guards[1].balance;
            assert!(c.guards[0].offset.abs() <= 0.5 * balance.abs() + per_sample(&p) + 1e-15);
        }
        assert!((c.guards[1].balance - p.guard_max_offset).abs() < 1e-12);
        assert!((c.guards[0].offset + 0.5 * p.guard_max_offset).abs() <= per_sample(&p) + 1e-12);
    }

    #[test]
    fn a_sliding_car_gets_no_guard() {
        // 20 m/s and 0.3 rad/s: 6 m/s2 of yaw-rate acceleration on mu 0.5 (4.9 m/s2).
        let p = FourWsParams::default();
        let mut c = FourWsController::new(p);
        for _ in 0..200 {
            c.step(&loaded(0.05, 20.0, 100.0));
        }
        assert!(c.guards[0].offset != 0.0);
        let mut sliding = loaded(0.05, 20.0, 100.0);
        sliding.mu = 0.5;
        sliding.fy[0] = p.guard_threshold(0.5, sliding.fz[0]) + 100.0;
        sliding.yaw_rate = 0.3;
        let ramp = (p.guard_max_offset / per_sample(&p)).ceil() as usize;
        let mut out = c.step(&sliding);
        for _ in 0..ramp {
            out = c.step(&sliding);
        }
        assert_eq!(out.guard, [false; 4]);
        assert_eq!(out.delta[0], 0.05);
    }

    #[test]
    fn hold_at_stand_still_uses_the_speed_floor() {
        let p = FourWsParams::default();
        let mut c = FourWsController::new(p);
        c.step(&loaded(0.01, 0.0, 100.0));
        let mut n = 1;
        while c.step(&quiet(0.01, 0.0)).delta[0] != 0.01 {
            n += 1;
            assert!(n < 100_000);
        }
        let expected = (p.hold_distance() / (p.v_hold_floor * p.ts)).ceil() as usize;
        assert!(n >= expected && n <= expected + 2, "{n} vs {expected}");
    }

    #[test]
    fn validate_names_the_parameter() {
        assert!(FourWsParams::default().validate().is_ok());
        let p = FourWsParams {
            guard_release: 1.5,
            ..Default::default()
        };
        assert!(p.validate().unwrap_err().starts_with("guard_release"));
        let p = FourWsParams {
            rw: f64::NAN,
            ..Default::default()
        };
        assert!(p.validate().unwrap_err().starts_with("Rw"));
    }
}
