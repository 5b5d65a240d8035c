"""docs/tour.ipynb runs top to bottom (nbclient, pyvista's static backend) and shows its pictures;
its client-mode cell sends lightmodel's shaders to the browser (checked in the vtk.js scene it embeds)."""

from __future__ import annotations

import base64
import io
import json
import os
import zipfile
from pathlib import Path

import nbformat
from nbclient import NotebookClient

from lightmodel.export import BAKED_ARRAY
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
    _client_mode_cell_draws_lightmodel_live(nb)


def _replacements(node):
    """Every vtk.js shader replacement in a serialised scene tree."""
    if isinstance(node, dict):
        found = list(node.get("ShaderReplacements", []))
        return found + [r for v in node.values() for r in _replacements(v)]
    if isinstance(node, list):
        return [r for v in node for r in _replacements(v)]
    return []


def _client_mode_cell_draws_lightmodel_live(nb):
    """The "html" cell (vtk.js in the browser, as "client") embeds a scene whose mappers carry
    lightmodel's Phong, Gouraud and flat code, with nothing baked and no warning."""
    (cell,) = [c for c in nb.cells if c.cell_type == "code" and 'jupyter_backend="html"' in c.source]
    outputs = cell.outputs
    assert not [o for o in outputs if o.output_type == "stream" and "lightmodel" in o.text]  # no baking warning
    (view,) = [o.data["application/vnd.jupyter.widget-view+json"]["model_id"] for o in outputs
               if "application/vnd.jupyter.widget-view+json" in o.get("data", {})]
    state = nb.metadata["widgets"]["application/vnd.jupyter.widget-state+json"]["state"][view]["state"]
    with zipfile.ZipFile(io.BytesIO(base64.b64decode(state["scene"]))) as z:
        scene = json.loads(z.read("index.json"))
    code = "\n".join(r["replacementValue"] for r in _replacements(scene))
    for mode in ("phong", "gouraud", "flat"):
        assert f"lightmodel: {mode} lighting" in code, mode
    assert BAKED_ARRAY not in json.dumps(scene)
