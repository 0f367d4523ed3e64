//! Binds the LQG controller (`models::lqg`) to `modelDescription/LqgController.xml`: a
//! sampled Co-Simulation FMU. The controller is designed from the parameters when the
//! instance leaves initialization (so changing a parameter re-designs it); every `Ts` it
//! measures `theta1`, `theta2` through the seeded sensor model and writes the voltages,
//! measurements and estimates.

use super::MemoryAdapter;
use super::steer_by_wire::plant_params;
use crate::fmi::values::ValueStore;
use crate::fmi::{Model, StateVisitor};
use crate::models::lqg::{LqgController, LqgParams, LqgWeights};

/// The LqgController FMU.
#[derive(Clone)]
pub struct LqgControllerFmu {
    values: ValueStore,
    /// Designed at the end of initialization.
    controller: Option<Box<LqgController>>,
}

binding!(LqgControllerFmu, "LqgController");

impl LqgControllerFmu {
    fn params(&self) -> LqgParams {
        let v = |vr| self.values.real(vr);
        LqgParams {
            plant: plant_params(&self.values, vr::ETA),
            ts: v(vr::TS),
            sigma_theta: v(vr::SIGMA_THETA),
            seed: u64::from(self.values.integer(vr::SEED).unsigned_abs()),
            use_kalman: self.values.boolean(vr::USE_KALMAN),
            weights: LqgWeights {
                q_track: v(vr::Q_TRACK),
                q_track_rate: v(vr::Q_TRACK_RATE),
                q_integral: v(vr::Q_INTEGRAL),
                q_feel: v(vr::Q_FEEL),
                feel_damping: v(vr::FEEL_DAMPING),
                r_u1: v(vr::R_U1),
                r_u2: v(vr::R_U2),
                w_hum: v(vr::W_HUM),
                w_ext: v(vr::W_EXT),
            },
        }
    }

    fn design(&mut self) -> Result<(), String> {
        let params = self.params();
        params.validate()?;
        self.controller = Some(Box::new(LqgController::from_params(&params)?));
        Ok(())
    }
}

impl Model for LqgControllerFmu {
    fn new() -> Self {
        Self {
            values: ValueStore::from_start(&md::DESCRIPTION),
            controller: None,
        }
    }

    fn validate(&self) -> Result<(), String> {
        self.params().validate()
    }

    fn exit_initialization(&mut self) -> Result<(), String> {
        self.design()
    }

    fn sample_period(&self) -> Option<f64> {
        Some(self.values.real(vr::TS))
    }

    fn sample(&mut self, _time: f64) {
        let (theta1, theta2) = (self.values.real(vr::THETA1), self.values.real(vr::THETA2));
        let Some(controller) = self.controller.as_mut() else {
            return;
        };
        let out = controller.step(theta1, theta2);
        let pairs = [
            (vr::U1, out.u1),
            (vr::U2, out.u2),
            (vr::THETA1_MEAS, out.theta1_meas),
            (vr::THETA2_MEAS, out.theta2_meas),
            (vr::THETA1_HAT, out.theta1_hat),
            (vr::OMEGA1_HAT, out.omega1_hat),
            (vr::THETA2_HAT, out.theta2_hat),
            (vr::OMEGA2_HAT, out.omega2_hat),
            (vr::T_HUM_HAT, out.t_hum_hat),
            (vr::T_EXT_HAT, out.t_ext_hat),
        ];
        for (vr, value) in pairs {
            self.values.set_real(vr, value);
        }
    }

    fn solver_step(&self) -> f64 {
        self.values.real(vr::TS)
    }

    fn visit_state(&mut self, visitor: &mut dyn StateVisitor) {
        self.values.visit(visitor);
        let mut designed = self.controller.is_some();
        visitor.boolean(&mut designed);
        if designed && self.controller.is_none() && self.design().is_err() {
            self.controller = LqgController::from_params(&LqgParams::default())
                .ok()
                .map(Box::new);
        }
        if !designed {
            self.controller = None;
        }
        if let Some(controller) = self.controller.as_mut() {
            controller.visit_memory(&mut MemoryAdapter(visitor));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fmi::model::Bound;
    use crate::fmus::steer_by_wire::SteerByWireFmu;

    /// The XML's start values are the model's defaults, parameter by parameter.
    #[test]
    fn start_values_are_the_model_defaults() {
        assert_eq!(LqgControllerFmu::new().params(), LqgParams::default());
    }

    /// `plant_params` reads the plant block through SteerByWire's value references, so
    /// LqgController.xml must give those variables the same numbers, names and starts.
    #[test]
    fn plant_block_matches_steer_by_wire() {
        let sbw = SteerByWireFmu::DESCRIPTION.variables;
        let lqg = LqgControllerFmu::DESCRIPTION.variables;
        let block = sbw.iter().take_while(|v| v.name != "solver_step");
        let mut count = 0;
        for v in block {
            let w = &lqg[v.value_reference as usize];
            assert_eq!((w.name, w.kind, w.start), (v.name, v.kind, v.start));
            count += 1;
        }
        assert_eq!(count, 20);
    }
}
