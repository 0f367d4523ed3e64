"""LqgController: the Rust design against SciPy, its poles, and the FMU in closed loop with
SteerByWire.fmu (Co-Simulation, 1 ms macro steps, ``cosim.py``).

The design report comes from ``target/release/examples/lqg_design`` (``design_report`` of
``LqgDesign::new``, every matrix as JSON; build it with
``cargo build --release --example lqg_design``). The reference matrices are built here
from the equations of docs/steer_by_wire.md and docs/lqg.md and the XML's start values,
independently of the Rust code.

Tolerances and why:

* Continuous ``A, B`` against the docs' equations: 1e-13 relative (Frobenius): the same
  arithmetic in another order, rounding only.
* ``Ad, Bd`` against SciPy's ``expm`` of ``[[A, B], [0, 0]] Ts``: 1e-10 relative. Two Padé
  scaling-and-squaring implementations agree to ~1e-15 on a matrix of norm ~0.4e1 (measured
  ~4e-16); the bound leaves room for a differently conditioned parameter set.
* ``X``, ``K``, ``P``, ``M``, ``L`` against ``scipy.linalg.solve_discrete_are`` (Schur
  method) on the exported ``(A, B, Q, R)`` and the dual problem: 1e-8 relative. Both solve
  the same well-posed equation; the relative residuals are ~1e-15, and the conditioning of
  the solutions (the slowest closed-loop pole at 0.995) amplifies that to ~1e-12 (measured
  8e-13 for ``X``).
* Closed-loop poles: every design of the documented range (J1, J2 x0.5..x2, sigma_theta
  1e-4..1e-2, Ts 0.5..2 ms, 81 designs, with and without the Kalman filter) has its largest
  pole inside the unit circle with a slowest time constant ``-Ts / ln|z|`` below 1 s (the
  released hand wheel's return against the feel spring ``g K2 = 1.1 N m/rad``: 615 ms at the
  defaults, 649 ms at the slowest corner).
* Closed loop, hand-wheel torque step: see ``test_torque_step_road_wheel_follows_hand_wheel``.
* Noise: the variance of the estimation error and of the voltages is measured over 2 s
  (2000 samples) of a stationary window; the relative standard error of a sample variance
  is ``sqrt(2/N)`` = 3 % for white noise and several times that for the coloured estimation
  error, so the bounds sit at about twice the measured values (0.24 -> 0.5; voltage ratio
  0.05 -> 0.2).

The driver's arm: the hand wheel gets ``K1 = 10 N m/rad`` (docs/design.md: "a positive K1 stands
for a driver holding the wheel"), on the plant and in the controller's model, so a torque
step has a finite, quick answer that does not depend on the 1 % shortfall of the feel law
alone (with the default ``K1 = 0`` only the virtual feel spring ``g K2 = n K2 / (eta Q)
= 1.1 N m/rad`` holds the wheel, rise time ~1.3 s).
"""

from __future__ import annotations

import functools
import json
import math
import subprocess
import zipfile
from collections.abc import Iterator, Mapping, Sequence
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg as sl
from fmpy import read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import fmi2Error
from fmpy.validation import validate_fmu

from sbw4ws_sim.fmu.cosim import CoSim, Stage, Trace, open_stage, set_value
from sbw4ws_sim.fmu.importer import Importer, Instance

REPO_ROOT = Path(__file__).resolve().parents[2]
LQG_FMU = REPO_ROOT / "dist" / "LqgController.fmu"
SBW_FMU = REPO_ROOT / "dist" / "SteerByWire.fmu"
DESIGN_EXAMPLE = REPO_ROOT / "target" / "release" / "examples" / "lqg_design"

H = 1e-3  # s, macro step = the controller's default Ts
K_ARM = 10.0  # N m/rad, the driver's arm on the hand wheel (module docstring)
T_ON = 0.05  # s, time the torque steps are switched on
SIGMA = 1e-3  # rad, sensor noise of the noise tests (the default)
SIGMA_FLOOR = 1e-6  # rad, docs/lqg.md section 3: the filter's design floor

ZOH_RTOL = 1e-10
CONTINUOUS_RTOL = 1e-13
DARE_RTOL = 1e-8

#: the parameter sets compared with SciPy: name -> lqg_design arguments
CASES: dict[str, tuple[str, ...]] = {
    "defaults": (),
    "J1x2_sigma5e-3": ("J1=0.08", "sigma_theta=5e-3"),
    "Ts2ms_K2x0.5": ("Ts=2e-3", "K2=3"),
    "Mechanical": ("architecture=Mechanical",),
}


# ---------------------------------------------------------------------------------------
# Fixtures and the design report


def _unzipped(fmu: Path, tmp: pytest.TempPathFactory) -> Importer:
    if not fmu.is_file():
        pytest.fail(f"{fmu} is missing: build it with `make fmus`", pytrace=False)
    target = tmp.mktemp(fmu.stem)
    with zipfile.ZipFile(fmu) as archive:
        archive.extractall(target)
    return Importer(target, read_model_description(str(target)))


@pytest.fixture(scope="module")
def lqg(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Importer]:
    importer = _unzipped(LQG_FMU, tmp_path_factory)
    yield importer
    importer.close()


@pytest.fixture(scope="module")
def sbw(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Importer]:
    importer = _unzipped(SBW_FMU, tmp_path_factory)
    yield importer
    importer.close()


