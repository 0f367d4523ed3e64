//! Tyre characteristics of the default car, straight from the pure-Rust tyre API
//! (`sbw4ws::models::tyre`, no FMI): the front tyre that `VehicleParams::axle_tyres()` builds,
//! once as a Magic Formula tyre and once as a Dugoff tyre.
//!
//! ```text
//! cargo run --release --example tyre_curves [-- OUT_DIR]      (default docs/data)
//! ```
//!
//! Writes, in long format (one row per model, load or friction, and slip):
//!
//! - `tyre_fy_alpha_load.csv`: pure side slip, `Fy(alpha)` at 0.5, 1 and 1.5 times the
//!   front static wheel load, `mu = 0.85`;
//! - `tyre_fx_kappa_load.csv`: pure longitudinal slip, `Fx(kappa)`, same loads and `mu`;
//! - `tyre_mz_alpha_load.csv`: aligning moment `Mz(alpha)`, same loads and `mu`;
//! - `tyre_fy_alpha_mu.csv`: `Fy(alpha)` and `Mz(alpha)` at the static load for
//!   `mu = 0.2, 0.4, 0.6, 0.8` (the thesis's Table 4.3 range);
//! - `tyre_peaks.csv`: for every curve, the slip at the force peak (Magic Formula) or at
//!   90 % of the sliding force (Dugoff, which has no peak), and the force there.
//!
//! Dugoff's adhesion reduction `mu (1 - A_s V_s)` depends on the sliding speed, so the
//! wheel speed `vx_wheel` is fixed at 20 m/s for every curve (the FMU passes each wheel's
//! own speed). `examples/plot_tyres.py` turns the CSVs into `docs/figures/tyre_*.png`.

use sbw4ws::models::tyre::{AnyTyre, Tyre, TyreInput, TyreModel};
use sbw4ws::models::vehicle::VehicleParams;
use std::error::Error;
use std::fmt::Write as _;
use std::fs;
use std::path::{Path, PathBuf};

/// Wheel speed used for Dugoff's sliding speed [m/s].
const VX_WHEEL: f64 = 20.0;
/// Road friction of the load sweeps (Table 4.3's dry asphalt, the FMU's default).
const MU_DRY: f64 = 0.85;
const LOAD_FACTORS: [f64; 3] = [0.5, 1.0, 1.5];
const MUS: [f64; 4] = [0.2, 0.4, 0.6, 0.8];
const DEG: f64 = std::f64::consts::PI / 180.0;

/// The front tyre of the default car with the given model.
fn front_tyre(model: TyreModel) -> (AnyTyre, f64) {
    let params = VehicleParams {
        tire_model: model,
        ..VehicleParams::default()
    };
    let static_wheel_load = 0.5 * params.geometry().axle_static[0];
    (params.axle_tyres()[0], static_wheel_load)
}

fn model_name(model: TyreModel) -> &'static str {
    match model {
        TyreModel::MagicFormula => "MagicFormula",
        TyreModel::Dugoff => "Dugoff",
    }
}

fn input(alpha: f64, kappa: f64, fz: f64, mu: f64) -> TyreInput {
    TyreInput {
        alpha,
        kappa,
        fz,
        mu,
        vx_wheel: VX_WHEEL,
    }
}

/// `n + 1` equally spaced points from `a` to `b`.
fn grid(a: f64, b: f64, n: usize) -> impl Iterator<Item = f64> {
    (0..=n).map(move |i| a + (b - a) * i as f64 / n as f64)
}

/// Slip angles -20..20 deg in 0.05 deg steps.
fn alphas_deg() -> impl Iterator<Item = f64> {
    grid(-20.0, 20.0, 800)
}

/// Where a positive-slip curve `f(s)` peaks; for a curve that never falls (Dugoff), where
/// it first reaches 90 % of its value at the end of the scan. Returns (slip, force, kind).
fn peak_of(f: impl Fn(f64) -> f64, s_max: f64) -> (f64, f64, &'static str) {
    let n = 20_000;
    let samples: Vec<(f64, f64)> = grid(0.0, s_max, n).map(|s| (s, f(s))).collect();
    let (i_max, &(s_pk, f_pk)) = samples
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.1.total_cmp(&b.1.1))
        .expect("non-empty scan");
    if i_max < n {
        return (s_pk, f_pk, "peak");
    }
    let end = samples[n].1;
    let &(s90, f90) = samples
        .iter()
        .find(|(_, v)| *v >= 0.9 * end)
        .expect("the end reaches 90 % of itself");
    (s90, f90, "90pct_of_sliding")
}

