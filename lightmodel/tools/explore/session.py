"""The explorer's server side, without the web page: two linked views, settings, readouts, saving.

Defines
-------
ExploreSession
    A lightmodel view and a VTK view of the same mesh (two off-screen
    plotters sharing one camera), changed by :meth:`ExploreSession.update`
    and measured by :meth:`ExploreSession.readouts`; :meth:`ExploreSession.save`
    writes the scene file that ``lightmodel render`` draws as the lightmodel
    view was drawn.

The web page (:mod:`lightmodel.tools.explore.app`) only binds controls to
this object, so everything here is tested without a browser.
"""

from __future__ import annotations

import dataclasses
import os
import time
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any, cast

import numpy as np
import pyvista as pv

import lightmodel as lm
from lightmodel.camera import place_camera
from lightmodel.options import MODEL_SHADINGS

from .saving import SaveTarget
from .scene import ExploreScene, scene_to_toml

__all__ = ["ExploreSession", "vtk_equivalent"]


def vtk_equivalent(material: lm.Material,
                   lights: Sequence[lm.Light]) -> tuple[dict[str, Any], list[dict[str, Any]], list[str]]:
    """The vtkProperty values and VTK lights closest to lightmodel's (the gallery's conversion)."""
    from lightmodel.tools.gallery.equivalent import vtk_equivalent as convert

    return convert(material, lights)


