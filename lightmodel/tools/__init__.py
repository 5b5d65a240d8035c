"""Tools users run on top of the library: the gallery, the benchmarks and the explorer.

The top layer: these packages import the core; nothing in the core imports
them. Each has a command (``lightmodel gallery``, ``lightmodel bench``) and
runs from an installed wheel: bundled data is read through
:mod:`importlib.resources`, output goes under ``--out`` (relative to the
current folder), never into the installed package.

Defines
-------
gallery
    The comparison gallery: lightmodel beside VTK's built-in lighting, as a
    static web page.
bench
    The speed/accuracy grid behind the gallery's Trade-offs page, its
    property sweeps, and the frame-rate benchmark.
explore
    ``lightmodel explore``: an interactive trame page, lightmodel beside VTK's
    lighting.
"""
