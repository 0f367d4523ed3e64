//! The whole car natively: SbwVehicle's default experiment (the ISO 3888-1 lane change at
//! 60 km/h over 10 s) through the exported FMI 2.0 functions of the library, driven the way
//! `fmpy.simulate_fmu(..., output_interval=0.01)` drives it (`fmi2DoStep` of 10 ms, every Real
//! output read after each step), with no Python in the loop. Prints the median wall time of
//! `--repeat` runs (instantiation and initialization included) and the real-time factor;
//! `examples/benchmark_system.py` runs it beside the fmpy and master figures.
//!
//!     cargo run --profile fmu --example whole_car_native [-- --repeat 9]
//!
//! (`fmu`: the profile of the shipped binaries, Cargo.toml.)

#[path = "../tests/linked/mod.rs"]
mod linked;

use linked::*;
use std::hint::black_box;
use std::time::Instant;

/// Simulated time of the default experiment [s] and the communication step [s].
const STOP: f64 = 10.0;
const STEP: f64 = 0.01;

/// One run of the default experiment; returns the last value of the first output.
fn run(outputs: &[u32], values: &mut [f64]) -> f64 {
    let instance = initialized("SbwVehicle", 1);
    let steps = (STOP / STEP).round() as u32;
    for k in 0..steps {
        // SAFETY: a live CS instance and arrays of the given lengths.
        unsafe {
            assert_eq!(fmi2DoStep(instance, f64::from(k) * STEP, STEP, 1), 0);
            fmi2GetReal(
                instance,
                outputs.as_ptr(),
                outputs.len(),
                values.as_mut_ptr(),
            );
        }
    }
    // SAFETY: freed once.
    unsafe { fmi2FreeInstance(instance) };
    values[0]
}

fn repeat_argument() -> Result<usize, String> {
    let mut args = std::env::args().skip(1);
    match (args.next().as_deref(), args.next()) {
        (None, _) => Ok(9),
        (Some("--repeat"), Some(n)) => n
            .parse::<usize>()
            .ok()
            .filter(|&n| n > 0)
            .ok_or_else(|| format!("--repeat {n}: not a positive whole number")),
        _ => Err("usage: whole_car_native [--repeat N]".into()),
    }
}

fn main() {
    let repeat = repeat_argument().unwrap_or_else(|why| {
        eprintln!("whole_car_native: {why}");
        std::process::exit(2)
    });
    let outputs = output_vrs("SbwVehicle");
    let mut values = vec![0.0; outputs.len()];
    black_box(run(&outputs, &mut values));
    let mut walls: Vec<f64> = (0..repeat)
        .map(|_| {
            let start = Instant::now();
            black_box(run(&outputs, &mut values));
            start.elapsed().as_secs_f64()
        })
        .collect();
    walls.sort_by(f64::total_cmp);
    let median = walls[walls.len() / 2];
    println!(
        "SbwVehicle natively, {STOP} s lane change, {STEP} s steps, {} Real outputs read: median of {repeat} {:.1} ms, {:.0}x real time",
        outputs.len(),
        median * 1e3,
        STOP / median
    );
}
