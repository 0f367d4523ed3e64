//! Wheel spin dynamics (`docs/vehicle.md` §3, "Wheels"; the paper treats the wheel
//! speeds as given):
//!
//! ```text
//! Jw domega/dt = T_drive + T_brake - Rw Fx - f_r Fz Rw tanh(omega / omega_eps)
//! ```
//!
//! The input torque `T` of a wheel is a drive torque when positive and a brake torque when
//! negative. A brake is friction: it opposes the wheel's rotation and cannot spin it
//! backwards, `T_brake = -|T| tanh(omega / omega_eps)`, so a locked wheel stays locked
//! (sliding) instead of reversing, and brakes hold a car at rest. Rolling resistance is the
//! same kind of moment, proportional to the load. The `tanh` regularises the Coulomb
//! friction below `omega_eps`; its slope `|T| / (Jw omega_eps)` is the fastest rate it adds,
//! kept inside the stability region of RK4 at 1 ms for brake torques up to about
//! 3000 N m per wheel (see `docs/vehicle.md`). Reverse driving is not modelled.
//!
//! Derivatives (`docs/vehicle.md`, "Derivatives at the non-smooth points"): at `T = 0` the
//! branch the seed goes into ([`Scalar::sign_ahead`]): the drive branch, `d/dT = 1`, where it
//! raises `T` or leaves it, the brake branch where it lowers it; `max(Fz, 0)` passes the
//! load's derivative where the wheel touches the road, and where `Fz = 0` its forward
//! one-sided derivative.

use super::params::VehicleParams;
use crate::models::dual::{Over, Scalar};

/// Net torque on one wheel [N m] other than the tyre's `-Rw Fx`: drive or brake torque
/// `torque`, and rolling resistance at load `fz`, at spin speed `omega`.
pub fn wheel_torque<P: Scalar, S: Over<P>>(
    params: &VehicleParams<P>,
    torque: S,
    omega: S,
    fz: S,
) -> S {
    let friction_sign = (omega / params.omega_eps).tanh();
    let applied = if torque.sign_ahead() >= 0.0 {
        torque
    } else {
        torque * friction_sign
    };
    applied - fz.max(0.0) * params.f_roll * params.rw * friction_sign
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn brakes_oppose_rotation_and_drive_does_not_care() {
        let p = VehicleParams::default();
        assert_eq!(wheel_torque(&p, 100.0, 0.0, 0.0), 100.0);
        assert!((wheel_torque(&p, -800.0, 60.0, 0.0) + 800.0).abs() < 1e-9);
        assert!((wheel_torque(&p, -800.0, -60.0, 0.0) - 800.0).abs() < 1e-9);
        assert_eq!(wheel_torque(&p, -800.0, 0.0, 4000.0), 0.0);
        // Rolling resistance f_r Fz Rw against the rotation.
        let rr = wheel_torque(&p, 0.0, 60.0, 4000.0);
        assert!((rr + 0.013 * 4000.0 * 0.31).abs() < 1e-9);
    }
}
