//! The discrete algebraic Riccati equation (DARE)
//!
//! ```text
//! X = A' X A - A' X B (R + B' X B)^-1 B' X A + Q,     Q = Q' >= 0,  R = R' > 0,
//! ```
//!
//! solved for its stabilising solution by the structured doubling algorithm SDA-1 of
//! Chu, Fan and Lin ("A structure-preserving doubling algorithm for discrete-time algebraic
//! Riccati equations", Linear Algebra Appl. 396, 2005):
//!
//! ```text
//! A0 = A,  G0 = B R^-1 B',  H0 = Q,  W_k = I + G_k H_k
//! A_{k+1} = A_k W_k^-1 A_k
//! G_{k+1} = G_k + A_k W_k^-1 G_k A_k'
//! H_{k+1} = H_k + A_k' H_k W_k^-1 A_k          H_k -> X (quadratically)
//! ```
//!
//! Iterate k computes the Riccati difference equation's value after 2^k steps, so the
//! algorithm converges whenever the stabilising solution exists ((A, B) stabilisable,
//! (A, Q^1/2) without unobservable modes on the unit circle). Convergence is declared when
//! successive `H` differ by less than `TOLERANCE` relative; the result is then checked
//! against the equation itself, and any failure (singular `W`, non-finite values, no
//! convergence, a residual above `RESIDUAL_LIMIT`, an unstable closed loop) is an `Err`
//! naming the problem.

use nalgebra::{DMatrix, SMatrix};

/// Relative change of `H` between iterations at which SDA stops.
const TOLERANCE: f64 = 1e-13;
/// Below this relative change, a change that no longer shrinks is rounding: SDA stops.
const STAGNATION: f64 = 1e-8;
/// Iterations allowed (2^60 steps of the Riccati difference equation).
const MAX_ITERATIONS: usize = 60;
/// Relative DARE residual above which a solution is refused.
pub const RESIDUAL_LIMIT: f64 = 1e-9;

/// How far inside the unit circle every closed-loop pole must lie: a pole within rounding
/// of the circle (an unpenalised, uncontrolled mode) is not stable.
pub const STABILITY_MARGIN: f64 = 1e-9;

/// The stabilising solution `X` of the DARE and its gain `K = (R + B'XB)^-1 B'XA`.
#[derive(Debug, Clone, PartialEq)]
pub struct DareSolution<const N: usize, const M: usize> {
    pub x: SMatrix<f64, N, N>,
    pub gain: SMatrix<f64, M, N>,
    /// Iterations of the doubling algorithm used.
    pub iterations: usize,
    /// `||X - Ric(X)||_F / ||X||_F` at the returned solution.
    pub residual: f64,
}

/// Solves the DARE; `what` names the equation in error messages ("LQR", "Kalman").
/// The work is done on dynamic matrices (this runs once per design, never per sample).
pub fn solve_dare<const N: usize, const M: usize>(
    a: &SMatrix<f64, N, N>,
    b: &SMatrix<f64, N, M>,
    q: &SMatrix<f64, N, N>,
    r: &SMatrix<f64, M, M>,
    what: &str,
) -> Result<DareSolution<N, M>, String> {
    let (a, b, q, r) = (dynamic(a), dynamic(b), dynamic(q), dynamic(r));
    let r_inv = r
        .clone()
        .try_inverse()
        .ok_or_else(|| format!("{what} DARE: the input weight R is singular"))?;
    let g = &b * r_inv * b.transpose();
    let (x, iterations) = doubling(&a, &g, &q, what)?;
    let gain = gain_of(&a, &b, &r, &x)
        .ok_or_else(|| format!("{what} DARE: R + B'XB is singular at the solution"))?;
    let residual = residual_of(&a, &b, &q, &r, &x);
    if residual.is_nan() || residual > RESIDUAL_LIMIT {
        return Err(format!(
            "{what} DARE: residual {residual:e} exceeds {RESIDUAL_LIMIT:e}"
        ));
    }
    let radius = super::eigen::eigenvalues(&(&a - &b * &gain))
        .map_err(|e| format!("{what} DARE: closed-loop {e}"))?
        .iter()
        .map(|z| z.norm())
        .fold(0.0, f64::max);
    if radius.is_nan() || radius >= 1.0 - STABILITY_MARGIN {
        return Err(format!(
            "{what} DARE: the solution is not stabilising (closed-loop spectral radius {radius})"
        ));
    }
    Ok(DareSolution {
        x: SMatrix::from_fn(|i, j| x[(i, j)]),
        gain: SMatrix::from_fn(|i, j| gain[(i, j)]),
        iterations,
        residual,
    })
}