@functools.cache
def xml_defaults() -> dict[str, float]:
    """Start values of LqgController.xml (Real, Integer, Boolean as float; architecture
    as its enumeration value)."""
    md = read_model_description(str(LQG_FMU))
    out: dict[str, float] = {}
    for v in md.modelVariables:
        if v.start is not None:
            out[v.name] = float(v.start in ("true", True)) if v.type == "Boolean" else float(v.start)
    return out


def run_design(*args: str) -> subprocess.CompletedProcess[str]:
    if not DESIGN_EXAMPLE.is_file():
        pytest.fail(
            f"{DESIGN_EXAMPLE} is missing: build it with `cargo build --release --example lqg_design`",
            pytrace=False,
        )
    return subprocess.run([str(DESIGN_EXAMPLE), *args], capture_output=True, text=True, timeout=30)


@functools.cache
def report(*args: str) -> dict[str, object]:
    """The design report for ``LqgParams::default()`` with ``NAME=VALUE`` overrides, with
    every matrix as a float ndarray."""
    done = run_design(*args)
    assert done.returncode == 0, f"lqg_design {' '.join(args)} failed: {done.stderr}"
    raw = json.loads(done.stdout)
    return {k: np.array(v, dtype=float) if isinstance(v, list) else v for k, v in raw.items()}


def parameters(args: Sequence[str]) -> dict[str, float]:
    """The XML defaults with the ``NAME=VALUE`` overrides applied."""
    p = dict(xml_defaults())
    for arg in args:
        name, value = arg.split("=")
        p[name] = {"Mechanical": 1.0, "SteerByWire": 2.0}.get(value, None) or float(value)
    return p


def rel(actual: np.ndarray, expected: np.ndarray) -> float:
    """Relative difference in the Frobenius norm (absolute when ``expected`` is zero, as
    the motor columns are in Mechanical)."""
    scale = float(np.linalg.norm(expected))
    return float(np.linalg.norm(actual - expected)) / (scale if scale > 0.0 else 1.0)


def radius(poles: np.ndarray) -> float:
    """Largest |z| of a list of ``[re, im]`` pairs."""
    return float(np.max(np.hypot(poles[:, 0], poles[:, 1])))


# ---------------------------------------------------------------------------------------
# The reference model, from the docs


def continuous_plant(p: Mapping[str, float]) -> tuple[np.ndarray, np.ndarray]:
    """``dx/dt = A x + B [T_hum, u1, u2, T_ext]``, ``x = [theta1, omega1, theta2, omega2,
    i1, i2]``, as docs/steer_by_wire.md writes the equations (voltage clip left out)."""
    A = np.zeros((6, 6))
    B = np.zeros((6, 4))
    A[0, 1] = A[2, 3] = 1.0
    A[1, 1] = -p["B1"] / p["J1"]
    A[1, 0] = -p["K1"] / p["J1"]
    A[3, 3] = -p["B2"] / p["J2"]
    A[3, 2] = -p["K2"] / p["J2"]
    A[4, 4] = -p["R1"] / p["L1"]
    A[5, 5] = -p["R2"] / p["L2"]
    B[1, 0] = 1.0 / p["J1"]
    B[3, 3] = p["eta"] / (p["n"] * p["J2"])
    if p["architecture"] == 1.0:  # Mechanical: the column joins the two sides
        kc, bc = p["K_col"], p["B_col"]
        A[1, 0] -= kc / p["J1"]
        A[1, 2] += kc / p["J1"]
        A[1, 1] -= bc / p["J1"]
        A[1, 3] += bc / p["J1"]
        A[3, 2] -= kc / p["J2"]
        A[3, 0] += kc / p["J2"]
        A[3, 3] -= bc / p["J2"]
        A[3, 1] += bc / p["J2"]
    else:  # SteerByWire: the motors
        A[1, 4] = p["Kt1"] / p["J1"]
        A[3, 5] = p["Kt2"] / p["J2"]
        A[4, 1] = -p["Ke1"] / p["L1"]
        A[5, 3] = -p["Ke2"] / p["L2"]
        B[4, 1] = 1.0 / p["L1"]
        B[5, 2] = 1.0 / p["L2"]
    return A, B


def zoh(A: np.ndarray, B: np.ndarray, ts: float) -> tuple[np.ndarray, np.ndarray]:
    """``expm([[A, B], [0, 0]] Ts) = [[Ad, Bd], [0, I]]``."""
    n, m = B.shape
    big = np.zeros((n + m, n + m))
    big[:n, :n] = A * ts
    big[:n, n:] = B * ts
    e = sl.expm(big)
    return e[:n, :n], e[:n, n:]


def regulator_problem(p: Mapping[str, float], Ad: np.ndarray, Bd: np.ndarray) -> tuple[np.ndarray, ...]:
    """``(A_r, B_r, Q, R)`` of docs/lqg.md section 2."""
    ts = p["Ts"]
    Ar = np.zeros((7, 7))
    Ar[:6, :6] = Ad
    Ar[6, 2], Ar[6, 0], Ar[6, 6] = ts, -ts, 1.0
    Br = np.zeros((7, 2))
    Br[:6] = Bd[:, 1:3]
    Cz = np.zeros((4, 7))
    Cz[0, 2], Cz[0, 0] = 1.0, -1.0
    Cz[1, 3], Cz[1, 1] = 1.0, -1.0
    Cz[2, 6] = 1.0
    Cz[3, 4], Cz[3, 5], Cz[3, 1] = p["Kt1"], p["n"] / (p["eta"] * p["Q"]) * p["Kt2"], p["feel_damping"]
    W = np.diag([p["q_track"], p["q_track_rate"], p["q_integral"], p["q_feel"]])
    return Ar, Br, Cz.T @ W @ Cz, np.diag([p["r_u1"], p["r_u2"]])


