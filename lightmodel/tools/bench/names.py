"""The names of the scenes ``lightmodel bench`` measures, importable without VTK (for the command's help).

Defines
-------
SCENES
    The scenes the grid can measure (:mod:`lightmodel.tools.bench.grid` builds them).
"""

__all__ = ["SCENES"]

#: The scenes the grid can measure.
SCENES = ("sphere", "torus", "superquadric", "airplane")