/// `||X - (A'XA - A'XB (R + B'XB)^-1 B'XA + Q)||_F / ||X||_F` for static matrices.
pub fn relative_residual<const N: usize, const M: usize>(
    a: &SMatrix<f64, N, N>,
    b: &SMatrix<f64, N, M>,
    q: &SMatrix<f64, N, N>,
    r: &SMatrix<f64, M, M>,
    x: &SMatrix<f64, N, N>,
) -> f64 {
    residual_of(
        &dynamic(a),
        &dynamic(b),
        &dynamic(q),
        &dynamic(r),
        &dynamic(x),
    )
}

/// A static matrix as a dynamic one.
fn dynamic<const R: usize, const C: usize>(m: &SMatrix<f64, R, C>) -> DMatrix<f64> {
    DMatrix::from_fn(R, C, |i, j| m[(i, j)])
}

/// The doubling iteration proper; returns `H` at convergence and the iterations used.
fn doubling(
    a: &DMatrix<f64>,
    g: &DMatrix<f64>,
    q: &DMatrix<f64>,
    what: &str,
) -> Result<(DMatrix<f64>, usize), String> {
    let (mut a_k, mut g_k, mut h_k) = (a.clone(), g.clone(), q.clone());
    let mut previous_change = f64::INFINITY;
    for iteration in 0..MAX_ITERATIONS {
        let (a_n, g_n, h_n) = doubling_step(&a_k, &g_k, &h_k).ok_or_else(|| {
            format!("{what} DARE: I + G H is singular at doubling iteration {iteration}")
        })?;
        if !h_n.iter().all(|v| v.is_finite()) {
            return Err(format!(
                "{what} DARE: non-finite values at doubling iteration {iteration}"
            ));
        }
        let change = (&h_n - &h_k).norm() / h_n.norm().max(f64::MIN_POSITIVE);
        (a_k, g_k, h_k) = (a_n, g_n, h_n);
        if change <= TOLERANCE || (change < STAGNATION && change >= previous_change) {
            return Ok((h_k, iteration + 1));
        }
        previous_change = change;
    }
    Err(format!(
        "{what} DARE: the doubling algorithm did not converge in {MAX_ITERATIONS} iterations \
         (is (A, B) stabilisable and (A, Q) detectable?)"
    ))
}

type Triple = (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>);

/// One SDA-1 step; `None` when `I + G H` is singular.
fn doubling_step(a: &DMatrix<f64>, g: &DMatrix<f64>, h: &DMatrix<f64>) -> Option<Triple> {
    let n = a.nrows();
    let w = DMatrix::<f64>::identity(n, n) + g * h;
    let lu = w.lu();
    let w_inv_a = lu.solve(a)?;
    let w_inv_g = lu.solve(g)?;
    let a_next = a * &w_inv_a;
    let g_next = symmetric(&(g + a * w_inv_g * a.transpose()));
    let h_next = symmetric(&(h + a.transpose() * h * w_inv_a));
    Some((a_next, g_next, h_next))
}

/// `(M + M') / 2`.
fn symmetric(m: &DMatrix<f64>) -> DMatrix<f64> {
    (m + m.transpose()) * 0.5
}

/// `K = (R + B'XB)^-1 B'XA`, `None` when `R + B'XB` is singular.
fn gain_of(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    r: &DMatrix<f64>,
    x: &DMatrix<f64>,
) -> Option<DMatrix<f64>> {
    let bt_x = b.transpose() * x;
    (r + &bt_x * b).lu().solve(&(bt_x * a))
}

/// The relative residual of the DARE at `x`.
fn residual_of(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    x: &DMatrix<f64>,
) -> f64 {
    let Some(k) = gain_of(a, b, r, x) else {
        return f64::INFINITY;
    };
    let at_x = a.transpose() * x;
    let ric = &at_x * a - at_x * b * k + q;
    (x - ric).norm() / x.norm().max(f64::MIN_POSITIVE)
}