def estimator_problem(p: Mapping[str, float], Ad: np.ndarray, Bd: np.ndarray) -> tuple[np.ndarray, ...]:
    """``(Ae, Be, Ce, G Q_w G', R_v)`` of docs/lqg.md section 3."""
    Ae = np.eye(8)
    Ae[:6, :6] = Ad
    Ae[:6, 6:] = Bd[:, [0, 3]]
    Be = np.zeros((8, 2))
    Be[:6] = Bd[:, 1:3]
    Ce = np.zeros((2, 8))
    Ce[0, 0] = Ce[1, 2] = 1.0
    Qkf = np.zeros((8, 8))
    Qkf[6, 6] = p["w_hum"] ** 2 * p["Ts"]
    Qkf[7, 7] = p["w_ext"] ** 2 * p["Ts"]
    sigma = max(p["sigma_theta"], SIGMA_FLOOR)
    return Ae, Be, Ce, Qkf, sigma**2 * np.eye(2)


def kalman_loop(r: Mapping[str, object]) -> np.ndarray:
    """The sampled loop ``[x (6); prior (8); xi]`` of the plant with the Kalman-filter
    controller, from the exported matrices (docs/lqg.md section 3's per-sample equations)."""
    Ad, Bd, K, M = (np.asarray(r[k]) for k in ("Ad", "Bd", "K", "M"))
    Ae, Be, Ce, C = (np.asarray(r[k]) for k in ("A_kf", "B_kf", "C_kf", "C"))
    ts = float(r["Ts"])  # type: ignore[arg-type]
    n = 15
    post = np.zeros((8, n))  # posterior = M C x + (I - M Ce) prior
    post[:, :6] = M @ C
    post[:, 6:14] = np.eye(8) - M @ Ce
    u = -K[:, :6] @ post[:6]
    u[:, 14] -= K[:, 6]
    Z = np.zeros((n, n))
    Z[:6, :6] = Ad
    Z[:6] += Bd[:, 1:3] @ u
    Z[6:14] = Ae @ post + Be @ u
    Z[14] = ts * (post[2] - post[0])
    Z[14, 14] += 1.0
    return Z


# ---------------------------------------------------------------------------------------
# Validation and the design against SciPy


def test_validate_fmu() -> None:
    problems = validate_fmu(str(LQG_FMU))
    assert problems == [], "\n".join(problems)


@pytest.mark.parametrize("case", CASES)
def test_exported_model_matches_the_docs_and_scipy_zoh(case: str) -> None:
    """``A, B`` as docs/steer_by_wire.md writes them from the XML defaults (so the Rust
    defaults are the XML's too), ``Ad, Bd`` as SciPy's ``expm`` ZOH, and the LQR and Kalman
    problems as docs/lqg.md builds them on those."""
    args = CASES[case]
    r = report(*args)
    p = parameters(args)
    A, B = continuous_plant(p)
    assert rel(r["A"], A) <= CONTINUOUS_RTOL and rel(r["B"], B) <= CONTINUOUS_RTOL
    Ad, Bd = zoh(A, B, p["Ts"])
    errors = {"Ad": rel(r["Ad"], Ad), "Bd": rel(r["Bd"], Bd)}
    print(f"{case}: ZOH against scipy expm: Ad {errors['Ad']:.1e}, Bd {errors['Bd']:.1e}")
    assert max(errors.values()) <= ZOH_RTOL, errors
    names = ("A_lqr", "B_lqr", "Q_lqr", "R_lqr")
    for name, expected in zip(names, regulator_problem(p, Ad, Bd)):
        assert rel(r[name], expected) <= ZOH_RTOL, name
    names = ("A_kf", "B_kf", "C_kf", "Q_kf", "R_kf")
    for name, expected in zip(names, estimator_problem(p, Ad, Bd)):
        assert rel(r[name], expected) <= ZOH_RTOL, name


@pytest.mark.parametrize("case", CASES)
def test_lqr_and_kalman_gains_agree_with_scipy(case: str) -> None:
    """``solve_discrete_are`` on the exported ``(A_lqr, B_lqr, Q_lqr, R_lqr)`` and on the
    dual ``(A_kf', C_kf', Q_kf, R_kf)``; the gains ``K = (R + B'XB)^-1 B'XA``,
    ``M = P C'(C P C' + R)^-1``, ``L = A M``. In Mechanical there is nothing to control:
    ``K = 0`` exactly."""
    r = report(*CASES[case])
    errors: dict[str, float] = {}
    if r["architecture"] == "SteerByWire":
        A, B, Q, R = (r[k] for k in ("A_lqr", "B_lqr", "Q_lqr", "R_lqr"))
        X = sl.solve_discrete_are(A, B, Q, R)
        K = np.linalg.solve(R + B.T @ X @ B, B.T @ X @ A)
        errors |= {"X": rel(r["X_lqr"], X), "K": rel(r["K"], K)}
    else:
        assert not np.any(r["K"]), "Mechanical: K must be zero"
    A, C, Q, R = (r[k] for k in ("A_kf", "C_kf", "Q_kf", "R_kf"))
    P = sl.solve_discrete_are(A.T, C.T, Q, R)
    M = P @ C.T @ np.linalg.inv(C @ P @ C.T + R)
    errors |= {"P": rel(r["P_kf"], P), "M": rel(r["M"], M), "L": rel(r["L"], A @ M)}
    print(f"{case}: against scipy: " + ", ".join(f"{k} {v:.1e}" for k, v in errors.items()))
    assert max(errors.values()) <= DARE_RTOL, errors


