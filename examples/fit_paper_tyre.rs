//! Fits the paper's tyre (the default Magic Formula of `models::tyre::magic_formula` with
//! Table 4.2's stiffnesses, one tyre per axle referred to its static wheel load) in MF 6.1
//! form and writes `resources/tyres/paper_front.tir` and `paper_rear.tir`.
//!
//! Pure slip maps exactly: `Kyα = PKY1 Fz0 sin(2 atan(Fz / (PKY2 Fz0)))` is the paper's
//! rational stiffness law with `PKY2 = c2`, `PKY1 = c_alpha (c2^2 + 1) / (2 c2 Fz0)`;
//! `Kxκ = PKX1 Fz` with `PKX1 = C_s / Fz0`; `μ = PD1 + PD2 dfz` with `PD1 = 1`,
//! `PD2 = p_D`; `C`, `E` as they stand (MF 6.1 evaluates `tan α` where the paper uses `α`,
//! the one pure-slip difference). The residual moment of `Fx` on the laterally deflected
//! patch maps exactly to `SSZ2 = -Fz0 / (R0 c_y)`, and the trail at zero slip to
//! `QDZ1 = t0 / R0`. Fitted by Nelder–Mead, at the default road friction 0.85 and loads
//! 0.5, 1 and 1.5 `Fz0`: the combined-slip weighting (`RBX1`, `RBX2`, `RCX1`, `REX1`;
//! `RBY1`, `RBY2`, `RCY1`, `REY1`) and the trail's shape (`QBZ1`–`QBZ3`, `QCZ1`, `QEZ1`,
//! `QEZ2`). Prints the fit error (RMS and largest, as a share of the peak `mu Fz0`) and
//! writes it into each file's header.
//!
//! Run: `cargo run --release --example fit_paper_tyre`

use sbw4ws::models::tyre::mf61::Mf61;
use sbw4ws::models::tyre::tir::TirFile;
use sbw4ws::models::tyre::{AnyTyre, MagicFormula, Tyre, TyreInput};
use sbw4ws::models::vehicle::VehicleParams;
use std::fmt::Write as _;

const MU: f64 = 0.85;
const LOAD_RATIOS: [f64; 3] = [0.5, 1.0, 1.5];
const DEG: f64 = std::f64::consts::PI / 180.0;

/// Minimises `f` from `x0` by Nelder–Mead with initial steps `step`.
fn nelder_mead(f: &dyn Fn(&[f64]) -> f64, x0: &[f64], step: &[f64], iterations: usize) -> Vec<f64> {
    let n = x0.len();
    let mut simplex: Vec<(Vec<f64>, f64)> = (0..=n)
        .map(|i| {
            let mut x = x0.to_vec();
            if i > 0 {
                x[i - 1] += step[i - 1];
            }
            let v = f(&x);
            (x, v)
        })
        .collect();
    for _ in 0..iterations {
        simplex.sort_by(|a, b| a.1.total_cmp(&b.1));
        let centroid: Vec<f64> = (0..n)
            .map(|j| simplex[..n].iter().map(|p| p.0[j]).sum::<f64>() / n as f64)
            .collect();
        let along = |t: f64| -> Vec<f64> {
            (0..n)
                .map(|j| centroid[j] + t * (simplex[n].0[j] - centroid[j]))
                .collect()
        };
        let reflected = along(-1.0);
        let fr = f(&reflected);
        if fr < simplex[0].1 {
            let expanded = along(-2.0);
            let fe = f(&expanded);
            simplex[n] = if fe < fr {
                (expanded, fe)
            } else {
                (reflected, fr)
            };
        } else if fr < simplex[n - 1].1 {
            simplex[n] = (reflected, fr);
        } else {
            let contracted = along(0.5);
            let fc = f(&contracted);
            if fc < simplex[n].1 {
                simplex[n] = (contracted, fc);
            } else {
                let best = simplex[0].0.clone();
                for p in simplex.iter_mut().skip(1) {
                    p.0 = (0..n).map(|j| 0.5 * (best[j] + p.0[j])).collect();
                    p.1 = f(&p.0);
                }
            }
        }
    }
    simplex.sort_by(|a, b| a.1.total_cmp(&b.1));
    simplex[0].0.clone()
}

/// The grid of slips the fit compares on: slip angle [rad] and longitudinal slip.
fn grid() -> Vec<(f64, f64)> {
    let mut g = Vec::new();
    for i in -8..=8 {
        for j in -8..=8 {
            g.push((i as f64 * 1.5 * DEG, j as f64 * 0.025));
        }
    }
    g
}

