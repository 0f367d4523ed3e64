"""``python -m sbw4ws_sim.ssp [--dist DIR]``: prints the default parameter set of
``SbwVehicle.ssp`` (:func:`sbw4ws_sim.car.parameter_set.default_ssv`), e.g.
``python -m sbw4ws_sim.ssp > modelDescription/SbwVehicle.ssv``."""

import sys

from ..car.parameter_set import main

sys.exit(main())
