//! The steady-state Magic Formula of standard tyre property files: MF 6.1 and MF 5.2
//! (Pacejka, "Tyre and Vehicle Dynamics", 3rd ed., §4.3.2, equations 4.E1–4.E78, and the
//! MF 5.2 / PAC2002 form they extend), for `Fx`, `Fy`, `Mz` and the rolling-resistance
//! moment `My`, with combined slip, load and inflation-pressure dependence and the
//! `L*` scaling factors.
//!
//! Readings (each stated in `docs/tyre_mf.md`, with the list of keys read and ignored):
//!
//! - Camber is zero: the vehicle provides none, so every camber term (`PDX3`, `PKY3`,
//!   `PKY5`–`PKY7`, `PHY3`, `PVY3`–`PVY4`, `QBZ4`–`QBZ6`, `QDZ3`–`QDZ4`, `QDZ8`–`QDZ11`, ...)
//!   vanishes, as do turn slip (all `ζ = 1`) and the speed dependence of friction
//!   (`LMUV = 0`).
//! - Inflation pressure is the file's `INFLPRES`, or `NOMPRES` (`dpi = 0`) when it has none.
//! - The road friction `mu` multiplies `LMUX` and `LMUY` (the file's friction is that of a
//!   road with `mu = 1`); MF 6.1's shifts use the degressive `λ'μ = 10 λμ / (1 + 9 λμ)`
//!   (eq. 4.E8, `Aμ = 10`), MF 5.2's the plain `λμ`.
//! - The slip `α*` is `tan α` in MF 6.1 (eq. 4.E3) and `α` in MF 5.2; `sgn(Vcx) = +1`, as
//!   the vehicle's slips already refer to the direction of travel.
//! - Axes are ISO-W (`tan α = Vcy / |Vcx|`): [`Mf61::iso_forces`]. The [`Tyre`] face turns
//!   the vehicle's slip angle (positive gives a positive `Fy`) into ISO's by a sign, and
//!   mirrors a tyre mounted on the side opposite `TYRESIDE` (`α` negated in, `Fy` and `Mz`
//!   negated out).
//! - A file without combined-slip coefficients (`RBX1`, `RBY1` absent) combines nothing:
//!   `Gxα = Gyκ = 1`.

use super::magic_formula::magic_formula;
use super::tir::{MfVersion, TirError, TirFile};
use super::{Tyre, TyreForces, TyreInput, carries_load};
use crate::models::dual::{Dual, Over, Scalar};
use std::f64::consts::FRAC_2_PI;

/// Guards of the divisions `B = K / (C D + ε)` and `K'yα = Kyα + ε` (Pacejka's ε).
const EPS: f64 = 1e-6;

/// `Aμ` of the degressive friction scaling of MF 6.1 (eq. 4.E8).
const A_MU: f64 = 10.0;

macro_rules! coefficients {
    ($( $field:ident : $section:literal $key:literal = $default:expr ;)*) => {
        /// The coefficients of a property file that the equations read, in SI units.
        #[derive(Debug, Clone, Copy, PartialEq)]
        #[allow(missing_docs)]
        pub struct Coefficients { $(pub $field: f64,)* }

        impl Coefficients {
            /// Every key read, as (section, key, default when the file lacks it).
            pub const KEYS: &'static [(&'static str, &'static str, f64)] =
                &[$(($section, $key, $default)),*];

            fn read(file: &TirFile) -> Result<Self, TirError> {
                Ok(Self { $($field: file.optional($section, $key, $default)?,)* })
            }

            /// The coefficient of `KEYS[index]`.
            fn field_mut(&mut self, index: usize) -> Option<&mut f64> {
                [$(&mut self.$field),*].into_iter().nth(index)
            }
        }
    };
}

