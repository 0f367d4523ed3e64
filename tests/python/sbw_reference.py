"""An independent Python statement of the SteerByWire equations, for checking the FMU.

Written from the equations in docs/fmu/SteerByWire.html, not from the Rust:

Mechanical::

    T_col = K_col (theta1 - theta2) + B_col (omega1 - omega2)
    J1 omega1' = T_hum - B1 omega1 - K1 theta1 - T_col
    J2 omega2' = T_col - B2 omega2 - K2 theta2 + eta T_ext / n
    L i' = -R i,  T_m = 0

SteerByWire::

    L1 i1' = clip(u1) - R1 i1 - Ke1 omega1,  T_m1 = Kt1 i1   (same for side 2)
    J1 omega1' = T_hum + T_m1 - B1 omega1 - K1 theta1
    J2 omega2' = T_m2 - B2 omega2 - K2 theta2 + eta T_ext / n
    clip(u) = u limited to [-u_max, u_max]

(``Q``, the feel ratio, does not enter the plant: the LqgController uses it.)

State order ``theta1, omega1, theta2, omega2, i1, i2``; input order ``T_hum, u1, u2, T_ext``.
"""

from __future__ import annotations

import numpy as np
from fmpy.model_description import ModelDescription
from scipy.linalg import expm

MECHANICAL: int = 1
STEER_BY_WIRE: int = 2

STATES: tuple[str, ...] = ("theta1", "omega1", "theta2", "omega2", "i1", "i2")
INPUTS: tuple[str, ...] = ("T_hum", "u1", "u2", "T_ext")


def start_values(md: ModelDescription) -> dict[str, float]:
    """Start value of every variable that has one, as a float, read from the XML."""
    return {v.name: float(v.start) for v in md.modelVariables if v.start is not None}


def parameters(md: ModelDescription, **overrides: float) -> dict[str, float]:
    """The XML default of every parameter, with ``overrides`` applied."""
    p = {v.name: float(v.start) for v in md.modelVariables if v.causality == "parameter"}
    unknown = set(overrides) - set(p)
    if unknown:
        raise KeyError(f"not parameters of the model: {sorted(unknown)}")
    p.update(overrides)
    return p


def value_references(md: ModelDescription) -> dict[str, int]:
    """Variable name -> value reference."""
    return {v.name: v.valueReference for v in md.modelVariables}


def linear_system(p: dict[str, float]) -> tuple[np.ndarray, np.ndarray]:
    """``(A, B)`` of ``x' = A x + B u`` for ``p["architecture"]``, without the voltage clip."""
    arch = int(p["architecture"])
    J1, B1, K1 = p["J1"], p["B1"], p["K1"]
    J2, B2, K2 = p["J2"], p["B2"], p["K2"]
    L1, R1, Ke1, Kt1 = p["L1"], p["R1"], p["Ke1"], p["Kt1"]
    L2, R2, Ke2, Kt2 = p["L2"], p["R2"], p["Ke2"], p["Kt2"]
    eta, n = p["eta"], p["n"]
    A = np.zeros((6, 6))
    B = np.zeros((6, 4))
    A[0, 1] = 1.0
    A[2, 3] = 1.0
    A[1, 0] = -K1 / J1
    A[1, 1] = -B1 / J1
    A[3, 2] = -K2 / J2
    A[3, 3] = -B2 / J2
    A[4, 4] = -R1 / L1
    A[5, 5] = -R2 / L2
    B[1, 0] = 1.0 / J1
    B[3, 3] = eta / (n * J2)
    if arch == MECHANICAL:
        Kc, Bc = p["K_col"], p["B_col"]
        # T_col = Kc (th1 - th2) + Bc (w1 - w2) leaves side 1 and enters side 2.
        A[1, 0] -= Kc / J1
        A[1, 1] -= Bc / J1
        A[1, 2] += Kc / J1
        A[1, 3] += Bc / J1
        A[3, 0] += Kc / J2
        A[3, 1] += Bc / J2
        A[3, 2] -= Kc / J2
        A[3, 3] -= Bc / J2
    elif arch == STEER_BY_WIRE:
        A[1, 4] = Kt1 / J1
        A[3, 5] = Kt2 / J2
        A[4, 1] = -Ke1 / L1
        A[5, 3] = -Ke2 / L2
        B[4, 1] = 1.0 / L1
        B[5, 2] = 1.0 / L2
    else:
        raise ValueError(f"unknown architecture {arch}")
    return A, B


def clip_inputs(p: dict[str, float], u: np.ndarray) -> np.ndarray:
    """The inputs with the motor voltages limited to ``[-u_max, u_max]``."""
    out = np.array(u, dtype=float)
    out[1:3] = np.clip(out[1:3], -p["u_max"], p["u_max"])
    return out


def derivatives(p: dict[str, float], x: np.ndarray, u: np.ndarray) -> np.ndarray:
    """``dx/dt`` including the voltage clip (the only nonlinearity)."""
    A, B = linear_system(p)
    return A @ np.asarray(x, dtype=float) + B @ clip_inputs(p, u)


def step_response(
    p: dict[str, float], u: np.ndarray, times: np.ndarray, t_step: float
) -> np.ndarray:
    """States at ``times`` for a zero initial state and the constant input ``u`` switched
    on at ``t_step`` (zero before), exactly, by the augmented-matrix exponential:

    ``expm([[A, B u], [0, 0]] t)[:n, n] = integral_0^t expm(A s) ds B u``.
    """
    A, B = linear_system(p)
    n = A.shape[0]
    M = np.zeros((n + 1, n + 1))
    M[:n, :n] = A
    M[:n, n] = B @ clip_inputs(p, u)
    out = np.zeros((len(times), n))
    for k, t in enumerate(times):
        if t > t_step:
            out[k] = expm(M * (t - t_step))[:n, n]
    return out


def steady_state(p: dict[str, float], u: np.ndarray) -> np.ndarray:
    """The equilibrium ``x = -A^-1 B clip(u)`` (A must be invertible: K1 > 0 or a column)."""
    A, B = linear_system(p)
    return np.linalg.solve(A, -B @ clip_inputs(p, u))