/// Which quantity a fit compares.
#[derive(Clone, Copy)]
enum Quantity {
    Fx,
    Fy,
    Mz,
}

/// RMS and largest difference of `quantity` between the two tyres over the grid and the
/// loads, each as a share of its scale (`mu Fz` for forces, the paper's largest `|Mz|` at
/// that load for the moment).
fn error(paper: &MagicFormula, mf: &Mf61, fz0: f64, quantity: Quantity) -> (f64, f64) {
    let (mut sum, mut worst, mut n) = (0.0, 0.0f64, 0);
    for ratio in LOAD_RATIOS {
        let fz = ratio * fz0;
        let input = |alpha, kappa| TyreInput {
            alpha,
            kappa,
            fz,
            mu: MU,
            vx_wheel: 20.0,
        };
        let pick = |f: sbw4ws::models::tyre::TyreForces| match quantity {
            Quantity::Fx => f.fx,
            Quantity::Fy => f.fy,
            Quantity::Mz => f.mz,
        };
        let scale = match quantity {
            Quantity::Mz => grid()
                .iter()
                .map(|&(a, k)| pick(paper.forces(&input(a, k))).abs())
                .fold(0.0, f64::max),
            _ => MU * fz,
        };
        for (a, k) in grid() {
            let d = (pick(paper.forces(&input(a, k))) - pick(mf.forces(&input(a, k)))) / scale;
            sum += d * d;
            worst = worst.max(d.abs());
            n += 1;
        }
    }
    ((sum / n as f64).sqrt(), worst)
}

/// The file's text: the exact coefficients of the module documentation and the fitted ones
/// (`fitted`: RBX1 RBX2 RCX1 REX1 RBY1 RBY2 RCY1 REY1 QBZ1 QBZ2 QBZ3 QCZ1 QEZ1 QEZ2).
fn tir_text(
    params: &VehicleParams,
    axle: &str,
    c_alpha: f64,
    fz0: f64,
    fitted: &[f64],
    header: &str,
) -> String {
    let p = params;
    let c2 = p.kalpha_peak_load;
    let pky1 = -c_alpha * (c2 * c2 + 1.0) / (2.0 * c2 * fz0);
    let mut t = String::new();
    let _ = write!(
        t,
        "$------------------------------------------------------------------------ header\n\
         ! The {axle} tyre of J. P. Wideberg, \"Vehicle dynamics of a car with independent\n\
         ! four wheel steering\" (University of Seville), Table 4.2 of the steer-by-wire/LQG\n\
         ! thesis, in MF 6.1 form: written by sbw4ws's examples/fit_paper_tyre.rs (MIT).\n\
         ! Pure slip is the paper's exactly (up to MF 6.1's tan(alpha)); combined slip and\n\
         ! the aligning moment are fitted to the paper's tyre at mu = {MU}, Fz/FNOMIN = 0.5, 1, 1.5:\n\
         {header}\
         $------------------------------------------------------------------------ units\n\
         [UNITS]\n\
         LENGTH = 'meter'\n\
         FORCE = 'newton'\n\
         ANGLE = 'radian'\n\
         MASS = 'kg'\n\
         TIME = 'second'\n\
         [MODEL]\n\
         FITTYP = 61\n\
         TYRESIDE = 'LEFT'\n\
         LONGVL = 20\n\
         [DIMENSION]\n\
         UNLOADED_RADIUS = {r0}\n\
         [VERTICAL]\n\
         FNOMIN = {fz0}\n\
         [SCALING_COEFFICIENTS]\n\
         LFZO = 1\n\
         LMUX = 1\n\
         LMUY = 1\n\
         LKX = 1\n\
         LKY = 1\n\
         [LONGITUDINAL_COEFFICIENTS]\n\
         PCX1 = {pcx1}\n\
         PDX1 = 1\n\
         PDX2 = {pd2}\n\
         PEX1 = {pex1}\n\
         PKX1 = {pkx1}\n\
         RBX1 = {rbx1}\n\
         RBX2 = {rbx2}\n\
         RCX1 = {rcx1}\n\
         REX1 = {rex1}\n\
         [LATERAL_COEFFICIENTS]\n\
         PCY1 = {pcy1}\n\
         PDY1 = 1\n\
         PDY2 = {pd2}\n\
         PEY1 = {pey1}\n\
         PKY1 = {pky1}\n\
         PKY2 = {c2}\n\
         PKY4 = 2\n\
         RBY1 = {rby1}\n\
         RBY2 = {rby2}\n\
         RCY1 = {rcy1}\n\
         REY1 = {rey1}\n\
         [ROLLING_COEFFICIENTS]\n\
         QSY1 = {qsy1}\n\
         [ALIGNING_COEFFICIENTS]\n\
         QBZ1 = {qbz1}\n\
         QBZ2 = {qbz2}\n\
         QBZ3 = {qbz3}\n\
         QCZ1 = {qcz1}\n\
         QDZ1 = {qdz1}\n\
         QEZ1 = {qez1}\n\
         QEZ2 = {qez2}\n\
         SSZ2 = {ssz2}\n",
        r0 = p.rw,
        pcx1 = p.mf_c_x,
        pd2 = p.mf_load_sens,
        pex1 = p.mf_e_x,
        pkx1 = p.c_s / fz0,
        pcy1 = p.mf_c_y,
        pey1 = p.mf_e_y,
        qsy1 = p.f_roll,
        qdz1 = p.trail0 / p.rw,
        ssz2 = -fz0 / (p.rw * p.tyre_lat_stiffness),
        rbx1 = fitted[0],
        rbx2 = fitted[1],
        rcx1 = fitted[2],
        rex1 = fitted[3],
        rby1 = fitted[4],
        rby2 = fitted[5],
        rcy1 = fitted[6],
        rey1 = fitted[7],
        qbz1 = fitted[8],
        qbz2 = fitted[9],
        qbz3 = fitted[10],
        qcz1 = fitted[11],
        qez1 = fitted[12],
        qez2 = fitted[13],
    );
    t
}

