"""Analysis of the FMUs beyond a time run: linearization from the FMUs' own directional
derivatives (:mod:`.linearize`; the car at an operating point, :mod:`.linearize_vehicle`),
parameter sensitivities at the start point (:mod:`.sensitivities`), the analytic references
they are compared with (the bicycle model, :mod:`.bicycle`; Horiuchi's rear-steer law as a
state feedback, :mod:`.horiuchi`), and helpers for driving Vehicle4WS.fmu from Python
(:mod:`.vehicle`, for the examples and tests).
"""
