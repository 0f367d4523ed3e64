//! The running controller: one call of [`LqgController::step`] per sample `Ts`.
//!
//! With the Kalman filter (`use_kalman = true`), at sample k:
//!
//! ```text
//! y_k     = [theta1, theta2]_true + sigma n_k                  (sensor model)
//! xe_k|k  = xe_k|k-1 + M (y_k - Ce xe_k|k-1)                   (measurement update)
//! u_k     = sat(-K [x_k|k; xi_k])                               (LQR, |u| <= u_max)
//! xi_k+1  = xi_k + Ts (theta2_k|k - theta1_k|k)   unless u_k saturated (anti-windup)
//! xe_k+1|k = Ae xe_k|k + Be u_k                                 (prediction, applied u)
//! ```
//!
//! On raw measurements (`use_kalman = false`) the same `K` acts on
//! `[y1, (y1 - y1_prev)/Ts, y2, (y2 - y2_prev)/Ts, i1_model, i2_model]`: angles as
//! measured, speeds by backward differences of the measurements (zero at the first sample),
//! currents from the armature model `i_{k+1} = a i_k + b (u_k - Ke omega_k)` driven by the
//! applied voltage and the differenced speed, since no current is measured. No torque is
//! estimated in this mode (`t_hum_hat = t_ext_hat = 0`); the integral uses `y2 - y1`.
//!
//! The `*_hat` outputs are always the state the LQR acted on. A step allocates nothing.

use super::design::{CurrentModel, D_EXT, D_HUM, LqgDesign, NE, NR, NX, NY, XI, current_models};
use super::params::LqgParams;
use super::sensor::{Xoshiro256, measure};
use crate::models::memory::MemoryVisitor;
use crate::models::numeric::ClampSafe;
use crate::models::steer_by_wire::{Architecture, I1, I2, OMEGA1, OMEGA2, THETA1, THETA2};
use nalgebra::{SVector, Vector2};

/// What the controller puts out at each sample.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LqgOutput {
    /// Motor voltages after the `u_max` clip [V].
    pub u1: f64,
    pub u2: f64,
    /// The sensor outputs [rad].
    pub theta1_meas: f64,
    pub theta2_meas: f64,
    /// The state the LQR acted on [rad, rad/s].
    pub theta1_hat: f64,
    pub omega1_hat: f64,
    pub theta2_hat: f64,
    pub omega2_hat: f64,
    /// Estimated driver and kingpin torques (Kalman mode; 0 on raw measurements) [N m].
    pub t_hum_hat: f64,
    pub t_ext_hat: f64,
}

/// The LQG controller with its sensor model and memory.
#[derive(Debug, Clone, PartialEq)]
pub struct LqgController {
    pub design: LqgDesign,
    /// The estimate `[x; T_hum; T_ext]` the LQR used at the last sample.
    pub estimate: SVector<f64, NE>,
    /// The sensor-noise generator.
    pub rng: Xoshiro256,
    /// Kalman prior for the next sample.
    prior: SVector<f64, NE>,
    /// Integral of the tracking error [rad s].
    integral: f64,
    /// Raw mode: the previous measurement, if any, and the modelled currents.
    previous: Option<Vector2<f64>>,
    currents: Vector2<f64>,
    current_models: [CurrentModel; 2],
}

impl LqgController {
    /// A controller at rest (zero estimate, zero integral) with the noise seeded by
    /// `design.params.seed`.
    pub fn new(design: LqgDesign) -> Self {
        let current_models = current_models(&design.params);
        Self {
            rng: Xoshiro256::new(design.params.seed),
            design,
            estimate: SVector::zeros(),
            prior: SVector::zeros(),
            integral: 0.0,
            previous: None,
            currents: Vector2::zeros(),
            current_models,
        }
    }

    /// Designs and builds a controller in one call.
    pub fn from_params(params: &LqgParams) -> Result<Self, String> {
        LqgDesign::new(params).map(Self::new)
    }

    /// Back to the state of [`LqgController::new`] (same design, noise re-seeded).
    pub fn reset(&mut self) {
        *self = Self::new(self.design.clone());
    }

