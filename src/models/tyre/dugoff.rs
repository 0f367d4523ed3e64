//! Dugoff's tyre model (Dugoff, Fancher and Segel, SAE 700377, 1970; the thesis's [23]),
//! the second choice of `tire_model`, with Table 4.2's adhesion reduction `A_s`.
//!
//! Dugoff writes the braking slip `s = 1 - Rw omega / V`; with the driving-positive
//! `kappa = -s` used here (so `1 - s = 1 + kappa`):
//!
//! ```text
//! mu_eff = mu (1 - A_s V_s),            V_s = |vx_wheel| sqrt(kappa^2 + tan^2 alpha)
//! S      = sqrt((K_kappa kappa)^2 + (K_alpha tan alpha)^2)
//! lambda = mu_eff Fz (1 + kappa) / (2 S)
//! f      = (2 - lambda) lambda  if lambda < 1,   1 otherwise
//! Fx     = K_kappa kappa / (1 + kappa) f,   Fy = K_alpha tan(alpha) / (1 + kappa) f
//! ```
//!
//! For `lambda < 1` the factor `f / (1 + kappa)` is evaluated as
//! `(2 - lambda) mu_eff Fz / (2 S)`, which has no `1 + kappa` in the denominator, so a
//! locked wheel (`kappa = -1`) gives the finite sliding force. `kappa` is clamped at `-1`
//! (a wheel turning backwards while the car moves forwards is treated as locked) and the
//! adhesion factor at zero. The stiffnesses follow the load as in the Magic Formula
//! ([`TyreStiffness`]; Dugoff's paper keeps them constant) so the two models agree in the
//! linear range at every load.
//!
//! Dugoff has no aligning moment; the same trail and residual as the Magic Formula are used
//! ([`AligningMoment`]), with the normalised slip `rho = S / (2.5 mu_eff Fz)`: `rho = 1`
//! where the pure lateral force reaches 90 % of `mu_eff Fz` (Dugoff's force has no peak).

use super::{AligningMoment, Tyre, TyreForces, TyreInput, TyreStiffness, carries_load};
use crate::models::dual::{Over, Scalar};

/// A Dugoff tyre.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dugoff<P = f64> {
    /// Slip stiffnesses (`C_s` is the longitudinal one at the reference load).
    pub stiffness: TyreStiffness<P>,
    /// Aligning moment.
    pub aligning: AligningMoment<P>,
    /// Adhesion reduction coefficient `A_s` [s/m].
    pub adhesion_reduction: P,
}

impl<P> Dugoff<P> {
    /// A tyre from its parts.
    pub fn new(
        stiffness: TyreStiffness<P>,
        aligning: AligningMoment<P>,
        adhesion_reduction: P,
    ) -> Self {
        Self {
            stiffness,
            aligning,
            adhesion_reduction,
        }
    }
}