coefficients! {
    longvl: "MODEL" "LONGVL" = 0.0;
    r0: "DIMENSION" "UNLOADED_RADIUS" = f64::NAN;
    fnomin: "VERTICAL" "FNOMIN" = f64::NAN;
    vertical_stiffness: "VERTICAL" "VERTICAL_STIFFNESS" = 0.0;
    nompres: "OPERATING_CONDITIONS" "NOMPRES" = 0.0;
    inflpres: "OPERATING_CONDITIONS" "INFLPRES" = 0.0;
    lfzo: "SCALING_COEFFICIENTS" "LFZO" = 1.0;
    lcx: "SCALING_COEFFICIENTS" "LCX" = 1.0;
    lmux: "SCALING_COEFFICIENTS" "LMUX" = 1.0;
    lex: "SCALING_COEFFICIENTS" "LEX" = 1.0;
    lkx: "SCALING_COEFFICIENTS" "LKX" = 1.0;
    lhx: "SCALING_COEFFICIENTS" "LHX" = 1.0;
    lvx: "SCALING_COEFFICIENTS" "LVX" = 1.0;
    lcy: "SCALING_COEFFICIENTS" "LCY" = 1.0;
    lmuy: "SCALING_COEFFICIENTS" "LMUY" = 1.0;
    ley: "SCALING_COEFFICIENTS" "LEY" = 1.0;
    lky: "SCALING_COEFFICIENTS" "LKY" = 1.0;
    lhy: "SCALING_COEFFICIENTS" "LHY" = 1.0;
    lvy: "SCALING_COEFFICIENTS" "LVY" = 1.0;
    ltr: "SCALING_COEFFICIENTS" "LTR" = 1.0;
    lres: "SCALING_COEFFICIENTS" "LRES" = 1.0;
    lxal: "SCALING_COEFFICIENTS" "LXAL" = 1.0;
    lyka: "SCALING_COEFFICIENTS" "LYKA" = 1.0;
    lvyka: "SCALING_COEFFICIENTS" "LVYKA" = 1.0;
    ls: "SCALING_COEFFICIENTS" "LS" = 1.0;
    lmy: "SCALING_COEFFICIENTS" "LMY" = 1.0;
    pcx1: "LONGITUDINAL_COEFFICIENTS" "PCX1" = f64::NAN;
    pdx1: "LONGITUDINAL_COEFFICIENTS" "PDX1" = f64::NAN;
    pdx2: "LONGITUDINAL_COEFFICIENTS" "PDX2" = 0.0;
    pex1: "LONGITUDINAL_COEFFICIENTS" "PEX1" = 0.0;
    pex2: "LONGITUDINAL_COEFFICIENTS" "PEX2" = 0.0;
    pex3: "LONGITUDINAL_COEFFICIENTS" "PEX3" = 0.0;
    pex4: "LONGITUDINAL_COEFFICIENTS" "PEX4" = 0.0;
    pkx1: "LONGITUDINAL_COEFFICIENTS" "PKX1" = f64::NAN;
    pkx2: "LONGITUDINAL_COEFFICIENTS" "PKX2" = 0.0;
    pkx3: "LONGITUDINAL_COEFFICIENTS" "PKX3" = 0.0;
    phx1: "LONGITUDINAL_COEFFICIENTS" "PHX1" = 0.0;
    phx2: "LONGITUDINAL_COEFFICIENTS" "PHX2" = 0.0;
    pvx1: "LONGITUDINAL_COEFFICIENTS" "PVX1" = 0.0;
    pvx2: "LONGITUDINAL_COEFFICIENTS" "PVX2" = 0.0;
    ppx1: "LONGITUDINAL_COEFFICIENTS" "PPX1" = 0.0;
    ppx2: "LONGITUDINAL_COEFFICIENTS" "PPX2" = 0.0;
    ppx3: "LONGITUDINAL_COEFFICIENTS" "PPX3" = 0.0;
    ppx4: "LONGITUDINAL_COEFFICIENTS" "PPX4" = 0.0;
    rbx1: "LONGITUDINAL_COEFFICIENTS" "RBX1" = 0.0;
    rbx2: "LONGITUDINAL_COEFFICIENTS" "RBX2" = 0.0;
    rcx1: "LONGITUDINAL_COEFFICIENTS" "RCX1" = 0.0;
    rex1: "LONGITUDINAL_COEFFICIENTS" "REX1" = 0.0;
    rex2: "LONGITUDINAL_COEFFICIENTS" "REX2" = 0.0;
    rhx1: "LONGITUDINAL_COEFFICIENTS" "RHX1" = 0.0;
    pcy1: "LATERAL_COEFFICIENTS" "PCY1" = f64::NAN;
    pdy1: "LATERAL_COEFFICIENTS" "PDY1" = f64::NAN;
    pdy2: "LATERAL_COEFFICIENTS" "PDY2" = 0.0;
    pey1: "LATERAL_COEFFICIENTS" "PEY1" = 0.0;
    pey2: "LATERAL_COEFFICIENTS" "PEY2" = 0.0;
    pey3: "LATERAL_COEFFICIENTS" "PEY3" = 0.0;
    pky1: "LATERAL_COEFFICIENTS" "PKY1" = f64::NAN;
    pky2: "LATERAL_COEFFICIENTS" "PKY2" = f64::NAN;
    pky4: "LATERAL_COEFFICIENTS" "PKY4" = 2.0;
    phy1: "LATERAL_COEFFICIENTS" "PHY1" = 0.0;
    phy2: "LATERAL_COEFFICIENTS" "PHY2" = 0.0;
    pvy1: "LATERAL_COEFFICIENTS" "PVY1" = 0.0;
    pvy2: "LATERAL_COEFFICIENTS" "PVY2" = 0.0;
    ppy1: "LATERAL_COEFFICIENTS" "PPY1" = 0.0;
    ppy2: "LATERAL_COEFFICIENTS" "PPY2" = 0.0;
    ppy3: "LATERAL_COEFFICIENTS" "PPY3" = 0.0;
    ppy4: "LATERAL_COEFFICIENTS" "PPY4" = 0.0;
    rby1: "LATERAL_COEFFICIENTS" "RBY1" = 0.0;
    rby2: "LATERAL_COEFFICIENTS" "RBY2" = 0.0;
    rby3: "LATERAL_COEFFICIENTS" "RBY3" = 0.0;
    rcy1: "LATERAL_COEFFICIENTS" "RCY1" = 0.0;
    rey1: "LATERAL_COEFFICIENTS" "REY1" = 0.0;
    rey2: "LATERAL_COEFFICIENTS" "REY2" = 0.0;
    rhy1: "LATERAL_COEFFICIENTS" "RHY1" = 0.0;
    rhy2: "LATERAL_COEFFICIENTS" "RHY2" = 0.0;
    rvy1: "LATERAL_COEFFICIENTS" "RVY1" = 0.0;
    rvy2: "LATERAL_COEFFICIENTS" "RVY2" = 0.0;
    rvy4: "LATERAL_COEFFICIENTS" "RVY4" = 0.0;
    rvy5: "LATERAL_COEFFICIENTS" "RVY5" = 0.0;
    rvy6: "LATERAL_COEFFICIENTS" "RVY6" = 0.0;
    qsy1: "ROLLING_COEFFICIENTS" "QSY1" = 0.0;
    qsy2: "ROLLING_COEFFICIENTS" "QSY2" = 0.0;
    qsy3: "ROLLING_COEFFICIENTS" "QSY3" = 0.0;
    qsy4: "ROLLING_COEFFICIENTS" "QSY4" = 0.0;
    qsy7: "ROLLING_COEFFICIENTS" "QSY7" = 1.0;
    qsy8: "ROLLING_COEFFICIENTS" "QSY8" = 0.0;
    qbz1: "ALIGNING_COEFFICIENTS" "QBZ1" = 0.0;
    qbz2: "ALIGNING_COEFFICIENTS" "QBZ2" = 0.0;
    qbz3: "ALIGNING_COEFFICIENTS" "QBZ3" = 0.0;
    qbz9: "ALIGNING_COEFFICIENTS" "QBZ9" = 0.0;
    qbz10: "ALIGNING_COEFFICIENTS" "QBZ10" = 0.0;
    qcz1: "ALIGNING_COEFFICIENTS" "QCZ1" = 0.0;
    qdz1: "ALIGNING_COEFFICIENTS" "QDZ1" = 0.0;
    qdz2: "ALIGNING_COEFFICIENTS" "QDZ2" = 0.0;
    qdz6: "ALIGNING_COEFFICIENTS" "QDZ6" = 0.0;
    qdz7: "ALIGNING_COEFFICIENTS" "QDZ7" = 0.0;
    qez1: "ALIGNING_COEFFICIENTS" "QEZ1" = 0.0;
    qez2: "ALIGNING_COEFFICIENTS" "QEZ2" = 0.0;
    qez3: "ALIGNING_COEFFICIENTS" "QEZ3" = 0.0;
    qez4: "ALIGNING_COEFFICIENTS" "QEZ4" = 0.0;
    qhz1: "ALIGNING_COEFFICIENTS" "QHZ1" = 0.0;
    qhz2: "ALIGNING_COEFFICIENTS" "QHZ2" = 0.0;
    ssz1: "ALIGNING_COEFFICIENTS" "SSZ1" = 0.0;
    ssz2: "ALIGNING_COEFFICIENTS" "SSZ2" = 0.0;
    ppz1: "ALIGNING_COEFFICIENTS" "PPZ1" = 0.0;
}

