//! Forward-mode automatic differentiation: the scalar a model's equations are written over.
//!
//! A model written once over `S: Scalar` runs on `f64` (simulation: the generic code
//! monomorphizes to the same machine code as plain `f64` arithmetic) and on [`Dual`]
//! (`a + b ε` with `ε² = 0`): evaluating `f(x + ε v)` gives `f(x) + ε J(x) v`, the
//! directional derivative `J v` exactly (to rounding), in one pass and without a step size.
//! The rules are the chain rule of each operation. Where an operation is not differentiable
//! the derivative is the **forward one-sided directional derivative** along the dual part,
//! `f'(x; v) = lim_{t -> 0+} (f(x + t v) - f(x)) / t` (`docs/vehicle.md`, "Derivatives at the
//! non-smooth points"). It obeys the chain rule for the piecewise smooth, continuous
//! functions the models are built from, so every output of one evaluation gets the forward
//! one-sided derivative of the same direction, the limit of its forward difference, even
//! where two kinks meet (two wheels at a slip floor, one going under it, one over):
//!
//! - a clamp, `max` or `min` passes the derivative of the branch whose value it returns;
//!   where the argument ties with a limit, the branch the direction goes into:
//!   `max(x, c)` has `max(dx, dc)` there, `min(x, c)` has `min(dx, dc)`;
//! - `abs` has `|dx|` at zero, `copysign` `|dx|` with the sign's sign;
//! - [`Scalar::norm`] and `hypot` are the Euclidean norm: at the origin `|(dx, dy)|`;
//!   `sqrt` is only taken of what is not a sum of squares at zero (derivative zero there);
//! - comparisons and branches look at the value, and where a value sits exactly on the
//!   switch between two branches that meet continuously, at the sign it has just ahead,
//!   [`Scalar::sign_ahead`]; so a model's branch at a point is the same in both
//!   evaluations except on such a switch, where both give the same value.
//!
//! The price of a one-sided derivative is linearity: at a kink `f'(x; -v)` is not
//! `-f'(x; v)` (it is the backward one-sided derivative, negated), and a seed that is a sum
//! of two directions is not the sum of their derivatives. Away from the kinks, which is
//! everywhere but on sets of measure zero, it is the Jacobian times the seed.
//!
//! Each method of [`Scalar`] on `f64` is the `f64` method of the same name, so the generic
//! code on `f64` is the plain arithmetic it replaced, bit for bit.
//!
//! Two scalars, [`Over`]: a model's parameters are numbers of a scalar `P` and its
//! evaluation runs over a scalar `S: Over<P>` that combines with them. `(f64, f64)` is the
//! simulation, `(Dual, f64)` the derivative with respect to states and inputs (the
//! parameters are constants, and the code is the one it was with `f64` parameters), and
//! `(Dual, Dual)` the derivative with respect to parameters too, their seeds in the dual
//! parts of `P`.

use crate::models::numeric::ClampSafe;
use std::ops::{Add, Div, Mul, Neg, Sub};

