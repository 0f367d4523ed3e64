//! Equations of motion of the body (Wideberg eqs 1.1–1.8, re-derived; `docs/vehicle.md` §3)
//! and the one-pass evaluation of everything the derivatives and the outputs need.
//!
//! With the tyre forces rotated into the body frame,
//! `Fxb_j = Fx_j cos d_j - Fy_j sin d_j`, `Fyb_j = Fx_j sin d_j + Fy_j cos d_j`:
//!
//! ```text
//! m (dvx/dt - vy r) = sum Fxb_j - F_aero,      F_aero = rho_air Cd A vx |vx| / 2   (1.1)
//! m (dvy/dt + vx r) = sum Fyb_j                                                  (1.2)
//! Iz dr/dt          = sum (x_j Fyb_j - y_j Fxb_j + Mz_j)                          (1.3)
//! I_roll d2phi/dt2  = ms h_r (ay cos phi + g sin phi) - K_roll phi - C_roll dphi/dt (1.4)
//! I_pitch d2th/dt2  = -ms h_p ax + ms g h_p th - K_pitch th - C_pitch dth/dt      (1.5)
//! dpsi/dt = r,  dX/dt = vx cos psi - vy sin psi,  dY/dt = vx sin psi + vy cos psi (1.6-1.8)
//! dax_lag/dt = (ax - ax_lag) / tau_acc,   day_lag/dt = (ay - ay_lag) / tau_acc
//! ```
//!
//! where `ax = dvx/dt - vy r`, `ay = dvy/dt + vx r` are the body-frame accelerations of the
//! CG (centripetal part included), `I_roll = Ix + ms h_r^2` and `I_pitch = Iy + ms h_p^2`
//! (the parameters `Ix`, `Iy` are about the sprung CG; the paper's 1.4–1.5 are about the
//! roll and pitch axes), `K_roll = K_roll_f + K_roll_r`, `C_roll = C_roll_f + C_roll_r`.
//! As in the paper, roll and pitch are driven by the planar motion but do not feed back into
//! it except through the wheel loads. Sums over the wheels are taken as
//! `(fl + fr) + (rl + rr)` so that a mirrored manoeuvre gives bit-for-bit mirrored results.
//!
//! Written once over the scalar (`models::dual`): the drag's `|vx|` has the forward
//! one-sided derivative at zero, where the product `vx |vx|` has derivative zero either way
//! (`docs/vehicle.md`, "Derivatives at the non-smooth points").

use super::VehicleInputs;
use super::kingpin::kingpin_torque_front;
use super::loads::{BodyAttitude, Loads, vertical_loads};
use super::params::{GRAVITY, Geometry, VehicleParams};
use super::slip::{WheelSlip, wheel_slip};
use super::state::{
    AX_LAG, AY_LAG, N_STATES, OMEGA, PITCH, PITCH_RATE, PSI, R, ROLL, ROLL_RATE, VX, VY, X, Y,
};
use super::wheel::wheel_torque;
use crate::models::dual::{Over, Scalar};
use crate::models::tyre::{AnyTyre, Tyre, TyreForces, TyreInput};

/// Everything computed from one state: slips, loads, tyre forces, accelerations.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Evaluation<S = f64> {
    /// Wheel velocities and slips.
    pub slip: WheelSlip<S>,
    /// Wheel loads.
    pub loads: Loads<S>,
    /// Tyre forces in the tyre frames.
    pub tyre: [TyreForces<S>; 4],
    /// Longitudinal acceleration of the CG in the body frame [m/s2].
    pub ax: S,
    /// Lateral acceleration of the CG in the body frame [m/s2].
    pub ay: S,
    /// Yaw moment about the CG [N m].
    pub yaw_moment: S,
    /// Net torque on each wheel [N m].
    pub wheel_torque: [S; 4],
    /// Moment about the front kingpins [N m].
    pub kingpin_torque: S,
}

/// `(a[0] + a[1]) + (a[2] + a[3])`: mirror-exact sum over the wheels.
fn sum4<S: Scalar>(a: [S; 4]) -> S {
    (a[0] + a[1]) + (a[2] + a[3])
}

