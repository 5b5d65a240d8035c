"""The names ``lightmodel bench`` takes, importable without VTK (for the command's help).

Defines
-------
SCENES
    The scenes the grid can measure (:mod:`lightmodel.tools.bench.grid` builds them).
MICRO
    The micro-benchmarks, ``lightmodel bench NAME`` (:mod:`lightmodel.tools.bench.micro`).
"""

__all__ = ["SCENES", "MICRO"]

#: The scenes the grid can measure.
SCENES = ("sphere", "torus", "superquadric", "airplane")

#: The micro-benchmarks, by the name ``lightmodel bench NAME`` takes.
MICRO = ("shade", "compile", "numpy-backend", "dask-disk")