/// What a model's equations need of a number.
pub trait Scalar:
    Copy
    + Default
    + std::fmt::Debug
    + PartialEq
    + From<f64>
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + Add<f64, Output = Self>
    + Sub<f64, Output = Self>
    + Mul<f64, Output = Self>
    + Div<f64, Output = Self>
{
    /// The value (the real part of a dual number).
    fn value(self) -> f64;
    /// The sign just ahead along the derivative: that of the value, and where the value is
    /// zero that of the derivative (`0` where both are zero, NaN for NaN). On `f64` the sign
    /// of the value. For a branch on the sign of a quantity whose two sides meet
    /// continuously, so that the derivative on the switch is the forward one-sided one.
    fn sign_ahead(self) -> f64;
    /// `self` limited to `[lo, hi]` as [`ClampSafe::clamp_safe`]; the derivative is zero
    /// where the limit is active, and the forward one-sided one where `self` ties with it.
    fn clamp_safe(self, lo: f64, hi: f64) -> Self;
    /// `self` limited to `[lo, hi]`, bounds that vary too, as [`ClampSafe::clamp_safe`];
    /// the derivative is that of the bound where one is active, and where `self` ties with
    /// one, the larger (at `lo`) or smaller (at `hi`) of the two derivatives.
    fn clamp_safe_to(self, lo: Self, hi: Self) -> Self;
    /// `max(self, lo)` as `f64::max`; the derivative is zero where `lo` is larger, and
    /// `max(dself, 0)` where they tie.
    fn max(self, lo: f64) -> Self;
    /// `min(self, hi)` as `f64::min`; the derivative is zero where `hi` is smaller, and
    /// `min(dself, 0)` where they tie.
    fn min(self, hi: f64) -> Self;
    /// `|self|`, with the derivative `|dself|` at zero.
    fn abs(self) -> Self;
    /// `|self|` with the sign of `sign`; the derivative follows the sign flip, and at zero
    /// is `|dself|` with the sign of `sign`.
    fn copysign(self, sign: f64) -> Self;
    /// `sqrt(self)`; the derivative is zero at zero (see the module documentation).
    fn sqrt(self) -> Self;
    /// `sqrt(self^2 + other^2)` without overflow; at the origin the derivative is the norm
    /// of the derivatives, `|(dself, dother)|`.
    fn hypot(self, other: Self) -> Self;
    /// `sqrt(self * self + other * other)`, bit for bit that expression on `f64`; at the
    /// origin the derivative is the norm of the derivatives, as for [`Scalar::hypot`].
    fn norm(self, other: Self) -> Self;
    fn sin(self) -> Self;
    fn cos(self) -> Self;
    fn sin_cos(self) -> (Self, Self);
    /// `(sin self, cos self)` from `sin_cos`, the `f64::sin_cos` of `self.value()` known
    /// already (a cache): only the derivative is computed.
    fn sin_cos_known(self, sin_cos: (f64, f64)) -> (Self, Self);
    fn tan(self) -> Self;
    fn atan(self) -> Self;
    fn tanh(self) -> Self;
    fn exp(self) -> Self;
    fn powi(self, n: i32) -> Self;
    fn powf(self, p: f64) -> Self;
}

impl Scalar for f64 {
    #[inline(always)]
    fn value(self) -> f64 {
        self
    }
    #[inline(always)]
    fn sign_ahead(self) -> f64 {
        sign_of(self)
    }
    #[inline(always)]
    fn clamp_safe(self, lo: f64, hi: f64) -> Self {
        ClampSafe::clamp_safe(self, lo, hi)
    }
    #[inline(always)]
    fn clamp_safe_to(self, lo: Self, hi: Self) -> Self {
        ClampSafe::clamp_safe(self, lo, hi)
    }
    #[inline(always)]
    fn max(self, lo: f64) -> Self {
        f64::max(self, lo)
    }
    #[inline(always)]
    fn min(self, hi: f64) -> Self {
        f64::min(self, hi)
    }
    #[inline(always)]
    fn abs(self) -> Self {
        f64::abs(self)
    }
    #[inline(always)]
    fn copysign(self, sign: f64) -> Self {
        f64::copysign(self, sign)
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn hypot(self, other: Self) -> Self {
        f64::hypot(self, other)
    }
    #[inline(always)]
    fn norm(self, other: Self) -> Self {
        (self * self + other * other).sqrt()
    }
    #[inline(always)]
    fn sin(self) -> Self {
        f64::sin(self)
    }
    #[inline(always)]
    fn cos(self) -> Self {
        f64::cos(self)
    }
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        f64::sin_cos(self)
    }
    #[inline(always)]
    fn sin_cos_known(self, sin_cos: (f64, f64)) -> (Self, Self) {
        sin_cos
    }
    #[inline(always)]
    fn tan(self) -> Self {
        f64::tan(self)
    }
    #[inline(always)]
    fn atan(self) -> Self {
        f64::atan(self)
    }
    #[inline(always)]
    fn tanh(self) -> Self {
        f64::tanh(self)
    }
    #[inline(always)]
    fn exp(self) -> Self {
        f64::exp(self)
    }
    #[inline(always)]
    fn powi(self, n: i32) -> Self {
        f64::powi(self, n)
    }
    #[inline(always)]
    fn powf(self, p: f64) -> Self {
        f64::powf(self, p)
    }
}