def test_reported_poles_are_those_of_the_loop_built_from_the_matrices() -> None:
    """The 15 poles of the Kalman loop (defaults) equal numpy's eigenvalues of the loop
    matrix built here from ``Ad, Bd, K, M`` (same largest radius to 1e-9), which by the
    separation principle are ``eig(A_lqr - B_lqr K)`` and ``eig(A_kf - L C_kf)``."""
    r = report()
    loop = np.linalg.eigvals(kalman_loop(r))
    sep = np.concatenate(
        [
            np.linalg.eigvals(r["A_lqr"] - r["B_lqr"] @ r["K"]),
            np.linalg.eigvals(r["A_kf"] - r["L"] @ r["C_kf"]),
        ]
    )
    reported = r["poles"]
    assert len(reported) == 15
    assert abs(np.max(np.abs(loop)) - radius(reported)) <= 1e-9
    assert abs(np.max(np.abs(sep)) - radius(reported)) <= 1e-9
    # every reported pole is an eigenvalue of the loop matrix
    z = reported[:, 0] + 1j * reported[:, 1]
    assert np.max(np.min(np.abs(z[:, None] - loop[None, :]), axis=1)) <= 1e-6


J_FACTORS = (0.5, 1.0, 2.0)
SIGMAS = (1e-4, 1e-3, 1e-2)
SAMPLE_TIMES = (5e-4, 1e-3, 2e-3)
SLOWEST_TAU = 1.0  # s


def test_closed_loop_poles_inside_unit_circle_over_the_documented_range() -> None:
    """J1, J2 x0.5/x1/x2, sigma_theta 1e-4/1e-3/1e-2, Ts 0.5/1/2 ms (81 designs), each
    with the Kalman filter and on raw measurements: every design succeeds and its largest
    pole has ``|z| < 1`` with a time constant ``-Ts / ln|z| < 1 s``."""
    p0 = xml_defaults()
    worst: dict[bool, tuple[float, float, str]] = {}
    for f1 in J_FACTORS:
        for f2 in J_FACTORS:
            for sigma in SIGMAS:
                for ts in SAMPLE_TIMES:
                    for kalman in (True, False):
                        args = (
                            f"J1={p0['J1'] * f1}",
                            f"J2={p0['J2'] * f2}",
                            f"sigma_theta={sigma}",
                            f"Ts={ts}",
                            f"use_kalman={str(kalman).lower()}",
                        )
                        rho = radius(report(*args)["poles"])
                        tau = -ts / math.log(rho)
                        if kalman not in worst or tau > worst[kalman][1]:
                            worst[kalman] = (rho, tau, " ".join(args))
                        assert rho < 1.0 and tau < SLOWEST_TAU, (args, rho, tau)
    largest = max(radius(report(f"Ts={ts}")["poles"]) for ts in SAMPLE_TIMES)
    for kalman, (rho, tau, args) in worst.items():
        print(f"use_kalman={kalman}: slowest design {args}: |z| = {rho:.6f}, tau = {tau * 1e3:.0f} ms")
    print(f"defaults at Ts 0.5/1/2 ms: largest |z| {largest:.6f}; at 1 ms {radius(report()['poles']):.6f}")


# ---------------------------------------------------------------------------------------
# Closed loop LqgController + SteerByWire


def closed_loop(
    sbw: Importer,
    lqg: Importer,
    t_end: float,
    T_hum: float = 0.0,
    T_ext: float = 0.0,
    controller: Mapping[str, float | bool | int] | None = None,
) -> Trace:
    """SteerByWire (architecture SteerByWire, K1 = K_ARM) stepped first, then
    LqgController (designed for the same plant) — see cosim.py for why this order is the
    sampled-data loop of the design. ``T_hum`` and ``T_ext`` step on at ``T_ON``."""
    plant = {"K1": K_ARM}
    a = open_stage(sbw, "sbw", plant, {"u1": ("lqg", "u1"), "u2": ("lqg", "u2")})
    b = open_stage(
        lqg, "lqg", {**plant, **(controller or {})}, {"theta1": ("sbw", "theta1"), "theta2": ("sbw", "theta2")}
    )
    loop = CoSim([a, b], H)
    loop.initialize()

    def external(t: float) -> dict[str, dict[str, float]]:
        on = t >= T_ON - 1e-12
        return {"sbw": {"T_hum": T_hum if on else 0.0, "T_ext": T_ext if on else 0.0}}

    record = {
        "sbw": ["theta1", "theta2", "omega1", "T_m1", "T_m2"],
        "lqg": ["u1", "u2", "theta1_meas", "theta2_meas", "theta1_hat", "theta2_hat", "T_ext_hat"],
    }
    trace = loop.run(t_end, record, external)
    for s in (a, b):
        assert s.inst.errors() == [], s.inst.errors()
    sbw.free(a.inst)
    lqg.free(b.inst)
    return trace


def feel_gain(p: Mapping[str, float]) -> float:
    """``g = n / (eta Q)``: the driver feels the road's torque at the feel ratio ``Q``."""
    return p["n"] / (p["eta"] * p["Q"])


def crossing(t: np.ndarray, y: np.ndarray, level: float) -> float:
    """First time ``y`` reaches ``level`` (linear interpolation between samples)."""
    i = int(np.argmax(y >= level))
    assert y[i] >= level, "level never reached"
    return float(t[i - 1] + (level - y[i - 1]) / (y[i] - y[i - 1]) * (t[i] - t[i - 1]))


