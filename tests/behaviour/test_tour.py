"""docs/tour.ipynb runs top to bottom (nbclient, pyvista's static backend) and shows its pictures."""

from __future__ import annotations

import os
from pathlib import Path

import nbformat
from nbclient import NotebookClient

from tests.support.render import require_gl

TOUR = Path(__file__).resolve().parents[2] / "docs" / "tour.ipynb"


def test_tour_runs_and_shows_its_images(tmp_path):
    require_gl()
    nb = nbformat.read(TOUR, as_version=4)
    os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")
    NotebookClient(nb, timeout=300, kernel_name="python3", resources={"metadata": {"path": str(tmp_path)}}).execute()
    outputs = [o for cell in nb.cells if cell.cell_type == "code" for o in cell.get("outputs", [])]
    assert not [o for o in outputs if o.output_type == "error"]
    images = [o for o in outputs if any(k.startswith("image/") for k in o.get("data", {}))]
    shows = sum(cell.source.count("pl.show()") for cell in nb.cells if cell.cell_type == "code")
    assert shows >= 3 and len(images) == shows  # one picture per `pl.show()`
