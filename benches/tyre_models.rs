//! Cost of one tyre evaluation (`Tyre::forces`, combined slip), side by side: the paper's
//! Magic Formula (the default tyre of Vehicle4WS) and the MF 6.1 tyre read from
//! `resources/tyres/paper_front.tir`, over the same 64 slip states; and what it costs the
//! FMU: one second of Vehicle4WS (1000 `fmi2DoStep` of 1 ms, each 4 RK4 stages and 16 tyre
//! evaluations) through the C ABI, from the start speed `vx0` (20 m/s) with 0.05 rad of front steer, with the
//! default tyre and with the paper `.tir` pair in `tyre_file_front/rear`. Each iteration
//! restores the FMU state of t = 0 first, so every one runs the same second (a car left
//! to roll on for minutes would come to rest and be timed on subnormal numbers).

#[path = "../tests/linked/mod.rs"]
mod linked;

use criterion::{Criterion, criterion_group, criterion_main};
use linked::*;
use sbw4ws::models::tyre::mf61::Mf61;
use sbw4ws::models::tyre::{Tyre, TyreInput};
use sbw4ws::models::vehicle::VehicleParams;
use std::hint::black_box;
use std::path::Path;

fn inputs() -> Vec<TyreInput> {
    let mut v = Vec::new();
    for i in 0..8 {
        for j in 0..8 {
            v.push(TyreInput {
                alpha: (i as f64 - 3.5) * 0.03,
                kappa: (j as f64 - 3.5) * 0.04,
                fz: 3000.0 + 300.0 * i as f64,
                mu: 0.85,
                vx_wheel: 20.0,
            });
        }
    }
    v
}

fn run<T: Tyre>(c: &mut Criterion, name: &str, tyre: &T) {
    let inputs = inputs();
    c.bench_function(name, |b| {
        b.iter(|| {
            let mut sum = 0.0;
            for input in &inputs {
                let f = tyre.forces(black_box(input));
                sum += f.fx + f.fy + f.mz;
            }
            black_box(sum)
        })
    });
}

fn tyres(c: &mut Criterion) {
    let paper = VehicleParams::default().axle_tyres()[0];
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("resources/tyres/paper_front.tir");
    let mf61 = Mf61::read(&path).expect("the shipped file reads");
    run(c, "tyre/paper Magic Formula x64", &paper);
    run(c, "tyre/MF 6.1 paper_front.tir x64", &mf61);
}

fn vehicle_do_step(c: &mut Criterion) {
    let (front, rear) = (
        shipped_tyre("paper_front.tir"),
        shipped_tyre("paper_rear.tir"),
    );
    let runs: [(&str, Vec<(&str, &str)>); 2] = [
        ("paper tyre (tire_model)", vec![]),
        (
            "MF 6.1 paper_front/rear.tir",
            vec![("tyre_file_front", &front), ("tyre_file_rear", &rear)],
        ),
    ];
    let md = sbw4ws::fmus::find_by_identifier("Vehicle4WS")
        .unwrap()
        .description;
    let steer: Vec<u32> = md
        .variables
        .iter()
        .filter(|v| v.name == "delta_fl" || v.name == "delta_fr")
        .map(|v| v.value_reference)
        .collect();
    let mut group = c.benchmark_group("Vehicle4WS 1 s of 1 ms fmi2DoStep");
    for (name, strings) in runs {
        let instance = initialized_with("Vehicle4WS", 1, &strings);
        let mut start = std::ptr::null_mut();
        // SAFETY: a live instance, two value references with two values, a fresh token.
        unsafe {
            assert_eq!(
                fmi2SetReal(instance, steer.as_ptr(), 2, [0.05; 2].as_ptr()),
                0
            );
            assert_eq!(fmi2GetFMUstate(instance, &mut start), 0);
        }
        group.bench_function(name, |b| {
            b.iter(|| {
                // SAFETY: a live CS instance and a state of it.
                unsafe {
                    assert_eq!(fmi2SetFMUstate(instance, start), 0);
                    for k in 0..1000 {
                        assert_eq!(fmi2DoStep(instance, f64::from(k) * 1e-3, 1e-3, 1), 0);
                    }
                }
            })
        });
        // SAFETY: freed once (with its state).
        unsafe { fmi2FreeInstance(instance) };
    }
    group.finish();
}

criterion_group!(benches, tyres, vehicle_do_step);
criterion_main!(benches);