/// A scalar `S` whose numbers combine with the parameters' scalar `P`: the evaluation's
/// scalar over the parameters' (see the module documentation). The limits take bounds of
/// `P` and pass, where a bound is active, the bound's derivative (zero for an `f64` bound).
pub trait Over<P: Scalar>:
    Scalar
    + From<P>
    + Add<P, Output = Self>
    + Sub<P, Output = Self>
    + Mul<P, Output = Self>
    + Div<P, Output = Self>
{
    /// `max(self, lo)` as [`Scalar::max`].
    fn max_of(self, lo: P) -> Self;
    /// `self` limited to `[lo, hi]` as [`Scalar::clamp_safe`].
    fn clamp_between(self, lo: P, hi: P) -> Self;
}

/// Every scalar over `f64` parameters: the limits are [`Scalar`]'s own.
impl<S: Scalar> Over<f64> for S {
    #[inline(always)]
    fn max_of(self, lo: f64) -> Self {
        Scalar::max(self, lo)
    }
    #[inline(always)]
    fn clamp_between(self, lo: f64, hi: f64) -> Self {
        Scalar::clamp_safe(self, lo, hi)
    }
}

/// Dual numbers over dual parameters: where the bound wins, its derivative.
impl Over<Dual> for Dual {
    #[inline]
    fn max_of(self, lo: Dual) -> Self {
        if self.re > lo.re {
            self
        } else if self.re < lo.re {
            lo
        } else {
            Self::new(self.re, if lo.du > self.du { lo.du } else { self.du })
        }
    }
    #[inline]
    fn clamp_between(self, lo: Dual, hi: Dual) -> Self {
        self.clamp_safe_to(lo, hi)
    }
}

/// A dual number `re + du ε`: a value and its derivative along one direction.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Dual {
    pub re: f64,
    pub du: f64,
}

impl Dual {
    pub const fn new(re: f64, du: f64) -> Self {
        Self { re, du }
    }
}

impl From<f64> for Dual {
    #[inline]
    fn from(re: f64) -> Self {
        Self { re, du: 0.0 }
    }
}

