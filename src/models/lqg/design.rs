//! The LQG design: exact zero-order-hold discretisation of the linear SBW plant, the LQR on
//! the plant augmented with the integral of the tracking error, the steady-state Kalman
//! filter on the plant augmented with the two torque disturbances, the closed-loop poles and
//! a plain-text report of all matrices.
//!
//! Discretisation (ZOH, exact for inputs held over a sample):
//!
//! ```text
//! exp([[A, B], [0, 0]] Ts) = [[Ad, Bd], [0, I]]
//! ```
//!
//! Regulator model, state `xr = [x; xi]` with `xi` the integral of `theta2 - theta1`:
//!
//! ```text
//! x_{k+1}  = Ad x_k + Bu u_k             (Bu = columns u1, u2 of Bd)
//! xi_{k+1} = xi_k + Ts (theta2_k - theta1_k)
//! u_k = -K xr_k,   K from the DARE with Q = Cz' W Cz, R = diag(r_u1, r_u2)
//! ```
//!
//! Estimator model, state `xe = [x; T_hum; T_ext]`, the torques random walks:
//!
//! ```text
//! xe_{k+1} = Ae xe_k + Be u_k + G w_k,   Ae = [[Ad, Bw], [0, I]],  G = [0; I]
//! y_k = Ce xe_k + v_k = [theta1_k, theta2_k] + v_k
//! E[w w'] = Q_w = Ts diag(w_hum^2, w_ext^2),  E[v v'] = R_v = sigma^2 I
//! P = the DARE solution for (Ae', Ce', G Q_w G', R_v)   (prior covariance)
//! M = P Ce' (Ce P Ce' + R_v)^-1                           (measurement update)
//! ```
//!
//! In the `Mechanical` architecture the motors do not act on the plant (`Bu = 0`, nothing
//! to stabilise or to control): the design has `K = 0`, the controller only estimates (its
//! Kalman filter is designed on the mechanical column model) and puts out `u1 = u2 = 0`.

use super::eigen::eigenvalues;
use super::params::LqgParams;
use super::riccati::{DareSolution, solve_dare};
use crate::models::steer_by_wire::{
    Architecture, I1, I2, N_STATES, OMEGA1, OMEGA2, SbwParams, SteerByWire, THETA1, THETA2,
};
use nalgebra::{Complex, DMatrix, SMatrix};

/// Plant states `theta1, omega1, theta2, omega2, i1, i2`.
pub const NX: usize = N_STATES;
/// Controlled inputs `u1, u2`.
pub const NU: usize = 2;
/// Disturbance inputs `T_hum, T_ext`.
pub const NW: usize = 2;
/// Measurements `theta1, theta2`.
pub const NY: usize = 2;
/// Estimator states: the plant and the two disturbances.
pub const NE: usize = NX + NW;
/// Regulator states: the plant and the integral of the tracking error.
pub const NR: usize = NX + 1;
/// Index of `T_hum` in the estimator state.
pub const D_HUM: usize = NX;
/// Index of `T_ext` in the estimator state.
pub const D_EXT: usize = NX + 1;
/// Index of the integral in the regulator state.
pub const XI: usize = NX;

/// Columns of `SteerByWire::linear_system`'s `B`.
const COL_HUM: usize = 0;
const COL_U1: usize = 1;
const COL_U2: usize = 2;
const COL_EXT: usize = 3;

/// Performance outputs of the LQR: tracking, tracking rate, integral, feel.
const NZ: usize = 4;

type Mat<const R: usize, const C: usize> = SMatrix<f64, R, C>;

