//! Binds the four-wheel-steering controller (`models::four_ws`) to
//! `modelDescription/FourWsController.xml`: a sampled Co-Simulation FMU that every `Ts`
//! applies Horiuchi's law and the saturation guard to its inputs and writes the four steer
//! angles and guard flags.

use super::MemoryAdapter;
use crate::fmi::values::ValueStore;
use crate::fmi::{Model, StateVisitor};
use crate::models::four_ws::{FourWsController, FourWsInputs, FourWsMode, FourWsParams};

type Wheels = [u32; 4];

const FZ: Wheels = [vr::FZ_FL, vr::FZ_FR, vr::FZ_RL, vr::FZ_RR];
const FY: Wheels = [vr::FY_FL, vr::FY_FR, vr::FY_RL, vr::FY_RR];
const DELTA: Wheels = [vr::DELTA_FL, vr::DELTA_FR, vr::DELTA_RL, vr::DELTA_RR];
const GUARD: Wheels = [vr::GUARD_FL, vr::GUARD_FR, vr::GUARD_RL, vr::GUARD_RR];

/// The FourWsController FMU.
#[derive(Clone)]
pub struct FourWsControllerFmu {
    values: ValueStore,
    controller: FourWsController,
}

binding!(FourWsControllerFmu, "FourWsController");

/// The controller's mode for the XML's enumeration value.
fn mode(value: i32) -> FourWsMode {
    match value {
        items::four_ws_mode::FRONT_ONLY => FourWsMode::FrontOnly,
        items::four_ws_mode::HORIUCHI => FourWsMode::Horiuchi,
        _ => FourWsMode::HoriuchiGuard,
    }
}

impl FourWsControllerFmu {
    fn params(&self) -> FourWsParams {
        let v = |vr| self.values.real(vr);
        FourWsParams {
            mode: mode(self.values.integer(vr::MODE)),
            ts: v(vr::TS),
            m: v(vr::M),
            lf: v(vr::LF),
            lr: v(vr::LR),
            c_alpha_f: v(vr::C_ALPHA_F),
            c_alpha_r: v(vr::C_ALPHA_R),
            rw: v(vr::RW),
            delta_r_max: v(vr::DELTA_R_MAX),
            v_min: v(vr::V_MIN),
            guard_release: v(vr::GUARD_RELEASE),
            guard_max_offset: v(vr::GUARD_MAX_OFFSET),
            guard_rate: v(vr::GUARD_RATE),
            guard_hold_revs: v(vr::GUARD_HOLD_REVS),
            v_hold_floor: v(vr::V_HOLD_FLOOR),
        }
    }

    fn inputs(&self) -> FourWsInputs {
        let v = |vr| self.values.real(vr);
        FourWsInputs {
            delta_f: v(vr::DELTA_F),
            vx: v(vr::VX),
            yaw_rate: v(vr::YAW_RATE),
            fz: FZ.map(v),
            fy: FY.map(v),
            mu: v(vr::MU),
        }
    }
}

impl Model for FourWsControllerFmu {
    fn new() -> Self {
        let values = ValueStore::from_start(&md::DESCRIPTION);
        let mut fmu = Self {
            values,
            controller: FourWsController::new(FourWsParams::default()),
        };
        fmu.controller = FourWsController::new(fmu.params());
        fmu
    }

    fn validate(&self) -> Result<(), String> {
        self.params().validate()
    }

    fn exit_initialization(&mut self) -> Result<(), String> {
        let params = self.params();
        params.validate()?;
        self.controller = FourWsController::new(params);
        Ok(())
    }

    fn sample_period(&self) -> Option<f64> {
        Some(self.values.real(vr::TS))
    }

    fn sample(&mut self, _time: f64) {
        let out = self.controller.step(&self.inputs());
        self.values.scatter(&DELTA, &out.delta);
        for (vr, active) in GUARD.into_iter().zip(out.guard) {
            self.values.set_boolean(vr, active);
        }
        self.values.set_real(vr::DELTA_R_CMD, out.delta_r_cmd);
    }

    fn solver_step(&self) -> f64 {
        self.values.real(vr::TS)
    }

    fn visit_state(&mut self, visitor: &mut dyn StateVisitor) {
        self.values.visit(visitor);
        self.controller.params = self.params();
        self.controller.visit_memory(&mut MemoryAdapter(visitor));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The XML's start values are the model's defaults, parameter by parameter.
    #[test]
    fn start_values_are_the_model_defaults() {
        assert_eq!(FourWsControllerFmu::new().params(), FourWsParams::default());
    }

    #[test]
    fn modes_map_by_name() {
        assert_eq!(mode(items::four_ws_mode::FRONT_ONLY), FourWsMode::FrontOnly);
        assert_eq!(mode(items::four_ws_mode::HORIUCHI), FourWsMode::Horiuchi);
        assert_eq!(
            mode(items::four_ws_mode::HORIUCHI_GUARD),
            FourWsMode::HoriuchiGuard
        );
    }
}
