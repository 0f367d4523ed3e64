//! Eigenvalues of a real square matrix, for the pole computations of the design.
//!
//! nalgebra's `complex_eigenvalues` runs its shifted QR without exceptional shifts and
//! without an iteration limit, and it cycles for ever on some of the loop matrices here
//! (the `Mechanical` design, with its decoupled current blocks, is one). This module uses
//! the classical EISPACK route instead, as given in Press et al., *Numerical Recipes in C*,
//! 2nd ed., section 11.5–11.6: balancing (`balanc`), reduction to upper Hessenberg form
//! (nalgebra's Householder `Hessenberg`), and the Francis double-shift QR `hqr` with
//! exceptional shifts after 10 and 20 iterations and a limit of 30 per eigenvalue.

use nalgebra::{Complex, DMatrix};

/// Iterations allowed per eigenvalue before `hqr` gives up.
const MAX_ITS: usize = 30;

/// Eigenvalues of `m`; `Err` if the QR iteration does not converge or `m` is not finite.
pub fn eigenvalues(m: &DMatrix<f64>) -> Result<Vec<Complex<f64>>, String> {
    assert!(m.is_square(), "eigenvalues of a non-square matrix");
    if !m.iter().all(|v| v.is_finite()) {
        return Err("eigenvalues: the matrix has non-finite entries".to_string());
    }
    let n = m.nrows();
    if n == 0 {
        return Ok(Vec::new());
    }
    let mut balanced = m.clone();
    balance(&mut balanced);
    let h = nalgebra::linalg::Hessenberg::new(balanced).unpack_h();
    let mut a = OneBased::from(&h);
    hqr(&mut a)
}

/// A square matrix indexed from 1, as in the algorithm's source.
struct OneBased {
    n: usize,
    data: Vec<f64>,
}

impl OneBased {
    fn from(m: &DMatrix<f64>) -> Self {
        let n = m.nrows();
        let mut data = vec![0.0; (n + 1) * (n + 1)];
        for i in 0..n {
            for j in 0..n {
                data[(i + 1) * (n + 1) + j + 1] = m[(i, j)];
            }
        }
        Self { n, data }
    }
}

impl std::ops::Index<(usize, usize)> for OneBased {
    type Output = f64;
    fn index(&self, (i, j): (usize, usize)) -> &f64 {
        &self.data[i * (self.n + 1) + j]
    }
}

impl std::ops::IndexMut<(usize, usize)> for OneBased {
    fn index_mut(&mut self, (i, j): (usize, usize)) -> &mut f64 {
        &mut self.data[i * (self.n + 1) + j]
    }
}

/// Balances `a` in place by a diagonal similarity of powers of 2 (`balanc`).
fn balance(a: &mut DMatrix<f64>) {
    const RADIX: f64 = 2.0;
    let n = a.nrows();
    let mut done = false;
    while !done {
        done = true;
        for i in 0..n {
            let (mut c, mut r) = (0.0, 0.0);
            for j in (0..n).filter(|&j| j != i) {
                c += a[(j, i)].abs();
                r += a[(i, j)].abs();
            }
            if c == 0.0 || r == 0.0 {
                continue;
            }
            let s = c + r;
            let mut f = 1.0;
            while c < r / RADIX {
                f *= RADIX;
                c *= RADIX * RADIX;
            }
            while c > r * RADIX {
                f /= RADIX;
                c /= RADIX * RADIX;
            }
            if (c + r) / f < 0.95 * s {
                done = false;
                a.row_mut(i).scale_mut(1.0 / f);
                a.column_mut(i).scale_mut(f);
            }
        }
    }
}

/// `|a|` with the sign of `b`.
fn sign(a: f64, b: f64) -> f64 {
    if b >= 0.0 { a.abs() } else { -a.abs() }
}

/// Sum of the magnitudes of the Hessenberg part, the scale of "negligible".
fn hessenberg_norm(a: &OneBased) -> f64 {
    let n = a.n;
    let mut norm = 0.0;
    for i in 1..=n {
        for j in i.saturating_sub(1).max(1)..=n {
            norm += a[(i, j)].abs();
        }
    }
    norm
}

