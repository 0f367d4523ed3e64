//! Prints the LQG design of the steer-by-wire controller as JSON, straight from the
//! pure-Rust API (`sbw4ws::models::lqg`, no FMI): `LqgParams::default()` with overrides
//! given by the names of `modelDescription/LqgController.xml`.
//!
//! ```text
//! cargo run --release --example lqg_design -- [NAME=VALUE ...]
//! cargo run --release --example lqg_design -- J1=0.08 sigma_theta=5e-3
//! cargo run --release --example lqg_design -- architecture=Mechanical Ts=2e-3
//! ```
//!
//! Names: the plant block `architecture` (`Mechanical`, `SteerByWire` or the enumeration
//! values 1, 2), `J1 B1 K1 L1 R1 Ke1 Kt1 J2 B2 K2 L2 R2 Ke2 Kt2 K_col B_col n Q u_max eta`;
//! the controller `Ts sigma_theta seed use_kalman` (`true`/`false`/`1`/`0`); the weights
//! `q_track q_track_rate q_integral q_feel feel_damping r_u1 r_u2 w_hum w_ext`.
//!
//! On success the JSON of `design_report` (every matrix: `A`, `B`, `Ad`, `Bd`, the LQR
//! problem and its solution `X_lqr`, `K`, the Kalman problem and `P_kf`, `M`, `L`, the
//! poles) goes to standard output and the exit code is 0. An unknown name or a value that
//! does not parse exits with 2, a design that `LqgDesign::new` refuses (a bad parameter,
//! a Riccati equation that fails) with 1; either way one line on standard error says why.
//! `tests/python/test_lqg.py` compares the report with SciPy.

use sbw4ws::models::lqg::{LqgDesign, LqgParams, design_report};
use sbw4ws::models::steer_by_wire::Architecture;
use std::io::Write as _;
use std::process::ExitCode;

/// Applies one `NAME=VALUE` override to `params`.
fn apply(params: &mut LqgParams, name: &str, value: &str) -> Result<(), String> {
    let number = || {
        value
            .parse::<f64>()
            .map_err(|e| format!("{name}: `{value}` is not a number ({e})"))
    };
    let p = &mut params.plant;
    let w = &mut params.weights;
    let slot: &mut f64 = match name {
        "architecture" => {
            p.architecture = match value {
                "Mechanical" | "1" => Architecture::Mechanical,
                "SteerByWire" | "2" => Architecture::SteerByWire,
                _ => {
                    return Err(format!(
                        "architecture: `{value}` is not Mechanical or SteerByWire"
                    ));
                }
            };
            return Ok(());
        }
        "use_kalman" => {
            params.use_kalman = match value {
                "true" | "1" => true,
                "false" | "0" => false,
                _ => return Err(format!("use_kalman: `{value}` is not true or false")),
            };
            return Ok(());
        }
        "seed" => {
            params.seed = value
                .parse::<u64>()
                .map_err(|e| format!("seed: `{value}` is not a non-negative integer ({e})"))?;
            return Ok(());
        }
        "J1" => &mut p.j1,
        "B1" => &mut p.b1,
        "K1" => &mut p.k1,
        "L1" => &mut p.l1,
        "R1" => &mut p.r1,
        "Ke1" => &mut p.ke1,
        "Kt1" => &mut p.kt1,
        "J2" => &mut p.j2,
        "B2" => &mut p.b2,
        "K2" => &mut p.k2,
        "L2" => &mut p.l2,
        "R2" => &mut p.r2,
        "Ke2" => &mut p.ke2,
        "Kt2" => &mut p.kt2,
        "K_col" => &mut p.k_col,
        "B_col" => &mut p.b_col,
        "n" => &mut p.n,
        "Q" => &mut p.q,
        "u_max" => &mut p.u_max,
        "eta" => &mut p.eta,
        "Ts" => &mut params.ts,
        "sigma_theta" => &mut params.sigma_theta,
        "q_track" => &mut w.q_track,
        "q_track_rate" => &mut w.q_track_rate,
        "q_integral" => &mut w.q_integral,
        "q_feel" => &mut w.q_feel,
        "feel_damping" => &mut w.feel_damping,
        "r_u1" => &mut w.r_u1,
        "r_u2" => &mut w.r_u2,
        "w_hum" => &mut w.w_hum,
        "w_ext" => &mut w.w_ext,
        _ => return Err(format!("unknown parameter `{name}`")),
    };
    *slot = number()?;
    Ok(())
}

/// The parameters from the command-line arguments.
fn parse(args: impl Iterator<Item = String>) -> Result<LqgParams, String> {
    let mut params = LqgParams::default();
    for arg in args {
        let (name, value) = arg
            .split_once('=')
            .ok_or_else(|| format!("`{arg}` is not NAME=VALUE"))?;
        apply(&mut params, name.trim(), value.trim())?;
    }
    Ok(params)
}

fn main() -> ExitCode {
    let params = match parse(std::env::args().skip(1)) {
        Ok(params) => params,
        Err(e) => {
            eprintln!("lqg_design: {e}");
            return ExitCode::from(2);
        }
    };
    match LqgDesign::new(&params) {
        Ok(design) => {
            // A closed pipe (`| head`) is not an error of the design.
            let mut out = std::io::stdout().lock();
            match writeln!(out, "{}", design_report(&design)) {
                Ok(()) => ExitCode::SUCCESS,
                Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => ExitCode::SUCCESS,
                Err(e) => {
                    eprintln!("lqg_design: cannot write the report: {e}");
                    ExitCode::from(1)
                }
            }
        }
        Err(e) => {
            eprintln!("lqg_design: design failed: {e}");
            ExitCode::from(1)
        }
    }
}
