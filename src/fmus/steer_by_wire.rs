//! Binds the steer-by-wire plant (`models::steer_by_wire`) to `modelDescription/SteerByWire.xml`:
//! parameters and inputs come from the value store, states are `theta1, omega1, theta2,
//! omega2, i1, i2`, and the outputs `delta_f, T_m1, T_m2` and the derivatives are written back.

use crate::fmi::Model;
use crate::fmi::derivatives::{Seed, Sensitivities};
use crate::fmi::values::ValueStore;
use crate::models::dual::{Dual, Scalar};
use crate::models::steer_by_wire::{Architecture, N_STATES, SbwInputs, SbwParams, SteerByWire};

/// The SteerByWire FMU.
#[derive(Clone)]
pub struct SteerByWireFmu {
    values: ValueStore,
}

binding!(SteerByWireFmu, "SteerByWire");

/// The model's architecture for the XML's enumeration value.
pub(crate) fn architecture(value: i32) -> Architecture {
    match value {
        items::architecture::MECHANICAL => Architecture::Mechanical,
        _ => Architecture::SteerByWire,
    }
}

/// The plant parameters from a value store laid out like SteerByWire.xml's first 20
/// variables (`architecture` .. `u_max`), which LqgController.xml repeats with the same value
/// references (checked by a test of this module). `eta`, added later, sits at a different
/// place in each XML: the caller names its value reference.
pub(crate) fn plant_params(values: &ValueStore, eta: u32) -> SbwParams {
    let v = |vr| values.real(vr);
    SbwParams {
        architecture: architecture(values.integer(vr::ARCHITECTURE)),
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
        eta: v(eta),
    }
}

impl SteerByWireFmu {
    fn plant(&self) -> SteerByWire {
        let v = |vr| self.values.real(vr);
        SteerByWire {
            params: plant_params(&self.values, vr::ETA),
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

    /// The outputs `delta_f, T_m1, T_m2` and the derivatives for states `x` and inputs
    /// `inp`, over any scalar: what `update` writes back.
    fn outputs_and_derivatives<S: Scalar>(
        plant: &SteerByWire,
        x: &[S; N_STATES],
        inp: &SbwInputs<S>,
        dx: &mut [S; N_STATES],
    ) -> [S; 3] {
        let (t_m1, t_m2) = plant.motor_torques(x);
        plant.derivatives_at(x, inp, dx);
        [plant.road_wheel_angle(x), t_m1, t_m2]
    }
}

/// Value references of the outputs that are not states, in the order of
/// `outputs_and_derivatives`.
const OUTPUT_VRS: [u32; 3] = [vr::DELTA_F, vr::T_M1, vr::T_M2];

impl Model for SteerByWireFmu {
    fn new() -> Self {
        Self {
            values: ValueStore::from_start(&md::DESCRIPTION),
        }
    }

    fn update(&mut self, _time: f64) {
        let plant = self.plant();
        let mut dx = [0.0; N_STATES];
        let outputs = Self::outputs_and_derivatives(&plant, &self.states(), &plant.inputs, &mut dx);
        self.values.scatter(&OUTPUT_VRS, &outputs);
        self.values.scatter(&md::DERIVATIVE_VRS, &dx);
    }

    fn directional_derivative(
        &mut self,
        _time: f64,
        seed: &Seed,
        out: &mut Sensitivities,
    ) -> Result<(), String> {
        let plant = self.plant();
        let dual = |value: f64, vr: u32| Dual::new(value, seed.of(vr));
        let x0 = self.states();
        let x: [Dual; N_STATES] = std::array::from_fn(|k| dual(x0[k], md::STATE_VRS[k]));
        let u = plant.inputs;
        let inp = SbwInputs {
            t_hum: dual(u.t_hum, vr::T_HUM),
            u1: dual(u.u1, vr::U1),
            u2: dual(u.u2, vr::U2),
            t_ext: dual(u.t_ext, vr::T_EXT),
        };
        let mut dx = [Dual::default(); N_STATES];
        let outputs = Self::outputs_and_derivatives(&plant, &x, &inp, &mut dx);
        out.put_all(&md::STATE_VRS, x.map(|v| v.du));
        out.put_all(&OUTPUT_VRS, outputs.map(|v| v.du));
        out.put_all(&md::DERIVATIVE_VRS, dx.map(|v| v.du));
        Ok(())
    }

    fn validate(&self) -> Result<(), String> {
        self.plant().params.validate()
    }

    fn exit_initialization(&mut self) -> Result<(), String> {
        self.plant().params.validate()
    }

    fn derivatives(&mut self, _time: f64, dx: &mut [f64]) {
        self.plant().state_derivatives(&self.states(), dx);
    }

    fn solver_step(&self) -> f64 {
        self.values.real(vr::SOLVER_STEP)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The XML's start values are the model's defaults, parameter by parameter.
    #[test]
    fn start_values_are_the_model_defaults() {
        assert_eq!(SteerByWireFmu::new().plant().params, SbwParams::default());
    }

    /// Every item of the XML's enumeration names the architecture it is mapped to.
    #[test]
    fn architectures_map_by_name() {
        assert_eq!(
            architecture(items::architecture::MECHANICAL),
            Architecture::Mechanical
        );
        assert_eq!(
            architecture(items::architecture::STEER_BY_WIRE),
            Architecture::SteerByWire
        );
    }
}