impl<P: Scalar> Tyre<P> for Dugoff<P> {
    /// Non-smooth points (`docs/vehicle.md`, "Derivatives at the non-smooth points"): the
    /// sliding speed's `|vx_wheel|` and `hypot` have their forward one-sided derivatives at
    /// zero (`|dx|`, the norm of the derivatives); the clamps `kappa >= -1` and
    /// `mu_eff >= 0`, the switch at `lambda = 1` and the `grip <= 1` limit pass the
    /// derivative of the branch taken, at a tie the one the seed goes into.
    fn forces<S: Over<P>>(&self, input: &TyreInput<S>) -> TyreForces<S> {
        if !carries_load(input) {
            return TyreForces::default();
        }
        let fz = input.fz;
        let kappa = input.kappa.max(-1.0);
        let tan_a = input.alpha.tan();
        let kx = self.stiffness.longitudinal(fz);
        let ky = self.stiffness.cornering(fz);
        let sliding_speed = input.vx_wheel.abs() * kappa.hypot(tan_a);
        let mu_eff = input.mu * (S::from(1.0) - sliding_speed * self.adhesion_reduction).max(0.0);
        let available = mu_eff * fz;
        if !available.value().is_finite() || available.value() <= 0.0 {
            return TyreForces::default();
        }
        let lin_x = kx * kappa;
        let lin_y = ky * tan_a;
        let s = lin_x.hypot(lin_y);
        let half_load = available * 0.5 * (kappa + 1.0);
        let factor = if half_load.value() >= s.value() {
            S::from(1.0) / (kappa + 1.0)
        } else {
            let lambda = half_load / s;
            (S::from(2.0) - lambda) * 0.5 * available / s
        };
        let fx = lin_x * factor;
        let fy = lin_y * factor;
        let rho = s / (available * 2.5);
        let trail = self.aligning.trail(rho, fz / self.stiffness.fz0);
        TyreForces {
            fx,
            fy,
            mz: self.aligning.moment(fx, fy, trail),
            grip: (fx.hypot(fy) / available).min(1.0),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_support::*;
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    fn tyre() -> Dugoff {
        Dugoff::new(front_stiffness(), aligning(), 0.00353)
    }

    #[test]
    fn reduces_to_the_linear_tyre_at_small_slip() {
        let t = tyre();
        let fz0 = t.stiffness.fz0;
        for a in [1e-4, 1e-3, 5e-3] {
            let f = t.forces(&input(a, 0.0, fz0, 0.85));
            assert!(
                (f.fy / (58000.0 * a.tan()) - 1.0).abs() < 1e-12,
                "alpha={a}"
            );
        }
        for k in [1e-4, 1e-3, -5e-3] {
            let f = t.forces(&input(0.0, k, fz0, 0.85));
            assert!(
                (f.fx / (45837.0 * k / (1.0 + k)) - 1.0).abs() < 1e-12,
                "kappa={k}"
            );
        }
    }

    #[test]
    fn saturates_at_the_reduced_friction() {
        let t = tyre();
        let fz = 4000.0;
        let mut last = 0.0;
        for i in 1..=80 {
            let a = i as f64 * 0.01;
            let f = t.forces(&input(a, 0.0, fz, 0.85));
            let v_s = 20.0 * a.tan();
            let cap = 0.85 * (1.0 - 0.00353 * v_s) * fz;
            assert!(f.fy <= cap * (1.0 + 1e-12) && f.grip <= 1.0);
            if i < 10 {
                assert!(f.fy > last, "monotonic at moderate slip");
            }
            last = f.fy;
        }
        // Locked wheel: finite, the whole sliding force, opposing the motion.
        let locked = t.forces(&input(0.0, -1.0, fz, 0.85));
        let cap = 0.85 * (1.0 - 0.00353 * 20.0) * fz;
        assert!((locked.fx / -cap - 1.0).abs() < 1e-12, "{}", locked.fx);
        assert_eq!(t.forces(&input(0.0, -3.0, fz, 0.85)), locked);
    }

    #[test]
    fn odd_in_slip_and_zero_without_load() {
        let t = tyre();
        for &(a, k) in &[(0.02, 0.0), (0.2, -0.3), (0.7, 1.5)] {
            let p = t.forces(&input(a, k, 3500.0, 0.6));
            let m = t.forces(&input(-a, k, 3500.0, 0.6));
            assert_eq!(p.fy, -m.fy);
            assert_eq!(p.fx, m.fx);
            assert_eq!(p.mz, -m.mz);
        }
        assert_eq!(t.forces(&input(0.1, 0.1, 0.0, 0.9)), TyreForces::default());
        assert_eq!(
            t.forces(&input(0.1, 0.1, 3000.0, 0.0)),
            TyreForces::default()
        );
        let f = t.forces(&input(FRAC_PI_2 - 1e-4, 1e6, 1.0, 1e-6));
        assert!(f.fx.is_finite() && f.fy.is_finite() && f.mz.is_finite());
    }
}
