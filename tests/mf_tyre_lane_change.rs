//! The paper's tyre in MF 6.1 form (`resources/tyres/paper_*.tir`) drives the Vehicle4WS
//! model (`models::vehicle`, integrated by RK4 at 1 ms) through the same open-loop lane
//! change as the paper's own tyre: the responses agree within the fit's error.
//!
//! The model is driven through its public pieces (`body::evaluate`, `body::derivatives`) with
//! the wheel tyres given explicitly, those of the files mounted by `tyre::files::wheel_tyres`
//! as the Vehicle4WS binding mounts them.

use sbw4ws::models::tyre::{AnyTyre, files};
use sbw4ws::models::vehicle::{
    Geometry, N_STATES, R, VY, VehicleInputs, VehicleParams, Y, body, initial_state,
};
use sbw4ws::solver::{Ode, Rk4};
use std::path::Path;

/// The vehicle with given wheel tyres (fl, fr, rl, rr).
struct Car {
    params: VehicleParams,
    geometry: Geometry,
    tyres: [AnyTyre; 4],
    inputs: VehicleInputs,
}

impl Ode for Car {
    fn dimension(&self) -> usize {
        N_STATES
    }

    fn derivatives(&mut self, _t: f64, x: &[f64], dx: &mut [f64]) {
        let steer = self.inputs.delta.map(f64::sin_cos);
        let e = body::evaluate(
            &self.params,
            &self.geometry,
            &self.tyres,
            &self.inputs,
            &steer,
            x,
        );
        body::derivatives(&self.params, &self.geometry, &e, x, dx);
    }
}

/// Lateral acceleration, yaw rate, lateral speed and lateral position every 10 ms of a
/// one-period sine of front steer (amplitude `amplitude` rad, period 2.5 s) at 60 km/h.
fn lane_change(tyres: [AnyTyre; 4], amplitude: f64) -> Vec<[f64; 4]> {
    let params = VehicleParams {
        vx0: 60.0 / 3.6,
        ..VehicleParams::default()
    };
    let mut car = Car {
        params,
        geometry: params.geometry(),
        tyres,
        inputs: VehicleInputs::default(),
    };
    let mut x = initial_state(&params);
    let mut rk = Rk4::new(N_STATES);
    let mut trace = Vec::new();
    let h = 1e-3;
    for i in 0..5000 {
        let t = i as f64 * h;
        let steer = if t < 2.5 {
            amplitude * (2.0 * std::f64::consts::PI * t / 2.5).sin()
        } else {
            0.0
        };
        car.inputs.delta = [steer, steer, 0.0, 0.0];
        rk.step(&mut car, t, h, &mut x).expect("a finite step");
        if i % 10 == 9 {
            let steer = car.inputs.delta.map(f64::sin_cos);
            let e = body::evaluate(
                &car.params,
                &car.geometry,
                &car.tyres,
                &car.inputs,
                &steer,
                &x,
            );
            trace.push([e.ay, x[R], x[VY], x[Y]]);
        }
    }
    trace
}

fn paper_files() -> [AnyTyre; 4] {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("resources/tyres");
    files::wheel_tyres(
        ["paper_front.tir", "paper_rear.tir"],
        Some(&dir),
        VehicleParams::default().axle_tyres(),
    )
    .unwrap_or_else(|e| panic!("{e}"))
}

/// Largest difference of each signal, as a share of the paper run's largest magnitude.
fn differences(paper: &[[f64; 4]], file: &[[f64; 4]]) -> [f64; 4] {
    let mut out = [0.0; 4];
    for (k, o) in out.iter_mut().enumerate() {
        let scale = paper.iter().map(|s| s[k].abs()).fold(0.0, f64::max);
        let worst = paper
            .iter()
            .zip(file)
            .map(|(a, b)| (a[k] - b[k]).abs())
            .fold(0.0, f64::max);
        *o = worst / scale;
    }
    out
}

#[test]
fn paper_tir_files_reproduce_the_paper_tyre_lane_change() {
    // Peak ay 2.6, 4.8 and 6.5 m/s2 at mu = 0.85 (the last well into the non-linear range);
    // measured differences 0.4-0.6 % in ay, yaw rate and Y, 1.1-1.9 % in vy.
    for (amplitude, bound) in [(0.03, 0.03), (0.06, 0.03), (0.09, 0.05)] {
        let paper = lane_change(VehicleParams::default().wheel_tyres(), amplitude);
        let file = lane_change(paper_files(), amplitude);
        let peak_ay = paper.iter().map(|s| s[0].abs()).fold(0.0, f64::max);
        let d = differences(&paper, &file);
        eprintln!(
            "amplitude {amplitude} rad, peak ay {peak_ay:.2} m/s2: largest difference \
             ay {:.2} %, yaw rate {:.2} %, vy {:.2} %, Y {:.2} %",
            100.0 * d[0],
            100.0 * d[1],
            100.0 * d[2],
            100.0 * d[3]
        );
        assert!(
            peak_ay > 40.0 * amplitude,
            "the manoeuvre does something: {peak_ay}"
        );
        for (name, value) in ["ay", "yaw rate", "vy", "Y"].iter().zip(d) {
            assert!(value < bound, "{name}: {:.2} % of its peak", 100.0 * value);
        }
    }
}
