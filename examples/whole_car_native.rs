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
    black_box(whole_car_lane_change(&outputs, &mut values));
    let mut walls: Vec<f64> = (0..repeat)
        .map(|_| {
            let start = Instant::now();
            black_box(whole_car_lane_change(&outputs, &mut values));
            start.elapsed().as_secs_f64()
        })
        .collect();
    walls.sort_by(f64::total_cmp);
    let median = walls[walls.len() / 2];
    println!(
        "SbwVehicle natively, {WHOLE_CAR_STOP} s lane change, {WHOLE_CAR_STEP} s steps, {} Real outputs read: median of {repeat} {:.1} ms, {:.0}x real time",
        outputs.len(),
        median * 1e3,
        WHOLE_CAR_STOP / median
    );
}