/// Keys without which the equations have no meaning (their default above is NaN).
pub const REQUIRED: &[(&str, &str)] = &[
    ("DIMENSION", "UNLOADED_RADIUS"),
    ("VERTICAL", "FNOMIN"),
    ("LONGITUDINAL_COEFFICIENTS", "PCX1"),
    ("LONGITUDINAL_COEFFICIENTS", "PDX1"),
    ("LONGITUDINAL_COEFFICIENTS", "PKX1"),
    ("LATERAL_COEFFICIENTS", "PCY1"),
    ("LATERAL_COEFFICIENTS", "PDY1"),
    ("LATERAL_COEFFICIENTS", "PKY1"),
    ("LATERAL_COEFFICIENTS", "PKY2"),
];

/// The side of the car a tyre is mounted on, and the `TYRESIDE` a file was measured on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    Left,
    Right,
}

/// Forces and moments in ISO-W axes, with the quantities the tests and the vehicle need.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct IsoForces<S = f64> {
    /// Longitudinal force [N].
    pub fx: S,
    /// Lateral force [N] (ISO-W: negative for a positive `α` with `PKY1 < 0`).
    pub fy: S,
    /// Aligning moment [N m].
    pub mz: S,
    /// Pure-slip peaks `Dx`, `Dy` at this load and friction [N].
    pub dx: S,
    pub dy: S,
}

