//! Cost of the FMI hot paths of every plant FMU, through the exported C functions:
//! `fmi2DoStep` over 1 ms and `fmi2GetReal` of all outputs.

#[path = "../tests/linked/mod.rs"]
mod linked;

use criterion::{Criterion, criterion_group, criterion_main};
use linked::*;
use std::hint::black_box;

const PLANTS: [&str; 2] = ["SteerByWire", "Vehicle4WS"];

fn do_step(c: &mut Criterion) {
    for id in PLANTS {
        let instance = initialized(id, 1);
        let mut t = 0.0;
        c.bench_function(&format!("{id}/fmi2DoStep 1 ms"), |b| {
            b.iter(|| {
                // SAFETY: a live CS instance.
                let status = unsafe { fmi2DoStep(instance, t, 1e-3, 1) };
                t += 1e-3;
                black_box(status)
            })
        });
        // SAFETY: freed once.
        unsafe { fmi2FreeInstance(instance) };
    }
}

fn get_outputs(c: &mut Criterion) {
    for id in PLANTS {
        let instance = initialized(id, 1);
        let vrs = output_vrs(id);
        let mut values = vec![0.0; vrs.len()];
        c.bench_function(
            &format!("{id}/fmi2GetReal all {} outputs", vrs.len()),
            |b| {
                b.iter(|| {
                    // SAFETY: arrays of vrs.len() elements.
                    black_box(unsafe {
                        fmi2GetReal(instance, vrs.as_ptr(), vrs.len(), values.as_mut_ptr())
                    })
                })
            },
        );
        // SAFETY: freed once.
        unsafe { fmi2FreeInstance(instance) };
    }
}

criterion_group!(benches, do_step, get_outputs);
criterion_main!(benches);