impl Scalar for Dual {
    #[inline]
    fn value(self) -> f64 {
        self.re
    }
    #[inline]
    fn sign_ahead(self) -> f64 {
        if self.re == 0.0 {
            sign_of(self.du)
        } else {
            sign_of(self.re)
        }
    }
    #[inline]
    fn clamp_safe(self, lo: f64, hi: f64) -> Self {
        self.clamp_safe_to(Self::from(lo), Self::from(hi))
    }
    #[inline]
    fn clamp_safe_to(self, lo: Self, hi: Self) -> Self {
        let re = ClampSafe::clamp_safe(self.re, lo.re, hi.re);
        let du = if re.is_nan() {
            f64::NAN
        } else if self.re < lo.re {
            lo.du
        } else if self.re > hi.re {
            hi.du
        } else {
            let mut du = self.du;
            if self.re == hi.re && hi.du < du {
                du = hi.du;
            }
            if self.re == lo.re && lo.du > du {
                du = lo.du;
            }
            du
        };
        Self { re, du }
    }
    #[inline]
    fn max(self, lo: f64) -> Self {
        // At the tie the argument's derivative unless it falls below the limit's (zero).
        let passes = self.re > lo || (self.re == lo && (self.du >= 0.0 || self.du.is_nan()));
        Self::new(self.re.max(lo), if passes { self.du } else { 0.0 })
    }
    #[inline]
    fn min(self, hi: f64) -> Self {
        let passes = self.re < hi || (self.re == hi && (self.du <= 0.0 || self.du.is_nan()));
        Self::new(self.re.min(hi), if passes { self.du } else { 0.0 })
    }
    #[inline]
    fn abs(self) -> Self {
        let du = if self.re < 0.0 || (self.re == 0.0 && self.du < 0.0) {
            -self.du
        } else {
            self.du
        };
        Self::new(self.re.abs(), du)
    }
    #[inline]
    fn copysign(self, sign: f64) -> Self {
        let re = self.re.copysign(sign);
        let du = if self.re == 0.0 {
            self.du.abs().copysign(sign)
        } else if re.is_sign_negative() != self.re.is_sign_negative() {
            -self.du
        } else {
            self.du
        };
        Self::new(re, du)
    }
    #[inline]
    fn sqrt(self) -> Self {
        let re = self.re.sqrt();
        Self::new(re, if re == 0.0 { 0.0 } else { 0.5 * self.du / re })
    }
    #[inline]
    fn hypot(self, other: Self) -> Self {
        let re = self.re.hypot(other.re);
        Self::new(re, norm_derivative(re, self, other))
    }
    #[inline]
    fn norm(self, other: Self) -> Self {
        let re = (self.re * self.re + other.re * other.re).sqrt();
        Self::new(re, norm_derivative(re, self, other))
    }
    #[inline]
    fn sin(self) -> Self {
        let (s, c) = self.re.sin_cos();
        Self::new(s, c * self.du)
    }
    #[inline]
    fn cos(self) -> Self {
        let (s, c) = self.re.sin_cos();
        Self::new(c, -s * self.du)
    }
    #[inline]
    fn sin_cos(self) -> (Self, Self) {
        self.sin_cos_known(self.re.sin_cos())
    }
    #[inline]
    fn sin_cos_known(self, (s, c): (f64, f64)) -> (Self, Self) {
        (Self::new(s, c * self.du), Self::new(c, -s * self.du))
    }
    #[inline]
    fn tan(self) -> Self {
        let t = self.re.tan();
        Self::new(t, (1.0 + t * t) * self.du)
    }
    #[inline]
    fn atan(self) -> Self {
        Self::new(self.re.atan(), self.du / (1.0 + self.re * self.re))
    }
    #[inline]
    fn tanh(self) -> Self {
        let t = self.re.tanh();
        Self::new(t, (1.0 - t * t) * self.du)
    }
    #[inline]
    fn exp(self) -> Self {
        let e = self.re.exp();
        Self::new(e, e * self.du)
    }
    #[inline]
    fn powi(self, n: i32) -> Self {
        let d = if n == 0 {
            0.0
        } else {
            f64::from(n) * self.re.powi(n - 1)
        };
        Self::new(self.re.powi(n), d * self.du)
    }
    #[inline]
    fn powf(self, p: f64) -> Self {
        let d = if p == 0.0 {
            0.0
        } else {
            p * self.re.powf(p - 1.0)
        };
        Self::new(self.re.powf(p), d * self.du)
    }
}

impl Add for Dual {
    type Output = Self;
    #[inline]
    fn add(self, o: Self) -> Self {
        Self::new(self.re + o.re, self.du + o.du)
    }
}

impl Sub for Dual {
    type Output = Self;
    #[inline]
    fn sub(self, o: Self) -> Self {
        Self::new(self.re - o.re, self.du - o.du)
    }
}

impl Mul for Dual {
    type Output = Self;
    #[inline]
    fn mul(self, o: Self) -> Self {
        Self::new(self.re * o.re, self.du * o.re + self.re * o.du)
    }
}

impl Div for Dual {
    type Output = Self;
    #[inline]
    fn div(self, o: Self) -> Self {
        let re = self.re / o.re;
        Self::new(re, (self.du - re * o.du) / o.re)
    }
}

impl Neg for Dual {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        Self::new(-self.re, -self.du)
    }
}

impl Add<f64> for Dual {
    type Output = Self;
    #[inline]
    fn add(self, o: f64) -> Self {
        Self::new(self.re + o, self.du)
    }
}

impl Sub<f64> for Dual {
    type Output = Self;
    #[inline]
    fn sub(self, o: f64) -> Self {
        Self::new(self.re - o, self.du)
    }
}

impl Mul<f64> for Dual {
    type Output = Self;
    #[inline]
    fn mul(self, o: f64) -> Self {
        Self::new(self.re * o, self.du * o)
    }
}

impl Div<f64> for Dual {
    type Output = Self;
    #[inline]
    fn div(self, o: f64) -> Self {
        Self::new(self.re / o, self.du / o)
    }
}

/// `-1`, `0` or `1` as `x` is negative, zero or positive; NaN for NaN.
#[inline(always)]
fn sign_of(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else if x == 0.0 {
        0.0
    } else {
        f64::NAN
    }
}

