//! Binds the four-wheel-steered vehicle (`models::vehicle`) to
//! `modelDescription/Vehicle4WS.xml`: parameters and inputs come from the value store, the
//! 16 states are those of `models::vehicle::state` in `Derivatives` order, and every output
//! and derivative is written back by `update`.
//!
//! The model with what follows from its parameters alone (geometry, axle tyres) is kept
//! between calls and rebuilt only when a parameter changes; inputs are copied into it when
//! they are set. So a right-hand side of the RK4 step costs one evaluation of the equations,
//! and the outputs after a step one more.

use crate::fmi::derivatives::{Seed, Sensitivities};
use crate::fmi::values::ValueStore;
use crate::fmi::variables::Causality;
use crate::fmi::{Model, StateVisitor};
use crate::models::dual::Dual;
use crate::models::tyre::TyreModel;
use crate::models::vehicle::{
    N_STATES, OMEGA, VX, Vehicle, VehicleInputs, VehicleOutputs, VehicleParams, initial_state,
};
use crate::solver::Ode;

/// Value references of a per-wheel quantity, wheel order fl, fr, rl, rr.
type Wheels = [u32; 4];

const DELTA: Wheels = [vr::DELTA_FL, vr::DELTA_FR, vr::DELTA_RL, vr::DELTA_RR];
const TORQUE: Wheels = [vr::T_FL, vr::T_FR, vr::T_RL, vr::T_RR];
const MU: Wheels = [vr::MU_FL, vr::MU_FR, vr::MU_RL, vr::MU_RR];
const FX: Wheels = [vr::FX_FL, vr::FX_FR, vr::FX_RL, vr::FX_RR];
const FY: Wheels = [vr::FY_FL, vr::FY_FR, vr::FY_RL, vr::FY_RR];
const FZ: Wheels = [vr::FZ_FL, vr::FZ_FR, vr::FZ_RL, vr::FZ_RR];
const ALPHA: Wheels = [vr::ALPHA_FL, vr::ALPHA_FR, vr::ALPHA_RL, vr::ALPHA_RR];
const KAPPA: Wheels = [vr::KAPPA_FL, vr::KAPPA_FR, vr::KAPPA_RL, vr::KAPPA_RR];
const MZ: Wheels = [vr::MZ_FL, vr::MZ_FR, vr::MZ_RL, vr::MZ_RR];
const GRIP: Wheels = [vr::GRIP_FL, vr::GRIP_FR, vr::GRIP_RL, vr::GRIP_RR];

/// Every output that is not a state, by value reference: what `update` writes and what
/// the directional derivative reports.
fn each_output<S: Copy>(o: &VehicleOutputs<S>, mut put: impl FnMut(u32, S)) {
    put(vr::BETA, o.beta);
    put(vr::AX, o.ax);
    put(vr::AY, o.ay);
    put(vr::T_KINGPIN_F, o.t_kingpin_f);
    let wheels = [
        (FX, o.fx),
        (FY, o.fy),
        (FZ, o.fz),
        (ALPHA, o.alpha),
        (KAPPA, o.kappa),
        (MZ, o.mz),
        (GRIP, o.grip),
    ];
    for (vrs, values) in wheels {
        for (vr, value) in vrs.into_iter().zip(values) {
            put(vr, value);
        }
    }
}

/// The Vehicle4WS FMU.
#[derive(Clone)]
pub struct Vehicle4WsFmu {
    values: ValueStore,
    /// The model at the stored parameters and inputs.
    vehicle: Vehicle,
}

binding!(Vehicle4WsFmu, "Vehicle4WS");

/// The tyre model for the XML's enumeration value.
fn tyre_model(value: i32) -> TyreModel {
    match value {
        items::tire_model::DUGOFF => TyreModel::Dugoff,
        _ => TyreModel::MagicFormula,
    }
}

