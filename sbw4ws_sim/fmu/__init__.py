"""FMU access: everything that touches an ``.fmu`` through fmpy.

- :mod:`.importer`: the FMI 2.0 importer on fmpy's low-level classes (own logger, every call
  checked), the one way the package calls an FMU;
- :mod:`.model`: opening one ``.fmu`` file with the checks a user's mistake needs, and the
  facts about a model (variables, units, start values);
- :mod:`.enumerations`: the FMUs' enumerations from their TypeDefinitions, items by name;
- :mod:`.master`: the fixed-step Gauss–Seidel master of a system of FMUs wired by an SSD,
  stepping in the order of :mod:`.order`;
- :mod:`.composite`: running ``SbwVehicle.fmu``, the whole car as one FMU;
- :mod:`.cosim`: instances wired by hand (a part of the car, for the examples and tests).
"""
