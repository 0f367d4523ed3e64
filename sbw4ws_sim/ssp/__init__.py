"""SSP files (SSP 1.0): reading the system structure (:mod:`.ssd`), parameter sets
(:mod:`.ssv`), the car's ties between parameters (:mod:`.ties`, the ``SbwVehicle.ties`` the
whole-car FMU is built from) and one XML document of the standard (:mod:`.xmldoc`).

``python -m sbw4ws_sim.ssp`` prints the default parameter set that ``SbwVehicle.ssp`` ships
(:mod:`sbw4ws_sim.car.parameter_set`).
"""
