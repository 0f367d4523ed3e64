"""SteerByWire.fmu through fmpy's high-level ``simulate_fmu``, checked against the
equations solved independently in Python (tests/python/sbw_reference.py).

Tolerances (all relative to the peak magnitude of each signal over the run):

* Model Exchange, CVode with ``relative_tolerance=1e-10``: the global error of a BDF run at
  that tolerance is typically 10-100 times the tolerance; measured ~1e-8. Bound: 1e-6.
* Co-Simulation, the FMU's own RK4 at h = 1 ms (``solver_step`` default, one sub-step per
  1 ms communication step). RK4's global error is O(h^4) relative to each mode's time scale:
  for the slow mechanical modes (|lambda| ~ 3.5/s and 73/s, |h lambda| <= 0.08) it is below
  1e-6, but the column's fast mode lambda ~ -1198/s has h lambda ~ -1.2, where RK4's
  one-step amplification R(z) = 1 + z + z^2/2 + z^3/6 + z^4/24 differs from e^z by ~0.016,
  i.e. ~1.6 % of that mode's amplitude while it lasts (a few ms). The fast mode carries much
  of the speeds' first peak and a 1/|lambda| smaller share of the angles. Measured: speeds
  ~2e-4 of peak, angles ~1e-6. Bounds: speeds 1e-3, angles 1e-5.
* Steady states: after 8 s the slowest mechanical mode (Re lambda ~ -2.98/s) has decayed by
  e^-23; the equilibria are then exact to ~1e-9. Bound: 1e-6 relative.
* SteerByWire trajectories: see test_sbw_step_matches_analytic (armature mode at h lambda
  ~ -0.38: currents and speeds 5e-4, angles 1e-5).
* SteerByWire currents: after 10 s the slowest mode (-1.78/s, the road side on the
  linkage's soft K2, with the hand wheel held by K1 = 50, B1 = 1) has decayed by e^-17.8.
  Bound: 1e-4 relative.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import sbw_reference as ref
from fmpy import simulate_fmu
from fmpy.model_description import ModelDescription
from fmpy.validation import validate_fmu

T_STEP = 2.0  # N.m hand-wheel torque step
T_ON = 0.05  # s, time the step is switched on (an input event for ME, a grid point for CS)
H = 1e-3  # s, communication / output interval

ANGLES = ("theta1", "theta2")
SPEEDS = ("omega1", "omega2")
MECHANICAL_STATES = ("theta1", "omega1", "theta2", "omega2")
OUTPUTS = ["theta1", "omega1", "theta2", "omega2", "i1", "i2", "delta_f", "T_m1", "T_m2"]

ME_RTOL = 1e-6
CS_RTOL_ANGLE = 1e-5
CS_RTOL_SPEED = 1e-3
STEADY_RTOL = 1e-6


def input_signal(
    stop_time: float,
    t_on: float = 0.0,
    T_hum: float = 0.0,
    u1: float = 0.0,
    u2: float = 0.0,
    T_ext: float = 0.0,
) -> np.ndarray:
    """fmpy input table: every input zero before ``t_on``, the given constants after it."""
    names = list(ref.INPUTS)
    values = np.array([T_hum, u1, u2, T_ext])
    dtype = [("time", np.float64)] + [(n, np.float64) for n in names]
    rows: list[tuple[float, ...]] = []
    if t_on > 0.0:
        rows += [(0.0, *np.zeros(4)), (t_on, *np.zeros(4))]
    rows += [(t_on, *values), (stop_time, *values)]
    return np.array(rows, dtype=dtype)


def simulate(
    fmu: Path,
    fmi_type: str,
    start_values: dict[str, float],
    signal: np.ndarray,
    stop_time: float,
) -> np.ndarray:
    """One fmpy run, outputs every ``H``."""
    extra = (
        {"solver": "CVode", "relative_tolerance": 1e-10}
        if fmi_type == "ModelExchange"
        else {}
    )
    return simulate_fmu(
        str(fmu),
        fmi_type=fmi_type,
        start_values=start_values,
        input=signal,
        stop_time=stop_time,
        output_interval=H,
        output=OUTPUTS,
        **extra,
    )


def drop_duplicate_times(result: np.ndarray) -> np.ndarray:
    """ME results repeat the time of an input event (values before and after); keep the
    last row of each time so the grid matches the CS one."""
    t = result["time"]
    keep = np.append(np.diff(t) > 0.0, True)
    return result[keep]


def states_of(result: np.ndarray, names: tuple[str, ...]) -> np.ndarray:
    """The named columns as an (N, len(names)) array."""
    return np.column_stack([result[n] for n in names])


def assert_close_to_peak(
    actual: np.ndarray, expected: np.ndarray, names: tuple[str, ...], rtol: dict[str, float]
) -> None:
    """``max |actual - expected| <= rtol * max |expected|`` per column, with a message
    giving the achieved ratio."""
    for k, name in enumerate(names):
        peak = np.max(np.abs(expected[:, k]))
        assert peak > 0.0, f"{name}: reference is identically zero, the test is void"
        err = np.max(np.abs(actual[:, k] - expected[:, k]))
        assert err <= rtol[name] * peak, (
            f"{name}: max error {err:.3e} = {err / peak:.2e} of peak {peak:.3e}, "
            f"allowed {rtol[name]:.0e}"
        )


# ---------------------------------------------------------------------------------------
# Shared runs (module scope: each is simulated once)

STOP_MECH = 8.0


@pytest.fixture(scope="module")
def mech_params(sbw_md: ModelDescription) -> dict[str, float]:
    return ref.parameters(sbw_md, architecture=ref.MECHANICAL)


@pytest.fixture(scope="module")
def mech_me(sbw_fmu: Path) -> np.ndarray:
    signal = input_signal(STOP_MECH, t_on=T_ON, T_hum=T_STEP)
    result = simulate(sbw_fmu, "ModelExchange", {"architecture": ref.MECHANICAL}, signal, STOP_MECH)
    return drop_duplicate_times(result)


@pytest.fixture(scope="module")
def mech_cs(sbw_fmu: Path) -> np.ndarray:
    signal = input_signal(STOP_MECH, t_on=T_ON, T_hum=T_STEP)
    return simulate(sbw_fmu, "CoSimulation", {"architecture": ref.MECHANICAL}, signal, STOP_MECH)


@pytest.fixture(scope="module")
def mech_exact(mech_params: dict[str, float], mech_cs: np.ndarray) -> np.ndarray:
    """Analytic states on the CS grid, first 1.5 s (the transient; the rest is covered by
    the steady-state test, and expm per point is the slow part of this module)."""
    t = mech_cs["time"][mech_cs["time"] <= 1.5]
    u = np.array([T_STEP, 0.0, 0.0, 0.0])
    return ref.step_response(mech_params, u, t, T_ON)


# ---------------------------------------------------------------------------------------


def test_validate_fmu(sbw_fmu: Path) -> None:
    problems = validate_fmu(str(sbw_fmu))
    assert problems == [], "\n".join(problems)


def test_rk4_stable_at_default_step(mech_params: dict[str, float], sbw_md: ModelDescription) -> None:
    """The premise of the CS tolerances: every mode of the mechanical system lies inside
    RK4's stability region at the default solver_step (|h lambda| < 2.78 on the real axis)."""
    h = ref.start_values(sbw_md)["solver_step"]
    A, _ = ref.linear_system(mech_params)
    z = h * np.linalg.eigvals(A)
    amplification = np.abs(1 + z + z**2 / 2 + z**3 / 6 + z**4 / 24)
    assert np.all(amplification < 1.0), f"RK4 unstable at h = {h}: h*lambda = {z}"


