"""Tests of plugins/ (the pyvista plugin lightmodel_pyvista)."""