/// Evaluates slips, loads and forces for state `x` and `inputs`; `steer` holds
/// `inputs.delta[j].sin_cos()`, computed once for the step by the caller. Over any
/// scalar: the one implementation of the equations.
pub fn evaluate<P: Scalar, S: Over<P>>(
    params: &VehicleParams<P>,
    geometry: &Geometry<P>,
    tyres: &[AnyTyre<P>; 4],
    inputs: &VehicleInputs<S>,
    steer: &[(S, S); 4],
    x: &[S],
) -> Evaluation<S> {
    let p = params;
    let g = geometry;
    let omega = [x[OMEGA[0]], x[OMEGA[1]], x[OMEGA[2]], x[OMEGA[3]]];
    let slip = wheel_slip(p, g, (x[VX], x[VY], x[R]), steer, &omega);
    let loads = vertical_loads(
        p,
        g,
        &BodyAttitude {
            roll: x[ROLL],
            roll_rate: x[ROLL_RATE],
            pitch: x[PITCH],
            pitch_rate: x[PITCH_RATE],
            ax_lag: x[AX_LAG],
            ay_lag: x[AY_LAG],
        },
    );

    let mut tyre = [TyreForces::default(); 4];
    let mut fxb = [S::default(); 4];
    let mut fyb = [S::default(); 4];
    let mut yaw = [S::default(); 4];
    let mut torque = [S::default(); 4];
    for j in 0..4 {
        let f = tyres[j].forces(&TyreInput {
            alpha: slip.alpha[j],
            kappa: slip.kappa[j],
            fz: loads.fz[j],
            mu: inputs.mu[j],
            vx_wheel: slip.vx_w[j],
        });
        let (sin_d, cos_d) = steer[j];
        fxb[j] = f.fx * cos_d - f.fy * sin_d;
        fyb[j] = f.fx * sin_d + f.fy * cos_d;
        yaw[j] = (fyb[j] * g.x[j] - fxb[j] * g.y[j]) + f.mz;
        torque[j] = wheel_torque(p, inputs.torque[j], omega[j], loads.fz[j]) - f.fx * p.rw;
        tyre[j] = f;
    }
    let vx = x[VX];
    let drag = vx * (p.rho_air * 0.5 * p.cd * p.frontal_area) * vx.abs();
    let fx = [tyre[0].fx, tyre[1].fx, tyre[2].fx, tyre[3].fx];
    let fy = [tyre[0].fy, tyre[1].fy, tyre[2].fy, tyre[3].fy];
    let mz = [tyre[0].mz, tyre[1].mz, tyre[2].mz, tyre[3].mz];
    Evaluation {
        slip,
        loads,
        tyre,
        ax: (sum4(fxb) - drag) / p.m,
        ay: sum4(fyb) / p.m,
        yaw_moment: sum4(yaw),
        wheel_torque: torque,
        kingpin_torque: kingpin_torque_front(p, &steer.map(|(s, _)| s), &fx, &fy, &loads.fz, &mz),
    }
}

/// Writes the state derivatives for state `x` and its evaluation `e` into `dx`.
pub fn derivatives<P: Scalar, S: Over<P>>(
    params: &VehicleParams<P>,
    geometry: &Geometry<P>,
    e: &Evaluation<S>,
    x: &[S],
    dx: &mut [S],
) {
    debug_assert_eq!(dx.len(), N_STATES);
    let p = params;
    let g = geometry;
    let (vx, vy, r) = (x[VX], x[VY], x[R]);
    let (roll, pitch) = (x[ROLL], x[PITCH]);
    let (sin_psi, cos_psi) = x[PSI].sin_cos();

    dx[VX] = e.ax + vy * r;
    dx[VY] = e.ay - vx * r;
    dx[R] = e.yaw_moment / p.iz;

    let roll_moment = (e.ay * roll.cos() + roll.sin() * GRAVITY) * (g.ms * g.h_r)
        - roll * (p.k_roll_f + p.k_roll_r)
        - x[ROLL_RATE] * (p.c_roll_f + p.c_roll_r);
    dx[ROLL] = x[ROLL_RATE];
    dx[ROLL_RATE] = roll_moment / g.i_roll;

    let pitch_moment = e.ax * (-g.ms * g.h_p) + pitch * (g.ms * GRAVITY * g.h_p)
        - pitch * p.k_pitch
        - x[PITCH_RATE] * p.c_pitch;
    dx[PITCH] = x[PITCH_RATE];
    dx[PITCH_RATE] = pitch_moment / g.i_pitch;

    dx[X] = vx * cos_psi - vy * sin_psi;
    dx[Y] = vx * sin_psi + vy * cos_psi;
    dx[PSI] = r;

    for j in 0..4 {
        dx[OMEGA[j]] = e.wheel_torque[j] / p.jw;
    }
    dx[AX_LAG] = (e.ax - x[AX_LAG]) / p.tau_acc;
    dx[AY_LAG] = (e.ay - x[AY_LAG]) / p.tau_acc;
}