/// A designed LQG controller: every matrix it uses, its gains and its poles.
#[derive(Debug, Clone, PartialEq)]
pub struct LqgDesign {
    pub params: LqgParams,
    /// Discrete plant, `x_{k+1} = ad x_k + bd [T_hum, u1, u2, T_ext]_k`.
    pub ad: Mat<NX, NX>,
    pub bd: Mat<NX, 4>,
    /// Measurement matrix of the plant, `y = c x`.
    pub c: Mat<NY, NX>,
    /// Regulator model and weights.
    pub a_r: Mat<NR, NR>,
    pub b_r: Mat<NR, NU>,
    pub q_r: Mat<NR, NR>,
    pub r_r: Mat<NU, NU>,
    /// LQR DARE solution and gain, `u = -k [x; xi]` (zero in `Mechanical`).
    pub x_r: Mat<NR, NR>,
    pub k: Mat<NU, NR>,
    /// Estimator model and noise covariances.
    pub a_e: Mat<NE, NE>,
    pub b_e: Mat<NE, NU>,
    pub c_e: Mat<NY, NE>,
    pub q_e: Mat<NE, NE>,
    pub r_v: Mat<NY, NY>,
    /// Kalman DARE solution (prior covariance), measurement-update gain `m` and the
    /// predictor gain `l = a_e m`.
    pub p_e: Mat<NE, NE>,
    pub m: Mat<NE, NY>,
    pub l: Mat<NE, NY>,
    /// Eigenvalues of the whole sampled loop (plant, estimator or raw-measurement
    /// reconstruction, integral) for the configured `use_kalman`.
    pub poles: Vec<Complex<f64>>,
    /// Eigenvalues of `a_r - b_r k` (of the plant `ad` in `Mechanical`) and of `a_e - l c_e`.
    pub regulator_poles: Vec<Complex<f64>>,
    pub estimator_poles: Vec<Complex<f64>>,
    /// DARE iterations and relative residuals (LQR, Kalman).
    pub iterations: (usize, usize),
    pub residuals: (f64, f64),
}

/// Exact ZOH discretisation `(Ad, Bd)` of `dx/dt = A x + B u` at `ts`.
pub fn zoh<const N: usize, const M: usize>(
    a: &Mat<N, N>,
    b: &Mat<N, M>,
    ts: f64,
) -> (Mat<N, N>, Mat<N, M>) {
    let mut big = DMatrix::<f64>::zeros(N + M, N + M);
    big.view_mut((0, 0), (N, N)).copy_from(&(a * ts));
    big.view_mut((0, N), (N, M)).copy_from(&(b * ts));
    let e = big.exp();
    let mut ad = Mat::<N, N>::zeros();
    let mut bd = Mat::<N, M>::zeros();
    ad.copy_from(&e.view((0, 0), (N, N)));
    bd.copy_from(&e.view((0, N), (N, M)));
    (ad, bd)
}

/// Whether the motors act on the plant (and so there is something to control).
fn has_regulator(params: &LqgParams) -> bool {
    params.plant.architecture == Architecture::SteerByWire
}

impl LqgDesign {
    /// Designs the controller; `Err` names the bad parameter or the failed equation.
    pub fn new(params: &LqgParams) -> Result<LqgDesign, String> {
        params.validate()?;
        let (ad, bd) = discrete_plant(&params.plant, params.ts);
        let mut c = Mat::<NY, NX>::zeros();
        c[(0, THETA1)] = 1.0;
        c[(1, THETA2)] = 1.0;
        let (a_r, b_r) = regulator_model(&ad, &bd, params.ts);
        let (q_r, r_r) = regulator_weights(params);
        let lqr = solve_lqr(params, &a_r, &b_r, &q_r, &r_r)?;
        let (a_e, b_e, c_e) = estimator_model(&ad, &bd, &c);
        let (q_e, r_v) = estimator_noise(params);
        let kf = solve_dare(&a_e.transpose(), &c_e.transpose(), &q_e, &r_v, "Kalman")?;
        let p_e = kf.x;
        let m = filter_gain(&p_e, &c_e, &r_v)?;
        let mut design = LqgDesign {
            params: *params,
            ad,
            bd,
            c,
            a_r,
            b_r,
            q_r,
            r_r,
            x_r: lqr.x,
            k: lqr.gain,
            a_e,
            b_e,
            c_e,
            q_e,
            r_v,
            p_e,
            m,
            l: a_e * m,
            poles: Vec::new(),
            regulator_poles: regulator_poles(params, &a_r, &b_r, &lqr.gain, &ad)?,
            estimator_poles: eigenvalues(&dm(&(a_e - a_e * m * c_e)))?,
            iterations: (lqr.iterations, kf.iterations),
            residuals: (lqr.residual, kf.residual),
        };
        design.poles = design.closed_loop_poles(&params.plant, params.use_kalman)?;
        let radius = spectral_radius(&design.poles);
        if radius.is_nan() || radius >= 1.0 - super::riccati::STABILITY_MARGIN {
            return Err(format!(
                "LQG design: closed-loop spectral radius {radius} is not below 1 - 1e-9"
            ));
        }
        Ok(design)
    }

