//! Fixed-step integrators over a plain ODE trait, used by the Co-Simulation loop
//! (`fmi::co_simulation`) and by tests.
//!
//! The classical fourth-order Runge–Kutta method (Hairer, Nørsett, Wanner, *Solving Ordinary
//! Differential Equations I*, table 1.2) with all work vectors allocated once, so a step
//! allocates nothing.
//!
//! A state whose magnitude falls below [`FLUSH_TO_ZERO`] at the end of a step becomes a zero
//! of its sign: a decaying state (a car coasting to a stop and left parked) would otherwise
//! reach the subnormal range after about an hour of simulated time, where every arithmetic
//! operation on it is many times slower (measured: a Vehicle4WS step about 6x). No physical
//! quantity of the models is meaningful at that size.

/// A system of first-order ordinary differential equations `dx/dt = f(t, x)`.
///
/// `derivatives` takes `&mut self` so that an implementation may cache intermediate values
/// (tyre forces, loads) computed on the way to `dx`.
pub trait Ode {
    /// Number of states.
    fn dimension(&self) -> usize;
    /// Writes `f(t, x)` into `dx`; both slices have length `dimension()`.
    fn derivatives(&mut self, t: f64, x: &[f64], dx: &mut [f64]);
}

/// States smaller in magnitude than this at the end of a step are set to zero (of their sign).
pub const FLUSH_TO_ZERO: f64 = 1e-200;

/// Why a step could not be completed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StepError {
    /// A stage, a stage derivative or the result held a NaN or an infinity.
    NonFinite,
}

/// Classical RK4 with pre-allocated stage vectors.
#[derive(Debug, Clone)]
pub struct Rk4 {
    k1: Vec<f64>,
    k2: Vec<f64>,
    k3: Vec<f64>,
    k4: Vec<f64>,
    stage: Vec<f64>,
}

impl Rk4 {
    /// Work space for systems of `dimension` states.
    pub fn new(dimension: usize) -> Self {
        Self {
            k1: vec![0.0; dimension],
            k2: vec![0.0; dimension],
            k3: vec![0.0; dimension],
            k4: vec![0.0; dimension],
            stage: vec![0.0; dimension],
        }
    }

    /// Advances `x` from `t` to `t + h` in place. Every stage point is checked before the
    /// model is evaluated there and every stage derivative after, so a model is never asked
    /// for derivatives at a non-finite state. On error `x` is left unchanged.
    pub fn step<O: Ode + ?Sized>(
        &mut self,
        ode: &mut O,
        t: f64,
        h: f64,
        x: &mut [f64],
    ) -> Result<(), StepError> {
        let n = x.len();
        debug_assert_eq!(n, ode.dimension());
        debug_assert_eq!(n, self.k1.len());
        finite(x)?;
        ode.derivatives(t, x, &mut self.k1);
        finite(&self.k1)?;
        axpy(&mut self.stage, x, 0.5 * h, &self.k1);
        finite(&self.stage)?;
        ode.derivatives(t + 0.5 * h, &self.stage, &mut self.k2);
        finite(&self.k2)?;
        axpy(&mut self.stage, x, 0.5 * h, &self.k2);
        finite(&self.stage)?;
        ode.derivatives(t + 0.5 * h, &self.stage, &mut self.k3);
        finite(&self.k3)?;
        axpy(&mut self.stage, x, h, &self.k3);
        finite(&self.stage)?;
        ode.derivatives(t + h, &self.stage, &mut self.k4);
        finite(&self.k4)?;
        for (i, s) in self.stage.iter_mut().enumerate() {
            let next =
                x[i] + h / 6.0 * (self.k1[i] + 2.0 * self.k2[i] + 2.0 * self.k3[i] + self.k4[i]);
            *s = if next.abs() < FLUSH_TO_ZERO {
                0.0_f64.copysign(next)
            } else {
                next
            };
        }
        finite(&self.stage)?;
        x.copy_from_slice(&self.stage);
        Ok(())
    }

    /// Integrates from `t0` over `duration` in equal sub-steps no longer than `max_step`.
    /// Returns the time reached: `t0 + duration` on success, or the end of the last good
    /// sub-step together with the error.
    pub fn integrate<O: Ode + ?Sized>(
        &mut self,
        ode: &mut O,
        t0: f64,
        duration: f64,
        max_step: f64,
        x: &mut [f64],
    ) -> Result<f64, (f64, StepError)> {
        let steps = substep_count(duration, max_step);
        let h = duration / steps as f64;
        let mut t = t0;
        for k in 0..steps {
            self.step(ode, t, h, x).map_err(|e| (t, e))?;
            t = if k + 1 == steps {
                t0 + duration
            } else {
                t0 + (k + 1) as f64 * h
            };
        }
        Ok(t)
    }
}

