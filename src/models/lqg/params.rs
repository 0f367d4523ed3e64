//! Parameters of the LQG controller: the plant it is designed for, the sample time, the
//! sensor model and the LQR / Kalman weights. `docs/lqg.md` explains each weight.

use crate::models::steer_by_wire::SbwParams;

/// Cost weights of the LQR and noise intensities of the Kalman filter.
///
/// LQR stage cost (per sample, `xi` the integral of the tracking error):
///
/// ```text
/// J = sum_k  q_track (theta2 - theta1)^2 + q_track_rate (omega2 - omega1)^2
///          + q_integral xi^2 + q_feel e_feel^2 + r_u1 u1^2 + r_u2 u2^2
/// e_feel = Kt1 i1 + g Kt2 i2 + feel_damping omega1,   g = n / (eta Q)
/// ```
///
/// `g` follows from the plant ([`LqgParams::feel_gain`]): the road-wheel motor holds
/// `eta T_ext / n` of the road's torque, so `g` makes the driver feel `T_ext / Q`.
///
/// Kalman filter: `T_hum` and `T_ext` are random walks whose increments over one sample
/// have variances `w_hum^2 Ts` and `w_ext^2 Ts`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LqgWeights {
    /// On `(theta2 - theta1)^2` [1/rad^2].
    pub q_track: f64,
    /// On `(omega2 - omega1)^2` [s^2/rad^2].
    pub q_track_rate: f64,
    /// On the integral of the tracking error squared [1/(rad s)^2].
    pub q_integral: f64,
    /// On the feel error squared [1/(N m)^2].
    pub q_feel: f64,
    /// Extra viscous feel at the hand wheel [N m s/rad].
    pub feel_damping: f64,
    /// On `u1^2` [1/V^2].
    pub r_u1: f64,
    /// On `u2^2` [1/V^2].
    pub r_u2: f64,
    /// Random-walk intensity of the driver torque `T_hum` [N m/sqrt(s)].
    pub w_hum: f64,
    /// Random-walk intensity of the kingpin torque `T_ext` [N m/sqrt(s)].
    pub w_ext: f64,
}

impl Default for LqgWeights {
    fn default() -> Self {
        Self {
            q_track: 4.0e3,
            q_track_rate: 0.4,
            q_integral: 1.0e5,
            q_feel: 100.0,
            feel_damping: 0.2,
            r_u1: 0.4,
            r_u2: 0.4,
            w_hum: 5.0,
            w_ext: 10.0,
        }
    }
}

/// Everything the controller needs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LqgParams {
    /// The plant the controller is designed for (same names and defaults as `SteerByWire`).
    pub plant: SbwParams,
    /// Sample time [s].
    pub ts: f64,
    /// Standard deviation of each angle sensor's noise [rad]; 0 gives exact measurements.
    pub sigma_theta: f64,
    /// Seed of the sensor noise.
    pub seed: u64,
    /// `true`: LQR on the Kalman estimate (LQG); `false`: the same LQR on raw measurements.
    pub use_kalman: bool,
    pub weights: LqgWeights,
}

impl Default for LqgParams {
    fn default() -> Self {
        Self {
            plant: SbwParams::default(),
            ts: 1e-3,
            sigma_theta: 1e-3,
            seed: 1,
            use_kalman: true,
            weights: LqgWeights::default(),
        }
    }
}

/// The smallest sensor standard deviation the Kalman filter is designed with [rad], so that
/// a noise-free sensor (`sigma_theta = 0`) still gives a well-posed filter DARE.
pub const SIGMA_DESIGN_FLOOR: f64 = 1e-6;

impl LqgParams {
    /// Checks ranges; the message names the first bad parameter and its value.
    pub fn validate(&self) -> Result<(), String> {
        self.plant.validate()?;
        let w = &self.weights;
        let positive = [
            ("Ts", self.ts),
            ("r_u1", w.r_u1),
            ("r_u2", w.r_u2),
            ("w_hum", w.w_hum),
            ("w_ext", w.w_ext),
        ];
        let non_negative = [
            ("sigma_theta", self.sigma_theta),
            ("q_track", w.q_track),
            ("q_track_rate", w.q_track_rate),
            ("q_integral", w.q_integral),
            ("q_feel", w.q_feel),
            ("feel_damping", w.feel_damping),
        ];
        crate::models::checks::all_positive(&positive)?;
        crate::models::checks::all_non_negative(&non_negative)?;
        if self.ts > 0.1 {
            return Err(format!("Ts = {} must be <= 0.1 s", self.ts));
        }
        if w.q_track == 0.0 && w.q_integral == 0.0 {
            return Err("q_track and q_integral must not both be 0".to_string());
        }
        Ok(())
    }

    /// Scale `g = n / (eta Q)` of the road-wheel motor torque reproduced at the hand wheel:
    /// in a steady state the motor holds `K2 theta2 - eta T_ext / n`, so the driver holds
    /// `g K2 theta2 - T_ext / Q`, Table 4.1's feel ratio on the road's torque [1].
    pub fn feel_gain(&self) -> f64 {
        self.plant.n / (self.plant.eta * self.plant.q)
    }

    /// The sensor standard deviation the Kalman filter is designed with.
    pub fn sigma_design(&self) -> f64 {
        self.sigma_theta.max(SIGMA_DESIGN_FLOOR)
    }
}