    /// Eigenvalues of this controller (designed for `self.params.plant`) closing the loop
    /// around a plant with parameters `plant`, with the Kalman filter or on raw
    /// measurements. With `plant == self.params.plant` these are the nominal poles.
    pub fn closed_loop_poles(
        &self,
        plant: &SbwParams,
        use_kalman: bool,
    ) -> Result<Vec<Complex<f64>>, String> {
        plant.validate()?;
        let (ad, bd) = discrete_plant(plant, self.params.ts);
        let loop_matrix = if use_kalman {
            self.kalman_loop(&ad, &bd)
        } else {
            self.raw_loop(&ad, &bd)
        };
        eigenvalues(&loop_matrix).map_err(|e| format!("closed loop: {e}"))
    }

    /// `u = ku z` for the loop state `z`, given the map `phi` from `z` to the plant-state
    /// estimate and the index of the integral in `z` (if the integral is in the loop).
    fn input_map(&self, phi: &DMatrix<f64>, xi: Option<usize>) -> DMatrix<f64> {
        let kx = DMatrix::from_fn(NU, NX, |i, j| self.k[(i, j)]);
        let mut ku = -(kx * phi);
        if let Some(col) = xi {
            for i in 0..NU {
                ku[(i, col)] -= self.k[(i, XI)];
            }
        }
        ku
    }

    /// Loop with the Kalman filter; state `[x (6); prior estimate (8); xi]`.
    fn kalman_loop(&self, ad: &Mat<NX, NX>, bd: &Mat<NX, 4>) -> DMatrix<f64> {
        let with_xi = has_regulator(&self.params);
        let n = NX + NE + usize::from(with_xi);
        let xi = with_xi.then_some(NX + NE);
        // Posterior estimate xe_post = M C x + (I - M Ce) prior.
        let mut post = DMatrix::<f64>::zeros(NE, n);
        post.view_mut((0, 0), (NE, NX))
            .copy_from(&(self.m * self.c));
        post.view_mut((0, NX), (NE, NE))
            .copy_from(&(Mat::<NE, NE>::identity() - self.m * self.c_e));
        let ku = self.input_map(&post.rows(0, NX).into_owned(), xi);
        let bu = input_columns(bd);
        let mut z = DMatrix::<f64>::zeros(n, n);
        let mut top = DMatrix::<f64>::zeros(NX, n);
        top.view_mut((0, 0), (NX, NX)).copy_from(ad);
        z.rows_mut(0, NX).copy_from(&(top + dm(&bu) * &ku));
        let prior_next = dm(&self.a_e) * &post + dm(&self.b_e) * &ku;
        z.rows_mut(NX, NE).copy_from(&prior_next);
        if let Some(col) = xi {
            let mut row = (post.row(THETA2) - post.row(THETA1)) * self.params.ts;
            row[col] += 1.0;
            z.row_mut(col).copy_from(&row);
        }
        z
    }

    /// Loop on raw measurements; state `[x (6); previous measurements (2); modelled
    /// currents (2); xi]`. The estimate is `[y1, (y1 - y1_prev)/Ts, y2, (y2 - y2_prev)/Ts,
    /// i1_model, i2_model]`.
    fn raw_loop(&self, ad: &Mat<NX, NX>, bd: &Mat<NX, 4>) -> DMatrix<f64> {
        let ts = self.params.ts;
        let with_xi = has_regulator(&self.params);
        let (prev, cur) = (NX, NX + NY);
        let n = NX + 2 * NY + usize::from(with_xi);
        let xi = with_xi.then_some(NX + 2 * NY);
        let mut phi = DMatrix::<f64>::zeros(NX, n);
        for (k, (theta, omega)) in [(THETA1, OMEGA1), (THETA2, OMEGA2)].into_iter().enumerate() {
            phi[(theta, theta)] = 1.0;
            phi[(omega, theta)] = 1.0 / ts;
            phi[(omega, prev + k)] = -1.0 / ts;
        }
        phi[(I1, cur)] = 1.0;
        phi[(I2, cur + 1)] = 1.0;
        let ku = self.input_map(&phi, xi);
        let bu = input_columns(bd);
        let mut z = DMatrix::<f64>::zeros(n, n);
        let mut top = DMatrix::<f64>::zeros(NX, n);
        top.view_mut((0, 0), (NX, NX)).copy_from(ad);
        z.rows_mut(0, NX).copy_from(&(top + dm(&bu) * &ku));
        z[(prev, THETA1)] = 1.0;
        z[(prev + 1, THETA2)] = 1.0;
        let models = current_models(&self.params);
        for (k, (model, omega)) in models.iter().zip([OMEGA1, OMEGA2]).enumerate() {
            let row = ku.row(k) * model.gain - phi.row(omega) * (model.gain * model.ke);
            z.row_mut(cur + k).copy_from(&row);
            z[(cur + k, cur + k)] += model.decay;
        }
        if let Some(col) = xi {
            z[(col, THETA2)] += ts;
            z[(col, THETA1)] -= ts;
            z[(col, col)] += 1.0;
        }
        z
    }
}