fn tyre_of(params: &VehicleParams, c_alpha: f64, fz0: f64, fitted: &[f64]) -> Mf61 {
    let text = tir_text(params, "fit", c_alpha, fz0, fitted, "");
    Mf61::from_tir(&TirFile::parse("fit", &text).expect("generated text parses"))
        .expect("generated text is a tyre")
}

fn main() {
    let params = VehicleParams::default();
    let g = params.geometry();
    let tyres = params.axle_tyres();
    let out = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("resources/tyres");
    std::fs::create_dir_all(&out).expect("resources/tyres can be created");
    let axles = [
        ("front", params.c_alpha_f, 0.5 * g.axle_static[0], tyres[0]),
        ("rear", params.c_alpha_r, 0.5 * g.axle_static[1], tyres[1]),
    ];
    for (axle, c_alpha, fz0, tyre) in axles {
        let AnyTyre::MagicFormula(paper) = tyre else {
            panic!("the default tyre is the Magic Formula")
        };
        let mut x = vec![
            13.0, 10.0, 1.0, 0.0, 10.0, 8.0, 1.0, 0.0, 10.0, 0.0, 0.0, 1.2, -1.0, 0.0,
        ];
        let groups: [(Quantity, std::ops::Range<usize>); 3] = [
            (Quantity::Fx, 0..4),
            (Quantity::Fy, 4..8),
            (Quantity::Mz, 8..14),
        ];
        for (quantity, range) in groups.clone() {
            let objective = |v: &[f64]| {
                let mut all = x.clone();
                all[range.clone()].copy_from_slice(v);
                let mf = tyre_of(&params, c_alpha, fz0, &all);
                error(&paper, &mf, fz0, quantity).0
            };
            let start = x[range.clone()].to_vec();
            let step: Vec<f64> = start.iter().map(|v| 0.2 * v.abs().max(0.5)).collect();
            let best = nelder_mead(&objective, &start, &step, 600);
            x[range].copy_from_slice(&best);
        }
        let mf = tyre_of(&params, c_alpha, fz0, &x);
        let mut header = String::new();
        for (quantity, name) in [
            (Quantity::Fx, "Fx"),
            (Quantity::Fy, "Fy"),
            (Quantity::Mz, "Mz"),
        ] {
            let (rms, worst) = error(&paper, &mf, fz0, quantity);
            let scale = if matches!(quantity, Quantity::Mz) {
                "max |Mz|"
            } else {
                "mu Fz"
            };
            let line = format!(
                "! fit error {name}: RMS {:.2} %, largest {:.2} % of {scale} \
                 (|alpha| <= 12 deg, |kappa| <= 0.2)\n",
                100.0 * rms,
                100.0 * worst
            );
            print!("{axle}: {}", &line[2..]);
            header.push_str(&line);
        }
        let text = tir_text(&params, axle, c_alpha, fz0, &x, &header);
        let path = out.join(format!("paper_{axle}.tir"));
        std::fs::write(&path, text).expect("the tyre file can be written");
        println!("wrote {}", path.display());
    }
}