/// A Magic Formula tyre read from a property file.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mf61 {
    /// The coefficients read.
    pub c: Coefficients,
    /// MF 5.2 or MF 6.1.
    pub version: MfVersion,
    /// The side the file's tyre was measured on (`TYRESIDE`, left when absent).
    pub tyre_side: Side,
    /// `true` when mounted on the side opposite `tyre_side` (see [`Mf61::mounted`]).
    pub mirrored: bool,
}

/// Loads, in multiples of `FNOMIN`, at which a tyre read is checked to give finite forces
/// (with `FZMAX` where the file gives a larger one); zero load carries no force.
const CHECKED_LOADS: [f64; 6] = [0.01, 0.25, 0.5, 1.0, 1.5, 2.0];
/// Slip angles of the check [rad]: the vehicle's `atan(vy_w / vx_w)` lies within ±pi/2.
const CHECKED_ALPHA: [f64; 9] = [-1.5, -0.5, -0.15, -0.03, 0.0, 0.03, 0.15, 0.5, 1.5];
/// Longitudinal slips of the check, from a locked wheel to one spinning at twice its
/// rolling speed.
const CHECKED_KAPPA: [f64; 7] = [-1.0, -0.3, -0.05, 0.0, 0.05, 0.3, 1.0];
/// Road frictions of the check (the vehicle's inputs `mu_*` lie in `[0, 2]`).
const CHECKED_MU: [f64; 3] = [0.1, 1.0, 2.0];

/// `x` for a message: plain where that is short, in exponent form where it is not.
fn short(x: f64) -> String {
    if x == 0.0 || (1e-4..1e6).contains(&x.abs()) {
        x.to_string()
    } else {
        format!("{x:e}")
    }
}

/// One point of the check of a tyre read.
#[derive(Debug, Clone, Copy)]
struct Probe {
    fz: f64,
    alpha: f64,
    kappa: f64,
    mu: f64,
}

/// Intermediate values of one evaluation, shared by the forces and the moments.
struct Pure<S> {
    dfz: S,
    fz0: f64,
    dx: S,
    dy: S,
    muy: S,
    kxk: S,
    kya: S,
    by: S,
    cy: f64,
    shy: S,
    svy: S,
    fx0: S,
    fy0: S,
}

/// The sign of the value, `+1` at zero: a constant of the branch, derivative zero.
fn sign<S: Scalar>(x: S) -> f64 {
    if x.value() < 0.0 { -1.0 } else { 1.0 }
}

/// `cos(C atan(B x - E (B x - atan(B x))))`, the cosine version (weighting functions, trail).
fn comagic_formula<S: Scalar>(b: S, c: f64, e: S, x: S) -> S {
    let bx = b * x;
    ((bx - e * (bx - bx.atan())).atan() * c).cos()
}

/// `cos(atan(x))`, without the transcendental functions.
fn cos_atan<S: Scalar>(x: S) -> S {
    S::from(1.0) / (x * x + 1.0).sqrt()
}

/// MF 6.1's degressive friction scaling `λ'μ` (eq. 4.E8).
fn degressive<S: Scalar>(lambda: S) -> S {
    lambda * A_MU / (lambda * (A_MU - 1.0) + 1.0)
}

