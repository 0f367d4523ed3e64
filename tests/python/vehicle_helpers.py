"""The tests' own references for Vehicle4WS, used by no example: the linear bicycle model's
yaw-rate gains, the chatter metric, steer and control helpers, and the XML's tyre-model
enumeration. The driving helpers themselves are :mod:`sbw4ws_sim.analysis.vehicle`."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import numpy as np

from sbw4ws_sim.analysis.vehicle import (
    GRAVITY,
    REPO_ROOT,
    WHEELS,
    CarGeometry,
    Control,
    Trace,
    Vehicle,
    run,
    speed_hold,
    start_values,
    unzip_fmu,
)

__all__ = [
    "DUGOFF", "GRAVITY", "MAGIC_FORMULA", "REPO_ROOT", "VEHICLE_FMU", "WHEELS", "CarGeometry", "Control", "Trace",
    "Vehicle", "bicycle_yaw_gain", "chatter_rate", "combine", "corrected_yaw_gain", "front_steer", "per_wheel",
    "run", "speed_hold", "start_values", "unzip_fmu",
]  # fmt: skip

#: The checkout's Vehicle4WS.fmu.
VEHICLE_FMU: Path = REPO_ROOT / "dist" / "Vehicle4WS.fmu"
#: enumeration TireModel of the XML
MAGIC_FORMULA = 1
DUGOFF = 2


def per_wheel(prefix: str) -> list[str]:
    """``["<prefix>_fl", "<prefix>_fr", "<prefix>_rl", "<prefix>_rr"]``."""
    return [f"{prefix}_{w}" for w in WHEELS]


def bicycle_yaw_gain(g: CarGeometry, v: float) -> float:
    """Steady yaw-rate gain ``r / delta = V / (L + K_us V^2)`` of the linear bicycle model,
    ``K_us = (m/L)(lr/Cf - lf/Cr)`` with axle stiffnesses ``C = 2 C_alpha``."""
    cf, cr = 2.0 * g.c_alpha_f, 2.0 * g.c_alpha_r
    k_us = g.m / g.L * (g.lr / cf - g.lf / cr)
    return v / (g.L + k_us * v * v)


def corrected_yaw_gain(g: CarGeometry, v: float, trail_f: float, trail_r: float, h_cg: float | None = None) -> float:
    """The bicycle gain with the two linear effects docs/vehicle.md section 10 adds:
    each axle's force acts a pneumatic trail behind the axle (arms ``lf - t_f``,
    ``lr + t_r``) and the rolling resistance of the laterally loaded outer wheels gives a
    yaw moment ``-f_r m h ay``:

    ``K = m / (L - t_f + t_r) ((lr + t_r + f_r h)/Cf - (lf - t_f - f_r h)/Cr)``,
    ``r / delta = V / (L + K V^2)`` (the kinematic ``L`` is the real wheelbase: the slip
    angles are taken at the axles)."""
    h = g.h_cg if h_cg is None else h_cg
    cf, cr = 2.0 * g.c_alpha_f, 2.0 * g.c_alpha_r
    lf_e, lr_e = g.lf - trail_f, g.lr + trail_r
    k = g.m / (lf_e + lr_e) * ((lr_e + g.f_roll * h) / cf - (lf_e - g.f_roll * h) / cr)
    return v / (g.L + k * v * v)


def chatter_rate(signal: np.ndarray, dt: float, rel_floor: float = 1e-9, abs_floor: float = 1e-12) -> float:
    """Sign changes per second of the step-to-step increments of ``signal`` sampled every
    ``dt``. Increments smaller than ``max(abs_floor, rel_floor * max|signal|)`` count as
    zero and are skipped (a signal that has settled to rounding noise does not chatter).
    A smooth signal has one sign change per extremum; a numerical chatter at the step
    frequency has up to one per sample."""
    s = np.asarray(signal, dtype=float)
    if s.size < 3:
        return 0.0
    floor = max(abs_floor, rel_floor * float(np.max(np.abs(s))))
    d = np.diff(s)
    d = d[np.abs(d) > floor]
    changes = int(np.count_nonzero(np.sign(d[1:]) != np.sign(d[:-1])))
    return changes / (dt * (s.size - 1))


def front_steer(delta: float) -> dict[str, float]:
    """Both front wheels at ``delta``, rear wheels straight."""
    return {"delta_fl": delta, "delta_fr": delta, "delta_rl": 0.0, "delta_rr": 0.0}


def combine(*controls: Control) -> Control:
    """One control from several (later ones win on shared keys)."""

    def control(t: float, y: Mapping[str, float]) -> dict[str, float]:
        out: dict[str, float] = {}
        for c in controls:
            out.update(c(t, y))
        return out

    return control