STEP_T = 1.0  # N m


def test_torque_step_road_wheel_follows_hand_wheel(sbw: Importer, lqg: Importer) -> None:
    """``T_hum`` = 1 N m at 0.05 s, no sensor noise (``sigma_theta = 0``), 2 s.

    The hand wheel settles where the arm and the felt road-wheel centring hold it,
    ``T / (K1 + g K2)`` = 0.0900 rad (within 2 %: the feel law is about 1 % short,
    docs/lqg.md section 2); the road wheel follows: its 50 % crossing at most 3 ms after
    the hand wheel's (one sample plus the armature's L/R = 2.6 ms), largest
    ``|theta2 - theta1|`` below 5 % of the final angle, steady error (mean over the last
    0.5 s) below 1e-5 rad thanks to the integral action, the same overshoot as the hand
    wheel to 3 points (the overshoot is the hand wheel's own mass-spring answer), and a
    10-90 % rise time between 30 and 120 ms (the hand wheel's natural frequency
    sqrt((K1 + g K2)/J1) = 16.7 rad/s)."""
    tr = closed_loop(sbw, lqg, 2.0, T_hum=STEP_T, controller={"sigma_theta": 0.0})
    t, th1, th2 = tr.t, tr["sbw.theta1"], tr["sbw.theta2"]
    p = xml_defaults()
    expected = STEP_T / (K_ARM + feel_gain(p) * p["K2"])
    final = float(np.mean(th2[t >= 1.5]))
    steady_error = float(np.mean(np.abs(th2 - th1)[t >= 1.5]))
    rise = crossing(t, th2, 0.9 * final) - crossing(t, th2, 0.1 * final)
    lag = crossing(t, th2, 0.5 * final) - crossing(t, th1, 0.5 * final)
    largest = float(np.max(np.abs(th2 - th1)))
    overshoot1, overshoot2 = th1.max() / final - 1.0, th2.max() / final - 1.0
    print(
        f"final theta2 {final:.5f} rad (T/(K1+gK2) = {expected:.5f}), rise 10-90 % {rise * 1e3:.1f} ms, "
        f"lag at 50 % {lag * 1e3:.2f} ms, overshoot theta1 {overshoot1:.1%} theta2 {overshoot2:.1%}, "
        f"largest |theta2-theta1| {largest:.2e} rad, steady error {steady_error:.1e} rad"
    )
    assert final == pytest.approx(expected, rel=0.02)
    assert 0.030 <= rise <= 0.120
    assert 0.0 <= lag <= 0.003
    assert largest <= 0.05 * final
    assert steady_error <= 1e-5
    assert abs(overshoot2 - overshoot1) <= 0.03


@pytest.fixture(scope="module")
def noisy_runs(sbw: Importer, lqg: Importer) -> dict[bool, Trace]:
    """The torque step with sensor noise sigma = 1e-3 rad, 3 s, with and without the
    Kalman filter (same seed)."""
    return {
        kalman: closed_loop(sbw, lqg, 3.0, T_hum=STEP_T, controller={"sigma_theta": SIGMA, "use_kalman": kalman})
        for kalman in (True, False)
    }


NOISE_WINDOW = 1.0  # s: stationary from here on (the tracking poles are fast; the 615 ms pole is the released hand wheel's return, which the noise barely excites)


def test_kalman_estimate_beats_the_sensor_and_quiets_the_motors(noisy_runs: dict[bool, Trace]) -> None:
    """Figures 4.9-4.10 of the thesis as numbers, over ``t >= 1 s`` (2000 samples):
    the sensor error has variance sigma^2 (within 10 %); the Kalman estimate's error
    ``theta_hat - theta_true`` has a variance below 0.5 sigma^2 for both angles (measured
    ~0.24); the voltages' standard deviation (the motor-voltage noise, the steady value
    being constant) is below 0.2 times that of the raw-measurement loop for both motors
    (measured ~0.05 and ~0.07); both loops keep the road wheel on the hand wheel
    (std of the true ``theta2 - theta1`` below 2 sigma)."""
    stats: dict[bool, dict[str, float]] = {}
    for kalman, tr in noisy_runs.items():
        w = tr.t >= NOISE_WINDOW
        s: dict[str, float] = {}
        for k in ("1", "2"):
            true = tr[f"sbw.theta{k}"][w]
            s[f"meas{k}"] = float(np.var(tr[f"lqg.theta{k}_meas"][w] - true)) / SIGMA**2
            s[f"est{k}"] = float(np.var(tr[f"lqg.theta{k}_hat"][w] - true)) / SIGMA**2
            s[f"u{k}"] = float(np.std(tr[f"lqg.u{k}"][w]))
        s["track"] = float(np.std((tr["sbw.theta2"] - tr["sbw.theta1"])[w]))
        stats[kalman] = s
        print(f"use_kalman={kalman}: " + ", ".join(f"{k} {v:.4g}" for k, v in s.items()))
    kf, raw = stats[True], stats[False]
    for k in ("1", "2"):
        ratio = kf[f"u{k}"] / raw[f"u{k}"]
        print(f"motor {k}: voltage std {kf[f'u{k}']:.3f} V with Kalman, {raw[f'u{k}']:.3f} V raw, ratio {ratio:.3f}")
    for k in ("1", "2"):
        assert kf[f"meas{k}"] == pytest.approx(1.0, abs=0.1)
        assert kf[f"est{k}"] < 0.5
        assert raw[f"est{k}"] == pytest.approx(raw[f"meas{k}"], rel=1e-12)  # raw: theta_hat = y
        assert kf[f"u{k}"] < 0.2 * raw[f"u{k}"]
    assert kf["track"] < 2 * SIGMA and raw["track"] < 2 * SIGMA