impl Mf61 {
    /// The tyre of `file`: checks its version, reads its coefficients and checks those
    /// the equations divide by or need positive; errors name the file, line and key.
    pub fn from_tir(file: &TirFile) -> Result<Self, TirError> {
        let version = MfVersion::of(file)?;
        for (section, key) in REQUIRED {
            file.required(section, key)?;
        }
        let c = Coefficients::read(file)?;
        let positive = [
            ("DIMENSION", "UNLOADED_RADIUS", c.r0),
            ("VERTICAL", "FNOMIN", c.fnomin),
            ("SCALING_COEFFICIENTS", "LFZO", c.lfzo),
            ("LONGITUDINAL_COEFFICIENTS", "PCX1", c.pcx1),
            ("LONGITUDINAL_COEFFICIENTS", "PDX1", c.pdx1),
            ("LATERAL_COEFFICIENTS", "PCY1", c.pcy1),
            ("LATERAL_COEFFICIENTS", "PDY1", c.pdy1),
            ("LATERAL_COEFFICIENTS", "PKY2", c.pky2),
        ];
        for (section, key, value) in positive {
            if value <= 0.0 {
                return Err(file.invalid(section, key, format!("{value} must be > 0")));
            }
        }
        if c.pky1 == 0.0 {
            return Err(file.invalid(
                "LATERAL_COEFFICIENTS",
                "PKY1",
                "0 gives no cornering stiffness".into(),
            ));
        }
        if (c.qsy3 != 0.0 || c.qsy4 != 0.0) && c.longvl <= 0.0 {
            return Err(file.invalid(
                "MODEL",
                "LONGVL",
                "must be > 0 when QSY3 or QSY4 make rolling resistance speed dependent".into(),
            ));
        }
        let tyre_side = match file.text("MODEL", "TYRESIDE") {
            None => Side::Left,
            Some(s) if s.eq_ignore_ascii_case("LEFT") || s.eq_ignore_ascii_case("SYMMETRIC") => {
                Side::Left
            }
            Some(s) if s.eq_ignore_ascii_case("RIGHT") => Side::Right,
            Some(s) => {
                return Err(file.invalid(
                    "MODEL",
                    "TYRESIDE",
                    format!("'{s}' is not LEFT, RIGHT or SYMMETRIC"),
                ));
            }
        };
        let tyre = Self {
            c,
            version,
            tyre_side,
            mirrored: false,
        };
        tyre.check_forces(file)?;
        Ok(tyre)
    }

    /// The loads [N] the tyre is checked at: `CHECKED_LOADS` of its `FNOMIN`, and the
    /// file's `FZMAX` where it gives a larger one (up to ten times `FNOMIN`).
    fn checked_loads(&self, file: &TirFile) -> Vec<f64> {
        let mut loads: Vec<f64> = CHECKED_LOADS.iter().map(|f| f * self.c.fnomin).collect();
        if let Ok(Some(fzmax)) = file.real("VERTICAL", "FZMAX")
            && fzmax > 2.0 * self.c.fnomin
            && fzmax <= 10.0 * self.c.fnomin
        {
            loads.push(fzmax);
        }
        loads
    }

    /// The first point of the check's grid (loads `loads`, the slips and frictions of
    /// `CHECKED_ALPHA`, `CHECKED_KAPPA`, `CHECKED_MU`, camber zero), on either side of the
    /// car, where a force, the moment or their derivative is not finite; and which.
    fn first_non_finite(&self, loads: &[f64]) -> Option<(Probe, &'static str)> {
        for side in [Side::Left, Side::Right] {
            let tyre = self.mounted(side);
            for &fz in loads {
                for mu in CHECKED_MU {
                    for alpha in CHECKED_ALPHA {
                        for kappa in CHECKED_KAPPA {
                            let at = Probe {
                                fz,
                                alpha,
                                kappa,
                                mu,
                            };
                            if let Some(what) = tyre.non_finite_at(&at) {
                                return Some((at, what));
                            }
                        }
                    }
                }
            }
        }
        None
    }

