//! Binds the steer-by-wire plant (`models::steer_by_wire`) to `modelDescription/SteerByWire.xml`:
//! parameters and inputs come from the value store, states are `theta1, omega1, theta2,
//! omega2, i1, i2`, and the outputs `delta_f, T_m1, T_m2` and the derivatives are written back.

use crate::fmi::Model;
use crate::fmi::values::ValueStore;
use crate::fmi::variables::ModelDescription;
use crate::models::steer_by_wire::{Architecture, N_STATES, SbwInputs, SbwParams, SteerByWire};

#[allow(dead_code)]
mod md {
    include!(concat!(env!("OUT_DIR"), "/SteerByWire.rs"));
}
use md::vr;

/// The SteerByWire FMU.
#[derive(Clone)]
pub struct SteerByWireFmu {
    values: ValueStore,
}

const ARCHITECTURE_MECHANICAL: i32 = 1;

/// The plant parameters from a value store laid out like SteerByWire.xml's first 20
/// variables (`architecture` .. `u_max`), which LqgController.xml repeats with the same value
/// references (checked by a test of this module).
pub(crate) fn plant_params(values: &ValueStore) -> SbwParams {
    let v = |vr| values.real(vr);
    let architecture = if values.integer(vr::ARCHITECTURE) == ARCHITECTURE_MECHANICAL {
        Architecture::Mechanical
    } else {
        Architecture::SteerByWire
    };
    SbwParams {
        architecture,
        j1: v(vr::J1),
        b1: v(vr::B1),
        k1: v(vr::K1),
        l1: v(vr::L1),
        r1: v(vr::R1),
        ke1: v(vr::KE1),
        kt1: v(vr::KT1),
        j2: v(vr::J2),
        b2: v(vr::B2),
        k2: v(vr::K2),
        l2: v(vr::L2),
        r2: v(vr::R2),
        ke2: v(vr::KE2),
        kt2: v(vr::KT2),
        k_col: v(vr::K_COL),
        b_col: v(vr::B_COL),
        n: v(vr::N),
        q: v(vr::Q),
        u_max: v(vr::U_MAX),
    }
}

impl SteerByWireFmu {
    fn plant(&self) -> SteerByWire {
        let v = |vr| self.values.real(vr);
        SteerByWire {
            params: plant_params(&self.values),
            inputs: SbwInputs {
                t_hum: v(vr::T_HUM),
                u1: v(vr::U1),
                u2: v(vr::U2),
                t_ext: v(vr::T_EXT),
            },
        }
    }

    fn states(&self) -> [f64; N_STATES] {
        let mut x = [0.0; N_STATES];
        self.values.gather(&md::STATE_VRS, &mut x);
        x
    }
}

impl Model for SteerByWireFmu {
    const DESCRIPTION: &'static ModelDescription = &md::DESCRIPTION;

    fn values(&self) -> &ValueStore {
        &self.values
    }

    fn values_mut(&mut self) -> &mut ValueStore {
        &mut self.values
    }

    fn new() -> Self {
        Self {
            values: ValueStore::from_start(&md::DESCRIPTION),
        }
    }

    fn update(&mut self, _time: f64) {
        let plant = self.plant();
        let x = self.states();
        let (t_m1, t_m2) = plant.motor_torques(&x);
        let mut dx = [0.0; N_STATES];
        plant.state_derivatives(&x, &mut dx);
        self.values
            .set_real(vr::DELTA_F, plant.road_wheel_angle(&x));
        self.values.set_real(vr::T_M1, t_m1);
        self.values.set_real(vr::T_M2, t_m2);
        self.values.scatter(&md::DERIVATIVE_VRS, &dx);
    }

    fn exit_initialization(&mut self) -> Result<(), String> {
        self.plant().params.validate()
    }

    fn continuous_states(&self, x: &mut [f64]) {
        self.values.gather(&md::STATE_VRS, x);
    }

    fn set_continuous_states(&mut self, x: &[f64]) {
        self.values.scatter(&md::STATE_VRS, x);
    }

    fn derivatives(&mut self, _time: f64, dx: &mut [f64]) {
        self.plant().state_derivatives(&self.states(), dx);
    }

    fn solver_step(&self) -> f64 {
        self.values.real(vr::SOLVER_STEP)
    }
}
