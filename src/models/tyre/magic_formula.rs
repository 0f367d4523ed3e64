//! Pacejka's Magic Formula tyre (Wideberg eqs 1.18–1.19).
//!
//! Pure slip, for `Fy(alpha)` and `Fx(kappa)` alike:
//!
//! ```text
//! y(x) = D sin(C atan(B x - E (B x - atan(B x))))      (1.18)
//! Y(X) = y(x) + Sv,   x = X + Sh                        (1.19)
//! ```
//!
//! - `D = mu Fz (1 + p_D dfz)`, `dfz = (Fz - Fz0) / Fz0`: the peak, friction times load with
//!   a (negative) load sensitivity `p_D`;
//! - `B = K / (C D)`, so that `B C D`, the slope at the origin, is the load-dependent slip
//!   stiffness `K` of [`TyreStiffness`] — Table 4.2's value at the static load of the axle,
//!   for every friction coefficient (the stiffness is a carcass property; only the peak
//!   scales with `mu`);
//! - `C`, `E` the shape and curvature factors; `Sh`, `Sv` the shifts, zero by default (a
//!   symmetric tyre without camber, conicity or ply-steer). `Sh` is a slip, `Sv` is given
//!   as a fraction of `D` so that it vanishes with the load.
//!
//! The peak of (1.18) lies at `B x = u*`, the root of `(1 - E) u + E atan(u) = tan(pi/(2C))`
//! ([`peak_argument`]), so the peak slips are `alpha_m = u*_y / B_y`, `kappa_m = u*_x / B_x`.
//!
//! Combined slip by normalised slip (the similarity idea of Pacejka 2002, §4.3.2, in its
//! simplest isotropic form): with `rho_x = kappa / kappa_m`, `rho_y = alpha / alpha_m` and
//! `rho = |(rho_x, rho_y)|`,
//!
//! ```text
//! Fx = Fx0(rho kappa_m) rho_x / rho,    Fy = Fy0(rho alpha_m) rho_y / rho
//! ```
//!
//! Pure slip is reproduced exactly; under combined slip both components follow their pure
//! curves at the same normalised slip, peak together at `rho = 1`, and stay inside the
//! friction ellipse `(Fx / Dx)^2 + (Fy / Dy)^2 <= 1`. Each component keeps the sign of its
//! slip, so the tyre only ever dissipates. The aligning moment uses the same `rho`
//! ([`AligningMoment`]).

use super::{AligningMoment, Tyre, TyreForces, TyreInput, TyreStiffness, carries_load};
use crate::models::dual::{Over, Scalar};
use std::f64::consts::FRAC_PI_2;

/// Shape parameters of the Magic Formula.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MfShape<P = f64> {
    /// Shape factor `C` of `Fy` (between 1 and 2).
    pub c_y: P,
    /// Curvature factor `E` of `Fy` (below 1).
    pub e_y: P,
    /// Shape factor `C` of `Fx` (between 1 and 2).
    pub c_x: P,
    /// Curvature factor `E` of `Fx` (below 1).
    pub e_x: P,
    /// Load sensitivity `p_D` of the friction peak, per unit `dfz` (negative: the friction
    /// coefficient falls as the load grows).
    pub load_sensitivity: P,
    /// Horizontal shift of `Fy` [rad].
    pub sh_y: P,
    /// Vertical shift of `Fy`, as a fraction of `D_y`.
    pub sv_y: P,
    /// Horizontal shift of `Fx` [1].
    pub sh_x: P,
    /// Vertical shift of `Fx`, as a fraction of `D_x`.
    pub sv_x: P,
}

impl Default for MfShape {
    /// `C_y = 1.3`, `C_x = 1.65` (Pacejka 2002's typical values), `E_y = -1`, `E_x = -0.5`,
    /// `p_D = -0.1`, no shifts; see `docs/parameters.md`.
    fn default() -> Self {
        Self {
            c_y: 1.3,
            e_y: -1.0,
            c_x: 1.65,
            e_x: -0.5,
            load_sensitivity: -0.1,
            sh_y: 0.0,
            sv_y: 0.0,
            sh_x: 0.0,
            sv_x: 0.0,
        }
    }
}

/// `y(x) = D sin(C atan(B x - E (B x - atan(B x))))`, eq. 1.18, over any scalar (`B`,
/// `D`, `E` may depend on the load; `C` is a parameter).
pub fn magic_formula<P: Scalar, S: Over<P>>(b: S, c: P, d: S, e: S, x: S) -> S {
    let bx = b * x;
    d * ((bx - e * (bx - bx.atan())).atan() * c).sin()
}