fn write(dir: &Path, name: &str, text: &str) -> Result<(), Box<dyn Error>> {
    let path = dir.join(name);
    fs::write(&path, text)?;
    println!("wrote {}", path.display());
    Ok(())
}

fn main() -> Result<(), Box<dyn Error>> {
    let out: PathBuf = std::env::args_os()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("docs/data"));
    fs::create_dir_all(&out)?;

    let models = [TyreModel::MagicFormula, TyreModel::Dugoff];
    let mut fy_load = String::from("model,load_factor,fz_N,mu,alpha_deg,fy_N,grip\n");
    let mut fx_load = String::from("model,load_factor,fz_N,mu,kappa,fx_N,grip\n");
    let mut mz_load = String::from("model,load_factor,fz_N,mu,alpha_deg,mz_Nm,fy_N\n");
    let mut fy_mu = String::from("model,fz_N,mu,alpha_deg,fy_N,mz_Nm,grip\n");
    let mut peaks = String::from(
        "model,curve,load_factor,fz_N,mu,kind,slip,slip_deg,force_N,force_over_mu_fz\n",
    );

    for model in models {
        let (tyre, fz0) = front_tyre(model);
        let name = model_name(model);
        for lf in LOAD_FACTORS {
            let fz = lf * fz0;
            for a in alphas_deg() {
                let f = tyre.forces(&input(a * DEG, 0.0, fz, MU_DRY));
                writeln!(
                    fy_load,
                    "{name},{lf},{fz:.3},{MU_DRY},{a:.2},{:.6},{:.6}",
                    f.fy, f.grip
                )?;
                writeln!(
                    mz_load,
                    "{name},{lf},{fz:.3},{MU_DRY},{a:.2},{:.6},{:.6}",
                    f.mz, f.fy
                )?;
            }
            for k in grid(-1.0, 1.0, 800) {
                let f = tyre.forces(&input(0.0, k, fz, MU_DRY));
                writeln!(
                    fx_load,
                    "{name},{lf},{fz:.3},{MU_DRY},{k:.4},{:.6},{:.6}",
                    f.fx, f.grip
                )?;
            }
            let (a, fy, kind) = peak_of(|a| tyre.forces(&input(a, 0.0, fz, MU_DRY)).fy, 30.0 * DEG);
            writeln!(
                peaks,
                "{name},Fy(alpha),{lf},{fz:.3},{MU_DRY},{kind},{a:.6},{:.3},{fy:.3},{:.4}",
                a / DEG,
                fy / (MU_DRY * fz)
            )?;
            let (k, fx, kind) = peak_of(|k| tyre.forces(&input(0.0, k, fz, MU_DRY)).fx, 1.0);
            writeln!(
                peaks,
                "{name},Fx(kappa),{lf},{fz:.3},{MU_DRY},{kind},{k:.6},,{fx:.3},{:.4}",
                fx / (MU_DRY * fz)
            )?;
            let (a, mz, kind) =
                peak_of(|a| -tyre.forces(&input(a, 0.0, fz, MU_DRY)).mz, 30.0 * DEG);
            writeln!(
                peaks,
                "{name},-Mz(alpha),{lf},{fz:.3},{MU_DRY},{kind},{a:.6},{:.3},{mz:.3},",
                a / DEG
            )?;
        }
        for mu in MUS {
            for a in alphas_deg() {
                let f = tyre.forces(&input(a * DEG, 0.0, fz0, mu));
                writeln!(
                    fy_mu,
                    "{name},{fz0:.3},{mu},{a:.2},{:.6},{:.6},{:.6}",
                    f.fy, f.mz, f.grip
                )?;
            }
            let (a, fy, kind) = peak_of(|a| tyre.forces(&input(a, 0.0, fz0, mu)).fy, 30.0 * DEG);
            writeln!(
                peaks,
                "{name},Fy(alpha),1,{fz0:.3},{mu},{kind},{a:.6},{:.3},{fy:.3},{:.4}",
                a / DEG,
                fy / (mu * fz0)
            )?;
        }
    }

    write(&out, "tyre_fy_alpha_load.csv", &fy_load)?;
    write(&out, "tyre_fx_kappa_load.csv", &fx_load)?;
    write(&out, "tyre_mz_alpha_load.csv", &mz_load)?;
    write(&out, "tyre_fy_alpha_mu.csv", &fy_mu)?;
    write(&out, "tyre_peaks.csv", &peaks)?;
    print!("{peaks}");
    Ok(())
}