def test_same_seed_same_closed_loop_bits(sbw: Importer, lqg: Importer, noisy_runs: dict[bool, Trace]) -> None:
    """A second noisy Kalman run with the same (default) seed is bit-identical in every
    recorded signal."""
    again = closed_loop(sbw, lqg, 3.0, T_hum=STEP_T, controller={"sigma_theta": SIGMA, "use_kalman": True})
    for key, values in noisy_runs[True].data.items():
        assert values.tobytes() == again[key].tobytes(), key


@pytest.mark.parametrize("T_ext", [-10.0, 10.0])
def test_driver_feels_the_road_torque(sbw: Importer, lqg: Importer, T_ext: float) -> None:
    """``T_ext`` = -10 N m (and its mirror) on the plant from 0.05 s, no driver torque, the
    arm ``K1`` holding the hand wheel, no noise; the steady state at 2 s.

    What is asserted: the feedback torque ``T_m1`` has the sign of ``T_ext`` — it pulls the
    hand wheel the way the road pulls the road wheels, so the driver's arm must hold
    against it (``-K1 theta1``, the arm's torque, has the opposite sign of ``T_ext``); its
    size is the feel law's ``-g (K2 theta2 - eta T_ext / n)``, ``g = n / (eta Q)``, within 2 %
    (docs/lqg.md: ~1 % short) and the quasi-static prediction ``K1 T_ext / (Q (K1 + g K2))``
    within 2 %; the road wheel still follows the hand wheel (``|theta2 - theta1|`` below
    1e-5 rad) and the Kalman filter estimates ``T_ext`` within 0.1 %."""
    tr = closed_loop(sbw, lqg, 2.0, T_ext=T_ext, controller={"sigma_theta": 0.0})
    p = xml_defaults()
    g, q, k2 = feel_gain(p), p["Q"], p["K2"]
    th1, th2, tm1 = tr["sbw.theta1"][-1], tr["sbw.theta2"][-1], tr["sbw.T_m1"][-1]
    law = -g * (k2 * th2 - p["eta"] * T_ext / p["n"])
    quasi_static = K_ARM * T_ext / (q * (K_ARM + g * k2))
    print(
        f"T_ext {T_ext:+.0f}: T_m1 {tm1:+.4f} N m (feel law {law:+.4f}, quasi-static {quasi_static:+.4f}), "
        f"arm -K1 theta1 {-K_ARM * th1:+.4f}, theta1 {th1:+.5f}, theta2 {th2:+.5f}, "
        f"T_ext_hat {tr['lqg.T_ext_hat'][-1]:+.4f}"
    )
    assert np.sign(tm1) == np.sign(T_ext)
    assert np.sign(-K_ARM * th1) == -np.sign(T_ext)
    assert tm1 == pytest.approx(law, rel=0.02)
    assert tm1 == pytest.approx(quasi_static, rel=0.02)
    assert abs(th2 - th1) <= 1e-5
    assert tr["lqg.T_ext_hat"][-1] == pytest.approx(T_ext, rel=1e-3)


# ---------------------------------------------------------------------------------------
# Sensor noise and seeds (the controller alone, true angles held at zero)


N_NOISE = 5000


def noise(lqg: Importer, seed: int) -> np.ndarray:
    """``(theta1_meas, theta2_meas)`` of ``N_NOISE`` samples with the true angles at 0."""
    inst = lqg.instantiate("CoSimulation", f"noise{seed}")
    set_value(inst, "seed", seed)
    inst.fmu.setupExperiment(startTime=0.0)
    inst.fmu.enterInitializationMode()
    inst.fmu.exitInitializationMode()
    out = inst.run(N_NOISE, H, ["theta1_meas", "theta2_meas"])
    lqg.free(inst)
    return out


def test_same_seed_same_noise_different_seed_other_noise(lqg: Importer) -> None:
    """Seed 7 twice: bit-identical ``theta1_meas`` and ``theta2_meas``. Seed 8: no sample
    equal, correlation with seed 7 below 0.06 (independent: standard error
    1/sqrt(5000) = 0.014, so 4 standard errors). Within one seed the two sensors are
    uncorrelated (same bound), the noise has mean 0 (4 standard errors) and standard
    deviation sigma within 5 %."""
    a, b, c = noise(lqg, 7), noise(lqg, 7), noise(lqg, 8)
    assert a.tobytes() == b.tobytes()
    assert not np.any(a[:, 0] == c[:, 0])
    assert abs(np.corrcoef(a[:, 0], c[:, 0])[0, 1]) < 0.06
    assert abs(np.corrcoef(a[:, 0], a[:, 1])[0, 1]) < 0.06
    for column in (a[:, 0], a[:, 1], c[:, 0]):
        assert abs(np.mean(column)) < 4 * SIGMA / math.sqrt(N_NOISE)
        assert np.std(column) == pytest.approx(SIGMA, rel=0.05)