def test_mechanical_step_me_matches_analytic(mech_me: np.ndarray, mech_exact: np.ndarray) -> None:
    n = len(mech_exact)
    actual = states_of(mech_me[:n], MECHANICAL_STATES)
    expected = mech_exact[:, [0, 1, 2, 3]]
    assert_close_to_peak(actual, expected, MECHANICAL_STATES, dict.fromkeys(MECHANICAL_STATES, ME_RTOL))


def test_mechanical_step_cs_matches_analytic(mech_cs: np.ndarray, mech_exact: np.ndarray) -> None:
    n = len(mech_exact)
    actual = states_of(mech_cs[:n], MECHANICAL_STATES)
    expected = mech_exact[:, [0, 1, 2, 3]]
    rtol = {**dict.fromkeys(ANGLES, CS_RTOL_ANGLE), **dict.fromkeys(SPEEDS, CS_RTOL_SPEED)}
    assert_close_to_peak(actual, expected, MECHANICAL_STATES, rtol)


def test_mechanical_step_me_and_cs_agree(mech_me: np.ndarray, mech_cs: np.ndarray) -> None:
    assert len(mech_me) == len(mech_cs)
    np.testing.assert_allclose(mech_me["time"], mech_cs["time"], rtol=0, atol=1e-9)
    me = states_of(mech_me, MECHANICAL_STATES)
    cs = states_of(mech_cs, MECHANICAL_STATES)
    # ME is exact to ~1e-8, so the difference is the CS error: same bounds as above.
    rtol = {**dict.fromkeys(ANGLES, CS_RTOL_ANGLE), **dict.fromkeys(SPEEDS, CS_RTOL_SPEED)}
    assert_close_to_peak(cs, me, MECHANICAL_STATES, rtol)


