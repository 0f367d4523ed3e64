//! Forward-mode automatic differentiation: the scalar a model's equations are written over.
//!
//! A model written once over `S: Scalar` runs on `f64` (simulation: the generic code
//! monomorphizes to the same machine code as plain `f64` arithmetic) and on [`Dual`]
//! (`a + b ε` with `ε² = 0`): evaluating `f(x + ε v)` gives `f(x) + ε J(x) v`, the
//! directional derivative `J v` exactly (to rounding), in one pass and without a step size.
//! The rules are the chain rule of each operation; a clamp that is active passes a zero
//! derivative (the one-sided derivative of the saturated branch).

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
    /// `self` limited to `[lo, hi]` as [`ClampSafe::clamp_safe`]; the derivative is zero
    /// where the limit is active.
    fn clamp_safe(self, lo: f64, hi: f64) -> Self;
}

impl Scalar for f64 {
    #[inline(always)]
    fn value(self) -> f64 {
        self
    }
    #[inline(always)]
    fn clamp_safe(self, lo: f64, hi: f64) -> Self {
        ClampSafe::clamp_safe(self, lo, hi)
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
    fn clamp_safe(self, lo: f64, hi: f64) -> Self {
        let re = ClampSafe::clamp_safe(self.re, lo, hi);
        let du = if re == self.re { self.du } else { 0.0 };
        Self {
            re,
            du: if re.is_nan() { f64::NAN } else { du },
        }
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
}