    /// Which of the forces, the moment and their derivative (along slip angle, slip and
    /// load at once) is not finite at `at`, if one is.
    fn non_finite_at(&self, at: &Probe) -> Option<&'static str> {
        let f = self.forces(&TyreInput {
            alpha: Dual::new(at.alpha, 1.0),
            kappa: Dual::new(at.kappa, 1.0),
            fz: Dual::new(at.fz, at.fz),
            mu: Dual::from(at.mu),
            vx_wheel: Dual::from(20.0),
        });
        for (what, v) in [
            ("the longitudinal force", f.fx),
            ("the lateral force", f.fy),
            ("the aligning moment", f.mz),
        ] {
            if !v.re.is_finite() {
                return Some(what);
            }
            if !v.du.is_finite() {
                return Some(match what {
                    "the longitudinal force" => "the derivative of the longitudinal force",
                    "the lateral force" => "the derivative of the lateral force",
                    _ => "the derivative of the aligning moment",
                });
            }
        }
        None
    }

    /// Refuses a tyre whose coefficients, each finite, give a force, moment or derivative
    /// that is not finite somewhere over its loads, the slips the vehicle can produce and
    /// the road frictions of its inputs (a `LMUX = -1e308` that overflows the peak). The
    /// error names the key at fault, at its line: of the coefficients that, put back at
    /// their default (1 for a required one), make the failing point finite, the one
    /// farthest from its default (relative to the default's magnitude, at least 1).
    fn check_forces(&self, file: &TirFile) -> Result<(), TirError> {
        let Some((at, what)) = self.first_non_finite(&self.checked_loads(file)) else {
            return Ok(());
        };
        let point = format!(
            "at Fz = {} N, alpha = {} rad, kappa = {}, mu = {}",
            at.fz, at.alpha, at.kappa, at.mu
        );
        let mut suspects: Vec<(f64, usize, f64, f64)> = (0..Coefficients::KEYS.len())
            .filter_map(|index| {
                let default = Coefficients::KEYS[index].2;
                let reset = if default.is_nan() { 1.0 } else { default };
                let mut c = self.c;
                let value = *c.field_mut(index)?;
                let distance = (value - reset).abs() / reset.abs().max(1.0);
                (value != reset).then_some((distance, index, value, reset))
            })
            .collect();
        suspects.sort_by(|a, b| b.0.total_cmp(&a.0));
        let fault = suspects.into_iter().find_map(|(_, index, value, reset)| {
            let mut trial = *self;
            *trial.c.field_mut(index)? = reset;
            let fixed = [Side::Left, Side::Right]
                .iter()
                .all(|&side| trial.mounted(side).non_finite_at(&at).is_none());
            let (section, key, _) = Coefficients::KEYS[index];
            fixed.then_some((section, key, value, reset))
        });
        Err(match fault {
            Some((section, key, value, reset)) => file.invalid(
                section,
                key,
                format!(
                    "{} makes {what} non-finite {point} (finite with {key} = {reset}): \
                     not a tyre",
                    short(value)
                ),
            ),
            None => file.error(
                None,
                format!(
                    "its coefficients make {what} non-finite {point}, and no single \
                     coefficient put back at its default makes it finite: not a tyre"
                ),
            ),
        })
    }

    /// Reads the file at `path` and builds its tyre.
    pub fn read(path: &std::path::Path) -> Result<Self, TirError> {
        Self::from_tir(&TirFile::read(path)?)
    }

    /// This tyre mounted on `side` of the car: mirrored when that is not `TYRESIDE`.
    pub fn mounted(mut self, side: Side) -> Self {
        self.mirrored = side != self.tyre_side;
        self
    }

    /// `Fz0' = LFZO FNOMIN`, the scaled nominal load [N].
    pub fn nominal_load(&self) -> f64 {
        self.c.lfzo * self.c.fnomin
    }

    /// Normalised pressure change `dpi` (eq. 4.E2b): 0 unless the file gives both pressures.
    fn dpi(&self) -> f64 {
        if self.c.nompres > 0.0 && self.c.inflpres > 0.0 {
            (self.c.inflpres - self.c.nompres) / self.c.nompres
        } else {
            0.0
        }
    }

    /// `α*` from the slip angle `α` (ISO-W).
    fn alpha_star<S: Scalar>(&self, alpha: S) -> S {
        match self.version {
            MfVersion::Mf61 => alpha.tan(),
            MfVersion::Mf52 => alpha,
        }
    }

    /// Friction scaling of the shifts, `λ'μ` (6.1) or `λμ` (5.2).
    fn shift_mu<S: Scalar>(&self, lambda: S) -> S {
        match self.version {
            MfVersion::Mf61 => degressive(lambda),
            MfVersion::Mf52 => lambda,
        }
    }

    /// Longitudinal slip stiffness `Kxκ` (eq. 4.E15) at load `fz` [N].
    pub fn longitudinal_stiffness<S: Scalar>(&self, fz: S) -> S {
        let c = &self.c;
        let fz0 = self.nominal_load();
        let dfz = (fz - fz0) / fz0;
        let dpi = self.dpi();
        fz * (dfz * c.pkx2 + c.pkx1)
            * (dfz * c.pkx3).exp()
            * (1.0 + c.ppx1 * dpi + c.ppx2 * dpi * dpi)
            * c.lkx
    }

    /// Cornering stiffness `Kyα` (eq. 4.E25, camber zero) at load `fz` [N/rad]; ISO-W
    /// sign (negative for `PKY1 < 0`).
    pub fn cornering_stiffness<S: Scalar>(&self, fz: S) -> S {
        let c = &self.c;
        let fz0 = self.nominal_load();
        let dpi = self.dpi();
        let peak = c.pky1 * fz0 * (1.0 + c.ppy1 * dpi);
        let load = c.pky2 * (1.0 + c.ppy2 * dpi) * fz0;
        ((fz / load).atan() * c.pky4).sin() * peak * c.lky
    }

    /// Pure-slip evaluation (eqs. 4.E9–4.E30) at `α*`, `κ`, load and friction.
    fn pure<S: Scalar>(&self, alpha_s: S, kappa: S, fz: S, mu: S) -> Pure<S> {
        let c = &self.c;
        let fz0 = self.nominal_load();
        let dfz = (fz - fz0) / fz0;
        let dpi = self.dpi();
        let (lmux, lmuy) = (mu * c.lmux, mu * c.lmuy);

        let cx = c.pcx1 * c.lcx;
        let mux = (dfz * c.pdx2 + c.pdx1) * (1.0 + c.ppx3 * dpi + c.ppx4 * dpi * dpi) * lmux;
        let dx = (mux * fz).max(0.0);
        let kxk = self.longitudinal_stiffness(fz);
        let shx = (dfz * c.phx2 + c.phx1) * c.lhx;
        let svx = fz * (dfz * c.pvx2 + c.pvx1) * c.lvx * self.shift_mu(lmux);
        let kx = kappa + shx;
        let ex = ((dfz * c.pex2 + c.pex1 + dfz * c.pex3 * dfz) * (1.0 - c.pex4 * sign(kx)) * c.lex)
            .min(1.0);
        let bx = kxk / (dx * cx + EPS);
        let fx0 = magic_formula(bx, cx, dx, ex, kx) + svx;

        let cy = c.pcy1 * c.lcy;
        let muy = (dfz * c.pdy2 + c.pdy1) * (1.0 + c.ppy3 * dpi + c.ppy4 * dpi * dpi) * lmuy;
        let dy = (muy * fz).max(0.0);
        let kya = self.cornering_stiffness(fz);
        let shy = (dfz * c.phy2 + c.phy1) * c.lhy;
        let svy = fz * (dfz * c.pvy2 + c.pvy1) * c.lvy * self.shift_mu(lmuy);
        let ay = alpha_s + shy;
        let ey = ((dfz * c.pey2 + c.pey1) * (1.0 - c.pey3 * sign(ay)) * c.ley).min(1.0);
        let by = kya / (dy * cy + EPS);
        let fy0 = magic_formula(by, cy, dy, ey, ay) + svy;
        Pure {
            dfz,
            fz0,
            dx,
            dy,
            muy,
            kxk,
            kya,
            by,
            cy,
            shy,
            svy,
            fx0,
            fy0,
        }
    }

    /// Forces and aligning moment in ISO-W axes for slip angle `alpha` [rad], longitudinal
    /// slip `kappa`, load `fz > 0` and road friction `mu > 0`, with combined slip
    /// (eqs. 4.E50–4.E78). Not mirrored: this is the tyre on its `TYRESIDE`.
    ///
    /// Non-smooth points (`docs/vehicle.md`, "Derivatives at the non-smooth points"): the
    /// signs `sgn(κx)`, `sgn(αy)`, `sgn(Kyα)`, `sgn(α)` are constants of the branch; the
    /// `min(1)` of the curvatures and the `max(0)` of the peaks and weights pass the
    /// derivative of the branch taken; the norm of the equivalent slip enters the cosine
    /// versions of the curves, which have zero slope at zero, so its derivative there
    /// (zero) is theirs; `grip` is the norm of the shares of the peaks ([`Scalar::norm`]).
    pub fn iso_forces<S: Scalar>(&self, alpha: S, kappa: S, fz: S, mu: S) -> IsoForces<S> {
        let c = &self.c;
        let alpha_s = self.alpha_star(alpha);
        let p = self.pure(alpha_s, kappa, fz, mu);
        let dfz = p.dfz;
        let lmuy = mu * c.lmuy;

        // Combined slip: weighting of Fx by alpha (4.E50-4.E57).
        let bxa = (cos_atan(kappa * c.rbx2) * c.rbx1 * c.lxal).max(0.0);
        let exa = (dfz * c.rex2 + c.rex1).min(1.0);
        let gxa = comagic_formula(bxa, c.rcx1, exa, alpha_s + c.rhx1)
            / comagic_formula(bxa, c.rcx1, exa, S::from(c.rhx1));
        let fx = gxa * p.fx0;

        // Weighting of Fy by kappa and the kappa-induced side force (4.E58-4.E67).
        let byk = (cos_atan((alpha_s - c.rby3) * c.rby2) * c.rby1 * c.lyka).max(0.0);
        let eyk = (dfz * c.rey2 + c.rey1).min(1.0);
        let shyk = dfz * c.rhy2 + c.rhy1;
        let gyk = comagic_formula(byk, c.rcy1, eyk, kappa + shyk)
            / comagic_formula(byk, c.rcy1, eyk, shyk);
        let dvyk = p.muy * fz * (dfz * c.rvy2 + c.rvy1) * cos_atan(alpha_s * c.rvy4);
        let svyk = if dvyk.value() == 0.0 {
            S::default()
        } else {
            dvyk * ((kappa * c.rvy6).atan() * c.rvy5).sin() * c.lvyka
        };
        let fy = gyk * p.fy0 + svyk;

        // Aligning moment (4.E31-4.E49, 4.E71-4.E78), camber zero.
        let cos_a = alpha.cos();
        let kya_p = p.kya + EPS * sign(p.kya);
        let at = alpha_s + c.qhz1 + dfz * c.qhz2;
        let ar = alpha_s + p.shy + p.svy / kya_p;
        let bt = ((dfz * c.qbz2 + c.qbz1 + dfz * c.qbz3 * dfz) * c.lky / lmuy).max(0.0);
        let ct = c.qcz1;
        let dt =
            fz * (c.r0 / p.fz0) * (dfz * c.qdz2 + c.qdz1) * (1.0 - c.ppz1 * self.dpi()) * c.ltr;
        let et = ((dfz * c.qez2 + c.qez1 + dfz * c.qez3 * dfz)
            * ((bt * ct * at).atan() * (c.qez4 * FRAC_2_PI) + 1.0))
            .min(1.0);
        let br = S::from(c.qbz9 * c.lky) / lmuy + p.by * c.qbz10 * p.cy;
        let dr = fz * c.r0 * (dfz * c.qdz7 + c.qdz6) * c.lres * lmuy * cos_a;
        let kk = p.kxk / kya_p * kappa;
        let equivalent = |a: S| match self.version {
            MfVersion::Mf61 => {
                let t = a.tan();
                (t * t + kk * kk).sqrt().atan() * sign(a)
            }
            MfVersion::Mf52 => (a * a + kk * kk).sqrt() * sign(a),
        };
        let trail = dt * comagic_formula(bt, ct, et, equivalent(at)) * cos_a;
        let mzr = if dr.value() == 0.0 {
            S::default()
        } else {
            dr * cos_atan(br * equivalent(ar))
        };
        let s = (fy * c.ssz2 / p.fz0 + c.ssz1) * c.r0 * c.ls;
        let mz = -trail * (fy - svyk) + mzr + s * fx;
        IsoForces {
            fx,
            fy,
            mz,
            dx: p.dx,
            dy: p.dy,
        }
    }

    /// Pure-slip peak `Dy` [N] (eq. 4.E22) at load `fz` and friction `mu`.
    pub fn lateral_peak(&self, fz: f64, mu: f64) -> f64 {
        self.pure(0.0, 0.0, fz, mu).dy
    }

    /// Pure-slip peak `Dx` [N] (eq. 4.E11) at load `fz` and friction `mu`.
    pub fn longitudinal_peak(&self, fz: f64, mu: f64) -> f64 {
        self.pure(0.0, 0.0, fz, mu).dx
    }

    /// Rolling-resistance moment `|My|` [N m] (eq. 4.E70, camber zero), opposing the
    /// rolling, at load `fz`, longitudinal force `fx` and forward speed `vx`.
    pub fn rolling_resistance(&self, fz: f64, fx: f64, vx: f64) -> f64 {
        let c = &self.c;
        if fz <= 0.0 {
            return 0.0;
        }
        let fz0 = self.nominal_load();
        let v = if c.longvl > 0.0 { vx / c.longvl } else { 0.0 };
        let pressure = if c.nompres > 0.0 && c.inflpres > 0.0 {
            (c.inflpres / c.nompres).powf(c.qsy8)
        } else {
            1.0
        };
        let coefficient = c.qsy1 + c.qsy2 * fx / fz0 + c.qsy3 * v.abs() + c.qsy4 * v.powi(4);
        fz0 * c.r0 * coefficient * (fz / fz0).powf(c.qsy7) * pressure * c.lmy
    }
}

impl Tyre for Mf61 {
    /// The vehicle's slip angle is ISO-W's with the opposite sign; a mirrored tyre sees
    /// `-α` and returns `-Fy`, `-Mz`.
    fn forces<S: Over<f64>>(&self, input: &TyreInput<S>) -> TyreForces<S> {
        if !carries_load(input) {
            return TyreForces::default();
        }
        let side = if self.mirrored { -1.0 } else { 1.0 };
        let f = self.iso_forces(input.alpha * -side, input.kappa, input.fz, input.mu);
        let share = |force: S, peak: S| {
            if peak.value() > 0.0 {
                force / peak
            } else {
                S::default()
            }
        };
        let grip = share(f.fx, f.dx).norm(share(f.fy, f.dy));
        TyreForces {
            fx: f.fx,
            fy: f.fy * side,
            mz: f.mz * side,
            grip: grip.min(1.0),
        }
    }
}

#[cfg(test)]
mod tests;
