//! Tyre models of the vehicle: the Magic Formula (Wideberg eqs 1.18–1.19, after Pacejka)
//! and Dugoff's model (the thesis's reference [23]), behind one small trait, [`Tyre`].
//!
//! Both models take the slip of one wheel in its own frame and return the force and moment
//! the road exerts on the tyre, in the tyre frame (ISO 8855: `x` along the wheel heading,
//! `y` to the left, `z` up):
//!
//! - `alpha` [rad] slip angle, positive when the wheel points to the left of its velocity;
//!   it gives a positive (leftward) `Fy`;
//! - `kappa` [1] longitudinal slip `(Rw omega - vx_wheel) / |vx_wheel|`, positive when
//!   driving; it gives a positive (forward) `Fx`;
//! - `Fz` [N] wheel load (no force at all when `Fz <= 0` or `mu <= 0`);
//! - `mu` [1] road friction coefficient under the wheel;
//! - `vx_wheel` [m/s] the wheel's speed along its heading (Dugoff's sliding speed).
//!
//! Shared by both models ([`TyreStiffness`], [`AligningMoment`]): the load dependence of
//! the slip stiffnesses (equal to Table 4.2's values at the axle's static load) and the
//! aligning moment `Mz = -t Fy - (Fy / c_y) Fx`, a pneumatic trail `t` that falls to zero
//! at the force peak plus the residual moment of `Fx` acting on the laterally deflected
//! contact patch. The choice between the models is [`TyreModel`]; [`AnyTyre`] dispatches
//! by `match` (no allocation, no trait object).
//!
//! A third model reads standard tyre property files: [`tir`] (the `.tir` reader) and
//! [`mf61`] (the steady-state Magic Formula 6.1 / 5.2 of such a file, `docs/tyre_mf.md`).

pub mod dugoff;
pub mod files;
pub mod magic_formula;
pub mod mf61;
pub mod tir;

pub use dugoff::Dugoff;
pub use magic_formula::{MagicFormula, MfShape};

use crate::models::dual::{Over, Scalar};

/// The slip state of one wheel, in its own frame, over the scalar of the evaluation (`f64`,
/// or a dual number for derivatives). See the module documentation for signs.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TyreInput<S = f64> {
    /// Slip angle [rad].
    pub alpha: S,
    /// Longitudinal slip [1].
    pub kappa: S,
    /// Wheel load [N].
    pub fz: S,
    /// Road friction coefficient [1].
    pub mu: S,
    /// Wheel speed along its heading [m/s].
    pub vx_wheel: S,
}

/// Force and moment of the road on one tyre, in the tyre frame.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TyreForces<S = f64> {
    /// Longitudinal force [N], forward positive.
    pub fx: S,
    /// Lateral force [N], leftward positive.
    pub fy: S,
    /// Aligning moment about the vertical axis [N m], counter-clockwise positive.
    pub mz: S,
    /// Share of the available friction in use, 0..1.
    pub grip: S,
}

/// A steady-state tyre model with parameters of the scalar `P`, its equations written once
/// over the scalar `S` of the evaluation (`models::dual`, [`Over`]).
pub trait Tyre<P: Scalar = f64> {
    /// Force and moment for the given slip state. Finite for every finite input.
    fn forces<S: Over<P>>(&self, input: &TyreInput<S>) -> TyreForces<S>;
}

/// Which tyre model the vehicle uses (the `tire_model` parameter).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum TyreModel {
    /// Pacejka's Magic Formula with normalised-slip combination (the default).
    #[default]
    MagicFormula,
    /// Dugoff, Fancher and Segel (1970) with adhesion reduction.
    Dugoff,
}

/// Load-dependent slip stiffnesses of one tyre.
///
/// Cornering stiffness after Pacejka (2002), `K_alpha ~ sin(2 atan(Fz / (c2 Fz0)))`, written
/// in rational form and scaled so that `K_alpha(Fz0) = c_alpha`:
/// `K_alpha(Fz) = c_alpha f (1 + q^2) / (1 + q^2 f^2)` with `f = Fz / Fz0`, `q = 1 / c2`; it
/// grows with load, degressively, up to its maximum at `Fz = c2 Fz0`. Longitudinal slip
/// stiffness proportional to load, `K_kappa(Fz) = c_kappa Fz / Fz0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TyreStiffness<P = f64> {
    /// Cornering stiffness at `fz0` [N/rad].
    pub c_alpha: P,
    /// Longitudinal slip stiffness at `fz0` [N].
    pub c_kappa: P,
    /// Reference load: the static wheel load of the axle [N].
    pub fz0: P,
    /// `c2`: load, in multiples of `fz0`, at which the cornering stiffness peaks [1].
    pub kalpha_peak_load: P,
}

impl<P: Scalar> TyreStiffness<P> {
    /// Cornering stiffness at load `fz` [N/rad].
    pub fn cornering<S: Over<P>>(&self, fz: S) -> S {
        self.cornering_at_ratio(fz / self.fz0)
    }

