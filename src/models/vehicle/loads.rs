//! Vertical wheel loads with longitudinal and lateral load transfer (Wideberg eqs
//! 1.11–1.17, re-derived), computed from states only.
//!
//! The paper computes the transfers from the accelerations `ax`, `ay`, which follow from
//! the tyre forces, which follow from the loads: an algebraic loop. Here every term comes
//! from a state:
//!
//! - the part carried by the springs and dampers comes from the roll and pitch states,
//!   `K phi + C dphi/dt` per axle and `K_pitch theta + C_pitch dtheta/dt`;
//! - the part carried by the suspension links (roll centres, pitch axis) and by the
//!   unsprung masses, which the paper's 1.13, 1.15 and 1.17 give, comes from the lagged
//!   accelerations `ax_lag`, `ay_lag`, first-order lags of `ax`, `ay` with time constant
//!   `tau_acc` (states `AX_LAG`, `AY_LAG`).
//!
//! In a steady state `K phi = ms h_r (ay cos phi + g sin phi)` and the lags equal the
//! accelerations, so the total transfer is the rigid-body `m a h / (track or L)` plus the
//! small shift of the rolled or pitched sprung CG. With the sprung CG `a_s` behind the front
//! axle (`b_s = L - a_s` ahead of the rear), positive transfers moving load to the front
//! and to the right wheels:
//!
//! ```text
//! dFz_long = (K_pitch theta + C_pitch dtheta/dt - (ms h_pc + m_us Rw) ax_lag) / L
//! dFz_f    = (K_roll_f phi + C_roll_f dphi/dt + (ms b_s/L h_rc_f + m_us_f Rw) ay_lag) / t_f
//! dFz_r    = (K_roll_r phi + C_roll_r dphi/dt + (ms a_s/L h_rc_r + m_us_r Rw) ay_lag) / t_r
//! Fz_fl = (m g lr/L + dFz_long)/2 - dFz_f      Fz_fr = (m g lr/L + dFz_long)/2 + dFz_f
//! Fz_rl = (m g lf/L - dFz_long)/2 - dFz_r      Fz_rr = (m g lf/L - dFz_long)/2 + dFz_r
//! ```
//!
//! (the paper's 1.12 with `c` for the rear-right static share corrected to `b`, and the
//! per-wheel terms of 1.15–1.17 divided by the full track, not twice the track: a moment
//! `M` on an axle moves `M / t` from one wheel to the other).
//!
//! Every transfer moves load between two wheels, so `sum Fz = m g` exactly. A transfer
//! larger than an axle can carry would make a wheel load negative: that wheel lifts
//! (`Fz = 0`); the lateral moment its axle cannot carry goes to the other axle (the body is
//! stiff in torsion), and a longitudinal transfer is capped at the whole weight on one
//! axle. Heave is not modelled (no vertical acceleration of the CG), so on a flat road the
//! loads always sum to the weight.
//!
//! Derivatives (`docs/vehicle.md`, "Derivatives at the non-smooth points"): a capped
//! transfer has the derivative of its cap (a lifted wheel's load stays zero), the moment
//! moved to the other axle that of the excess; at the cap itself the branch the seed goes
//! into (capped where it lifts the wheel, [`Scalar::sign_ahead`]), so the derivative is the
//! forward one-sided one.

use super::params::{GRAVITY, Geometry, VehicleParams};
use crate::models::dual::{Over, Scalar};

/// Vertical loads and the transfers that built them.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Loads<S = f64> {
    /// Wheel loads, order fl, fr, rl, rr [N].
    pub fz: [S; 4],
    /// Load moved to the front axle [N] (after capping).
    pub transfer_long: S,
    /// Load moved to the right wheel of the front and the rear axle [N] (after capping).
    pub transfer_lat: [S; 2],
}

/// The body states the loads depend on.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BodyAttitude<S = f64> {
    /// Roll angle [rad].
    pub roll: S,
    /// Roll rate [rad/s].
    pub roll_rate: S,
    /// Pitch angle [rad].
    pub pitch: S,
    /// Pitch rate [rad/s].
    pub pitch_rate: S,
    /// Lagged longitudinal acceleration [m/s2].
    pub ax_lag: S,
    /// Lagged lateral acceleration [m/s2].
    pub ay_lag: S,
}

