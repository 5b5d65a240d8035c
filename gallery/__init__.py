"""The bundled gallery scenes (installed as ``lightmodel.tools.gallery.scenes``).

Each ``NN_name.py`` here is one scene script for ``lightmodel gallery``; see
:mod:`lightmodel.tools.gallery` for how one looks. Edit them here; the wheel
ships them as package data, found through :mod:`importlib.resources`.
"""
