//! Tyre curves of every `.tir` file shipped in `resources/tyres/`, read and evaluated by the
//! crate's Magic Formula 6.1 / 5.2 (`sbw4ws::models::tyre::mf61`), next to the paper's tyre
//! of the same axle (the default `VehicleParams::axle_tyres()`, front for files whose name
//! does not say `rear`).
//!
//! ```text
//! cargo run --release --example mf_tyre_curves [-- OUT_DIR]      (default docs/data)
//! ```
//!
//! Writes `tyre_mf_curves.csv` in long format: `file, model (mf | paper), curve, load_factor,
//! fz_N, mu, alpha_deg, kappa, fx_N, fy_N, mz_Nm`, with the curves
//! `fy_alpha` (pure side slip), `fx_kappa` (pure longitudinal slip), and `combined`
//! (`kappa` swept at `alpha` = 2, 4 and 8 deg, static load), all at `mu = 0.85` and loads 0.5,
//! 1 and 1.5 times the file's `FNOMIN`. `examples/plot_mf_tyres.py` plots it into
//! `docs/figures/tyre_mf_*.png`.

use sbw4ws::models::tyre::mf61::Mf61;
use sbw4ws::models::tyre::{AnyTyre, Tyre, TyreForces, TyreInput};
use sbw4ws::models::vehicle::VehicleParams;
use std::error::Error;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

const MU: f64 = 0.85;
const DEG: f64 = std::f64::consts::PI / 180.0;

fn input(alpha: f64, kappa: f64, fz: f64) -> TyreInput {
    TyreInput {
        alpha,
        kappa,
        fz,
        mu: MU,
        vx_wheel: 20.0,
    }
}

fn row(
    csv: &mut String,
    head: &str,
    (alpha, kappa): (f64, f64),
    f: TyreForces,
) -> std::fmt::Result {
    writeln!(
        csv,
        "{head},{:.3},{kappa:.4},{:.4},{:.4},{:.4}",
        alpha / DEG,
        f.fx,
        f.fy,
        f.mz
    )
}

fn main() -> Result<(), Box<dyn Error>> {
    let out: PathBuf = std::env::args_os()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("docs/data"));
    std::fs::create_dir_all(&out)?;
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("resources/tyres");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)?
        .map(|e| e.map(|e| e.path()))
        .collect::<Result<_, _>>()?;
    files.retain(|p| p.extension().is_some_and(|e| e == "tir"));
    files.sort();
    let paper = VehicleParams::default().axle_tyres();

    let mut csv =
        String::from("file,model,curve,load_factor,fz_N,mu,alpha_deg,kappa,fx_N,fy_N,mz_Nm\n");
    for path in files {
        let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("?");
        let mf = Mf61::read(&path)?;
        let axle: AnyTyre = paper[usize::from(name.contains("rear"))];
        let fz0 = mf.nominal_load();
        let models: [(&str, AnyTyre); 2] = [("mf", AnyTyre::Mf61(mf)), ("paper", axle)];
        for (model, tyre) in models {
            for lf in [0.5, 1.0, 1.5] {
                let fz = lf * fz0;
                let head = |curve: &str| format!("{name},{model},{curve},{lf},{fz:.1},{MU}");
                for i in 0..=100 {
                    let a = i as f64 * 0.2 * DEG;
                    row(
                        &mut csv,
                        &head("fy_alpha"),
                        (a, 0.0),
                        tyre.forces(&input(a, 0.0, fz)),
                    )?;
                }
                for i in -100..=100 {
                    let k = i as f64 * 0.01;
                    row(
                        &mut csv,
                        &head("fx_kappa"),
                        (0.0, k),
                        tyre.forces(&input(0.0, k, fz)),
                    )?;
                }
            }
            for a_deg in [2.0, 4.0, 8.0] {
                let head = format!("{name},{model},combined,1,{fz0:.1},{MU}");
                for i in -100..=100 {
                    let (a, k) = (a_deg * DEG, i as f64 * 0.003);
                    row(&mut csv, &head, (a, k), tyre.forces(&input(a, k, fz0)))?;
                }
            }
        }
        println!("{name}: {}", mf_summary(&mf));
    }
    let path = out.join("tyre_mf_curves.csv");
    std::fs::write(&path, csv)?;
    println!("wrote {}", path.display());
    Ok(())
}

/// Nominal load, cornering and slip stiffness at it, peaks at mu = 0.85.
fn mf_summary(mf: &Mf61) -> String {
    let fz0 = mf.nominal_load();
    format!(
        "FNOMIN {fz0:.1} N, K_alpha {:.0} N/rad, K_kappa {:.0} N, Dy {:.0} N, Dx {:.0} N at mu {MU}",
        -mf.cornering_stiffness(fz0),
        mf.longitudinal_stiffness(fz0),
        mf.lateral_peak(fz0, MU),
        mf.longitudinal_peak(fz0, MU)
    )
}