/// Number of equal sub-steps of at most `max_step` covering `duration` (at least one).
/// A step within one part in 10^9 of a multiple of `max_step` is not split further.
pub fn substep_count(duration: f64, max_step: f64) -> usize {
    let ratio = duration / max_step;
    let n = (ratio * (1.0 - 1e-9)).ceil();
    if n.is_finite() && n >= 1.0 {
        n as usize
    } else {
        1
    }
}

/// `Err(NonFinite)` unless every element is finite.
fn finite(v: &[f64]) -> Result<(), StepError> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(StepError::NonFinite)
    }
}

/// `out = x + a * k`
fn axpy(out: &mut [f64], x: &[f64], a: f64, k: &[f64]) {
    for ((o, xi), ki) in out.iter_mut().zip(x).zip(k) {
        *o = xi + a * ki;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// dx/dt = lambda x, exact solution exp(lambda t).
    struct Decay(f64);

    impl Ode for Decay {
        fn dimension(&self) -> usize {
            1
        }
        fn derivatives(&mut self, _t: f64, x: &[f64], dx: &mut [f64]) {
            dx[0] = self.0 * x[0];
        }
    }

    #[test]
    fn rk4_is_fourth_order() {
        let error = |h: f64| {
            let mut x = [1.0];
            let mut rk = Rk4::new(1);
            rk.integrate(&mut Decay(-2.0), 0.0, 1.0, h, &mut x).unwrap();
            (x[0] - (-2.0f64).exp()).abs()
        };
        let ratio = error(0.02) / error(0.01);
        assert!((ratio - 16.0).abs() < 1.0, "error ratio {ratio}");
    }

    #[test]
    fn a_decaying_state_reaches_zero_instead_of_the_subnormal_range() {
        for start in [1.0, -1.0] {
            let mut rk = Rk4::new(1);
            let mut x = [start];
            let mut smallest_nonzero = f64::INFINITY;
            let mut first_zero = None;
            for k in 0..2_000 {
                rk.step(&mut Decay(-1.0), f64::from(k), 1.0, &mut x)
                    .unwrap();
                if x[0] != 0.0 {
                    smallest_nonzero = smallest_nonzero.min(x[0].abs());
                } else if first_zero.is_none() {
                    first_zero = Some(x[0]);
                }
            }
            assert_eq!(x[0], 0.0);
            assert_eq!(first_zero.map(f64::is_sign_negative), Some(start < 0.0));
            assert!(smallest_nonzero >= FLUSH_TO_ZERO, "{smallest_nonzero}");
        }
    }

    #[test]
    fn substeps_cover_the_step() {
        assert_eq!(substep_count(0.01, 0.001), 10);
        assert_eq!(substep_count(0.0105, 0.001), 11);
        assert_eq!(substep_count(0.0005, 0.001), 1);
        assert_eq!(substep_count(1e-3 * 3.0, 1e-3), 3);
    }

    /// A model that overflows inside a step is never evaluated at the overflowed stage.
    #[test]
    fn no_stage_is_evaluated_at_a_non_finite_state() {
        struct Explode;
        impl Ode for Explode {
            fn dimension(&self) -> usize {
                1
            }
            fn derivatives(&mut self, _t: f64, x: &[f64], dx: &mut [f64]) {
                assert!(x[0].is_finite(), "evaluated at {}", x[0]);
                dx[0] = 1e300 * x[0];
            }
        }
        let mut x = [1e10];
        let mut rk = Rk4::new(1);
        assert_eq!(
            rk.step(&mut Explode, 0.0, 1.0, &mut x),
            Err(StepError::NonFinite)
        );
        assert_eq!(x, [1e10]);
    }

    #[test]
    fn non_finite_leaves_state_and_reports_time() {
        struct Blow;
        impl Ode for Blow {
            fn dimension(&self) -> usize {
                1
            }
            fn derivatives(&mut self, t: f64, _x: &[f64], dx: &mut [f64]) {
                dx[0] = if t > 0.25 { f64::NAN } else { 1.0 };
            }
        }
        let mut x = [0.0];
        let mut rk = Rk4::new(1);
        let (t, err) = rk.integrate(&mut Blow, 0.0, 1.0, 0.1, &mut x).unwrap_err();
        assert_eq!(err, StepError::NonFinite);
        assert!((t - 0.2).abs() < 1e-12);
        assert!((x[0] - 0.2).abs() < 1e-12);
    }
}