    /// Cornering stiffness at the load ratio `f = Fz / Fz0` [N/rad].
    pub fn cornering_at_ratio<S: Over<P>>(&self, f: S) -> S {
        let q2 = P::from(1.0) / (self.kalpha_peak_load * self.kalpha_peak_load);
        f * self.c_alpha * (q2 + 1.0) / (f * q2 * f + 1.0)
    }

    /// Longitudinal slip stiffness at load `fz` [N].
    pub fn longitudinal<S: Over<P>>(&self, fz: S) -> S {
        fz * self.c_kappa / self.fz0
    }
}

/// Aligning moment of one tyre.
///
/// `Mz = -t Fy + Mzr`. The pneumatic trail is the brush model's (Pacejka 2002, ch. 3, pure
/// side slip with a parabolic pressure distribution), `t = t0 (Fz / Fz0) g(rho)` with
/// `g(rho) = (1 - rho)^3 / (1 - rho + rho^2 / 3)` for `rho < 1` and `0` beyond, where `rho`
/// is the normalised resultant slip (1 at the force peak): `t0` at zero slip, falling
/// (about linearly at first, `g ~ 1 - 2 rho`) to exactly zero, with zero slope and
/// curvature, at the peak. The residual moment is that of `Fx` acting on the contact patch,
/// which the lateral force has shifted sideways by `Fy / c_y` (carcass lateral stiffness
/// `c_y`): `Mzr = -(Fy / c_y) Fx`. Camber, conicity and ply-steer are not modelled, so there
/// is no moment at zero slip and the tyre is left/right symmetric.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AligningMoment<P = f64> {
    /// Pneumatic trail at small slip and reference load [m].
    pub trail0: P,
    /// Lateral carcass stiffness `c_y` [N/m].
    pub lateral_stiffness: P,
}

impl<P: Scalar> AligningMoment<P> {
    /// Pneumatic trail [m] at normalised resultant slip `rho` and load ratio `Fz / Fz0`.
    pub fn trail<S: Over<P>>(&self, rho: S, load_ratio: S) -> S {
        if rho.value() >= 1.0 {
            return S::default();
        }
        let free = S::from(1.0) - rho;
        load_ratio * self.trail0 * free * free * free / (free + rho * rho / 3.0)
    }

    /// Aligning moment [N m] from the tyre forces and the trail.
    pub fn moment<S: Over<P>>(&self, fx: S, fy: S, trail: S) -> S {
        -trail * fy - fy / self.lateral_stiffness * fx
    }
}

/// One tyre of either model, dispatched by `match`, with parameters of the scalar `P`
/// (an MF 6.1 tyre's coefficients are its file's, always `f64`).
///
/// The MF 6.1 variant holds its ~100 coefficients inline (848 bytes) rather than boxed, so
/// the enum stays `Copy` and allocation-free; a vehicle builds its tyres once per parameter
/// change and evaluates them by reference.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum AnyTyre<P = f64> {
    /// Magic Formula tyre.
    MagicFormula(MagicFormula<P>),
    /// Dugoff tyre.
    Dugoff(Dugoff<P>),
    /// Magic Formula 6.1 / 5.2 tyre of a property file ([`mf61`]).
    Mf61(mf61::Mf61),
}

impl<P: Scalar> AnyTyre<P> {
    fn model_forces<S: Over<P>>(&self, input: &TyreInput<S>) -> TyreForces<S> {
        match self {
            AnyTyre::MagicFormula(t) => t.forces(input),
            AnyTyre::Dugoff(t) => t.forces(input),
            AnyTyre::Mf61(t) => t.forces(input),
        }
    }

    /// The forces where the load or the friction is zero and grows along the derivative's
    /// direction (a wheel touching down, a road starting to grip): zero, with the forward
    /// one-sided derivative. Every model's forces grow from zero in proportion to the load
    /// and to the friction, `F ~ x F(x = e) / e` for the one growing from zero, so that
    /// derivative is `dx F(e) / e` at a vanishing `e` ([`VANISHING`]); both growing at once,
    /// it is zero (second order). The friction share `grip` jumps from zero to its value
    /// under any load, so it stays zero.
    fn growing_from_zero<S: Over<P>>(
        &self,
        input: &TyreInput<S>,
        load: bool,
        friction: bool,
    ) -> TyreForces<S> {
        let mut at = *input;
        let mut factor = S::from(1.0);
        if load {
            at.fz = S::from(VANISHING);
            factor = factor * input.fz / VANISHING;
        }
        if friction {
            at.mu = S::from(VANISHING);
            factor = factor * input.mu / VANISHING;
        }
        let f = self.model_forces(&at);
        // `0 + x`: the value is +0 as the model's own zero forces, whatever the sign of x.
        let grown = |x: S| S::default() + x * factor;
        TyreForces {
            fx: grown(f.fx),
            fy: grown(f.fy),
            mz: grown(f.mz),
            grip: S::default(),
        }
    }
}

