//! Arithmetic that never panics on what a host can make the states become: `f64::clamp`
//! panics when a bound is NaN or the bounds cross, which a bound computed from states (a
//! wheel load from a pitch of 1e308) can be. [`ClampSafe::clamp_safe`] returns NaN instead,
//! which the integrator's stage check turns into `fmi2Discard`.

/// A clamp that propagates NaN instead of panicking.
pub trait ClampSafe {
    /// `self` limited to `[lo, hi]`, bit for bit as `f64::clamp` where that is defined; NaN
    /// when `self` or a bound is NaN or `lo > hi`.
    fn clamp_safe(self, lo: f64, hi: f64) -> f64;
}

impl ClampSafe for f64 {
    fn clamp_safe(self, lo: f64, hi: f64) -> f64 {
        if self.is_nan() || lo.is_nan() || hi.is_nan() || lo > hi {
            f64::NAN
        } else if self < lo {
            lo
        } else if self > hi {
            hi
        } else {
            self
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn agrees_with_clamp_and_never_panics() {
        for x in [-2.0, -0.0, 0.0, 0.5, 3.0, f64::INFINITY, f64::NEG_INFINITY] {
            assert_eq!(
                x.clamp_safe(-1.0, 1.0).to_bits(),
                x.clamp(-1.0, 1.0).to_bits()
            );
        }
        assert!(f64::NAN.clamp_safe(-1.0, 1.0).is_nan());
        assert!(0.5.clamp_safe(f64::NAN, 1.0).is_nan());
        assert!(0.5.clamp_safe(-1.0, f64::NAN).is_nan());
        assert!(0.5.clamp_safe(1.0, -1.0).is_nan());
    }
}
