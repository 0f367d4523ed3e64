"""Whole-car runs: one scenario type for a single run and a sweep's case (:mod:`.scenarios`),
run on either backend with the one tie resolution (:mod:`.runner`), the outcome
(:mod:`.results`) and its one set of metrics (:mod:`.metrics`), the ISO 3888-1 course and
its gates (:mod:`.course`, :mod:`.gates`), the road presets (:mod:`.roads`), the figure of a
command's runs (:mod:`.plots`) and the parameter set ``SbwVehicle.ssp`` ships
(:mod:`.parameter_set`).
"""