/// The index `l` at which the active block `l..=nn` splits off (a negligible subdiagonal).
fn split_point(a: &mut OneBased, nn: usize, norm: f64) -> usize {
    let mut l = nn;
    while l >= 2 {
        let mut s = a[(l - 1, l - 1)].abs() + a[(l, l)].abs();
        if s == 0.0 {
            s = norm;
        }
        if a[(l, l - 1)].abs() + s == s {
            a[(l, l - 1)] = 0.0;
            return l;
        }
        l -= 1;
    }
    1
}

/// Francis double-shift QR on an upper Hessenberg matrix (`hqr`); destroys `a`.
fn hqr(a: &mut OneBased) -> Result<Vec<Complex<f64>>, String> {
    let n = a.n;
    let mut wr = vec![0.0; n + 1];
    let mut wi = vec![0.0; n + 1];
    let norm = hessenberg_norm(a);
    let mut nn = n;
    let mut t = 0.0;
    while nn >= 1 {
        let mut its = 0;
        loop {
            let l = split_point(a, nn, norm);
            let x = a[(nn, nn)];
            if l == nn {
                wr[nn] = x + t;
                wi[nn] = 0.0;
                nn -= 1;
                break;
            }
            let y = a[(nn - 1, nn - 1)];
            let w = a[(nn, nn - 1)] * a[(nn - 1, nn)];
            if l == nn - 1 {
                let (re, im) = two_by_two(x, y, w, t);
                wr[nn - 1] = re.0;
                wr[nn] = re.1;
                wi[nn - 1] = im.0;
                wi[nn] = im.1;
                nn -= 2;
                break;
            }
            if its == MAX_ITS {
                return Err(format!(
                    "eigenvalues: QR did not converge in {MAX_ITS} iterations"
                ));
            }
            let (mut x, mut y, mut w) = (x, y, w);
            if its == 10 || its == 20 {
                t += x;
                for i in 1..=nn {
                    a[(i, i)] -= x;
                }
                let s = a[(nn, nn - 1)].abs() + a[(nn - 1, nn - 2)].abs();
                x = 0.75 * s;
                y = x;
                w = -0.4375 * s * s;
            }
            its += 1;
            qr_sweep(a, l, nn, x, y, w);
        }
    }
    Ok((1..=n).map(|i| Complex::new(wr[i], wi[i])).collect())
}

/// The eigenvalues of a converged trailing 2x2 block with diagonal `y, x` and off-diagonal
/// product `w`, shifted back by `t`: `((re1, re2), (im1, im2))`.
fn two_by_two(x: f64, y: f64, w: f64, t: f64) -> ((f64, f64), (f64, f64)) {
    let p = 0.5 * (y - x);
    let q = p * p + w;
    let z = q.abs().sqrt();
    let x = x + t;
    if q >= 0.0 {
        let z = p + sign(z, p);
        let second = if z != 0.0 { x - w / z } else { x + z };
        ((x + z, second), (0.0, 0.0))
    } else {
        ((x + p, x + p), (-z, z))
    }
}

/// One implicit double-shift QR sweep over rows `l..=nn` with shifts from `x, y, w`.
fn qr_sweep(a: &mut OneBased, l: usize, nn: usize, x: f64, y: f64, w: f64) {
    let (m, mut p, mut q, mut r) = start_of_sweep(a, l, nn, x, y, w);
    for i in m + 2..=nn {
        a[(i, i - 2)] = 0.0;
        if i != m + 2 {
            a[(i, i - 3)] = 0.0;
        }
    }
    for k in m..nn {
        let mut scale = 1.0;
        if k != m {
            p = a[(k, k - 1)];
            q = a[(k + 1, k - 1)];
            r = if k != nn - 1 { a[(k + 2, k - 1)] } else { 0.0 };
            scale = p.abs() + q.abs() + r.abs();
            if scale != 0.0 {
                p /= scale;
                q /= scale;
                r /= scale;
            }
        }
        let s = sign((p * p + q * q + r * r).sqrt(), p);
        if s == 0.0 {
            continue;
        }
        if k == m {
            if l != m {
                a[(k, k - 1)] = -a[(k, k - 1)];
            }
        } else {
            a[(k, k - 1)] = -s * scale;
        }
        reflect(a, k, l, nn, (p, q, r), s);
    }
}