def test_samples_fall_on_the_ts_grid(lqg: Importer) -> None:
    """``Ts = 2 ms`` stepped at 1 ms: the first sample is taken at the end of
    initialization, the next ones at 2, 4, 6 ms, so the (noisy) outputs change in the steps
    that end on the grid and only there; one 6 ms step takes the samples in (0, 6 ms] —
    three of them — and ends bit-identical to six 1 ms steps."""

    def instance(name: str) -> Instance:
        inst = lqg.instantiate("CoSimulation", name)
        set_value(inst, "Ts", 2e-3)
        inst.fmu.setupExperiment(startTime=0.0)
        inst.fmu.enterInitializationMode()
        inst.fmu.exitInitializationMode()
        return inst

    fine = instance("fine")
    first = fine.get("theta1_meas")[0]
    y = np.concatenate([[first], fine.run(6, H, ["theta1_meas"])[:, 0]])
    changed = y[1:] != y[:-1]  # step k ends at (k + 1) ms
    assert changed.tolist() == [False, True, False, True, False, True]
    coarse = instance("coarse")
    coarse.fmu.doStep(0.0, 6e-3)
    assert coarse.get("theta1_meas", "u1") == fine.get("theta1_meas", "u1")
    lqg.free(fine)
    lqg.free(coarse)


# ---------------------------------------------------------------------------------------
# Bad values


def run_alone(inst: Instance, n: int = 300) -> np.ndarray:
    """``n`` steps of the controller with fixed true angles (a deterministic check that
    an instance behaves like a clean one)."""
    inst.set(theta1=0.02, theta2=0.01)
    return inst.run(n, H, ["u1", "u2", "theta1_meas", "theta1_hat", "omega2_hat", "T_ext_hat"])


def clean_run(lqg: Importer) -> np.ndarray:
    inst = lqg.open("CoSimulation", "clean")
    out = run_alone(inst)
    lqg.free(inst)
    return out


@pytest.mark.parametrize(
    "name, value, reason",
    [
        ("Ts", 0.0, "below its minimum"),
        ("sigma_theta", -1e-3, "below its minimum 0"),
        ("J1", 0.0, "below its minimum"),
        ("seed", -1, "below its minimum 0"),
        ("theta1", math.nan, "not a finite number"),
    ],
)
def test_bad_value_is_refused_and_the_instance_stays_usable(
    lqg: Importer, name: str, value: float, reason: str
) -> None:
    """Before initialization: fmi2Error, one log line naming the variable, the value and
    the reason; the variable keeps its start value, and the instance initializes and runs
    bit-identically to a clean one."""
    inst = lqg.instantiate("CoSimulation", "bad")
    with pytest.raises(FMICallException) as caught:
        set_value(inst, name, value)
    assert caught.value.status == fmi2Error
    errors = inst.errors()
    assert len(errors) == 1 and f"{name} = " in errors[0] and reason in errors[0], errors
    inst.fmu.setupExperiment(startTime=0.0)
    inst.fmu.enterInitializationMode()
    inst.fmu.exitInitializationMode()
    got = inst.get_integer(name)[0] if name == "seed" else inst.get(name)[0]
    assert got == xml_defaults()[name]
    assert run_alone(inst).tobytes() == clean_run(lqg).tobytes()
    lqg.free(inst)


def test_nan_angle_during_the_run_is_refused_and_the_loop_goes_on(sbw: Importer, lqg: Importer) -> None:
    """In step mode, after 0.5 s of the noisy closed loop: ``theta1 = NaN`` is refused
    (fmi2Error, a log line naming theta1), the input keeps its value, and the run goes on
    bit-identically to a clean one."""

    def build() -> tuple[CoSim, Stage]:
        plant = {"K1": K_ARM}
        a = open_stage(sbw, "sbw", plant, {"u1": ("lqg", "u1"), "u2": ("lqg", "u2")})
        b = open_stage(lqg, "lqg", plant, {"theta1": ("sbw", "theta1"), "theta2": ("sbw", "theta2")})
        loop = CoSim([a, b], H)
        loop.initialize()
        return loop, b

    external = lambda t: {"sbw": {"T_hum": STEP_T}}  # noqa: E731
    record = {"sbw": ["theta1", "theta2"], "lqg": ["u1", "u2", "theta1_hat"]}
    clean_loop, _ = build()
    clean = clean_loop.run(1.0, record, external)
    loop, ctl = build()
    first = loop.run(0.5, record, external)
    before = ctl.inst.get("theta1")[0]
    with pytest.raises(FMICallException) as caught:
        ctl.inst.set(theta1=math.nan)
    assert caught.value.status == fmi2Error
    assert ctl.inst.errors() and "theta1 = NaN" in ctl.inst.errors()[-1], ctl.inst.errors()
    assert ctl.inst.get("theta1")[0] == before
    second = loop.run(1.0, record, external)
    for key in clean.data:
        joined = np.concatenate([first[key], second[key][1:]])
        assert joined.tobytes() == clean[key].tobytes(), key


def pbh_uncontrollable_at_one(A: np.ndarray, B: np.ndarray) -> bool:
    """PBH test: ``rank [A - I, B] < n``, an uncontrollable mode at z = 1."""
    n = A.shape[0]
    return bool(np.linalg.matrix_rank(np.hstack([A - np.eye(n), B]), tol=1e-9) < n)