@pytest.mark.parametrize("run", ["mech_me", "mech_cs"])
def test_mechanical_step_steady_state(
    run: str, request: pytest.FixtureRequest, mech_params: dict[str, float]
) -> None:
    result: np.ndarray = request.getfixturevalue(run)
    final = result[-1]
    assert final["time"] == pytest.approx(STOP_MECH)
    # Road side held by K2 alone: theta2 = T / K2; the column carries all of T: dtheta = T / K_col.
    assert final["theta2"] == pytest.approx(T_STEP / mech_params["K2"], rel=STEADY_RTOL)
    assert final["theta1"] - final["theta2"] == pytest.approx(
        T_STEP / mech_params["K_col"], rel=STEADY_RTOL
    )
    assert abs(final["omega1"]) < 1e-6 and abs(final["omega2"]) < 1e-6
    assert final["delta_f"] == pytest.approx(final["theta2"] / mech_params["n"], rel=1e-12)


def test_mechanical_outputs_consistent(mech_cs: np.ndarray, mech_params: dict[str, float]) -> None:
    """Motors idle in the mechanical architecture; delta_f is theta2 / n at every point."""
    for name in ("i1", "i2", "T_m1", "T_m2"):
        assert np.all(mech_cs[name] == 0.0), f"{name} not zero in Mechanical"
    np.testing.assert_allclose(mech_cs["delta_f"], mech_cs["theta2"] / mech_params["n"], rtol=1e-12, atol=0)


# ---------------------------------------------------------------------------------------
# SteerByWire architecture: motors driven by constant voltages, wheel held

HELD = {"K1": 50.0, "B1": 1.0}  # the driver holds the hand wheel; K2 holds the road side
STOP_SBW = 10.0  # the road side settles on the linkage's soft K2 (slowest mode -1.8 1/s)


