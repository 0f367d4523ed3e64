//! Cost of one tyre evaluation (`Tyre::forces`, combined slip), side by side: the paper's
//! Magic Formula (the default tyre of Vehicle4WS) and the MF 6.1 tyre read from
//! `resources/tyres/paper_front.tir`, over the same 64 slip states.

use criterion::{Criterion, criterion_group, criterion_main};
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

criterion_group!(benches, tyres);
criterion_main!(benches);