/// The plant's linear model discretised at `ts`: `(Ad, Bd)`, inputs `T_hum, u1, u2, T_ext`.
fn discrete_plant(plant: &SbwParams, ts: f64) -> (Mat<NX, NX>, Mat<NX, 4>) {
    let model = SteerByWire {
        params: *plant,
        ..Default::default()
    };
    let (a, b) = model.linear_system();
    zoh(&a, &b, ts)
}

/// The LQR DARE; in `Mechanical` nothing to control: `X = 0`, `K = 0`.
fn solve_lqr(
    params: &LqgParams,
    a_r: &Mat<NR, NR>,
    b_r: &Mat<NR, NU>,
    q_r: &Mat<NR, NR>,
    r_r: &Mat<NU, NU>,
) -> Result<DareSolution<NR, NU>, String> {
    if has_regulator(params) {
        solve_dare(a_r, b_r, q_r, r_r, "LQR")
    } else {
        Ok(DareSolution {
            x: Mat::zeros(),
            gain: Mat::zeros(),
            iterations: 0,
            residual: 0.0,
        })
    }
}

/// A statically sized matrix as a dynamic one.
fn dm<const R: usize, const C: usize>(m: &Mat<R, C>) -> DMatrix<f64> {
    DMatrix::from_fn(R, C, |i, j| m[(i, j)])
}

/// Columns `u1, u2` of the discrete input matrix.
fn input_columns(bd: &Mat<NX, 4>) -> Mat<NX, NU> {
    let mut bu = Mat::<NX, NU>::zeros();
    bu.set_column(0, &bd.column(COL_U1));
    bu.set_column(1, &bd.column(COL_U2));
    bu
}

/// Columns `T_hum, T_ext` of the discrete input matrix.
fn disturbance_columns(bd: &Mat<NX, 4>) -> Mat<NX, NW> {
    let mut bw = Mat::<NX, NW>::zeros();
    bw.set_column(0, &bd.column(COL_HUM));
    bw.set_column(1, &bd.column(COL_EXT));
    bw
}

/// `(A_r, B_r)` of the plant augmented with the integral of `theta2 - theta1`.
fn regulator_model(ad: &Mat<NX, NX>, bd: &Mat<NX, 4>, ts: f64) -> (Mat<NR, NR>, Mat<NR, NU>) {
    let mut a_r = Mat::<NR, NR>::zeros();
    a_r.fixed_view_mut::<NX, NX>(0, 0).copy_from(ad);
    a_r[(XI, THETA2)] = ts;
    a_r[(XI, THETA1)] = -ts;
    a_r[(XI, XI)] = 1.0;
    let mut b_r = Mat::<NR, NU>::zeros();
    b_r.fixed_view_mut::<NX, NU>(0, 0)
        .copy_from(&input_columns(bd));
    (a_r, b_r)
}

/// Performance outputs `z = Cz [x; xi]`: tracking error, its rate, its integral and the
/// feel error `Kt1 i1 + g Kt2 i2 + b_feel omega1`, `g = n / (eta Q)` ([`LqgParams::feel_gain`]).
pub fn performance_outputs(params: &LqgParams) -> Mat<NZ, NR> {
    let p = &params.plant;
    let w = &params.weights;
    let mut cz = Mat::<NZ, NR>::zeros();
    cz[(0, THETA2)] = 1.0;
    cz[(0, THETA1)] = -1.0;
    cz[(1, OMEGA2)] = 1.0;
    cz[(1, OMEGA1)] = -1.0;
    cz[(2, XI)] = 1.0;
    cz[(3, I1)] = p.kt1;
    cz[(3, I2)] = params.feel_gain() * p.kt2;
    cz[(3, OMEGA1)] = w.feel_damping;
    cz
}