impl Vehicle4WsFmu {
    fn params(&self) -> VehicleParams {
        let v = |vr| self.values.real(vr);
        VehicleParams {
            m: v(vr::M),
            lf: v(vr::LF),
            lr: v(vr::LR),
            iz: v(vr::IZ),
            c_alpha_f: v(vr::C_ALPHA_F),
            c_alpha_r: v(vr::C_ALPHA_R),
            c_s: v(vr::C_S),
            a_s: v(vr::A_S),
            tire_model: tyre_model(self.values.integer(vr::TIRE_MODEL)),
            vx0: v(vr::VX0),
            track_f: v(vr::TRACK_F),
            track_r: v(vr::TRACK_R),
            h_cg: v(vr::H_CG),
            m_us_f: v(vr::M_US_F),
            m_us_r: v(vr::M_US_R),
            h_rc_f: v(vr::H_RC_F),
            h_rc_r: v(vr::H_RC_R),
            h_pc: v(vr::H_PC),
            ix: v(vr::IX),
            iy: v(vr::IY),
            k_roll_f: v(vr::K_ROLL_F),
            k_roll_r: v(vr::K_ROLL_R),
            c_roll_f: v(vr::C_ROLL_F),
            c_roll_r: v(vr::C_ROLL_R),
            k_pitch: v(vr::K_PITCH),
            c_pitch: v(vr::C_PITCH),
            rw: v(vr::RW),
            jw: v(vr::JW),
            f_roll: v(vr::F_ROLL),
            rho_air: v(vr::RHO_AIR),
            cd: v(vr::CD),
            frontal_area: v(vr::FRONTAL_AREA),
            mf_c_y: v(vr::MF_C_Y),
            mf_e_y: v(vr::MF_E_Y),
            mf_c_x: v(vr::MF_C_X),
            mf_e_x: v(vr::MF_E_X),
            mf_load_sens: v(vr::MF_LOAD_SENS),
            mf_sh_y: v(vr::MF_SH_Y),
            mf_sv_y: v(vr::MF_SV_Y),
            mf_sh_x: v(vr::MF_SH_X),
            mf_sv_x: v(vr::MF_SV_X),
            kalpha_peak_load: v(vr::KALPHA_PEAK_LOAD),
            trail0: v(vr::TRAIL0),
            tyre_lat_stiffness: v(vr::TYRE_LAT_STIFFNESS),
            caster_trail: v(vr::CASTER_TRAIL),
            scrub_radius: v(vr::SCRUB_RADIUS),
            kingpin_incl: v(vr::KINGPIN_INCL),
            v_eps_kappa: v(vr::V_EPS_KAPPA),
            v_eps_alpha: v(vr::V_EPS_ALPHA),
            omega_eps: v(vr::OMEGA_EPS),
            tau_acc: v(vr::TAU_ACC),
        }
    }

    fn wheels(&self, vrs: Wheels) -> [f64; 4] {
        vrs.map(|vr| self.values.real(vr))
    }

    fn inputs(&self) -> VehicleInputs {
        VehicleInputs {
            delta: self.wheels(DELTA),
            torque: self.wheels(TORQUE),
            mu: self.wheels(MU),
        }
    }

    /// Rebuilds the model from the stored parameters and inputs.
    fn rebuild(&mut self) {
        self.vehicle = Vehicle::new(self.params());
        self.vehicle.inputs = self.inputs();
    }

    /// Brings the model up to date after the variable `vr` was written.
    fn changed(&mut self, vr: u32) {
        let wheel = |vrs: Wheels| vrs.iter().position(|&w| w == vr);
        let inputs = &mut self.vehicle.inputs;
        let value = self.values.real(vr);
        if let Some(j) = wheel(DELTA) {
            inputs.delta[j] = value;
        } else if let Some(j) = wheel(TORQUE) {
            inputs.torque[j] = value;
        } else if let Some(j) = wheel(MU) {
            inputs.mu[j] = value;
        } else if md::DESCRIPTION.variables[vr as usize].causality == Causality::Parameter {
            self.rebuild();
        }
    }