/// A load [N] or friction coefficient small enough to stand for zero approached from
/// above (its relative effect on a force per unit load is below rounding), large enough
/// that the squares and products of the forces it gives stay normal numbers.
const VANISHING: f64 = 1e-100;

impl<P: Scalar> Tyre<P> for AnyTyre<P> {
    /// The model's forces; at zero load or friction growing along the derivative's
    /// direction, [`AnyTyre::growing_from_zero`] (on `f64` this never happens: the
    /// model's own `carries_load` branch).
    fn forces<S: Over<P>>(&self, input: &TyreInput<S>) -> TyreForces<S> {
        let growing = |x: S| x.value() == 0.0 && x.sign_ahead() > 0.0;
        let (load, friction) = (growing(input.fz), growing(input.mu));
        if (load || friction) && input.fz.sign_ahead() > 0.0 && input.mu.sign_ahead() > 0.0 {
            return self.growing_from_zero(input, load, friction);
        }
        self.model_forces(input)
    }
}

/// `true` when the tyre can carry force at all.
fn carries_load<S: Scalar>(input: &TyreInput<S>) -> bool {
    input.fz.value() > 0.0 && input.mu.value() > 0.0
}

#[cfg(test)]
pub(crate) mod test_support {
    use super::*;

    /// Front tyre of the default car: Table 4.2's 58000 N/rad and 45837 N at the front
    /// static wheel load of 1573 kg on lf = 0.96 m, lr = 1.225 m.
    pub fn front_stiffness() -> TyreStiffness {
        TyreStiffness {
            c_alpha: 58000.0,
            c_kappa: 45837.0,
            fz0: 1573.0 * 9.81 * 1.225 / (2.0 * 2.185),
            kalpha_peak_load: 2.0,
        }
    }

    pub fn aligning() -> AligningMoment {
        AligningMoment {
            trail0: 0.03,
            lateral_stiffness: 150e3,
        }
    }

    pub fn input(alpha: f64, kappa: f64, fz: f64, mu: f64) -> TyreInput {
        TyreInput {
            alpha,
            kappa,
            fz,
            mu,
            vx_wheel: 20.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::test_support::*;
    use super::*;

    #[test]
    fn cornering_stiffness_is_table_value_at_reference_load_and_degressive() {
        let s = front_stiffness();
        assert!((s.cornering(s.fz0) - 58000.0).abs() < 1e-9);
        assert!((s.longitudinal(s.fz0) - 45837.0).abs() < 1e-9);
        // Degressive: doubling the load less than doubles the stiffness, and the peak is
        // at kalpha_peak_load * fz0.
        let k2 = s.cornering(2.0 * s.fz0);
        assert!(k2 > 58000.0 && k2 < 2.0 * 58000.0, "{k2}");
        assert!(s.cornering(2.1 * s.fz0) < k2 && s.cornering(1.9 * s.fz0) < k2);
        assert_eq!(s.cornering(0.0), 0.0);
    }

    #[test]
    fn trail_falls_to_zero_at_the_peak() {
        let a = aligning();
        assert!((a.trail(0.0, 1.0) - 0.03).abs() < 1e-15);
        assert!((a.trail(0.0, 2.0) - 0.06).abs() < 1e-15);
        assert_eq!(a.trail(1.0, 1.0), 0.0);
        assert_eq!(a.trail(3.0, 1.0), 0.0);
        // Monotonic fall, about 1 - 2 rho at first, and smooth at the peak.
        let mut last = a.trail(0.0, 1.0);
        for i in 1..=100 {
            let t = a.trail(i as f64 * 0.01, 1.0);
            assert!(t < last && t >= 0.0);
            last = t;
        }
        assert!((a.trail(0.01, 1.0) / 0.03 - 0.98).abs() < 1e-3);
        assert!(a.trail(0.99, 1.0) < 1e-6 * 0.03 * 30.0);
    }

    #[test]
    fn dispatch_matches_the_models() {
        let mf = MagicFormula::new(front_stiffness(), aligning(), MfShape::default());
        let du = Dugoff::new(front_stiffness(), aligning(), 0.00353);
        let i = input(0.05, -0.02, 4000.0, 0.9);
        assert_eq!(AnyTyre::MagicFormula(mf).forces(&i), mf.forces(&i));
        assert_eq!(AnyTyre::Dugoff(du).forces(&i), du.forces(&i));
        assert_ne!(mf.forces(&i), du.forces(&i));
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("resources/tyres/paper_front.tir");
        let mf61 = mf61::Mf61::read(&path).unwrap();
        assert_eq!(AnyTyre::Mf61(mf61).forces(&i), mf61.forces(&i));
    }
}