    /// One sample: measure the true angles, estimate, and compute the voltages.
    pub fn step(&mut self, theta1_true: f64, theta2_true: f64) -> LqgOutput {
        let p = self.design.params;
        let (y1, y2) = measure(&mut self.rng, p.sigma_theta, theta1_true, theta2_true);
        let y = Vector2::new(y1, y2);
        self.estimate = if p.use_kalman {
            self.prior + self.design.m * (y - self.design.c_e * self.prior)
        } else {
            self.raw_estimate(&y)
        };
        let (u, saturated) = self.control();
        if !saturated && p.plant.architecture == Architecture::SteerByWire {
            self.integral += p.ts * (self.estimate[THETA2] - self.estimate[THETA1]);
        }
        if p.use_kalman {
            self.prior = self.design.a_e * self.estimate + self.design.b_e * u;
        } else {
            self.advance_raw(&y, &u);
        }
        self.output(&u, &y)
    }

    /// The raw-measurement state: measured angles, differenced speeds, modelled currents.
    fn raw_estimate(&self, y: &Vector2<f64>) -> SVector<f64, NE> {
        let speed = match self.previous {
            Some(prev) => (y - prev) / self.design.params.ts,
            None => Vector2::zeros(),
        };
        let mut x = SVector::<f64, NE>::zeros();
        x[THETA1] = y[0];
        x[OMEGA1] = speed[0];
        x[THETA2] = y[1];
        x[OMEGA2] = speed[1];
        x[I1] = self.currents[0];
        x[I2] = self.currents[1];
        x
    }

    /// Advances the raw mode's memory: previous measurement and the current models.
    fn advance_raw(&mut self, y: &Vector2<f64>, u: &Vector2<f64>) {
        let omega = [self.estimate[OMEGA1], self.estimate[OMEGA2]];
        for k in 0..NY {
            let m = self.current_models[k];
            self.currents[k] = m.decay * self.currents[k] + m.gain * (u[k] - m.ke * omega[k]);
        }
        self.previous = Some(*y);
    }

    /// `u = sat(-K [x; xi])` and whether either voltage hit the limit.
    fn control(&self) -> (Vector2<f64>, bool) {
        let mut xr = SVector::<f64, NR>::zeros();
        xr.fixed_rows_mut::<NX>(0)
            .copy_from(&self.estimate.fixed_rows::<NX>(0));
        xr[XI] = self.integral;
        let v = -(self.design.k * xr);
        let u_max = self.design.params.plant.u_max;
        let u = v.map(|x| x.clamp_safe(-u_max, u_max));
        (u, v.amax() > u_max)
    }

    fn output(&self, u: &Vector2<f64>, y: &Vector2<f64>) -> LqgOutput {
        let x = &self.estimate;
        LqgOutput {
            u1: u[0],
            u2: u[1],
            theta1_meas: y[0],
            theta2_meas: y[1],
            theta1_hat: x[THETA1],
            omega1_hat: x[OMEGA1],
            theta2_hat: x[THETA2],
            omega2_hat: x[OMEGA2],
            t_hum_hat: x[D_HUM],
            t_ext_hat: x[D_EXT],
        }
    }

    /// Visits the controller's memory: estimate, prior, integral, the raw mode's previous
    /// measurement and modelled currents, and the noise generator.
    pub fn visit_memory(&mut self, visitor: &mut dyn MemoryVisitor) {
        self.estimate.iter_mut().for_each(|x| visitor.real(x));
        self.prior.iter_mut().for_each(|x| visitor.real(x));
        visitor.real(&mut self.integral);
        let mut has_previous = self.previous.is_some();
        let mut previous = self.previous.unwrap_or_default();
        visitor.flag(&mut has_previous);
        previous.iter_mut().for_each(|x| visitor.real(x));
        self.previous = has_previous.then_some(previous);
        self.currents.iter_mut().for_each(|x| visitor.real(x));
        self.rng.visit_memory(visitor);
    }

    /// The integral of the tracking error [rad s].
    pub fn integral(&self) -> f64 {
        self.integral
    }
}
