//! LQG controller of the steer-by-wire plant (thesis chapter 4, figures 3.12 and 4.5–4.10):
//! exact ZOH discretisation of [`SteerByWire::linear_system`], an LQR from the discrete
//! algebraic Riccati equation, a steady-state Kalman filter from the dual equation, a seeded
//! Gaussian sensor model, and the controller that runs them every `Ts`. Everything is
//! computed here in Rust (nalgebra); nothing is hard-coded. `docs/lqg.md` has the full
//! derivation and every interpretation of the thesis excerpt.
//!
//! Plant (SteerByWire architecture), `x = [theta1, omega1, theta2, omega2, i1, i2]`,
//! inputs `u1, u2` (controlled) and `T_hum, T_ext` (unknown to the controller), measured
//! `y = [theta1, theta2] + v`. Both angles are at pinion scale (`theta2 = n delta_f`), so
//! "the road wheel follows the driver" is `theta2 -> theta1`.
//!
//! Goals and cost. The LQR state is `[x; xi]`, `xi_{k+1} = xi_k + Ts (theta2 - theta1)_k`
//! (integral action: no steady tracking error under constant torques or model error). Per
//! sample it minimises
//!
//! ```text
//! q_track (theta2 - theta1)^2 + q_track_rate (omega2 - omega1)^2 + q_integral xi^2
//!   + q_feel (Kt1 i1 + g Kt2 i2 + b_feel omega1)^2 + r_u1 u1^2 + r_u2 u2^2
//! ```
//!
//! The feel term makes the feedback motor reproduce the road-wheel motor's torque, scaled
//! by `g = n / (eta Q)` and with a viscous `b_feel = feel_damping`: `T_m1 = -g T_m2 -
//! b_feel omega1`. In a steady state the road motor holds `T_m2 = K2 theta2 - eta T_ext / n`
//! (the kingpin torque reaches the pinion through the linkage's ratio `n` and efficiency
//! `eta`), so the driver holds `T_hum = g K2 theta2 - T_ext / Q`: the road's torque at
//! Table 4.1's feel ratio `Q`, plus the linkage's own centring scaled by `g`. `T_ext` thus reaches the driver through the
//! estimated actuator current, with no measurement of it; the Kalman filter also estimates
//! `T_ext` itself (`t_ext_hat`).
//!
//! Kalman filter. The estimator state is `[x; T_hum; T_ext]`, the two torques random walks
//! (`Q_w = Ts diag(w_hum^2, w_ext^2)`), the sensor noise white with `R_v = sigma^2 I`.
//! `use_kalman = false` applies the same `K` to the raw measurements: angles as measured,
//! speeds by backward differences, currents from an armature model (see [`LqgController`]).
//!
//! `Mechanical` architecture: the motors act on nothing, so the design has `K = 0` and the
//! controller is a pure estimator (its filter designed on the column model), `u1 = u2 = 0`.
//!
//! Files: `params` (parameters, weights), `design` (ZOH, models, gains, poles), `riccati`
//! (structured doubling DARE solver), `eigen` (eigenvalues for the poles), `sensor`
//! (xoshiro256** + Box–Muller), `controller` (the per-sample step, allocation-free),
//! `report` (plain JSON of every matrix for comparison with SciPy).
//!
//! [`SteerByWire::linear_system`]: crate::models::steer_by_wire::SteerByWire::linear_system

mod controller;
mod design;
mod eigen;
mod params;
mod report;
mod riccati;
mod sensor;
#[cfg(test)]
mod tests;

pub use controller::{LqgController, LqgOutput};
pub use design::{
    CurrentModel, D_EXT, D_HUM, LqgDesign, NE, NR, NU, NW, NX, NY, XI, current_models,
    performance_outputs, spectral_radius, zoh,
};
pub use eigen::eigenvalues;
pub use params::{LqgParams, LqgWeights, SIGMA_DESIGN_FLOOR};
pub use report::design_report;
pub use riccati::{DareSolution, relative_residual, solve_dare};
pub use sensor::{Xoshiro256, measure};
