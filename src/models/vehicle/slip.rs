//! Wheel kinematics and slip (Wideberg eqs 1.9–1.10, re-derived, plus the longitudinal slip
//! the paper leaves implicit), regularised for low speed and stand-still.
//!
//! The contact point of wheel `j` sits at `(x_j, y_j)` from the CG; its velocity in the body
//! frame is `(vx - y_j r, vy + x_j r)`, and in the frame of the wheel, steered by `delta_j`,
//!
//! ```text
//! vx_w = (vx - y_j r) cos(delta_j) + (vy + x_j r) sin(delta_j)
//! vy_w = -(vx - y_j r) sin(delta_j) + (vy + x_j r) cos(delta_j)
//! ```
//!
//! The slip angle of `docs/vehicle.md` §5, `alpha = delta - atan2(vy + x r, vx - y r)`, equals
//! `-atan(vy_w / vx_w)` whenever the wheel rolls forwards; it is evaluated as
//!
//! ```text
//! alpha = -atan(vy_w / max(|vx_w|, v_eps_alpha))
//! kappa = (Rw omega - vx_w) / max(|vx_w|, v_eps_kappa)
//! ```
//!
//! Above the floors these are the textbook slips. Below them the tyre becomes a stiff
//! viscous element (force proportional to the sliding velocity), which removes the
//! division by zero and the singular stiffness at stand-still; the `|vx_w|` also keeps the
//! forces opposing the sliding velocity when rolling backwards. The floors are chosen so
//! that the fastest mode, a wheel's spin against its tyre at the floor speed,
//! `Rw^2 K_kappa / (Jw v_eps_kappa)`, stays inside the stability region of RK4 at the
//! 1 ms step of Co-Simulation (see `docs/vehicle.md`).
//!
//! Derivatives (`docs/vehicle.md`, "Derivatives at the non-smooth points"): the floor
//! `max(|vx_w|, v_eps)` passes the derivative of `|vx_w|` where `|vx_w| > v_eps` and zero
//! below, where the floor is active (the viscous branch); at the floor itself, the forward
//! one-sided derivative along the seed (that of `|vx_w|` where the seed raises it, zero
//! where it lowers it); the kink of `|vx_w|` at zero lies below the floor, so its
//! derivative there is never used.

use super::params::{Geometry, VehicleParams};
use crate::models::dual::{Over, Scalar};

/// Velocities and slips of the four wheels, order fl, fr, rl, rr.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WheelSlip<S = f64> {
    /// Contact-point speed along the wheel heading [m/s].
    pub vx_w: [S; 4],
    /// Contact-point speed across the wheel heading [m/s].
    pub vy_w: [S; 4],
    /// Slip angle [rad].
    pub alpha: [S; 4],
    /// Longitudinal slip [1].
    pub kappa: [S; 4],
}

/// The slips of all four wheels from the body motion, the steer angles (`sin_cos` of
/// each) and the spin speeds.
pub fn wheel_slip<P: Scalar, S: Over<P>>(
    params: &VehicleParams<P>,
    geometry: &Geometry<P>,
    (vx, vy, r): (S, S, S),
    steer: &[(S, S); 4],
    omega: &[S; 4],
) -> WheelSlip<S> {
    let mut s = WheelSlip::default();
    for j in 0..4 {
        let u = vx - r * geometry.y[j];
        let v = vy + r * geometry.x[j];
        let (sin_d, cos_d) = steer[j];
        let vx_w = u * cos_d + v * sin_d;
        let vy_w = v * cos_d - u * sin_d;
        s.vx_w[j] = vx_w;
        s.vy_w[j] = vy_w;
        s.alpha[j] = -(vy_w / vx_w.abs().max_of(params.v_eps_alpha)).atan();
        s.kappa[j] = (omega[j] * params.rw - vx_w) / vx_w.abs().max_of(params.v_eps_kappa);
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_the_design_definition_above_the_floor() {
        let p = VehicleParams::default();
        let g = p.geometry();
        let (vx, vy, r) = (20.0, 0.7, 0.3);
        let delta = [0.05, 0.04, -0.01, 0.02];
        let omega = [65.0, 64.0, 66.0, 64.5];
        let s = wheel_slip(&p, &g, (vx, vy, r), &delta.map(f64::sin_cos), &omega);
        for j in 0..4 {
            let design = delta[j] - (vy + g.x[j] * r).atan2(vx - g.y[j] * r);
            assert!((s.alpha[j] - design).abs() < 1e-14, "wheel {j}");
            let speed = (vx - g.y[j] * r).hypot(vy + g.x[j] * r);
            assert!((s.vx_w[j].hypot(s.vy_w[j]) - speed).abs() < 1e-12);
            assert!((s.kappa[j] - (p.rw * omega[j] - s.vx_w[j]) / s.vx_w[j]).abs() < 1e-14);
        }
    }

    #[test]
    fn finite_at_stand_still_and_signs_oppose_sliding() {
        let p = VehicleParams::default();
        let g = p.geometry();
        let s = wheel_slip(&p, &g, (0.0, 0.0, 0.0), &[0.5f64.sin_cos(); 4], &[0.0; 4]);
        assert!(s.alpha.iter().chain(&s.kappa).all(|v| *v == 0.0));
        // Sliding sideways to the left at stand-still: negative slip (force to the right).
        let s = wheel_slip(&p, &g, (0.0, 0.2, 0.0), &[(0.0, 1.0); 4], &[0.0; 4]);
        assert!(s.alpha.iter().all(|a| *a < 0.0 && a.is_finite()));
        // Reversing with the wheels rolling: no longitudinal slip, and lateral sliding to
        // the left still gives a force to the right.
        let s = wheel_slip(
            &p,
            &g,
            (-5.0, 0.3, 0.0),
            &[(0.0, 1.0); 4],
            &[-5.0 / p.rw; 4],
        );
        assert!(s.kappa.iter().all(|k| k.abs() < 1e-15));
        assert!(s.alpha.iter().all(|a| *a < 0.0));
    }
}