/// `u = B x` at the peak of eq. 1.18: the root of `(1 - E) u + E atan(u) = tan(pi / (2 C))`.
///
/// The left side grows monotonically for `E < 1`, so Newton's method from the `E = 0`
/// solution converges; requires `1 < C < 2` and `E < 1` (checked by the vehicle's
/// parameter validation).
///
/// Over dual parameters its derivative is that of the implicit function (`docs/vehicle.md`,
/// "Derivatives with respect to parameters"): with `g(u; C, E) = (1 - E) u + E atan(u) -
/// tan(pi / (2 C))` and the converged root `u*`, one Newton step from `u*` in the
/// parameters' arithmetic, `u* - (g - g(u*)) / g_u`, keeps the value `u*` exactly (the
/// step's value is `0 / g_u`) and carries the derivative `-g_p dp / g_u`.
pub fn peak_argument<P: Scalar>(c: P, e: P) -> P {
    let u = peak_root(c.value(), e.value());
    let at_root = P::from(u);
    let residual =
        (P::from(1.0) - e) * at_root + e * at_root.atan() - (P::from(FRAC_PI_2) / c).tan();
    let slope = (1.0 - e.value()) + e.value() / (1.0 + u * u);
    at_root - (residual - residual.value()) / slope
}

/// The root `u*` of [`peak_argument`]'s equation by Newton's method.
fn peak_root(c: f64, e: f64) -> f64 {
    let target = (FRAC_PI_2 / c).tan();
    let mut u = target;
    for _ in 0..50 {
        let f = (1.0 - e) * u + e * u.atan() - target;
        let df = (1.0 - e) + e / (1.0 + u * u);
        let step = f / df;
        u = (u - step).max(0.5 * u);
        if step.abs() <= 1e-14 * u {
            break;
        }
    }
    u
}

/// A Magic Formula tyre: stiffness, aligning moment and shape, with the peak arguments
/// of both curves solved once in [`MagicFormula::new`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MagicFormula<P = f64> {
    /// Slip stiffnesses.
    pub stiffness: TyreStiffness<P>,
    /// Aligning moment.
    pub aligning: AligningMoment<P>,
    /// Shape factors and shifts.
    pub shape: MfShape<P>,
    u_peak_y: P,
    u_peak_x: P,
    /// Parameter-only factors of [`Tyre::forces`]: `1 / Fz0`, `1 / (C_y u*_y)`,
    /// `1 / (C_x u*_x)`.
    inv_fz0: P,
    inv_cu_y: P,
    inv_cu_x: P,
}

impl<P: Scalar> MagicFormula<P> {
    /// A tyre from its parts; solves the peak arguments of both curves.
    pub fn new(
        stiffness: TyreStiffness<P>,
        aligning: AligningMoment<P>,
        shape: MfShape<P>,
    ) -> Self {
        let u_peak_y = peak_argument(shape.c_y, shape.e_y);
        let u_peak_x = peak_argument(shape.c_x, shape.e_x);
        Self {
            stiffness,
            aligning,
            shape,
            u_peak_y,
            u_peak_x,
            inv_fz0: P::from(1.0) / stiffness.fz0,
            inv_cu_y: P::from(1.0) / (shape.c_y * u_peak_y),
            inv_cu_x: P::from(1.0) / (shape.c_x * u_peak_x),
        }
    }

    /// Pure-slip peak force `D` [N] at load `fz` and friction `mu`; the floor of the load
    /// factor at 0.1 passes the derivative of the branch taken.
    pub fn peak_force<S: Over<P>>(&self, fz: S, mu: S) -> S {
        let dfz = fz * self.inv_fz0 - 1.0;
        mu * fz * (dfz * self.shape.load_sensitivity + 1.0).max(0.1)
    }
}

impl MagicFormula {
    /// Pure-slip peak slip angle `alpha_m` [rad] at load `fz > 0` and friction `mu > 0`.
    pub fn peak_slip_angle(&self, fz: f64, mu: f64) -> f64 {
        let b = self.stiffness.cornering(fz) / (self.shape.c_y * self.peak_force(fz, mu));
        self.u_peak_y / b
    }

    /// Pure-slip peak longitudinal slip `kappa_m` [1] at load `fz > 0` and friction `mu > 0`.
    pub fn peak_slip_ratio(&self, fz: f64, mu: f64) -> f64 {
        let b = self.stiffness.longitudinal(fz) / (self.shape.c_x * self.peak_force(fz, mu));
        self.u_peak_x / b
    }
}