class ExploreSession:
    """The two views of ``scene`` and everything the page shows about them.

    Parameters
    ----------
    scene : ExploreScene
        What to show; material and lights left None are resolved here, once:
        the actor's colour with ka 0.1, ks 0.5, shininess 30 (a highlight to
        explore), and pyvista's light kit.

    Examples
    --------
    >>> from lightmodel.tools.explore.scene import scene_from_argument
    >>> s = ExploreSession(scene_from_argument(example="sphere"))
    >>> s.update(shininess=50.0)
    >>> s.scene.material.ns
    50.0
    >>> s.readouts(reference=False)["backend"]
    'shader'
    >>> s.close()
    """

    def __init__(self, scene: ExploreScene):
        self.scene = scene
        mesh = scene.load_mesh()
        size = list(scene.window_size)
        self.lm_plotter = pv.Plotter(off_screen=True, window_size=size)
        self.vtk_plotter = pv.Plotter(off_screen=True, window_size=size)
        for pl in (self.lm_plotter, self.vtk_plotter):
            pl.set_background(scene.background)
        self.lm_actor = self.lm_plotter.add_mesh(mesh, **scene.mesh_kwargs)
        self.vtk_actor = self.vtk_plotter.add_mesh(mesh, **scene.mesh_kwargs)
        if scene.material is None:  # a mesh or an example: pyvista's colour, with a highlight to explore
            base = lm.material_from_property(self.lm_actor.prop)
            scene.material = base.replace(ambient=0.1, specular=0.5, shininess=30.0)
        if scene.lights is None:
            scene.lights = lm.lights_from_renderer(self.lm_plotter.renderer)
        self._place_camera(scene.camera)
        self.vtk_plotter.renderer.camera = self.lm_plotter.renderer.camera  # one camera: the views are linked
        self.error: str | None = None
        self._apply()

    @property
    def material(self) -> lm.Material:
        """The scene's material (resolved by the constructor, so never None here)."""
        if self.scene.material is None:
            raise RuntimeError("the session's material is resolved when it is built")
        return self.scene.material

    @property
    def lights(self) -> tuple[lm.Light, ...]:
        """The scene's lights (resolved by the constructor, so never None here)."""
        if self.scene.lights is None:
            raise RuntimeError("the session's lights are resolved when it is built")
        return self.scene.lights

    # ------------------------------------------------------------------ settings
    def _place_camera(self, cam: dict[str, Any]) -> None:
        """As ``lightmodel render`` places it (:func:`lightmodel.camera.place_camera`)."""
        place_camera(self.lm_plotter, cam)

    def camera_now(self) -> dict[str, Any]:
        """The shared camera as scene-file keys (what :meth:`save` writes)."""
        c = self.lm_plotter.camera
        return {"position": tuple(map(float, c.position)), "focal_point": tuple(map(float, c.focal_point)),
                "view_up": tuple(map(float, c.up)), "view_angle": float(c.view_angle),
                "parallel_projection": bool(c.parallel_projection)}

    def update(self, *, material: lm.Material | None = None, lights: Iterable[lm.Light] | None = None,
               shininess: float | None = None, **apply_keywords: Any) -> None:
        """Change the material (or only its shininess), the lights or any keyword of ``lm.apply``.

        A value that ``lm.apply`` rejects leaves the views as they were and
        is kept in :attr:`error` (the page shows it).
        """
        scene = self.scene
        new = dataclasses.replace(scene)
        if material is not None:
            new.material = material
        if shininess is not None:
            new.material = (material if material is not None else self.material).replace(shininess=shininess)
        if lights is not None:
            new.lights = tuple(lights)
        for key, value in apply_keywords.items():
            if not hasattr(new, key):
                raise TypeError(f"unknown setting {key!r}")
            setattr(new, key, value)
        old, self.scene = self.scene, new
        try:
            self._apply()
        except (TypeError, ValueError, lm.BackendUnavailable) as exc:
            self.scene = old
            self._apply()
            self.error = f"{type(exc).__name__}: {exc}"
            return
        self.error = None

    def _apply(self) -> None:
        s = self.scene
        lm.apply(self.lm_actor, s.material, s.lights, shading=s.shading, backend=s.backend,
                 tolerance=s.tolerance, color_space=s.color_space)
        prop, vtk_lights, notes = vtk_equivalent(self.material, self.lights)
        from lightmodel.tools.gallery.equivalent import set_vtk_property

        set_vtk_property(self.vtk_actor.GetProperty(), prop)
        renderer = self.vtk_plotter.renderer
        renderer.RemoveAllLights()
        # the lights vtk_equivalent gives a VTK light, in order (ambient and hemisphere lights are folded into
        # the property's ambient colour)
        lit_lights = [light for light in self.lights if isinstance(light, (lm.PointLight, lm.DirectionalLight))]
        for spec, light in zip(vtk_lights, lit_lights, strict=False):
            vl = pv.Light(position=spec["position"], focal_point=spec["focal_point"], color=spec["color"],
                          intensity=spec["intensity"], positional=spec["kind"] == "positional",
                          light_type="camera light" if light.frame == "camera" else "scene light")
            if spec["kind"] == "positional":
                vl.cone_angle = float(getattr(light, "cone_angle", 90.0))
                vl.exponent = float(getattr(light, "exponent", 1.0))
                vl.attenuation_values = tuple(cast(lm.PointLight, light).attenuation)
            renderer.AddLight(vl)
        self.vtk_notes = notes

    # ------------------------------------------------------------------ readouts
    def render(self) -> None:
        """Render both views now."""
        for pl in (self.lm_plotter, self.vtk_plotter):
            pl.render_window.Render()

    def frame_ms(self) -> dict[str, float]:
        """Milliseconds of one frame of each view (a render with glFinish, median of 3)."""
        out: dict[str, float] = {}
        for name, pl in (("lightmodel", self.lm_plotter), ("vtk", self.vtk_plotter)):
            times: list[float] = []
            for _ in range(3):
                t = time.perf_counter()
                pl.render_window.Render()
                pl.render_window.WaitForCompletion()
                times.append((time.perf_counter() - t) * 1e3)
            out[name] = float(np.median(times))
        return out

    def lightmodel_image(self) -> np.ndarray:
        """The lightmodel view as the server's render window holds it, (H, W, 3) uint8."""
        self.lm_plotter.render_window.Render()
        return np.asarray(self.lm_plotter.screenshot(return_img=True))[..., :3].copy()

    def reference_delta_e(self) -> dict[str, Any]:
        """ΔE2000 mean/p95/max of the lightmodel view against its per-pixel NumPy reference."""
        from lightmodel.metrics import delta_e_image, erode, summarize

        shading = self.drawn_shading()
        img = self.lightmodel_image()
        ref, info = lm.render_reference(self.lm_plotter, shading=shading, return_info=True)
        ref8 = np.round(ref * 255).astype(np.uint8)
        return summarize(delta_e_image(img, ref8), erode(info["mask"], 1))

    def drawn_shading(self) -> str:
        """The model's mode the lightmodel view draws: ``"vtk"`` is flat for a flat property, else per fragment."""
        shading = lm.lighting_of(self.lm_actor).shading
        if shading in MODEL_SHADINGS:
            return shading
        flat = self.lm_actor.GetProperty().GetInterpolation() == 0  # VTK_FLAT
        return "flat" if flat else "phong"

    def variant_size(self) -> int:
        """Characters of GLSL the shader variant adds to VTK's shaders (0 on the NumPy backend)."""
        lit = lm.lighting_of(self.lm_actor)
        if lit is None or lit.backend != "shader":
            return 0
        code = lm.glsl(lit.material, lit.lights, self.drawn_shading(), color_space=lit.color_space)
        return sum(len(code[stage]) for stage in ("vertex", "fragment", "geometry"))

    def readouts(self, *, reference: bool = True) -> dict[str, Any]:
        """Everything the page shows about the views; ``reference=False`` skips the ΔE (the slow part)."""
        lit = lm.lighting_of(self.lm_actor)
        ms = self.frame_ms()
        out: dict[str, Any] = {
            "frame_ms_lightmodel": ms["lightmodel"],
            "frame_ms_vtk": ms["vtk"],
            "backend": None if lit is None else lit.backend,
            "shading": None if lit is None else lit.shading,
            "auto_choice": lit.shading if lit is not None and self.scene.shading == "auto" else None,
            "variant_chars": self.variant_size(),
            "vtk_notes": list(self.vtk_notes),
            "error": self.error,
        }
        if reference:
            out["delta_e"] = self.reference_delta_e()
        return out

    # ------------------------------------------------------------------ saving
    def scene_text(self) -> str:
        """The scene file of the lightmodel view as it is now (camera included)."""
        return scene_to_toml(dataclasses.replace(self.scene, camera=self.camera_now()))

    def save(self, path: str | os.PathLike[str]) -> Path:
        """Write :meth:`scene_text` to ``path``, replacing a file there (a temporary file renamed into
        place; a symlink is refused). The page saves through its :class:`SaveTarget` instead, which asks
        before replacing."""
        target = SaveTarget(path)
        target.write(self.scene_text(), replace=True)
        return target.path

    def close(self) -> None:
        for pl in (self.lm_plotter, self.vtk_plotter):
            pl.close()
