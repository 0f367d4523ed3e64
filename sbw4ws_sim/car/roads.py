"""Road friction presets from Table 4.3 of the thesis (Rivers, 1997, *Technical traffic
accident investigators' handbook*): each surface's range of the friction coefficient, and
the mid-range value a scenario uses.

The table's text came out of the PDF garbled; the reading used here is in
``docs/results.md`` ("Roads"). In particular the snow and ice columns are read as loose snow,
packed snow and ice, with a dry and a wet row each.
"""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class Road:
    """A surface of Table 4.3 and the friction range the table gives for it."""

    name: str
    description: str
    mu_low: float
    mu_high: float

    @property
    def mu(self) -> float:
        """The value a scenario uses: the middle of the range."""
        return round(0.5 * (self.mu_low + self.mu_high), 4)


def _roads(*rows: tuple[str, str, float, float]) -> dict[str, Road]:
    return {name: Road(name, text, lo, hi) for name, text, lo, hi in rows}


ROADS: dict[str, Road] = _roads(
    ("dry_new_concrete", "Portland cement, new, coarse, dry", 0.70, 1.00),
    ("wet_new_concrete", "Portland cement, new, coarse, wet", 0.50, 0.80),
    ("dry_concrete", "Portland cement, well-travelled, dry", 0.60, 0.75),
    ("wet_concrete", "Portland cement, well-travelled, wet", 0.45, 0.70),
    ("dry_polished_concrete", "Portland cement, polished or glazed, dry", 0.50, 0.75),
    ("wet_polished_concrete", "Portland cement, polished or glazed, wet", 0.35, 0.60),
    ("dry_new_asphalt", "asphalt or tar, new, coarse, dry", 0.65, 1.00),
    ("wet_new_asphalt", "asphalt or tar, new, coarse, wet", 0.45, 0.80),
    ("dry_asphalt", "asphalt or tar, well-travelled, smooth, dry", 0.55, 0.80),
    ("wet_asphalt", "asphalt or tar, well-travelled, smooth, wet", 0.40, 0.65),
    ("dry_polished_asphalt", "asphalt or tar, polished or glazed, dry", 0.45, 0.75),
    ("wet_polished_asphalt", "asphalt or tar, polished or glazed, wet", 0.40, 0.65),
    ("dry_bleeding_asphalt", "asphalt or tar, excess tar (bleeding), dry", 0.35, 0.60),
    ("wet_bleeding_asphalt", "asphalt or tar, excess tar (bleeding), wet", 0.25, 0.55),
    ("loose_gravel", "gravel, loose", 0.40, 0.70),
    ("packed_gravel", "gravel, packed, well-travelled", 0.50, 0.85),
    ("loose_snow", "snow, cold, loose", 0.10, 0.25),
    ("packed_snow", "snow, cold, packed", 0.25, 0.55),
    ("ice", "ice, cold, frosted", 0.10, 0.25),
    ("wet_ice", "ice, warm, wet", 0.05, 0.10),
)


#: The friction coefficients a run accepts on a wheel (a road preset's, a friction change's,
#: a sweep's --mu), both ends included.
MU_RANGE = (0.0, 2.0)


def check_mu(mu: float, what: str) -> float:
    """``mu`` if it is a finite friction in :data:`MU_RANGE`, else a ValueError naming ``what``."""
    low, high = MU_RANGE
    if not (math.isfinite(mu) and low <= mu <= high):
        raise ValueError(f"{what} must be a friction coefficient in [{low:g}, {high:g}], got {mu:g}")
    return mu


def road(name: str) -> Road:
    """The preset called ``name``, or a ValueError listing the presets."""
    try:
        return ROADS[name]
    except KeyError:
        raise ValueError(f"unknown road {name!r}; presets: {', '.join(ROADS)}") from None