impl<P: Scalar> Tyre<P> for MagicFormula<P> {
    /// The equations of the module documentation, arranged to divide little: with
    /// `B = K / (C D)` and the peak slip `u* / B`, the normalised slips are
    /// `rho = slip K / (C D u*)` and the curves are evaluated at `B x = rho u*`.
    ///
    /// Non-smooth points (`docs/vehicle.md`, "Derivatives at the non-smooth points"): below
    /// `rho = 1e-9` the linear branch is taken in both evaluations (its derivative is the
    /// slip stiffness, the limit of the curve's); the norms `rho` and `|F|` have the norm of
    /// their arguments' derivatives at zero slip (the forward one-sided derivative: `grip`
    /// grows at that rate in every direction, the trail multiplies a zero `Fy`); the
    /// `grip <= 1` limit passes the branch taken.
    fn forces<S: Over<P>>(&self, input: &TyreInput<S>) -> TyreForces<S> {
        if !carries_load(input) {
            return TyreForces::default();
        }
        let s = &self.shape;
        let fz = input.fz;
        let load_ratio = fz * self.inv_fz0;
        let d = self.peak_force(fz, input.mu);
        let ky = self.stiffness.cornering_at_ratio(load_ratio);
        let kx = load_ratio * self.stiffness.c_kappa;
        let inv_d = S::from(1.0) / d;

        let alpha = input.alpha + s.sh_y;
        let kappa = input.kappa + s.sh_x;
        let rho_x = kappa * kx * inv_d * self.inv_cu_x;
        let rho_y = alpha * ky * inv_d * self.inv_cu_y;
        let rho = rho_x.norm(rho_y);
        let (fx, fy) = if rho.value() > 1e-9 {
            let inv_rho = S::from(1.0) / rho;
            let one = S::from(1.0);
            let fx0 = magic_formula(one, s.c_x, d, S::from(s.e_x), rho * self.u_peak_x);
            let fy0 = magic_formula(one, s.c_y, d, S::from(s.e_y), rho * self.u_peak_y);
            (fx0 * (rho_x * inv_rho), fy0 * (rho_y * inv_rho))
        } else {
            (kx * kappa, ky * alpha)
        };
        let fx = fx + d * s.sv_x;
        let fy = fy + d * s.sv_y;

        let trail = self.aligning.trail(rho, load_ratio);
        TyreForces {
            fx,
            fy,
            mz: self.aligning.moment(fx, fy, trail),
            grip: (fx.norm(fy) * inv_d).min(1.0),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_support::*;
    use super::*;

    fn tyre() -> MagicFormula {
        MagicFormula::new(front_stiffness(), aligning(), MfShape::default())
    }

    #[test]
    fn peak_argument_solves_its_equation() {
        for (c, e) in [
            (1.3, -1.0),
            (1.65, -0.5),
            (1.3, 0.0),
            (1.5, 0.9),
            (1.9, -1.5),
        ] {
            let u = peak_argument(c, e);
            let lhs = (1.0 - e) * u + e * u.atan();
            assert!((lhs - (FRAC_PI_2 / c).tan()).abs() < 1e-12, "C={c} E={e}");
            // It is the maximum of the curve.
            let y = |x: f64| magic_formula(1.0, c, 1.0, e, x);
            assert!((y(u) - 1.0).abs() < 1e-12);
            assert!(y(u * 0.99) < y(u) && y(u * 1.01) < y(u));
        }
    }

    /// The implicit derivative of the peak argument against central differences of the
    /// Newton solve, and its value the f64 root bit for bit.
    #[test]
    fn peak_argument_has_the_implicit_derivative() {
        use crate::models::dual::Dual;
        for (c, e) in [(1.3, -1.0), (1.65, -0.5), (1.5, 0.9), (1.9, -1.5)] {
            let by_c = peak_argument(Dual::new(c, 1.0), Dual::from(e));
            let by_e = peak_argument(Dual::from(c), Dual::new(e, 1.0));
            let u = peak_argument(c, e);
            assert_eq!(
                (by_c.re.to_bits(), by_e.re.to_bits()),
                (u.to_bits(), u.to_bits())
            );
            let h = 1e-6;
            let fd_c = (peak_argument(c + h, e) - peak_argument(c - h, e)) / (2.0 * h);
            let fd_e = (peak_argument(c, e + h) - peak_argument(c, e - h)) / (2.0 * h);
            assert!((by_c.du - fd_c).abs() <= 1e-6 * fd_c.abs(), "C={c} E={e}");
            assert!((by_e.du - fd_e).abs() <= 1e-6 * fd_e.abs(), "C={c} E={e}");
        }
    }

    #[test]
    fn bcd_is_the_cornering_and_slip_stiffness_at_static_load() {
        let t = tyre();
        let fz0 = t.stiffness.fz0;
        for mu in [0.1, 0.5, 0.85, 1.2] {
            let h = 1e-7;
            let fy = t.forces(&input(h, 0.0, fz0, mu)).fy;
            let fx = t.forces(&input(0.0, h, fz0, mu)).fx;
            assert!((fy / h / 58000.0 - 1.0).abs() < 1e-6, "mu={mu}: {}", fy / h);
            assert!((fx / h / 45837.0 - 1.0).abs() < 1e-6, "mu={mu}: {}", fx / h);
        }
    }

    #[test]
    fn lateral_peak_position_and_value() {
        let t = tyre();
        let fz0 = t.stiffness.fz0;
        let deg = std::f64::consts::PI / 180.0;
        let fy = |a: f64, mu: f64| t.forces(&input(a, 0.0, fz0, mu)).fy;
        for mu in [0.85, 1.0] {
            // Scan for the maximum.
            let (mut best_a, mut best_f) = (0.0, 0.0);
            for i in 1..=3000 {
                let a = i as f64 * 0.01 * deg;
                if fy(a, mu) > best_f {
                    best_f = fy(a, mu);
                    best_a = a;
                }
            }
            assert!((best_f / (mu * fz0) - 1.0).abs() < 1e-6, "peak {best_f}");
            assert!((best_a - t.peak_slip_angle(fz0, mu)).abs() < 0.02 * deg);
            // Table 4.2's stiffness puts the tangent's crossing of mu Fz at 3.6-4.3 deg; the
            // curve is within 6 % of its peak from 5.4 deg (Wideberg's "4 to 6 degrees") and
            // peaks at 8.7-10.2 deg (see docs/vehicle.md).
            assert!(
                best_a > 8.0 * deg && best_a < 10.5 * deg,
                "{}",
                best_a / deg
            );
            assert!(fy(5.4 * deg * mu / 0.85, mu) > 0.94 * best_f);
            assert!(fy(3.0 * deg, mu) < 0.75 * best_f);
        }
        // Past the peak the force falls, towards D sin(C pi/2) at full sliding.
        let slide = fy(89.0 * deg, 0.85) / (0.85 * fz0);
        assert!(
            slide < 0.95 && slide > (1.3 * FRAC_PI_2).sin() - 0.01,
            "{slide}"
        );
    }

    #[test]
    fn longitudinal_peak() {
        let t = tyre();
        let fz0 = t.stiffness.fz0;
        let km = t.peak_slip_ratio(fz0, 0.85);
        assert!(km > 0.1 && km < 0.2, "{km}");
        let f = |k: f64| t.forces(&input(0.0, k, fz0, 0.85)).fx;
        assert!((f(km) / (0.85 * fz0) - 1.0).abs() < 1e-9);
        assert!(f(km * 0.9) < f(km) && f(km * 1.1) < f(km));
        // Locked wheel: about 60-70 % of the peak.
        let locked = -f(-1.0) / f(km);
        assert!(locked > 0.5 && locked < 0.8, "{locked}");
    }

    #[test]
    fn forces_are_odd_and_mu_scales_the_peak() {
        let t = tyre();
        for &(a, k) in &[
            (0.01, 0.0),
            (0.1, 0.05),
            (0.3, -0.4),
            (1.2, 2.0),
            (0.0, 0.3),
        ] {
            let p = t.forces(&input(a, k, 3900.0, 0.7));
            let m = t.forces(&input(-a, k, 3900.0, 0.7));
            assert_eq!(p.fy, -m.fy);
            assert_eq!(p.mz, -m.mz);
            assert_eq!(p.fx, m.fx);
            let kneg = t.forces(&input(a, -k, 3900.0, 0.7));
            assert_eq!(p.fx, -kneg.fx);
        }
        let fz0 = t.stiffness.fz0;
        for mu in [0.1, 0.3, 0.6, 0.9, 1.5] {
            let am = t.peak_slip_angle(fz0, mu);
            let peak = t.forces(&input(am, 0.0, fz0, mu)).fy;
            assert!((peak / (mu * fz0) - 1.0).abs() < 1e-12, "mu={mu}");
        }
        // The peak slip grows with mu: the stiffness does not scale, the peak does.
        assert!(t.peak_slip_angle(fz0, 0.3) < t.peak_slip_angle(fz0, 0.9));
    }

    #[test]
    fn load_sensitivity_lowers_the_friction_coefficient_under_load() {
        let t = tyre();
        let fz0 = t.stiffness.fz0;
        let mu_eff = |fz: f64| t.peak_force(fz, 1.0) / fz;
        assert!((mu_eff(fz0) - 1.0).abs() < 1e-15);
        assert!((mu_eff(2.0 * fz0) - 0.9).abs() < 1e-12);
        assert!(mu_eff(0.5 * fz0) > 1.0);
    }

    #[test]
    fn combined_slip_stays_in_the_friction_ellipse_and_reduces_both() {
        let t = tyre();
        let (fz, mu) = (5000.0, 0.9);
        let d = t.peak_force(fz, mu);
        for i in -20..=20 {
            for j in -20..=20 {
                let a = i as f64 * 0.03;
                let k = j as f64 * 0.05;
                let f = t.forces(&input(a, k, fz, mu));
                let used = (f.fx / d).hypot(f.fy / d);
                assert!(used <= 1.0 + 1e-12, "a={a} k={k}: {used}");
                assert!((f.grip - used).abs() < 1e-12);
                assert!(f.fx * k >= 0.0 && f.fy * a >= 0.0, "dissipative signs");
                let pure_y = t.forces(&input(a, 0.0, fz, mu)).fy;
                let pure_x = t.forces(&input(0.0, k, fz, mu)).fx;
                assert!(f.fy.abs() <= pure_y.abs() + 1e-9);
                assert!(f.fx.abs() <= pure_x.abs() + 1e-9);
            }
        }
        // At the peak in both directions together the tyre uses all of its friction.
        let am = t.peak_slip_angle(fz, mu);
        let km = t.peak_slip_ratio(fz, mu);
        let s = std::f64::consts::FRAC_1_SQRT_2;
        let f = t.forces(&input(am * s, km * s, fz, mu));
        assert!((f.grip - 1.0).abs() < 1e-12);
    }

    #[test]
    fn aligning_moment_restores_then_vanishes_at_the_peak() {
        let t = tyre();
        let fz0 = t.stiffness.fz0;
        let f = t.forces(&input(1e-4, 0.0, fz0, 0.85));
        assert!(f.mz < 0.0, "restoring for positive slip");
        assert!(
            (f.mz / (-0.03 * f.fy) - 1.0).abs() < 0.01,
            "trail t0 at small slip"
        );
        let am = t.peak_slip_angle(fz0, 0.85);
        assert!(t.forces(&input(am, 0.0, fz0, 0.85)).mz.abs() < 1e-9);
        // The moment peaks at moderate slip, well below the force peak.
        let mz = |a: f64| -t.forces(&input(a, 0.0, fz0, 0.85)).mz;
        assert!(mz(0.3 * am) > mz(0.1 * am) && mz(0.3 * am) > mz(0.7 * am));
        // Residual: braking in a left-hand slip turns the moment towards the turn.
        let braking = t.forces(&input(0.5 * am, -0.05, fz0, 0.85));
        let free = t.forces(&input(0.5 * am, 0.0, fz0, 0.85));
        assert!(braking.mz > free.mz);
    }

    #[test]
    fn no_load_or_no_friction_gives_nothing_and_extremes_stay_finite() {
        let t = tyre();
        assert_eq!(t.forces(&input(0.2, 0.1, 0.0, 0.9)), TyreForces::default());
        assert_eq!(t.forces(&input(0.2, 0.1, -5.0, 0.9)), TyreForces::default());
        assert_eq!(
            t.forces(&input(0.2, 0.1, 4000.0, 0.0)),
            TyreForces::default()
        );
        for &(a, k, fz, mu) in &[
            (FRAC_PI_2 - 1e-4, 1e6, 1.0, 1e-6),
            (1e-4 - FRAC_PI_2, -1.0, 2e4, 2.0),
            (0.0, 0.0, 1e-9, 0.85),
            (1e-300, -1e-300, 4000.0, 0.85),
        ] {
            let f = t.forces(&input(a, k, fz, mu));
            assert!(f.fx.is_finite() && f.fy.is_finite() && f.mz.is_finite() && f.grip.is_finite());
        }
    }
}