def test_design_that_cannot_exist_is_refused_and_the_instance_recovers(lqg: Importer) -> None:
    """``Kt1 = 0``: the feedback motor gives no torque, so the free hand wheel (K1 = B1 = 0,
    a double integrator at z = 1) is not stabilisable (PBH test on the docs' regulator
    model) and no stabilising DARE solution exists: the design refuses it. The XML's range
    says so (``Kt1`` min 0.001: a motor without torque constant cannot be controlled), so
    fmi2SetReal returns fmi2Error with a log line naming ``Kt1`` and its minimum; the
    instance keeps its ``Kt1``, initializes and runs bit-identically to a clean one."""
    p = parameters(("Kt1=0",))
    Ad, Bd = zoh(*continuous_plant(p), p["Ts"])
    Ar, Br, _, _ = regulator_problem(p, Ad, Bd)
    assert pbh_uncontrollable_at_one(Ar, Br)
    assert run_design("Kt1=0").returncode == 1
    inst = lqg.instantiate("CoSimulation", "kt1")
    with pytest.raises(FMICallException) as caught:
        set_value(inst, "Kt1", 0.0)
    assert caught.value.status == fmi2Error
    errors = inst.errors()
    print(f"Kt1 = 0: {errors[-1]}")
    assert errors and "Kt1" in errors[-1] and "below its minimum" in errors[-1], errors
    inst.fmu.setupExperiment(startTime=0.0)
    inst.fmu.enterInitializationMode()
    inst.fmu.exitInitializationMode()
    assert run_alone(inst).tobytes() == clean_run(lqg).tobytes()
    lqg.free(inst)


# ---------------------------------------------------------------------------------------
# Findings: these tests once failed and changed the controller (docs/results-controllers.md §7)


def dare_residual(A: np.ndarray, B: np.ndarray, Q: np.ndarray, R: np.ndarray, X: np.ndarray) -> float:
    """Relative residual of ``A'XA - X - A'XB (R + B'XB)^-1 B'XA + Q = 0``."""
    F = A.T @ X @ A - X - A.T @ X @ B @ np.linalg.solve(R + B.T @ X @ B, B.T @ X @ A) + Q
    return float(np.linalg.norm(F) / np.linalg.norm(X))


def test_smallest_allowed_effort_weight_is_designed(lqg: Importer) -> None:
    """The XML's minimum of ``r_u1``, ``r_u2`` is a promise that the FMU designs a controller
    there. The DARE is well posed: SciPy solves the docs' regulator problem with a small
    relative residual and a stabilising gain; the FMU must initialize. (The minimum is
    1e-6: at 1e-9 the structured doubling iteration stalls at a residual of 1.4e-8, so
    the XML does not offer it.)"""
    r_min = next(v.min for v in lqg.md.modelVariables if v.name == "r_u1")
    assert float(r_min) <= 1e-6
    args = (f"r_u1={r_min}", f"r_u2={r_min}")
    p = parameters(args)
    Ad, Bd = zoh(*continuous_plant(p), p["Ts"])
    A, B, Q, R = regulator_problem(p, Ad, Bd)
    X = sl.solve_discrete_are(A, B, Q, R)
    K = np.linalg.solve(R + B.T @ X @ B, B.T @ X @ A)
    assert dare_residual(A, B, Q, R, X) < 1e-12
    assert np.max(np.abs(np.linalg.eigvals(A - B @ K))) < 0.999
    inst = lqg.instantiate("CoSimulation", "tiny_r")
    set_value(inst, "r_u1", float(r_min))
    set_value(inst, "r_u2", float(r_min))
    inst.fmu.setupExperiment(startTime=0.0)
    inst.fmu.enterInitializationMode()
    try:
        inst.fmu.exitInitializationMode()
    except FMICallException:
        pytest.fail(f"a solvable in-range design is refused: {inst.errors()[-1:]}")
    finally:
        lqg.free(inst)


STABILITY_MARGIN = 1e-9  # |z| <= 1 - 1e-9: a time constant of 11.6 days at Ts = 1 ms


@pytest.mark.parametrize("args", [("K2=0",), ("K2=0", "B2=0"), ("K2=0", "B2=0", "Ke2=1e-3")], ids=" ".join)
def test_a_design_with_a_pole_on_the_unit_circle_is_refused(lqg: Importer, args: tuple[str, ...]) -> None:
    """``K2 = 0`` with the default ``K1 = 0``: nothing centres either wheel and the cost
    does not see their common angle (``theta1 = theta2 = c`` costs nothing), so that mode
    stays at z = 1 in every design; the problem has no stabilising solution (SciPy's
    closed loop: |z| = 1 to 4e-16). ``LqgDesign::new`` promises ``rho < 1`` and refuses
    ``rho >= 1``, so whether such a design is accepted is decided by the last bit of the
    eigenvalue: the three variants here are structurally the same. The test asks that a
    design is refused, or accepted only with ``rho <= 1 - 1e-9``. The design refuses
    ``rho >= 1 - 1e-9`` (``riccati::STABILITY_MARGIN``), so all three are refused (before that
    margin, ``K2=0`` at rho = 1 - 7.3e-15 and ``K2=0 B2=0`` at 1 - 5.8e-15 were accepted).
    The FMU's XML now keeps ``K2`` at 0.01 or more, so its setter refuses ``K2 = 0`` first."""
    done = run_design(*args)
    inst = lqg.instantiate("CoSimulation", "marginal")
    try:
        for arg in args:
            name, value = arg.split("=")
            set_value(inst, name, float(value))
        inst.fmu.setupExperiment(startTime=0.0)
        inst.fmu.enterInitializationMode()
        inst.fmu.exitInitializationMode()
        accepted = True
    except FMICallException:
        accepted = False
    finally:
        lqg.free(inst)
    assert accepted == (done.returncode == 0), "the FMU and LqgDesign::new disagree"
    if accepted:
        rho = radius(report(*args)["poles"])
        assert rho <= 1.0 - STABILITY_MARGIN, f"accepted with a pole at |z| = 1 - {1.0 - rho:.1e}"