/// Finds where the sweep starts (two consecutive small subdiagonals) and the first
/// Householder vector `(p, q, r)`, normalised.
fn start_of_sweep(
    a: &OneBased,
    l: usize,
    nn: usize,
    x: f64,
    y: f64,
    w: f64,
) -> (usize, f64, f64, f64) {
    let mut m = nn - 2;
    loop {
        let z = a[(m, m)];
        let r0 = x - z;
        let s0 = y - z;
        let p = (r0 * s0 - w) / a[(m + 1, m)] + a[(m, m + 1)];
        let q = a[(m + 1, m + 1)] - z - r0 - s0;
        let r = a[(m + 2, m + 1)];
        let s = p.abs() + q.abs() + r.abs();
        let (p, q, r) = (p / s, q / s, r / s);
        if m == l {
            return (m, p, q, r);
        }
        let u = a[(m, m - 1)].abs() * (q.abs() + r.abs());
        let v = p.abs() * (a[(m - 1, m - 1)].abs() + z.abs() + a[(m + 1, m + 1)].abs());
        if u + v == v {
            return (m, p, q, r);
        }
        m -= 1;
    }
}

/// Applies the Householder reflection built from `(p, q, r)` and its norm `s` at row `k`.
fn reflect(a: &mut OneBased, k: usize, l: usize, nn: usize, pqr: (f64, f64, f64), s: f64) {
    let (p, q, r) = pqr;
    let p = p + s;
    let (x, y, z) = (p / s, q / s, r / s);
    let (q, r) = (q / p, r / p);
    let last = k == nn - 1;
    for j in k..=nn {
        let mut p = a[(k, j)] + q * a[(k + 1, j)];
        if !last {
            p += r * a[(k + 2, j)];
            a[(k + 2, j)] -= p * z;
        }
        a[(k + 1, j)] -= p * y;
        a[(k, j)] -= p * x;
    }
    for i in l..=nn.min(k + 3) {
        let mut p = x * a[(i, k)] + y * a[(i, k + 1)];
        if !last {
            p += z * a[(i, k + 2)];
            a[(i, k + 2)] -= p * r;
        }
        a[(i, k + 1)] -= p * q;
        a[(i, k)] -= p;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn companion_matrix_gives_the_polynomial_roots() {
        // (z - 0.5)(z + 0.25)(z^2 - z + 0.5): roots 0.5, -0.25, 0.5 +- 0.5i.
        // Expanded: z^4 - 1.25 z^3 + 0.625 z^2 - 0.0625.
        let c = [-0.0625, 0.0, 0.625, -1.25];
        let mut m = DMatrix::<f64>::zeros(4, 4);
        for i in 1..4 {
            m[(i, i - 1)] = 1.0;
        }
        for i in 0..4 {
            m[(i, 3)] = -c[i];
        }
        let got = eigenvalues(&m).unwrap();
        assert_eq!(got.len(), 4);
        let want = [
            Complex::new(0.5, 0.0),
            Complex::new(-0.25, 0.0),
            Complex::new(0.5, 0.5),
            Complex::new(0.5, -0.5),
        ];
        for w in want {
            let nearest = got.iter().map(|g| (g - w).norm()).fold(f64::MAX, f64::min);
            assert!(nearest < 1e-12, "{w} not found in {got:?}");
        }
    }

    #[test]
    fn block_diagonal_with_exact_zeros() {
        let mut m = DMatrix::<f64>::identity(7, 7) * 0.3;
        m[(0, 1)] = 2.0;
        m[(1, 0)] = -2.0;
        m[(5, 5)] = 1.0;
        m[(6, 6)] = 0.0;
        let got = eigenvalues(&m).unwrap();
        assert_eq!(got.len(), 7);
        let trace: f64 = got.iter().map(|z| z.re).sum();
        assert!((trace - m.trace()).abs() < 1e-12);
        assert!(
            got.iter()
                .any(|z| (z - Complex::new(0.3, 2.0)).norm() < 1e-12)
        );
    }

    #[test]
    fn rotation_has_unit_modulus_eigenvalues() {
        let (s, c) = 0.3f64.sin_cos();
        let m = DMatrix::from_row_slice(3, 3, &[c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0]);
        for z in eigenvalues(&m).unwrap() {
            assert!((z.norm() - 1.0).abs() < 1e-13);
        }
    }
}