/// The derivative of the norm `re = |(a, b)|`: the chain rule away from the origin, the
/// norm of the derivatives at it (the forward one-sided derivative, `|(a, b)|` growing
/// from zero at that rate along any direction).
#[inline]
fn norm_derivative(re: f64, a: Dual, b: Dual) -> f64 {
    if re == 0.0 {
        a.du.hypot(b.du)
    } else {
        (a.re / re) * a.du + (b.re / re) * b.du
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `f(x) = (3 x - 1) x / (x + 2) + 4 + x / 2`, written once over the scalar.
    fn f<S: Scalar>(x: S) -> S {
        (x * 3.0 - 1.0) * x / (x + 2.0) + 4.0 - (-x) / 2.0
    }

    #[test]
    fn the_derivative_is_the_chain_rule() {
        for x in [-1.5, 0.0, 0.3, 7.0] {
            let d = f(Dual::new(x, 1.0));
            assert_eq!(d.re.to_bits(), f(x).to_bits());
            let exact =
                ((6.0 * x - 1.0) * (x + 2.0) - (3.0 * x - 1.0) * x) / (x + 2.0).powi(2) + 0.5;
            assert!(
                (d.du - exact).abs() <= 1e-14 * (1.0 + exact.abs()),
                "at {x}"
            );
        }
    }

    #[test]
    fn a_clamp_passes_the_derivative_inside_and_zero_outside() {
        assert_eq!(Scalar::clamp_safe(Dual::new(0.5, 2.0), -1.0, 1.0).du, 2.0);
        assert_eq!(
            Scalar::clamp_safe(Dual::new(3.0, 2.0), -1.0, 1.0),
            Dual::new(1.0, 0.0)
        );
        assert!(
            Scalar::clamp_safe(Dual::new(f64::NAN, 1.0), -1.0, 1.0)
                .du
                .is_nan()
        );
    }

    /// At a tie every rule gives the forward one-sided derivative: the limit of
    /// `(f(x + t dx) - f(x)) / t` as `t` falls to zero, for both signs of `dx`.
    #[test]
    fn at_a_tie_the_derivative_is_the_forward_one_sided_one() {
        let t = 1e-9;
        let check = |f: &dyn Fn(Dual) -> Dual, x: f64| {
            for dx in [2.0, -2.0, 0.0] {
                let exact = f(Dual::new(x, dx));
                let forward = (f(Dual::from(x + t * dx)).re - f(Dual::from(x)).re) / t;
                assert!(
                    (exact.du - forward).abs() <= 1e-6,
                    "at {x} along {dx}: {} exact, {forward} forward",
                    exact.du
                );
                assert_eq!(exact.re.to_bits(), f(Dual::from(x)).re.to_bits());
            }
        };
        check(&|x| Scalar::max(x, 1.0), 1.0);
        check(&|x| Scalar::min(x, 1.0), 1.0);
        check(&|x| Scalar::clamp_safe(x, -1.0, 1.0), -1.0);
        check(&|x| Scalar::clamp_safe(x, -1.0, 1.0), 1.0);
        // Bounds that move with x at half its rate, tying with it at -1 and 1.
        check(&|x| x.clamp_safe_to(x * 0.5 - 0.5, x * 0.5 + 0.5), 1.0);
        check(&|x| x.clamp_safe_to(x * 0.5 - 0.5, x * 0.5 + 0.5), -1.0);
        check(&|x| x.max_of(x * 0.5 + 0.5), 1.0);
        check(&|x| x.abs(), 0.0);
        check(&|x| x.copysign(-1.0), 0.0);
        check(&|x| x.hypot(x * 3.0), 0.0);
        check(&|x| x.norm(x * -3.0), 0.0);
        assert_eq!(Dual::new(0.0, -1.0).sign_ahead(), -1.0);
        assert_eq!(Dual::new(0.0, 0.0).sign_ahead(), 0.0);
        assert_eq!(Dual::new(-1.0, 5.0).sign_ahead(), -1.0);
        assert!(Dual::new(f64::NAN, 5.0).sign_ahead().is_nan());
    }
}
