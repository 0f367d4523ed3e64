"""The linear single-track (bicycle) model of the car's yaw and sideslip, from Vehicle4WS's
own parameters: the analytic reference of the car's linearization (docs/results.md §10).

With the axles' cornering stiffnesses ``Cf = 2 C_alpha_f``, ``Cr = 2 C_alpha_r``
(``C_alpha_f``, ``C_alpha_r`` are per tyre, docs/parameters.md), the slip angles at the
axles ``alpha_f = delta_f - (vy + lf r)/V``, ``alpha_r = delta_r - (vy - lr r)/V`` and
``m (dvy/dt + V r) = Cf alpha_f + Cr alpha_r``, ``Iz dr/dt = lf Cf alpha_f - lr Cr alpha_r``
(Wideberg eqs 1.2-1.3 with linear tyres, one wheel per axle, no aligning moment)::

    d/dt [vy]   [ -(Cf + Cr)/(m V)          -(lf Cf - lr Cr)/(m V) - V ] [vy]   [ Cf/m      Cr/m     ] [delta_f]
         [r ] = [ -(lf Cf - lr Cr)/(Iz V)   -(lf^2 Cf + lr^2 Cr)/(Iz V) ] [r ] + [ lf Cf/Iz  -lr Cr/Iz ] [delta_r]

A rear steer law ``delta_r = k_delta delta_f + k_Omega r`` (Horiuchi's, :mod:`.horiuchi`)
closes the loop: ``A + B[:, 1] [0, k_Omega]``.

What the bicycle model leaves out of the car in straight running even in its linear range
(no aligning moment, rolling resistance or drag) is the two-track car's coupling of yaw and
wheel spin (:func:`with_wheel_spin`): a yaw rate makes the left and right contact points
roll at ``V - y_j r`` (``y_j = +-track/2``, left positive), so the longitudinal slips differ,
``kappa_j = (Rw omega_j - V + y_j r) / V``, the forces ``C_s kappa_j`` give a yaw moment
``-sum y_j Fx_j``, and ``Jw domega_j/dt = -Rw Fx_j`` spins the wheels up or down within
their time constant ``tau = Jw V / (Rw^2 C_s)`` (5 ms at 20 m/s). The yaw modes (5-25 1/s)
are far slower than that: the wheels follow the yaw rate, ``Rw omega_j ~ V - y_j r``, and
the force that turns them, ``Fx_j = Jw y_j / Rw^2 dr/dt``, is a yaw moment against the yaw
acceleration: the wheels add the yaw inertia ``sum Jw y_j^2 / Rw^2``
(:func:`with_spin_inertia`; 30 kg m2, 1.05 % of ``Iz``, with the car's defaults) and slow
the yaw modes. Exactly, the moment is ``-sum Jw y_j^2 / Rw^2 s r / (1 + s tau)``, so the
added inertia leaves an error of the order of ``|lambda| tau`` of its 1 %.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, replace

import numpy as np

#: the states of :meth:`Bicycle.a`, named as Vehicle4WS names them
STATES: tuple[str, str] = ("vy", "yaw_rate")


@dataclass(frozen=True)
class Bicycle:
    """Mass, yaw inertia, axle positions and axle cornering stiffnesses of the car."""

    m: float
    iz: float
    lf: float
    lr: float
    #: cornering stiffness of the front and the rear axle (two tyres) [N/rad]
    c_f: float
    c_r: float

    @staticmethod
    def of_car(parameters: Mapping[str, float]) -> Bicycle:
        """The bicycle of a Vehicle4WS parameter set (``m``, ``Iz``, ``lf``, ``lr``,
        ``C_alpha_f``, ``C_alpha_r`` per tyre)."""
        p = parameters
        return Bicycle(p["m"], p["Iz"], p["lf"], p["lr"], 2.0 * p["C_alpha_f"], 2.0 * p["C_alpha_r"])

    def a(self, v: float) -> np.ndarray:
        """The state matrix over ``(vy, yaw_rate)`` at forward speed ``v`` [m/s]."""
        m, iz, lf, lr, cf, cr = self.m, self.iz, self.lf, self.lr, self.c_f, self.c_r
        return np.array(
            [
                [-(cf + cr) / (m * v), -(lf * cf - lr * cr) / (m * v) - v],
                [-(lf * cf - lr * cr) / (iz * v), -(lf * lf * cf + lr * lr * cr) / (iz * v)],
            ]
        )

    def b(self) -> np.ndarray:
        """The input matrix over ``(delta_f, delta_r)``, each the angle of both wheels of
        an axle."""
        return np.array([[self.c_f / self.m, self.c_r / self.m], [self.lf * self.c_f / self.iz, -self.lr * self.c_r / self.iz]])

    def closed_loop(self, v: float, k_omega: float) -> np.ndarray:
        """The state matrix with the rear steer fed back from the yaw rate,
        ``delta_r = k_Omega r`` (the feed-forward ``k_delta delta_f`` moves no pole)."""
        return self.a(v) + np.outer(self.b()[:, 1], [0.0, k_omega])

    def steady_turn(self, v: float, ay: float, k_delta: float = 0.0, k_omega: float = 0.0) -> tuple[float, float]:
        """``(delta_f, vy)`` of the steady turn at speed ``v`` and lateral acceleration
        ``ay`` (yaw rate ``ay / v``), the rear steered by ``k_delta delta_f + k_Omega r``."""
        r = ay / v
        b = self.b()
        b_front = b[:, 0] + k_delta * b[:, 1]
        a = self.closed_loop(v, k_omega)
        # 0 = a[:, 0] vy + a[:, 1] r + b_front delta_f, solved for (vy, delta_f)
        vy, delta_f = np.linalg.solve(np.column_stack([a[:, 0], b_front]), -a[:, 1] * r)
        return float(delta_f), float(vy)


def with_wheel_spin(bicycle: Bicycle, v: float, a: np.ndarray, car: Mapping[str, float]) -> np.ndarray:
    """``a`` (a bicycle state matrix over ``(vy, yaw_rate)`` at speed ``v``) extended by the
    four wheel speeds (fl, fr, rl, rr) of the car ``car`` (``C_s`` per tyre, ``Rw``, ``Jw``,
    ``track_f``, ``track_r``), linearized in straight running without drive torque: the
    states ``(vy, yaw_rate, omega_fl, omega_fr, omega_rl, omega_rr)``."""
    c_s, rw, jw = car["C_s"], car["Rw"], car["Jw"]
    lateral = (0.5 * car["track_f"], -0.5 * car["track_f"], 0.5 * car["track_r"], -0.5 * car["track_r"])
    out = np.zeros((6, 6))
    out[:2, :2] = a
    for j, y in enumerate(lateral):
        # dFx_j = C_s (Rw d omega_j + y_j d r) / V
        d_omega, d_r = c_s * rw / v, c_s * y / v
        out[1, 2 + j] -= y * d_omega / bicycle.iz
        out[1, 1] -= y * d_r / bicycle.iz
        out[2 + j, 2 + j] = -rw * d_omega / jw
        out[2 + j, 1] = -rw * d_r / jw
    return out


def spin_inertia(car: Mapping[str, float]) -> float:
    """The yaw inertia the four spinning wheels add, ``sum Jw y_j^2 / Rw^2`` with
    ``y_j = +-track / 2`` [kg m2] (``Jw``, ``Rw``, ``track_f``, ``track_r`` of the car)."""
    return 2.0 * car["Jw"] * (0.25 * car["track_f"] ** 2 + 0.25 * car["track_r"] ** 2) / car["Rw"] ** 2


def with_spin_inertia(bicycle: Bicycle, car: Mapping[str, float]) -> Bicycle:
    """``bicycle`` with the yaw inertia of the wheels' spin, :func:`spin_inertia`, added to
    ``Iz``: the car's linear-range yaw modes where they are slow against the wheels' spin."""
    return replace(bicycle, iz=bicycle.iz + spin_inertia(car))


def eigenvalues(a: np.ndarray) -> np.ndarray:
    """The eigenvalues of a 2x2 matrix from its trace and determinant, ``Im >= 0`` first."""
    half_trace = 0.5 * (a[0, 0] + a[1, 1])
    det = a[0, 0] * a[1, 1] - a[0, 1] * a[1, 0]
    root = np.sqrt(complex(half_trace * half_trace - det))
    return np.array([half_trace + root, half_trace - root])
