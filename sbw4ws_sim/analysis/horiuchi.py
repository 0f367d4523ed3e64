"""Horiuchi's rear-steer law of the FourWsController (mode ``Horiuchi``; Wideberg eqs
1.20-1.21, docs/four_ws.md §1) as a state feedback on Vehicle4WS:

    delta_r = clamp(k_delta delta_f + s(vx / v_min) k_Omega(vx) r, +-delta_r_max)
    k_delta = -C_alpha_f / C_alpha_r
    k_Omega(V) = (m V^2 + 2 (lf C_alpha_f - lr C_alpha_r)) / (2 C_alpha_r V)
    s(x) = x^2 (3 - 2x) for 0 < x < 1, 1 for x >= 1, 0 at vx <= 0

Linearized about an operating point (inside the rear limit), the rear angle of both rear
wheels is ``d delta_r = K dx + k_delta d delta_f`` with ``K`` the row over the car's
states: ``d delta_r / d yaw_rate = k_Omega_used(vx)`` and
``d delta_r / d vx = k_Omega_used'(vx) r`` (zero in straight running). The closed loop of
the linearized car is ``A + B_r K`` with ``B_r`` the sum of the columns of
``delta_rl`` and ``delta_rr``, and its front steer enters through ``B_f + k_delta B_r``.

The controller's car parameters follow the vehicle's through the car's ties
(``modelDescription/SbwVehicle.ties``: ``fourws.m = vehicle.m`` ...); its own ``v_min`` and
``delta_r_max`` are its parameters.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from ..errors import InputError


@dataclass(frozen=True)
class HoriuchiLaw:
    """The parameters of the law, as the FourWsController names them."""

    m: float
    lf: float
    lr: float
    c_alpha_f: float
    c_alpha_r: float
    v_min: float = 5.0
    delta_r_max: float = np.radians(5.0)

    @staticmethod
    def of(parameters: Mapping[str, float]) -> HoriuchiLaw:
        """The law of a FourWsController parameter set (``m``, ``lf``, ``lr``,
        ``C_alpha_f``, ``C_alpha_r``, ``v_min``, ``delta_r_max``)."""
        p = parameters
        return HoriuchiLaw(p["m"], p["lf"], p["lr"], p["C_alpha_f"], p["C_alpha_r"], p["v_min"], p["delta_r_max"])

    @property
    def k_delta(self) -> float:
        """The feed-forward gain from the front steer angle [1]."""
        return -self.c_alpha_f / self.c_alpha_r

    def k_omega(self, v: float) -> float:
        """``k_Omega(V)`` without the low-speed fade [s]."""
        return (self.m * v * v + 2.0 * (self.lf * self.c_alpha_f - self.lr * self.c_alpha_r)) / (2.0 * self.c_alpha_r * v)

    def k_omega_used(self, vx: float) -> tuple[float, float]:
        """``k_Omega`` as the controller uses it at ``vx`` (faded out below ``v_min``, zero
        at and below stand-still) and its derivative with respect to ``vx``."""
        if vx <= 0.0:
            return 0.0, 0.0
        k = self.k_omega(vx)
        dk = (self.m * vx * vx - 2.0 * (self.lf * self.c_alpha_f - self.lr * self.c_alpha_r)) / (2.0 * self.c_alpha_r * vx * vx)
        if vx >= self.v_min:
            return k, dk
        x = vx / self.v_min
        fade, dfade = x * x * (3.0 - 2.0 * x), 6.0 * x * (1.0 - x) / self.v_min
        return fade * k, dfade * k + fade * dk

    def rear_steer(self, delta_f: float, vx: float, yaw_rate: float) -> float:
        """The rear wheels' angle [rad]."""
        raw = self.k_delta * delta_f + self.k_omega_used(vx)[0] * yaw_rate
        return float(np.clip(raw, -self.delta_r_max, self.delta_r_max))

    def feedback(self, states: Sequence[str], vx: float, yaw_rate: float, delta_f: float = 0.0) -> np.ndarray:
        """``K``: ``d delta_r / d x`` over ``states`` (Vehicle4WS's, by name) at the
        operating point; an InputError when the rear angle sits at its limit there (the
        law is then not differentiable, or has no gain)."""
        raw = self.k_delta * delta_f + self.k_omega_used(vx)[0] * yaw_rate
        if abs(raw) >= self.delta_r_max:
            raise InputError(
                f"the rear steer angle {np.degrees(raw):.2f} deg of Horiuchi's law is at its limit "
                f"delta_r_max = {np.degrees(self.delta_r_max):.2f} deg: no linear feedback there"
            )
        k, dk = self.k_omega_used(vx)
        row = np.zeros(len(states))
        row[list(states).index("yaw_rate")] = k
        row[list(states).index("vx")] = dk * yaw_rate
        return row


def close_loop(a: np.ndarray, b: np.ndarray, inputs: Sequence[str], feedback: np.ndarray) -> np.ndarray:
    """``A + B_r K``: the car's state matrix with both rear wheels steered by ``K x``
    (``B_r`` the sum of the columns of ``delta_rl`` and ``delta_rr`` of ``b``)."""
    names = list(inputs)
    b_rear = b[:, names.index("delta_rl")] + b[:, names.index("delta_rr")]
    return a + np.outer(b_rear, feedback)