/// `(Q, R)` of the LQR: `Q = Cz' W Cz`, `R = diag(r_u1, r_u2)`.
fn regulator_weights(params: &LqgParams) -> (Mat<NR, NR>, Mat<NU, NU>) {
    let w = &params.weights;
    let cz = performance_outputs(params);
    let wz = Mat::<NZ, NZ>::from_diagonal(&nalgebra::SVector::<f64, NZ>::new(
        w.q_track,
        w.q_track_rate,
        w.q_integral,
        w.q_feel,
    ));
    let q = cz.transpose() * wz * cz;
    let r = Mat::<NU, NU>::from_diagonal(&nalgebra::SVector::<f64, NU>::new(w.r_u1, w.r_u2));
    (q, r)
}

/// `(Ae, Be, Ce)` of the plant augmented with the random-walk torques `T_hum, T_ext`.
fn estimator_model(
    ad: &Mat<NX, NX>,
    bd: &Mat<NX, 4>,
    c: &Mat<NY, NX>,
) -> (Mat<NE, NE>, Mat<NE, NU>, Mat<NY, NE>) {
    let mut a_e = Mat::<NE, NE>::identity();
    a_e.fixed_view_mut::<NX, NX>(0, 0).copy_from(ad);
    a_e.fixed_view_mut::<NX, NW>(0, NX)
        .copy_from(&disturbance_columns(bd));
    let mut b_e = Mat::<NE, NU>::zeros();
    b_e.fixed_view_mut::<NX, NU>(0, 0)
        .copy_from(&input_columns(bd));
    let mut c_e = Mat::<NY, NE>::zeros();
    c_e.fixed_view_mut::<NY, NX>(0, 0).copy_from(c);
    (a_e, b_e, c_e)
}

/// `(G Q_w G', R_v)`: random-walk increments of the torques and the sensor noise.
fn estimator_noise(params: &LqgParams) -> (Mat<NE, NE>, Mat<NY, NY>) {
    let w = &params.weights;
    let mut q = Mat::<NE, NE>::zeros();
    q[(D_HUM, D_HUM)] = w.w_hum * w.w_hum * params.ts;
    q[(D_EXT, D_EXT)] = w.w_ext * w.w_ext * params.ts;
    let sigma = params.sigma_design();
    (q, Mat::<NY, NY>::identity() * (sigma * sigma))
}

/// `M = P Ce' (Ce P Ce' + R_v)^-1`.
fn filter_gain(
    p: &Mat<NE, NE>,
    c_e: &Mat<NY, NE>,
    r_v: &Mat<NY, NY>,
) -> Result<Mat<NE, NY>, String> {
    let s = c_e * p * c_e.transpose() + r_v;
    let s_inv = s
        .try_inverse()
        .ok_or("Kalman: innovation covariance C P C' + R_v is singular")?;
    Ok(p * c_e.transpose() * s_inv)
}

/// The armature of one motor as the raw-measurement mode models it:
/// `i_{k+1} = decay i_k + gain (u_k - ke omega_k)`, the exact ZOH of `L di/dt = u - R i - Ke w`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CurrentModel {
    pub decay: f64,
    pub gain: f64,
    pub ke: f64,
}

/// The two motors' current models (zero in `Mechanical`, where no voltage reaches them).
pub fn current_models(params: &LqgParams) -> [CurrentModel; 2] {
    let p = &params.plant;
    let active = has_regulator(params);
    let model = |l: f64, r: f64, ke: f64| {
        let decay = (-r * params.ts / l).exp();
        CurrentModel {
            decay,
            gain: if active { (1.0 - decay) / r } else { 0.0 },
            ke,
        }
    };
    [model(p.l1, p.r1, p.ke1), model(p.l2, p.r2, p.ke2)]
}

/// Eigenvalues of `A_r - B_r K`; in `Mechanical`, with no regulator, those of the plant.
fn regulator_poles(
    params: &LqgParams,
    a_r: &Mat<NR, NR>,
    b_r: &Mat<NR, NU>,
    k: &Mat<NU, NR>,
    ad: &Mat<NX, NX>,
) -> Result<Vec<Complex<f64>>, String> {
    if has_regulator(params) {
        eigenvalues(&dm(&(a_r - b_r * k)))
    } else {
        eigenvalues(&dm(ad))
    }
}

/// Largest modulus in a list of eigenvalues.
pub fn spectral_radius(poles: &[Complex<f64>]) -> f64 {
    poles.iter().map(|z| z.norm()).fold(0.0, f64::max)
}