@pytest.mark.parametrize(
    ("u1", "u2", "u_max"),
    [
        (0.01, -0.02, None),  # well inside the supply limit
        (5.0, -5.0, 1.0),  # beyond u_max: the voltage is clipped to +-u_max
    ],
    ids=["inside-limit", "clipped"],
)
def test_sbw_constant_voltage_currents_settle(
    sbw_fmu: Path, sbw_md: ModelDescription, u1: float, u2: float, u_max: float | None
) -> None:
    overrides: dict[str, float] = {"architecture": ref.STEER_BY_WIRE, **HELD}
    if u_max is not None:
        overrides["u_max"] = u_max
    p = ref.parameters(sbw_md, **overrides)
    signal = input_signal(STOP_SBW, u1=u1, u2=u2)
    result = simulate(sbw_fmu, "CoSimulation", overrides, signal, STOP_SBW)
    final = result[-1]
    v1 = float(np.clip(u1, -p["u_max"], p["u_max"]))
    v2 = float(np.clip(u2, -p["u_max"], p["u_max"]))
    # At rest the back-EMF vanishes: i = u / R and T_m = Kt u / R.
    assert final["i1"] == pytest.approx(v1 / p["R1"], rel=1e-4)
    assert final["i2"] == pytest.approx(v2 / p["R2"], rel=1e-4)
    assert final["T_m1"] == pytest.approx(p["Kt1"] * v1 / p["R1"], rel=1e-4)
    assert final["T_m2"] == pytest.approx(p["Kt2"] * v2 / p["R2"], rel=1e-4)
    # and the springs balance the motor torques
    assert final["theta1"] == pytest.approx(p["Kt1"] * v1 / p["R1"] / p["K1"], rel=1e-4)
    assert final["theta2"] == pytest.approx(p["Kt2"] * v2 / p["R2"] / p["K2"], rel=1e-4)
    # T_m = Kt i at every output point, not only at the end
    np.testing.assert_allclose(result["T_m1"], p["Kt1"] * result["i1"], rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(result["T_m2"], p["Kt2"] * result["i2"], rtol=1e-12, atol=1e-15)


@pytest.mark.parametrize("fmi_type", ["ModelExchange", "CoSimulation"])
def test_sbw_step_matches_analytic(sbw_fmu: Path, sbw_md: ModelDescription, fmi_type: str) -> None:
    """The whole SBW trajectory (all six states) against expm, for steps in T_hum, u1, u2.

    CS: the fastest SBW mode is the armature, lambda ~ -380/s, z = h lambda ~ -0.38, where
    RK4's one-step error is |R(z) - e^z| ~ |z|^5 / 120 ~ 7e-5 of that mode's amplitude. The
    currents (and the speeds through them) are mostly that mode: measured 8e-5 of peak for
    i1, i2, 6e-5 for omega2, below 3e-6 for the angles. Bounds: 5e-4 for currents and
    speeds, 1e-5 for angles. ME (CVode 1e-10): measured < 1e-7, bound ME_RTOL."""
    overrides = {"architecture": ref.STEER_BY_WIRE, **HELD}
    p = ref.parameters(sbw_md, **overrides)
    u = np.array([0.5, 0.01, -0.02, 0.0])
    stop = 0.6
    signal = input_signal(stop, t_on=T_ON, T_hum=u[0], u1=u[1], u2=u[2])
    result = drop_duplicate_times(simulate(sbw_fmu, fmi_type, overrides, signal, stop))
    assert len(result) == round(stop / H) + 1
    exact = ref.step_response(p, u, result["time"], T_ON)
    actual = states_of(result, ref.STATES)
    if fmi_type == "ModelExchange":
        rtol = dict.fromkeys(ref.STATES, ME_RTOL)
    else:
        rtol = {**dict.fromkeys(ref.STATES, 5e-4), **dict.fromkeys(ANGLES, CS_RTOL_ANGLE)}
    assert_close_to_peak(actual, exact, ref.STATES, rtol)


@pytest.mark.parametrize("architecture", [ref.MECHANICAL, ref.STEER_BY_WIRE], ids=["Mechanical", "SteerByWire"])
def test_negative_reaction_torque_steers_right(
    sbw_fmu: Path, sbw_md: ModelDescription, architecture: int
) -> None:
    """T_ext < 0 (the kingpin reaction in a left turn) pushes the road wheels to the right:
    delta_f < 0, settling at eta T_ext / (n K2 n) (nothing else holds the road side at rest)."""
    T_ext = -5.0
    p = ref.parameters(sbw_md, architecture=architecture)
    stop = 25.0  # the linkage's soft centring K2: slowest mode about -1.8 1/s
    result = simulate(sbw_fmu, "CoSimulation", {"architecture": architecture}, input_signal(stop, T_ext=T_ext), stop)
    delta_f = result["delta_f"]
    assert np.all(delta_f[1:] < 0.0), "delta_f must turn negative at once and stay negative"
    expected = p["eta"] * T_ext / (p["n"] * p["K2"] * p["n"])
    assert delta_f[-1] == pytest.approx(expected, rel=1e-5)