    fn states(&self) -> [f64; N_STATES] {
        let mut x = [0.0; N_STATES];
        self.values.gather(&md::STATE_VRS, &mut x);
        x
    }

    /// The states that follow `vx0` and `Rw` before the run: the speed and wheel spins.
    fn start_rolling(&mut self) {
        let start = initial_state(&self.params());
        let mut x = self.states();
        x[VX] = start[VX];
        for j in OMEGA {
            x[j] = start[j];
        }
        self.values.scatter(&md::STATE_VRS, &x);
    }
}

impl Model for Vehicle4WsFmu {
    fn new() -> Self {
        let mut fmu = Self {
            values: ValueStore::from_start(&md::DESCRIPTION),
            vehicle: Vehicle::default(),
        };
        fmu.rebuild();
        fmu.start_rolling();
        fmu
    }

    fn set_real(&mut self, vr: u32, value: f64) {
        self.values.set_real(vr, value);
        self.changed(vr);
        if vr == vr::VX0 || vr == vr::RW {
            self.start_rolling();
        }
    }

    fn set_integer(&mut self, vr: u32, value: i32) {
        self.values.set_integer(vr, value);
        self.changed(vr);
    }

    fn update(&mut self, _time: f64) {
        let x = self.states();
        let mut dx = [0.0; N_STATES];
        let out = self.vehicle.outputs_and_derivatives(&x, &mut dx);
        self.values.scatter(&md::DERIVATIVE_VRS, &dx);
        each_output(&out, |vr, value| self.values.set_real(vr, value));
    }

    /// Forward-mode AD through the model's one implementation (`models::dual`): states
    /// and inputs carry their seeds, every derivative and output its derivative.
    fn directional_derivative(
        &mut self,
        _time: f64,
        seed: &Seed,
        out: &mut Sensitivities,
    ) -> Result<(), String> {
        let dual = |value: f64, vr: u32| Dual::new(value, seed.of(vr));
        let x0 = self.states();
        let x: [Dual; N_STATES] = std::array::from_fn(|k| dual(x0[k], md::STATE_VRS[k]));
        let u = self.vehicle.inputs;
        let wheels =
            |values: [f64; 4], vrs: Wheels| std::array::from_fn(|j| dual(values[j], vrs[j]));
        let inputs = VehicleInputs {
            delta: wheels(u.delta, DELTA),
            torque: wheels(u.torque, TORQUE),
            mu: wheels(u.mu, MU),
        };
        let mut dx = [Dual::default(); N_STATES];
        let outputs = self
            .vehicle
            .outputs_and_derivatives_at(&x, &inputs, &mut dx);
        out.put_all(&md::STATE_VRS, x.map(|v| v.du));
        out.put_all(&md::DERIVATIVE_VRS, dx.map(|v| v.du));
        each_output(&outputs, |vr, value| out.put(vr, value.du));
        Ok(())
    }

    fn validate(&self) -> Result<(), String> {
        self.params().validate()
    }

    fn exit_initialization(&mut self) -> Result<(), String> {
        self.params().validate()
    }

    fn derivatives(&mut self, time: f64, dx: &mut [f64]) {
        let x = self.states();
        self.vehicle.derivatives(time, &x, dx);
    }

    fn solver_step(&self) -> f64 {
        self.values.real(vr::SOLVER_STEP)
    }

    fn visit_state(&mut self, visitor: &mut dyn StateVisitor) {
        self.values.visit(visitor);
        self.rebuild();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The XML's start values are the model's defaults, parameter by parameter.
    #[test]
    fn start_values_are_the_model_defaults() {
        assert_eq!(Vehicle4WsFmu::new().params(), VehicleParams::default());
    }

    #[test]
    fn tyre_models_map_by_name() {
        assert_eq!(tyre_model(items::tire_model::DUGOFF), TyreModel::Dugoff);
        assert_eq!(
            tyre_model(items::tire_model::MAGIC_FORMULA),
            TyreModel::MagicFormula
        );
    }
}