/// The four wheel loads for the given body attitude.
pub fn vertical_loads<P: Scalar, S: Over<P>>(
    params: &VehicleParams<P>,
    g: &Geometry<P>,
    s: &BodyAttitude<S>,
) -> Loads<S> {
    let p = params;
    let m_us = p.m_us_f + p.m_us_r;
    let [static_f, static_r] = g.axle_static;

    let long = (s.pitch * p.k_pitch + s.pitch_rate * p.c_pitch
        - s.ax_lag * (g.ms * p.h_pc + m_us * p.rw))
        / g.l;
    let long = long.clamp_between(-static_f, static_r);
    let axle = [long + static_f, S::from(static_r) - long];

    let share_f = (g.l - g.a_s) / g.l;
    let share_r = g.a_s / g.l;
    let link_f = g.ms * share_f * p.h_rc_f + p.m_us_f * p.rw;
    let link_r = g.ms * share_r * p.h_rc_r + p.m_us_r * p.rw;
    let mut lat = [
        (s.roll * p.k_roll_f + s.roll_rate * p.c_roll_f + s.ay_lag * link_f) / p.track_f,
        (s.roll * p.k_roll_r + s.roll_rate * p.c_roll_r + s.ay_lag * link_r) / p.track_r,
    ];
    let track = [p.track_f, p.track_r];

    for (from, to) in [(0, 1), (1, 0)] {
        let cap = axle[from] * 0.5;
        let excess = lat[from].abs() - cap;
        if excess.sign_ahead() > 0.0 {
            let side = lat[from].sign_ahead();
            lat[to] = lat[to] + (excess * track[from] / track[to]).copysign(side);
            lat[from] = cap.copysign(side);
        }
    }
    for k in 0..2 {
        let cap = axle[k] * 0.5;
        lat[k] = lat[k].clamp_safe_to(-cap, cap);
    }

    let half = [axle[0] * 0.5, axle[1] * 0.5];
    Loads {
        fz: [
            half[0] - lat[0],
            half[0] + lat[0],
            half[1] - lat[1],
            half[1] + lat[1],
        ],
        transfer_long: long,
        transfer_lat: lat,
    }
}

/// The static weight the loads must sum to [N].
pub fn weight(params: &VehicleParams) -> f64 {
    params.m * GRAVITY
}

#[cfg(test)]
mod tests {
    use super::*;

    fn loads(s: BodyAttitude) -> Loads {
        let p = VehicleParams::default();
        vertical_loads(&p, &p.geometry(), &s)
    }

    fn sum(l: &Loads) -> f64 {
        (l.fz[0] + l.fz[1]) + (l.fz[2] + l.fz[3])
    }

    #[test]
    fn static_loads_follow_the_cg_position() {
        let p = VehicleParams::default();
        let l = loads(BodyAttitude::default());
        let w = weight(&p);
        assert!((l.fz[0] - w * p.lr / (2.0 * 2.185)).abs() < 1e-9);
        assert!((l.fz[2] - w * p.lf / (2.0 * 2.185)).abs() < 1e-9);
        assert_eq!(l.fz[0], l.fz[1]);
        assert_eq!(l.fz[2], l.fz[3]);
    }

    #[test]
    fn transfers_have_the_right_signs_and_keep_the_sum() {
        let w = weight(&VehicleParams::default());
        // Left turn: body rolls right side down, right wheels gain.
        let l = loads(BodyAttitude {
            roll: 0.03,
            ay_lag: 5.0,
            ..Default::default()
        });
        assert!(l.fz[1] > l.fz[0] && l.fz[3] > l.fz[2]);
        assert!((sum(&l) - w).abs() < 1e-9 * w);
        // Braking: nose down, front gains.
        let l = loads(BodyAttitude {
            pitch: 0.02,
            ax_lag: -6.0,
            ..Default::default()
        });
        assert!(l.fz[0] > l.fz[2] + 2000.0);
        assert!((sum(&l) - w).abs() < 1e-9 * w);
    }

    #[test]
    fn lifted_wheels_carry_nothing_and_the_moment_moves_to_the_other_axle() {
        let p = VehicleParams::default();
        let w = weight(&p);
        // Front inner wheel lifts first (60 % of the roll stiffness is at the front); the
        // rear still carries the whole moment.
        let roll = 0.115;
        let l = loads(BodyAttitude {
            roll,
            ..Default::default()
        });
        assert_eq!(l.fz[0], 0.0);
        assert!(l.fz[2] > 0.0 && l.fz[1] > 0.0 && l.fz[3] > 0.0);
        let carried = l.transfer_lat[0] * p.track_f + l.transfer_lat[1] * p.track_r;
        let moment = (p.k_roll_f + p.k_roll_r) * roll;
        assert!((carried - moment).abs() < 1e-9 * moment);
        assert!((sum(&l) - w).abs() < 1e-9 * w);
        // Beyond what both axles can carry: the car tips, two wheels lift, none negative.
        for roll in [0.2, 0.4, -0.2, -1.0] {
            let l = loads(BodyAttitude {
                roll,
                ay_lag: 12.0 * roll.signum(),
                ..Default::default()
            });
            assert!(l.fz.iter().all(|f| *f >= 0.0), "{:?}", l.fz);
            assert!((sum(&l) - w).abs() < 1e-9 * w);
            assert_eq!(l.fz.iter().filter(|f| **f == 0.0).count(), 2, "{:?}", l.fz);
        }
        // Hard braking beyond the rear axle's weight: the rear lifts, nothing negative.
        let l = loads(BodyAttitude {
            pitch: 0.5,
            ax_lag: -30.0,
            ..Default::default()
        });
        assert_eq!((l.fz[2], l.fz[3]), (0.0, 0.0));
        assert!((sum(&l) - w).abs() < 1e-9 * w);
    }
}
