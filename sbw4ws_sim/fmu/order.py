"""The stepping order of a Gauss–Seidel master, derived from the system's signal flow.

Rule (applied to the SSD's connections and the variability of the FMUs' outputs):

1. A connection from an output of discrete variability (a sampled controller's command,
   held between its samples) orders its source before its target: the target integrates
   the macro step under the command sampled in it. A continuous output (a plant's motion,
   a tyre force) orders nothing: its consumers read it as the last step left it.
2. Among the components whose sources of rule 1 have all been placed, the next is the one
   with the most connections from components already placed (it reads their new values),
   then the first in the SSD: the SSD's element order is the author's preference, which
   the rules check and, where it breaks rule 1, correct.
3. A cycle of rule-1 connections (controllers commanding each other in a ring) has no
   order: an error naming the components.

For the steer-by-wire car this gives driver, lqg, sbw, fourws, vehicle: the driver and the
LQG controller act on the plants' state at ``t`` (neither reads the other, so their mutual
order does not change a bit), the steering moves under their new torque and voltages, the
4WS controller reads the new road-wheel angle, and the vehicle moves last under the new
steer angles and wheel torques. ``SbwVehicle.ssd`` lists its elements in this order, which
the whole-car FMU steps in; a test checks that the two agree.
"""

from __future__ import annotations

from collections.abc import Mapping

from ..errors import InputError
from ..ssp.ssd import SystemDescription


def signal_flow_order(system: SystemDescription, commands: Mapping[str, set[str]]) -> list[str]:
    """The components of ``system`` in stepping order; ``commands[c]`` are the outputs of
    ``c`` of discrete variability."""
    names = list(system.components)
    must_follow: dict[str, set[str]] = {n: set() for n in names}
    for c in system.connections:
        if c.start_connector in commands.get(c.start_element, set()) and c.start_element != c.end_element:
            must_follow[c.end_element].add(c.start_element)
    placed: list[str] = []
    while len(placed) < len(names):
        ready = [n for n in names if n not in placed and must_follow[n] <= set(placed)]
        if not ready:
            loop = sorted(n for n in names if n not in placed)
            raise InputError(f"{system.name}: the sampled commands of {', '.join(loop)} form a ring, which has no stepping order")

        def rank(name: str) -> tuple[int, int]:
            fresh = sum(c.start_element in placed for c in system.connections if c.end_element == name)
            return (-fresh, names.index(name))

        placed.append(min(ready, key=rank))
    return placed
